// What the image filter and the mapper share: preprocessing of the input
// (vtkTetrahedralMeshPreprocessor), the prepared mesh, the transfer function
// and the visibility sort, each cached until its input changes, and one
// frame rendered through the rasterizer.

#ifndef tetflowVolumeRenderEngine_h
#define tetflowVolumeRenderEngine_h

#include "tetflowPreparedMesh.h"
#include "tetflowProjectedTetrahedraRasterizer.h"
#include "tetflowTransferFunction.h"

#include "vtkSmartPointer.h"

#include <algorithm>
#include <functional>
#include <memory>
#include <string>
#include <vector>

class vtkCompositionNetworkSimulator;
class vtkCamera;
class vtkDataArray;
class vtkDataSet;
class vtkTetFlowVisibilitySort;
class vtkVolumeProperty;

namespace tetflow
{

enum class SortMethod
{
  Automatic = 0,     // circumsphere where the mesh is Delaunay, topological elsewhere
  Circumsphere = 1,
  Topological = 2,
  Centroid = 3
};

class VolumeRenderEngine
{
public:
  VolumeRenderEngine();
  ~VolumeRenderEngine();

  /** Prepares (or reuses) the mesh of a dataset and its scalar array, which
   *  must be point or cell data of it (one component is used: the first). */
  bool SetInput(vtkDataSet* input, vtkDataArray* scalars, std::string& error);

  /** Renders a frame into rgba (width * height * 4 floats).  False, with
   *  error set, on a view that cannot be rendered (checked first: a
   *  non-finite or degenerate camera, model matrix or transfer function, a
   *  unit distance that is not positive) or when memory runs out. */
  bool Render(vtkVolumeProperty* property, vtkCamera* camera, vtkMatrix4x4* modelToWorld,
    int width, int height, const float* depth, float* rgba, std::string& error);
  /** Why camera, modelToWorld (may be null) and property cannot be
   *  rendered, or empty; checkClipping: the camera's clipping range too. */
  static std::string CheckView(vtkVolumeProperty* property, vtkCamera* camera, vtkMatrix4x4* modelToWorld,
    bool checkClipping);

  SortMethod Method = SortMethod::Automatic;
  /** A frame of the last frame's view reuses its projection, order and
   *  tiles (ProjectedTetrahedraRasterizer::ReuseUnchangedView), on every
   *  board. */
  bool ReuseUnchangedView = true;
  /** With one renderer: the box (xmin, xmax, ymin, ymax, zmin, zmax) every
   *  ray segment is clipped to, as a board of a partition clips to its
   *  region (a distributed board, vtkPCompositionNetworkImageFilter); empty
   *  for none. */
  std::vector<double> ClipBox;
  /** Renderer boards (regions of vtkObjectSpacePartitioner), 1..4096. */
  int NumberOfRenderers = 1;
  int PartitionMethod = 0;  // vtkObjectSpacePartitioner::KD_TREE or SLABS
  int PartitionCost = 1;    // vtkObjectSpacePartitioner::COST_CELLS or COST_AREA
  /** The composition network the layers go through (R > 1); its timeline
   *  takes each board's measured render time as its start. */
  vtkSmartPointer<vtkCompositionNetworkSimulator> Network;
  /** Where the network's timeline starts each board: when its measured
   *  rendering here ends (0), or after PixelFlow's rate of 10^6 triangles/s
   *  a board for its tetrahedra and their triangles (1). */
  int NetworkTiming = 0;
  /** Per-board statistics of the last frame (one entry when unpartitioned). */
  std::vector<FrameStatistics> BoardStats;
  /** Front-to-back order of the boards in the last frame. */
  std::vector<int> BoardOrder;
  /** The size (width, height) the board layers were last rendered at. */
  int LayerSize[2] = { 0, 0 };
  /** Board r's layer of the last frame (LayerSize's width * height * 4
   *  floats), or null; with one board there is no separate layer (it is
   *  the image). */
  const float* Layer(int r) const
  {
    const size_t n = this->Layers.size() / std::max<size_t>(1, this->BoardStats.size());
    return (this->BoardStats.size() > 1 && r >= 0 && r < static_cast<int>(this->BoardStats.size()))
      ? &this->Layers[n * r]
      : nullptr;
  }
  /** Region boxes (6 per board) of the partition in use. */
  std::vector<double> RegionBoxes;
  double LoadBalance = 1.0, ReplicationFactor = 1.0;
  FrameStatistics Stats;
  std::string SortReason;  // why the automatic choice was made
  const PreparedMesh& Mesh() const { return *this->Prepared; }
  /** Bytes held between frames: prepared meshes, caches, sorts, per-frame
   *  buffers and board layers (not the preprocessed input). */
  size_t MemoryBytes() const;
  /** Progress of a frame, 0..1, reported between its stages. */
  void SetProgress(std::function<void(double)> progress) { this->Rasterizer.Progress = progress; }

private:
  bool RenderFrame(vtkVolumeProperty* property, vtkCamera* camera, vtkMatrix4x4* modelToWorld, int width, int height,
    const float* depth, float* rgba, std::string& error);
  std::unique_ptr<PreparedMesh> Prepared;
  vtkDataSet* PreparedInput = nullptr;
  vtkDataArray* PreparedScalars = nullptr;
  vtkMTimeType PreparedTime = 0;
  TransferFunction TF;
  vtkVolumeProperty* TFProperty = nullptr;
  vtkMTimeType TFTime = 0;
  double TFRange[2] = { 0, 0 };
  vtkSmartPointer<vtkTetFlowVisibilitySort> Sorts[4];
  // The partition: one prepared mesh per board, rebuilt when the input, the
  // number of boards or the method change.
  bool PreparePartition(std::string& error);
  int SortFor(const PreparedMesh& mesh, std::string& reason) const;
  // A board renders on its own: its mesh, rasterizer, sorts and camera.
  struct Board
  {
    std::unique_ptr<PreparedMesh> Mesh;
    ProjectedTetrahedraRasterizer Rasterizer;
    vtkSmartPointer<vtkTetFlowVisibilitySort> Sorts[4];
    vtkSmartPointer<vtkCamera> Camera;
    std::string Error, SortReason;
  };
  std::vector<std::unique_ptr<Board>> Boards;
  int BoardsFor = 0, BoardsMethod = -1, BoardsCost = -1;
  vtkMTimeType BoardsTime = 0;
  std::vector<float> Layers;
  ProjectedTetrahedraRasterizer Rasterizer;
};

}

#endif
