/**
 * @class   vtkCompositionNetworkVolumeMapper
 * @brief   Drop-in replacement for vtkProjectedTetrahedraMapper and
 *          vtkUnstructuredGridVolumeRayCastMapper: exact projected
 *          tetrahedra in software, for any number of simulated renderers.
 *
 * Put it in a vtkVolume like VTK's unstructured-grid mappers.  It honours the
 * vtkVolumeProperty of the volume (colour or gray transfer function, scalar
 * opacity, ScalarOpacityUnitDistance; attenuation = opacity / unit distance
 * as in vtkUnstructuredGridLinearRayIntegrator), the volume's matrix, the
 * mapper's scalar selection (ScalarMode, SelectScalarArray), and opaque
 * geometry already in the depth buffer: rays stop at it, and the volume is
 * blended over it with premultiplied alpha.
 *
 * Internally: vtkTetrahedralMeshPreprocessor (step I, cached), a visibility
 * sort (step II, automatic choice), the Shirley-Tuchman projection with the
 * exact per-pixel ray integral (III-VI) on all cores (vtkSMPTools).  The
 * image is drawn into the viewport with one textured quad.
 */

#ifndef vtkCompositionNetworkVolumeMapper_h
#define vtkCompositionNetworkVolumeMapper_h

#include "tetflowRenderingModule.h"
#include "vtkUnstructuredGridVolumeMapper.h"

#include <memory>
#include <string>
#include <vector>

class vtkTetrahedralMeshPreprocessor;
namespace tetflow
{
class VolumeRenderEngine;
}

class TETFLOWRENDERING_EXPORT vtkCompositionNetworkVolumeMapper
  : public vtkUnstructuredGridVolumeMapper
{
public:
  static vtkCompositionNetworkVolumeMapper* New();
  vtkTypeMacro(vtkCompositionNetworkVolumeMapper, vtkUnstructuredGridVolumeMapper);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Number of simulated renderer boards, 1..4096 (default 1): rendered
   *  through the partition and the layer compositing of
   *  vtkCompositionNetworkImageFilter. */
  vtkSetClampMacro(NumberOfRenderers, int, 1, 4096);
  vtkGetMacro(NumberOfRenderers, int);
  ///@}

  ///@{
  /** Visibility sort, as in vtkCompositionNetworkImageFilter (0 automatic,
   *  1 circumsphere, 2 topological, 3 centroid). */
  vtkSetClampMacro(SortMethod, int, 0, 3);
  vtkGetMacro(SortMethod, int);
  ///@}

  ///@{
  /** As vtkCompositionNetworkImageFilter's: a render of the last render's
   *  view (camera, volume matrix, window size) reuses its projection, order
   *  and tiles, so that editing the transfer function with the camera still
   *  redoes only the scan conversion and the integrals.  Default on. */
  vtkSetMacro(ReuseUnchangedView, bool);
  vtkGetMacro(ReuseUnchangedView, bool);
  vtkBooleanMacro(ReuseUnchangedView, bool);
  ///@}

  ///@{
  /** Statistics of the last frame. */
  /** Whether it reused the render before's projection, order and tiles. */
  bool GetReusedView();
  vtkIdType GetClassCount(int projectionClass);
  vtkIdType GetNumberOfFragments();
  double GetFrameTime();
  /** Bytes held between frames, as vtkCompositionNetworkImageFilter's. */
  vtkIdType GetRendererMemory();
  vtkIdType GetPreprocessedMeshMemory();
  const char* GetSortName();
  ///@}

  void Render(vtkRenderer* ren, vtkVolume* vol) override;

  /**
   * The software part of Render(): the volume for ren's camera into rgba
   * (w * h * 4 premultiplied floats), rays stopping at depth (window depth
   * values in [0, 1], or null).  vtkCompositionNetworkPass composites it
   * with the boards' opaque geometry.
   */
  bool RenderImage(vtkRenderer* ren, vtkVolume* vol, int w, int h, const float* depth, float* rgba);
  void ReleaseGraphicsResources(vtkWindow*) override;

protected:
  vtkCompositionNetworkVolumeMapper();
  ~vtkCompositionNetworkVolumeMapper() override;

  int FillInputPortInformation(int port, vtkInformation* info) override;

  int NumberOfRenderers = 1;
  int SortMethod = 0;
  bool ReuseUnchangedView = true;

private:
  std::unique_ptr<tetflow::VolumeRenderEngine> Engine;
  vtkTetrahedralMeshPreprocessor* Preprocessor;
  std::vector<float> Image, Depth;
  std::vector<unsigned char> RowBytes;  // the 8-bit image, then its covered rectangle packed
  std::string SortNameCache, ArrayKey;

  vtkCompositionNetworkVolumeMapper(const vtkCompositionNetworkVolumeMapper&) = delete;
  void operator=(const vtkCompositionNetworkVolumeMapper&) = delete;
};

#endif
