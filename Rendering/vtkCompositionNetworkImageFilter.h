/**
 * @class   vtkCompositionNetworkImageFilter
 * @brief   Renders a tetrahedral volume for a camera into a vtkImageData,
 *          with no window and no X server.
 *
 * The whole projected-tetrahedra pipeline of Wittenbrink (1998), Figure 1:
 * step I (vtkTetrahedralMeshPreprocessor: any cells in, clean tetrahedra
 * out), step II (a TetFlow visibility sort: by default the circumscribing
 * sphere sort where the mesh is Delaunay, the topological sort elsewhere),
 * steps III-VI (Shirley-Tuchman classification and scan conversion with
 * the exact ray-segment integral per pixel).  The composition-network steps
 * (NumberOfRenderers > 1) build on the same renderer.
 *
 * Input: a vtkDataSet with 3D cells and a scalar, chosen with
 * SetInputArrayToProcess(0, 0, 0, association, name) (default: the active
 * point scalars).  Parameters: Camera (required), VolumeProperty (required;
 * colour or gray transfer function, scalar opacity and
 * ScalarOpacityUnitDistance of component 0, with the attenuation convention
 * of vtkUnstructuredGridLinearRayIntegrator: opacity / unit distance),
 * Size (pixels), SortMethod, ResetClippingRange.
 * Output: vtkImageData of Size[0] x Size[1] x 1 with the point array "RGBA"
 * (4 floats, premultiplied by alpha, over a transparent background).
 */

#ifndef vtkCompositionNetworkImageFilter_h
#define vtkCompositionNetworkImageFilter_h

#include "tetflowRenderingModule.h"
#include "vtkCamera.h"  // for vtkNew
#include "vtkImageAlgorithm.h"
#include "vtkNew.h"
#include "vtkVolumeProperty.h"  // for vtkNew

#include <memory>
#include <string>

class vtkColorTransferFunction;
class vtkCompositionNetworkSimulator;
class vtkImageData;
class vtkMatrix4x4;
class vtkPiecewiseFunction;
class vtkTetrahedralMeshPreprocessor;
class vtkUnstructuredGrid;

namespace tetflow
{
class VolumeRenderEngine;
}

