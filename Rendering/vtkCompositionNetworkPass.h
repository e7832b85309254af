/**
 * @class   vtkCompositionNetworkPass
 * @brief   A render pass that renders a scene of opaque surfaces and
 *          TetFlow volumes as a composition network of boards does (the
 *          paper's Figure 9 on PixelFlow).
 *
 * Give it to a renderer with vtkRenderer::SetPass().  The opaque props are
 * dealt round-robin to NumberOfBoards boards; each board renders its share
 * (camera, lights, opaque geometry) into the window and its colour and depth
 * are read back; the boards' images are depth-composited, as PixelFlow's
 * network does for surfaces.  Then every vtkVolume whose mapper is a
 * vtkCompositionNetworkVolumeMapper is rendered through the same number of
 * boards (each its region, clipped, layers composited in view order), its
 * rays stopping at the composited depth, and composited over the surfaces.
 * The result is drawn into the viewport.  Volumes with other mappers are
 * not drawn (a warning says so); several TetFlow volumes are composited one
 * after the other, which is exact only where they do not overlap in depth.
 */

#ifndef vtkCompositionNetworkPass_h
#define vtkCompositionNetworkPass_h

#include "tetflowRenderingModule.h"
#include "vtkRenderPass.h"

#include <vector>

class vtkCameraPass;
class vtkFloatArray;
class vtkLightsPass;
class vtkOpaquePass;
class vtkSequencePass;

class TETFLOWRENDERING_EXPORT vtkCompositionNetworkPass : public vtkRenderPass
{
public:
  static vtkCompositionNetworkPass* New();
  vtkTypeMacro(vtkCompositionNetworkPass, vtkRenderPass);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Number of simulated boards, 1..4096.  Default 1. */
  vtkSetClampMacro(NumberOfBoards, int, 1, 4096);
  vtkGetMacro(NumberOfBoards, int);
  ///@}

  void Render(const vtkRenderState* s) override;
  void ReleaseGraphicsResources(vtkWindow* w) override;

protected:
  vtkCompositionNetworkPass();
  ~vtkCompositionNetworkPass() override;

  int NumberOfBoards = 1;
  vtkCameraPass* CameraPass;
  vtkSequencePass* Sequence;
  vtkLightsPass* Lights;
  vtkOpaquePass* Opaque;
  vtkFloatArray* Pixels;
  std::vector<float> Color, Depth, LayerColor, LayerDepth, Volume;

private:
  // Render() less its catch of std::bad_alloc (an error, not terminate).
  void RenderBoards(const vtkRenderState* s);

  vtkCompositionNetworkPass(const vtkCompositionNetworkPass&) = delete;
  void operator=(const vtkCompositionNetworkPass&) = delete;
};

#endif
