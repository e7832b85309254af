#include "vtkCompositionNetworkPass.h"

#include "vtkCameraPass.h"
#include "vtkFloatArray.h"
#include "vtkCompositionNetworkVolumeMapper.h"
#include "vtkLightsPass.h"
#include "vtkObjectFactory.h"
#include "vtkOpaquePass.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkProp.h"
#include "vtkRenderPassCollection.h"
#include "vtkRenderState.h"
#include "vtkRenderer.h"
#include "vtkSequencePass.h"
#include "vtkVolume.h"
#include "vtk_glew.h"

#include <algorithm>
#include <new>

vtkStandardNewMacro(vtkCompositionNetworkPass);

vtkCompositionNetworkPass::vtkCompositionNetworkPass()
  : CameraPass(vtkCameraPass::New())
  , Sequence(vtkSequencePass::New())
  , Lights(vtkLightsPass::New())
  , Opaque(vtkOpaquePass::New())
  , Pixels(vtkFloatArray::New())
{
  vtkRenderPassCollection* passes = vtkRenderPassCollection::New();
  passes->AddItem(this->Lights);
  passes->AddItem(this->Opaque);
  this->Sequence->SetPasses(passes);
  passes->Delete();
  this->CameraPass->SetDelegatePass(this->Sequence);
}

vtkCompositionNetworkPass::~vtkCompositionNetworkPass()
{
  this->CameraPass->Delete();
  this->Sequence->Delete();
  this->Lights->Delete();
  this->Opaque->Delete();
  this->Pixels->Delete();
}

void vtkCompositionNetworkPass::Render(const vtkRenderState* s)
{
  try
  {
    this->RenderBoards(s);
  }
  catch (const std::bad_alloc&)
  {
    // (The layers are the window's size; a volume's rendering, through
    // the mapper's RenderImage, can run out too.)
    this->NumberOfRenderedProps = 0;
    vtkErrorMacro("Out of memory rendering the boards' layers.");
  }
}

void vtkCompositionNetworkPass::RenderBoards(const vtkRenderState* s)
{
  vtkRenderer* ren = s->GetRenderer();
  auto* win = vtkOpenGLRenderWindow::SafeDownCast(ren->GetRenderWindow());
  this->NumberOfRenderedProps = 0;
  if (!win)
  {
    vtkErrorMacro("vtkCompositionNetworkPass needs an OpenGL render window.");
    return;
  }
  int* size = ren->GetSize();
  int* origin = ren->GetOrigin();
  const int w = size[0], h = size[1];
  if (w <= 0 || h <= 0)
  {
    return;
  }
  const int x0 = origin[0], y0 = origin[1], x1 = x0 + w - 1, y1 = y0 + h - 1;
  const size_t npix = static_cast<size_t>(w) * h;

  std::vector<vtkProp*> surfaces;
  std::vector<vtkVolume*> volumes;
  for (int i = 0; i < s->GetPropArrayCount(); ++i)
  {
    vtkProp* prop = s->GetPropArray()[i];
    if (auto* volume = vtkVolume::SafeDownCast(prop))
    {
      if (vtkCompositionNetworkVolumeMapper::SafeDownCast(volume->GetMapper()))
      {
        volumes.push_back(volume);
      }
      else
      {
        vtkWarningMacro("A volume whose mapper is not vtkCompositionNetworkVolumeMapper is not drawn.");
      }
    }
    else
    {
      surfaces.push_back(prop);
    }
  }

  // Surfaces: each board renders its share; the nearest depth wins.
  const int R = this->NumberOfBoards;
  this->Color.resize(4 * npix);
  this->Depth.assign(npix, 1.0f);
  this->LayerColor.resize(4 * npix);
  this->LayerDepth.resize(npix);
  for (int r = 0; r < R; ++r)
  {
    std::vector<vtkProp*> share;
    for (size_t i = r; i < surfaces.size(); i += R)
    {
      share.push_back(surfaces[i]);
    }
    vtkRenderState board(ren);
    board.SetPropArrayAndCount(share.empty() ? nullptr : share.data(), static_cast<int>(share.size()));
    board.SetFrameBuffer(s->GetFrameBuffer());
    this->CameraPass->Render(&board);
    this->NumberOfRenderedProps += this->CameraPass->GetNumberOfRenderedProps();
    win->GetRGBAPixelData(x0, y0, x1, y1, 0, this->Pixels);
    std::copy(this->Pixels->GetPointer(0), this->Pixels->GetPointer(0) + 4 * npix, this->LayerColor.data());
    win->GetZbufferData(x0, y0, x1, y1, this->LayerDepth.data());
    for (size_t p = 0; p < npix; ++p)
    {
      if (r == 0 || this->LayerDepth[p] < this->Depth[p])
      {
        this->Depth[p] = this->LayerDepth[p];
        std::copy(&this->LayerColor[4 * p], &this->LayerColor[4 * p] + 4, &this->Color[4 * p]);
      }
    }
  }

  // Volumes through the same boards, stopping at the composited depth.
  const bool opaque =
    std::any_of(this->Depth.begin(), this->Depth.end(), [](float z) { return z < 1.0f; });
  this->Volume.resize(4 * npix);
  for (vtkVolume* volume : volumes)
  {
    auto* mapper = vtkCompositionNetworkVolumeMapper::SafeDownCast(volume->GetMapper());
    // (The mapper's own board count back however RenderImage ends.)
    struct Boards
    {
      vtkCompositionNetworkVolumeMapper* Mapper;
      int Count;
      ~Boards() { this->Mapper->SetNumberOfRenderers(this->Count); }
    } restore{ mapper, mapper->GetNumberOfRenderers() };
    mapper->SetNumberOfRenderers(R);
    const bool ok = mapper->RenderImage(
      ren, volume, w, h, opaque ? this->Depth.data() : nullptr, this->Volume.data());
    if (!ok)
    {
      continue;
    }
    ++this->NumberOfRenderedProps;
    for (size_t p = 0; p < npix; ++p)
    {
      const float* v = &this->Volume[4 * p];
      float* c = &this->Color[4 * p];
      for (int k = 0; k < 4; ++k)
      {
        c[k] = v[k] + (1.0f - v[3]) * c[k];
      }
    }
  }

  // The composite replaces the viewport's colour.
  vtkOpenGLState* state = win->GetState();
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  state->vtkglDisable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  win->DrawPixels(x0, y0, x1, y1, 4, VTK_FLOAT, this->Color.data());
}

void vtkCompositionNetworkPass::ReleaseGraphicsResources(vtkWindow* w)
{
  this->CameraPass->ReleaseGraphicsResources(w);
}

void vtkCompositionNetworkPass::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfBoards: " << this->NumberOfBoards << "\n";
}