class TETFLOWRENDERING_EXPORT vtkCompositionNetworkImageFilter : public vtkImageAlgorithm
{
public:
  static vtkCompositionNetworkImageFilter* New();
  vtkTypeMacro(vtkCompositionNetworkImageFilter, vtkImageAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum SortMethods
  {
    SORT_AUTOMATIC = 0,
    SORT_CIRCUMSPHERE = 1,
    SORT_TOPOLOGICAL = 2,
    SORT_CENTROID = 3
  };

  ///@{
  /** The camera to render for (required). */
  virtual void SetCamera(vtkCamera*);
  vtkGetObjectMacro(Camera, vtkCamera);
  ///@}

  ///@{
  /** Transfer functions and unit distance (required). */
  virtual void SetVolumeProperty(vtkVolumeProperty*);
  vtkGetObjectMacro(VolumeProperty, vtkVolumeProperty);
  ///@}

  ///@{
  /**
   * Without a Camera object, the camera is made from these (the view
   * properties a ParaView proxy passes): position, focal point, view up,
   * view angle (degrees), parallel projection and its scale.  Defaults are
   * vtkCamera's.
   */
  vtkSetVector3Macro(CameraPosition, double);
  vtkGetVector3Macro(CameraPosition, double);
  vtkSetVector3Macro(CameraFocalPoint, double);
  vtkGetVector3Macro(CameraFocalPoint, double);
  vtkSetVector3Macro(CameraViewUp, double);
  vtkGetVector3Macro(CameraViewUp, double);
  vtkSetMacro(CameraViewAngle, double);
  vtkGetMacro(CameraViewAngle, double);
  vtkSetMacro(CameraParallelProjection, bool);
  vtkGetMacro(CameraParallelProjection, bool);
  vtkSetMacro(CameraParallelScale, double);
  vtkGetMacro(CameraParallelScale, double);
  ///@}

  ///@{
  /**
   * Without a VolumeProperty object, the property is made from these: a
   * colour transfer function (ParaView's colour map, a
   * vtkDiscretizableColorTransferFunction, will do), a scalar opacity
   * function and the unit distance (default 1).  With neither function
   * (nor a property), this filter renders with a grey ramp and an opacity
   * rising from 0 to 1 over the scalars' range (the distributed filter
   * needs them given: its ranks see parts of the range).
   */
  virtual void SetColorTransferFunction(vtkColorTransferFunction*);
  vtkGetObjectMacro(ColorTransferFunction, vtkColorTransferFunction);
  virtual void SetScalarOpacityFunction(vtkPiecewiseFunction*);
  vtkGetObjectMacro(ScalarOpacityFunction, vtkPiecewiseFunction);
  vtkSetMacro(ScalarOpacityUnitDistance, double);
  vtkGetMacro(ScalarOpacityUnitDistance, double);
  ///@}

  ///@{
  /** The topology of the composition network (GetNetwork()->SetTopology). */
  void SetNetworkTopology(int topology);
  int GetNetworkTopology();
  ///@}

  ///@{
  /** Optional model-to-world matrix of the volume (like vtkVolume's). */
  virtual void SetModelMatrix(vtkMatrix4x4*);
  vtkGetObjectMacro(ModelMatrix, vtkMatrix4x4);
  ///@}

  ///@{
  /** Image size in pixels, each in 1..16384.  Default 512 x 512. */
  vtkSetVector2Macro(Size, int);
  vtkGetVector2Macro(Size, int);
  ///@}

  ///@{
  /**
   * Number of simulated renderer boards, 1..4096 (default 1).  With R > 1
   * the mesh is partitioned into R regions (vtkObjectSpacePartitioner),
   * each board renders its region's cells with every ray segment clipped to
   * the region's box into a layer of its own, and the layers are composited
   * front to back in the view's order of the regions
   * (vtkLayerVisibilityOrder): the paper's Figure 6.  The image is the R = 1
   * image to rounding.
   */
  vtkSetMacro(NumberOfRenderers, int);
  vtkGetMacro(NumberOfRenderers, int);
  ///@}

  ///@{
  /** The partition: vtkObjectSpacePartitioner::KD_TREE (default) or SLABS. */
  vtkSetClampMacro(PartitionMethod, int, 0, 1);
  vtkGetMacro(PartitionMethod, int);
  ///@}

  ///@{
  /** The partition's cost model: vtkObjectSpacePartitioner::COST_CELLS
   *  (balances tetrahedra a board, what a geometry-bound board like
   *  PixelFlow's needs) or COST_AREA (default: balances fragments, what
   *  TetFlow's software boards spend their time on). */
  vtkSetClampMacro(PartitionCost, int, 0, 1);
  vtkGetMacro(PartitionCost, int);
  ///@}

  ///@{
  /** Visibility sort: SORT_AUTOMATIC (default), SORT_CIRCUMSPHERE,
   *  SORT_TOPOLOGICAL or SORT_CENTROID. */
  vtkSetClampMacro(SortMethod, int, SORT_AUTOMATIC, SORT_CENTROID);
  vtkGetMacro(SortMethod, int);
  ///@}

  ///@{
  /** Fit the near and far planes to the data before rendering, as
   *  vtkRenderer::ResetCameraClippingRange does (the camera itself is not
   *  changed).  Default on. */
  vtkSetMacro(ResetClippingRange, bool);
  vtkGetMacro(ResetClippingRange, bool);
  vtkBooleanMacro(ResetClippingRange, bool);
  ///@}

  ///@{
  /** Fit the camera to the data before rendering, as vtkRenderer::ResetCamera
   *  does (a copy of it: the camera given is not changed): the focal point
   *  at the bounds' centre, the eye back along the camera's own direction
   *  until the bounding sphere fills the view angle (parallel: the scale is
   *  its radius).  Default off; the ParaView proxy's default is on. */
  vtkSetMacro(FitCamera, bool);
  vtkGetMacro(FitCamera, bool);
  vtkBooleanMacro(FitCamera, bool);
  ///@}

  ///@{
  /** Whether a frame whose view is the last frame's (the same camera,
   *  model matrix, image size, sort and mesh, bit for bit) reuses that
   *  frame's projection, visibility order and tile lists, so that only the
   *  scan conversion and the integrals run again: editing the transfer
   *  function with the camera still.  The image is the same bits either
   *  way.  Default on. */
  vtkSetMacro(ReuseUnchangedView, bool);
  vtkGetMacro(ReuseUnchangedView, bool);
  vtkBooleanMacro(ReuseUnchangedView, bool);
  ///@}

  ///@{
  /** Statistics of the last frame. */
  /** Whether it reused the frame before's projection, order and tiles (on
   *  every board); its sort and binning times are then 0. */
  bool GetReusedView();
  vtkIdType GetNumberOfTetrahedra();
  vtkIdType GetNumberOfRenderedTetrahedra();
  /** Tetrahedra per Shirley-Tuchman class 1..4; 0: clipped by the near plane. */
  vtkIdType GetClassCount(int projectionClass);
  vtkIdType GetNumberOfTriangles();
  vtkIdType GetNumberOfFragments();
  vtkIdType GetNumberOfCycleBreaks();
  /** Seconds.  The sort's is the visibility order's: with the topological
   *  sort its gap relations too, and the order's cut into tiles (done beside
   *  its serial loop); binning is that cut after the other sorts.  The
   *  projection's is the vertices' projection, the tetrahedra's pixel boxes
   *  and their Shirley-Tuchman classes. */
  double GetSortTime();
  double GetProjectionTime();
  double GetBinningTime();
  double GetRasterTime();
  double GetFrameTime();
  /** Compositing the boards' layers through the network (R > 1), seconds. */
  double GetCompositeTime();
  const char* GetSortName();
  const char* GetSortReason();
  /** Partition of the last frame: max/mean region cost, cells in all
   *  regions / cells, the i-th board in compositing order, and per board
   *  its fragments and its time in seconds. */
  double GetLoadBalance();
  double GetReplicationFactor();
  int GetBoardOrder(int i);
  vtkIdType GetBoardFragments(int board);
  vtkIdType GetBoardTetrahedra(int board);
  double GetBoardTime(int board);
  /** Whether the renderer's AVX2 kernels run in this process: the
   *  processor has AVX2 and FMA, and the environment variable
   *  TETFLOW_NO_SIMD was not set (to anything but 0) when it first asked.
   *  Otherwise the scalar code renders (the same fragments; the integral in
   *  double). */
  static bool UsesAVX2Kernels();
  /** The composition network the boards' layers go through (topology,
   *  screen regions, link and compositing rates); its last timeline and
   *  frame time (boards start sending when their measured rendering is
   *  done). */
  vtkCompositionNetworkSimulator* GetNetwork();

  ///@{
  /** Boards start on the network when their rendering here is done
   *  (TIMING_MEASURED, default) or after PixelFlow's rendering rate, 10^6
   *  alpha-blended triangles/s a board (TIMING_PIXELFLOW, the paper's eq. 2). */
  enum NetworkTimings
  {
    TIMING_MEASURED = 0,
    TIMING_PIXELFLOW = 1
  };
  vtkSetClampMacro(NetworkTiming, int, TIMING_MEASURED, TIMING_PIXELFLOW);
  vtkGetMacro(NetworkTiming, int);
  ///@}

  /** Copies board r's layer of the last frame (premultiplied RGBA, like the
   *  output) into image; with one board that is the output itself.  False
   *  if there is no such board. */
  bool GetLayer(int board, vtkImageData* image);
  /** Time of the last preprocessing (step I), seconds; 0 when cached. */
  vtkGetMacro(PreprocessTime, double);
  /** Bytes the renderer holds between frames (prepared meshes and their
   *  caches, the sorts, per-frame buffers, board layers), and those of
   *  step I's tetrahedral copy of the input. */
  vtkIdType GetRendererMemory();
  vtkIdType GetPreprocessedMeshMemory();
  ///@}

  /** The preprocessor of step I (for its counts of degenerate tets etc.). */
  vtkTetrahedralMeshPreprocessor* GetPreprocessor();

  vtkMTimeType GetMTime() override;

protected:
  vtkCompositionNetworkImageFilter();
  ~vtkCompositionNetworkImageFilter() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  /** The camera and property in use: the objects, else those made from
   *  the vectors and functions, else the default grey ramp where this
   *  filter uses it (null if none applies). */
  vtkCamera* GetActiveCamera();
  vtkVolumeProperty* GetActiveVolumeProperty();
  bool CheckParameters();
  /** The default grey ramp and opacity over [lo, hi]. */
  void SetDefaultProperty(double lo, double hi);
  /** The scalar array chosen (SetInputArrayToProcess), as a string. */
  std::string ArraySelectionKey();
  /** Step I on the input: its tetrahedra (cached), or null after an error. */
  vtkUnstructuredGrid* PrepareTetrahedra(vtkDataSet* input);
  /** Steps II-VII of tets into output (Size, "RGBA"), the near and far
   *  planes fitted to fitBounds, every ray segment clipped to clipBox if
   *  given (one board of a distributed partition). */
  bool RenderTetrahedra(vtkUnstructuredGrid* tets, bool cellScalars, const double fitBounds[6],
    const double* clipBox, vtkImageData* output);

  vtkCamera* Camera = nullptr;
  vtkVolumeProperty* VolumeProperty = nullptr;
  double CameraPosition[3] = { 0, 0, 1 };
  double CameraFocalPoint[3] = { 0, 0, 0 };
  double CameraViewUp[3] = { 0, 1, 0 };
  double CameraViewAngle = 30.0;
  bool CameraParallelProjection = false;
  double CameraParallelScale = 1.0;
  vtkColorTransferFunction* ColorTransferFunction = nullptr;
  vtkPiecewiseFunction* ScalarOpacityFunction = nullptr;
  double ScalarOpacityUnitDistance = 1.0;
  vtkNew<vtkCamera> InternalCamera;
  vtkNew<vtkVolumeProperty> InternalProperty;
  vtkMatrix4x4* ModelMatrix = nullptr;
  int Size[2] = { 512, 512 };
  int NumberOfRenderers = 1;
  int PartitionMethod = 0;
  int PartitionCost = 1;
  int NetworkTiming = TIMING_MEASURED;
  int SortMethod = SORT_AUTOMATIC;
  bool ResetClippingRange = true;
  bool FitCamera = false;
  bool ReuseUnchangedView = true;
  double PreprocessTime = 0.0;
  // The grey ramp used without a property or functions (in-process only).
  vtkNew<vtkVolumeProperty> DefaultProperty;
  double DefaultRange[2] = { 0.0, 0.0 };  // its functions' range (none yet)
  bool UseDefaultProperty = false;

  std::unique_ptr<tetflow::VolumeRenderEngine> Engine;
  vtkTetrahedralMeshPreprocessor* Preprocessor;

private:
  std::string SortNameCache, SortReasonCache, ArrayRequestKey;

  vtkCompositionNetworkImageFilter(const vtkCompositionNetworkImageFilter&) = delete;
  void operator=(const vtkCompositionNetworkImageFilter&) = delete;
};

#endif
