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
#include "vtkTetrahedralMeshPreprocessor.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolume.h"
#include "vtkVolumeProperty.h"
#include "vtk_glew.h"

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

void vtkCompositionNetworkVolumeMapper::Render(vtkRenderer* ren, vtkVolume* vol)
{
  vtkDataSet* input = vtkDataSet::SafeDownCast(this->GetInputDataObject(0, 0));
  if (!input || input->GetNumberOfCells() == 0 || input->GetNumberOfPoints() == 0)
  {
    // Nothing to draw (VTK's ray caster crashes here).
    return;
  }
  // Scalar selection as VTK's mappers do it, passed on to step I.
  int cellFlag = 0;
  vtkDataArray* scalars = vtkAbstractMapper::GetScalars(input, this->ScalarMode,
    this->ArrayAccessMode, this->ArrayId, this->ArrayName, cellFlag);
  if (!scalars)
  {
    vtkErrorMacro("The input has no scalars to render.");
    return;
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
    return;
  }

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
  this->Depth.resize(npix);
  this->Image.resize(4 * npix);
  win->GetZbufferData(origin[0], origin[1], origin[0] + w - 1, origin[1] + h - 1, this->Depth.data());

  this->Engine->Method = static_cast<tetflow::SortMethod>(this->SortMethod);
  this->InvokeEvent(vtkCommand::VolumeMapperRenderStartEvent, nullptr);
  if (!this->Engine->Render(vol->GetProperty(), ren->GetActiveCamera(), vol->GetMatrix(), w, h,
        this->Depth.data(), this->Image.data(), error))
  {
    vtkErrorMacro("Rendering failed: " << error);
    return;
  }
  this->InvokeEvent(vtkCommand::VolumeMapperRenderEndEvent, nullptr);

  // Premultiplied "over": C = C_volume + (1 - A_volume) C_framebuffer.
  if (glwin)
  {
    vtkOpenGLState* state = glwin->GetState();
    vtkOpenGLState::ScopedglEnableDisable blend(state, GL_BLEND);
    vtkOpenGLState::ScopedglEnableDisable depthTest(state, GL_DEPTH_TEST);
    vtkOpenGLState::ScopedglBlendFuncSeparate blendFunc(state);
    vtkOpenGLState::ScopedglDepthMask depthMask(state);
    state->vtkglEnable(GL_BLEND);
    state->vtkglDisable(GL_DEPTH_TEST);
    state->vtkglDepthMask(GL_FALSE);
    state->vtkglBlendFuncSeparate(GL_ONE, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    glwin->DrawPixels(origin[0], origin[1], origin[0] + w - 1, origin[1] + h - 1, 4, VTK_FLOAT,
      this->Image.data());
  }
  else
  {
    vtkErrorMacro("vtkCompositionNetworkVolumeMapper needs an OpenGL render window.");
  }
}

void vtkCompositionNetworkVolumeMapper::ReleaseGraphicsResources(vtkWindow*) {}

vtkIdType vtkCompositionNetworkVolumeMapper::GetClassCount(int c)
{
  return (c >= 0 && c <= 4) ? this->Engine->Stats.ClassCounts[c] : 0;
}
vtkIdType vtkCompositionNetworkVolumeMapper::GetNumberOfFragments()
{
  return this->Engine->Stats.Fragments;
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
}
