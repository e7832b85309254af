#include "vtkCompositionNetworkVolumeMapper.h"
#include "tetflowVolumeRenderEngine.h"

#include "vtkCamera.h"
#include "vtkCommand.h"
#include "vtkCellData.h"
#include "vtkDataSet.h"
#include "vtkInformation.h"
#include "vtkObjectFactory.h"
#include "vtkOpenGLRenderWindow.h"
#include "vtkOpenGLState.h"
#include "vtkPointData.h"
#include "vtkRenderWindow.h"
#include "vtkRenderer.h"
#include "vtkPropCollection.h"
#include "vtkSMPTools.h"
#include "vtkTetrahedralMeshPreprocessor.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

#include <algorithm>
#include <cstring>
#include <new>

vtkStandardNewMacro(vtkCompositionNetworkVolumeMapper);

vtkCompositionNetworkVolumeMapper::vtkCompositionNetworkVolumeMapper()
  : Engine(new tetflow::VolumeRenderEngine)
  , Preprocessor(vtkTetrahedralMeshPreprocessor::New())
{
}

vtkCompositionNetworkVolumeMapper::~vtkCompositionNetworkVolumeMapper()
{
  this->Preprocessor->Delete();
}

int vtkCompositionNetworkVolumeMapper::FillInputPortInformation(int, vtkInformation* info)
{
  // Any dataset: non-tetrahedral cells are split in step I.
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

bool vtkCompositionNetworkVolumeMapper::RenderImage(
  vtkRenderer* ren, vtkVolume* vol, int w, int h, const float* depth, float* rgba)
{
  vtkDataSet* input = vtkDataSet::SafeDownCast(this->GetInputDataObject(0, 0));
  if (!input || input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0)
  {
    // Nothing to draw (VTK's ray caster crashes here).
    std::fill(rgba, rgba + 4 * static_cast<size_t>(w) * h, 0.0f);
    return true;
  }
  // Scalar selection as VTK's mappers do it, passed on to step I.
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(input, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no scalars to render.");
    return false;
  }
  const std::string key = std::string(scalars->GetName() ? scalars->GetName() : "") + ":" +
    std::to_string(cellFlag);
  if (key != this->ArrayKey || this->Preprocessor->GetInput() != input)
  {
    if (scalars->GetName())
    {
      this->Preprocessor->SetInputArrayToProcess(0, 0, 0,
        cellFlag ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS,
        scalars->GetName());
    }
    else
    {
      this->Preprocessor->SetInputArrayToProcess(0, 0, 0,
        cellFlag ? vtkDataObject::FIELD_ASSOCIATION_CELLS : vtkDataObject::FIELD_ASSOCIATION_POINTS,
        vtkDataSetAttributes::SCALARS);
    }
    this->Preprocessor->SetInputData(input);
    this->ArrayKey = key;
  }
  this->Preprocessor->Update();
  vtkUnstructuredGrid* tets = this->Preprocessor->GetOutput();
  vtkDataArray* tetScalars = this->Preprocessor->GetCellScalars()
    ? tets->GetCellData()->GetScalars()
    : tets->GetPointData()->GetScalars();
  std::string error;
  if (!tetScalars || !this->Engine->SetInput(tets, tetScalars, error))
  {
    vtkErrorMacro("Cannot prepare the volume: " << (error.empty() ? "no scalars" : error));
    return false;
  }
  this->Engine->Method = static_cast<tetflow::SortMethod>(this->SortMethod);
  this->Engine->ReuseUnchangedView = this->ReuseUnchangedView;
  this->Engine->NumberOfRenderers = this->NumberOfRenderers;
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  const bool ok = this->Engine->Render(
    vol->GetProperty(), ren->GetActiveCamera(), vol->GetMatrix(), w, h, depth, rgba, error);
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);
  if (!ok)
  {
    vtkErrorMacro("Rendering failed: " << error);
  }
  return ok;
}

void vtkCompositionNetworkVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  int* size = ren->GetSize();
  int* origin = ren->GetOrigin();
  const int w = size[0], h = size[1];
  if (w <= 0 || h <= 0)
  {
    return;
  }
  vtkRenderWindow* win = ren->GetRenderWindow();
  auto* glwin = vtkOpenGLRenderWindow::SafeDownCast(win);
  const size_t npix = static_cast<size_t>(w) * h;
  this->Image.resize(4 * npix);
  // Opaque geometry can be in the depth buffer only if the renderer kept it
  // or drew something other than volumes; without any in front of the far
  // plane, rays need no stop.
  bool opaque = ren->GetPreserveDepthBuffer() != 0;
  vtkCollectionSimpleIterator it;
  vtkPropCollection* props = ren->GetViewProps();
  props->InitTraversal(it);
  while (vtkProp* prop = props->GetNextProp(it))
  {
    opaque = opaque || (prop->GetVisibility() && !vtkVolume::SafeDownCast(prop));
  }
  if (opaque)
  {
    this->Depth.resize(npix);
    win->GetZbufferData(origin[0], origin[1], origin[0] + w - 1, origin[1] + h - 1, this->Depth.data());
    opaque = std::any_of(this->Depth.begin(), this->Depth.end(), [](float z) { return z < 1.0f; });
  }

  bool rendered = false;
  try
  {
    rendered = this->RenderImage(ren, vol, w, h, opaque ? this->Depth.data() : nullptr, this->Image.data());
  }
  catch (const std::bad_alloc&)
  {
    // (Step I of a large mesh can exceed an address-space or cgroup limit.)
    vtkErrorMacro("Out of memory rendering the volume.");
  }
  if (!rendered)
  {
    return;
  }
  if (!glwin)
  {
    vtkErrorMacro("vtkCompositionNetworkVolumeMapper needs an OpenGL render window.");
    return;
  }

  // The covered rectangle, as 8-bit premultiplied RGBA (the framebuffer's
  // precision), rounded: rows in parallel, each converted whole and its
  // covered extent noted.
  this->RowBytes.resize(4 * npix);
  std::vector<int> rowLo(h), rowHi(h);
  vtkSMPTools::For(0, h, [&](vtkIdType jb, vtkIdType je) {
    for (vtkIdType j = jb; j < je; ++j)
    {
      const float* src = &this->Image[4 * static_cast<size_t>(j) * w];
      unsigned char* dst = &this->RowBytes[4 * static_cast<size_t>(j) * w];
      int lo = w, hi = -1;
      for (int i = 0; i < w; ++i)
      {
        if (src[4 * i + 3] > 0.0f)
        {
          lo = std::min(lo, i);
          hi = i;
        }
      }
      rowLo[j] = lo;
      rowHi[j] = hi;
      for (int k = 4 * lo; k < 4 * (hi + 1); ++k)
      {
        const float v = src[k] * 255.0f + 0.5f;
        dst[k] = static_cast<unsigned char>(v >= 255.0f ? 255.0f : (v > 0.0f ? v : 0.0f));
      }
    }
  });
  int x0 = w, x1 = -1, y0 = h, y1 = -1;
  for (int j = 0; j < h; ++j)
  {
    if (rowHi[j] >= 0)
    {
      x0 = std::min(x0, rowLo[j]);
      x1 = std::max(x1, rowHi[j]);
      y0 = std::min(y0, j);
      y1 = j;
    }
  }
  if (x1 < x0)
  {
    return;  // nothing covered
  }
  const int cw = x1 - x0 + 1, ch = y1 - y0 + 1;
  // The rectangle packed in place at the start of RowBytes, row after row
  // (row j goes to j * cw, at or before where it lies: rows in order, each
  // moved before its margins are cleared, overwrite nothing not yet moved).
  unsigned char* const packed = this->RowBytes.data();
  for (int j = 0; j < ch; ++j)
  {
    // Outside a row's own extent the pixels are empty.
    unsigned char* dst = packed + 4 * static_cast<size_t>(j) * cw;
    const int lo = rowLo[j + y0], hi = rowHi[j + y0];
    if (hi >= lo)
    {
      const unsigned char* row = packed + 4 * static_cast<size_t>(j + y0) * w;
      std::memmove(dst + 4 * (lo - x0), row + 4 * lo, 4 * static_cast<size_t>(hi - lo + 1));
      std::fill(dst, dst + 4 * (lo - x0), static_cast<unsigned char>(0));
      std::fill(dst + 4 * (hi - x0 + 1), dst + 4 * cw, static_cast<unsigned char>(0));
    }
    else
    {
      std::fill(dst, dst + 4 * cw, static_cast<unsigned char>(0));
    }
  }

  // Premultiplied "over": C = C_volume + (1 - A_volume) C_framebuffer.
  vtkOpenGLState* state = glwin->GetState();
  vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
  vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
  vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
  vtkOpenGLState::ScopedglDepthMask depthMask(state);
  state->vtkglEnable(GL_BLEND);
  state->vtkglDisable(GL_DEPTH_TEST);
  state->vtkglDepthMask(GL_FALSE);
  state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
  glwin->DrawPixels(origin[0] + x0, origin[1] + y0, origin[0] + x1, origin[1] + y1, 4,
    VTK_UNSIGNED_CHAR, packed);
}

void vtkCompositionNetworkVolumeMapper::ReleaseGraphicsResources(vtkWindow*) {}

vtkIdType vtkCompositionNetworkVolumeMapper::GetClassCount(int c)
{
  return (c >= 0 && c <= 4) ? this->Engine->Stats.ClassCounts[c] : 0;
}
bool vtkCompositionNetworkVolumeMapper::GetReusedView()
{
  return this->Engine->Stats.ReusedView;
}
vtkIdType vtkCompositionNetworkVolumeMapper::GetNumberOfFragments()
{
  return this->Engine->Stats.Fragments;
}
vtkIdType vtkCompositionNetworkVolumeMapper::GetRendererMemory()
{
  return static_cast<vtkIdType>(this->Engine->MemoryBytes());
}
vtkIdType vtkCompositionNetworkVolumeMapper::GetPreprocessedMeshMemory()
{
  vtkDataObject* tets = this->Preprocessor->GetOutputDataObject(0);
  return tets ? 1024 * static_cast<vtkIdType>(tets->GetActualMemorySize()) : 0;
}
double vtkCompositionNetworkVolumeMapper::GetFrameTime()
{
  return this->Engine->Stats.TotalSeconds;
}
const char* vtkCompositionNetworkVolumeMapper::GetSortName()
{
  this->SortNameCache = this->Engine->Stats.SortName;
  return this->SortNameCache.c_str();
}

void vtkCompositionNetworkVolumeMapper::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfRenderers: " << this->NumberOfRenderers << "\n";
  os << indent << "SortMethod: " << this->SortMethod << "\n";
  os << indent << "ReuseUnchangedView: " << this->ReuseUnchangedView << "\n";
}
