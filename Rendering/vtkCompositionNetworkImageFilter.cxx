#include "vtkCompositionNetworkImageFilter.h"
#include "tetflowAvailableMemory.h"
#include "tetflowSIMD.h"
#include "tetflowVolumeRenderEngine.h"

#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkColorTransferFunction.h"
#include "vtkCompositionNetworkSimulator.h"
#include "vtkDataSet.h"
#include "vtkFloatArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMath.h"
#include "vtkMatrix4x4.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPiecewiseFunction.h"
#include "vtkPointData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkTetrahedralMeshPreprocessor.h"
#include "vtkUnstructuredGrid.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <new>

vtkStandardNewMacro(vtkCompositionNetworkImageFilter);
vtkCxxSetObjectMacro(vtkCompositionNetworkImageFilter, Camera, vtkCamera);
vtkCxxSetObjectMacro(vtkCompositionNetworkImageFilter, VolumeProperty, vtkVolumeProperty);
vtkCxxSetObjectMacro(vtkCompositionNetworkImageFilter, ModelMatrix, vtkMatrix4x4);
vtkCxxSetObjectMacro(vtkCompositionNetworkImageFilter, ColorTransferFunction, vtkColorTransferFunction);
vtkCxxSetObjectMacro(vtkCompositionNetworkImageFilter, ScalarOpacityFunction, vtkPiecewiseFunction);

vtkCompositionNetworkImageFilter::vtkCompositionNetworkImageFilter()
  : Engine(new tetflow::VolumeRenderEngine)
  , Preprocessor(vtkTetrahedralMeshPreprocessor::New())
{
  this->SetNumberOfInputPorts(1);
  this->SetNumberOfOutputPorts(1);
  this->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_POINTS_THEN_CELLS,
    vtkDataSetAttributes::SCALARS);
}

vtkCompositionNetworkImageFilter::~vtkCompositionNetworkImageFilter()
{
  this->SetCamera(nullptr);
  this->SetVolumeProperty(nullptr);
  this->SetModelMatrix(nullptr);
  this->SetColorTransferFunction(nullptr);
  this->SetScalarOpacityFunction(nullptr);
  this->Preprocessor->Delete();
}

vtkTetrahedralMeshPreprocessor* vtkCompositionNetworkImageFilter::GetPreprocessor()
{
  return this->Preprocessor;
}

vtkMTimeType vtkCompositionNetworkImageFilter::GetMTime()
{
  vtkMTimeType t = std::max(this->Superclass::GetMTime(), this->Engine->Network->GetMTime());
  if (this->Camera)
  {
    t = std::max(t, this->Camera->GetMTime());
  }
  if (this->VolumeProperty)
  {
    t = std::max(t, this->VolumeProperty->GetMTime());
    if (this->VolumeProperty->GetScalarOpacity(0))
    {
      t = std::max(t, this->VolumeProperty->GetScalarOpacity(0)->GetMTime());
    }
    if (this->VolumeProperty->GetColorChannels(0) == 3)
    {
      t = std::max(t, this->VolumeProperty->GetRGBTransferFunction(0)->GetMTime());
    }
    else
    {
      t = std::max(t, this->VolumeProperty->GetGrayTransferFunction(0)->GetMTime());
    }
  }
  if (this->ModelMatrix)
  {
    t = std::max(t, this->ModelMatrix->GetMTime());
  }
  if (this->ColorTransferFunction)
  {
    t = std::max(t, this->ColorTransferFunction->GetMTime());
  }
  if (this->ScalarOpacityFunction)
  {
    t = std::max(t, this->ScalarOpacityFunction->GetMTime());
  }
  return t;
}

int vtkCompositionNetworkImageFilter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  return 1;
}

int vtkCompositionNetworkImageFilter::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const int w = std::max(1, this->Size[0]), h = std::max(1, this->Size[1]);
  int extent[6] = { 0, w - 1, 0, h - 1, 0, 0 };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), extent, 6);
  vtkDataObject::SetPointDataActiveScalarInfo(outInfo, VTK_FLOAT, 4);
  return 1;
}

namespace
{
// Corner k (0..7) of a bounding box in model coordinates, in world
// coordinates (through the model matrix, if any).
void WorldCorner(const double bounds[6], vtkMatrix4x4* model, int k, double p[4])
{
  p[0] = bounds[k & 1];
  p[1] = bounds[2 + ((k >> 1) & 1)];
  p[2] = bounds[4 + ((k >> 2) & 1)];
  p[3] = 1.0;
  if (model)
  {
    model->MultiplyPoint(p, p);
    for (int i = 0; i < 3; ++i)
    {
      p[i] /= p[3];
    }
  }
}

// vtkRenderer::ResetCameraClippingRange for one bounding box.
void FitClippingRange(vtkCamera* camera, const double bounds[6], vtkMatrix4x4* model)
{
  double vn[3], pos[3];
  camera->GetViewPlaneNormal(vn);
  camera->GetPosition(pos);
  const double a = -vn[0], b = -vn[1], c = -vn[2];
  const double d = -(a * pos[0] + b * pos[1] + c * pos[2]);
  double range[2] = { VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int k = 0; k < 8; ++k)
  {
    double p[4];
    WorldCorner(bounds, model, k, p);
    const double dist = a * p[0] + b * p[1] + c * p[2] + d;
    range[0] = std::min(range[0], dist);
    range[1] = std::max(range[1], dist);
  }
  range[0] = 0.99 * range[0] - (range[1] - range[0]) * 0.005;
  range[1] = 1.01 * range[1] + (range[1] - range[0]) * 0.005;
  if (range[1] <= 0.0)
  {
    range[1] = 1.0;
  }
  range[0] = std::max(range[0], 0.001 * range[1]);
  camera->SetClippingRange(range);
}

// vtkRenderer::ResetCamera for one bounding box (model coordinates, with
// the model matrix to world): focal point at the centre, the eye back along
// the view plane normal until the bounding sphere fills the view angle.
void FitCameraTo(vtkCamera* camera, const double bounds[6], vtkMatrix4x4* model)
{
  double lo[3] = { VTK_DOUBLE_MAX, VTK_DOUBLE_MAX, VTK_DOUBLE_MAX };
  double hi[3] = { -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX };
  for (int k = 0; k < 8; ++k)
  {
    double p[4];
    WorldCorner(bounds, model, k, p);
    for (int i = 0; i < 3; ++i)
    {
      lo[i] = std::min(lo[i], p[i]);
      hi[i] = std::max(hi[i], p[i]);
    }
  }
  const double centre[3] = { 0.5 * (lo[0] + hi[0]), 0.5 * (lo[1] + hi[1]), 0.5 * (lo[2] + hi[2]) };
  double radius = 0.5 * std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                          (hi[2] - lo[2]) * (hi[2] - lo[2]));
  if (!(radius > 0.0))
  {
    radius = 0.5;
  }
  double normal[3];
  camera->GetViewPlaneNormal(normal);
  const double distance = radius / std::sin(0.5 * camera->GetViewAngle() * vtkMath::Pi() / 180.0);
  camera->SetFocalPoint(centre);
  camera->SetPosition(
    centre[0] + distance * normal[0], centre[1] + distance * normal[1], centre[2] + distance * normal[2]);
  camera->SetParallelScale(radius);
}
}

vtkCamera* vtkCompositionNetworkImageFilter::GetActiveCamera()
{
  if (this->Camera)
  {
    return this->Camera;
  }
  vtkCamera* c = this->InternalCamera;
  c->SetPosition(this->CameraPosition);
  c->SetFocalPoint(this->CameraFocalPoint);
  c->SetViewUp(this->CameraViewUp);
  c->SetViewAngle(this->CameraViewAngle);
  c->SetParallelProjection(this->CameraParallelProjection);
  c->SetParallelScale(this->CameraParallelScale);
  return c;
}

vtkVolumeProperty* vtkCompositionNetworkImageFilter::GetActiveVolumeProperty()
{
  if (this->VolumeProperty)
  {
    return this->VolumeProperty;
  }
  if (!this->ColorTransferFunction && !this->ScalarOpacityFunction && this->UseDefaultProperty)
  {
    return this->DefaultProperty;
  }
  if (!this->ColorTransferFunction || !this->ScalarOpacityFunction)
  {
    return nullptr;
  }
  vtkVolumeProperty* p = this->InternalProperty;
  if (p->GetRGBTransferFunction(0) != this->ColorTransferFunction)
  {
    p->SetColor(0, this->ColorTransferFunction);
  }
  if (p->GetScalarOpacity(0) != this->ScalarOpacityFunction)
  {
    p->SetScalarOpacity(0, this->ScalarOpacityFunction);
  }
  p->SetScalarOpacityUnitDistance(0, this->ScalarOpacityUnitDistance);
  p->SetInterpolationTypeToLinear();
  return p;
}

void vtkCompositionNetworkImageFilter::SetDefaultProperty(double lo, double hi)
{
  if (hi <= lo)
  {
    hi = lo + 1.0;
  }
  // (Rebuilt only when the range or the unit distance changes: the engine
  // rebuilds its transfer function whenever the functions are modified.)
  if (this->DefaultRange[0] == lo && this->DefaultRange[1] == hi &&
    this->DefaultProperty->GetScalarOpacityUnitDistance(0) == this->ScalarOpacityUnitDistance)
  {
    return;
  }
  this->DefaultRange[0] = lo;
  this->DefaultRange[1] = hi;
  vtkColorTransferFunction* colour = this->DefaultProperty->GetRGBTransferFunction(0);
  colour->RemoveAllPoints();
  colour->AddRGBPoint(lo, 0.0, 0.0, 0.0);
  colour->AddRGBPoint(hi, 1.0, 1.0, 1.0);
  vtkPiecewiseFunction* opacity = this->DefaultProperty->GetScalarOpacity(0);
  opacity->RemoveAllPoints();
  opacity->AddPoint(lo, 0.0);
  opacity->AddPoint(hi, 1.0);
  this->DefaultProperty->SetScalarOpacityUnitDistance(0, this->ScalarOpacityUnitDistance);
  this->DefaultProperty->SetInterpolationTypeToLinear();
}

bool vtkCompositionNetworkImageFilter::CheckParameters()
{
  if (!this->GetActiveCamera() || !this->GetActiveVolumeProperty())
  {
    vtkErrorMacro("A camera and a volume property (or a colour transfer function and a scalar "
                  "opacity function: both, or neither for the default grey ramp) are required.");
    return false;
  }
  if (!(this->ScalarOpacityUnitDistance > 0.0 && std::isfinite(this->ScalarOpacityUnitDistance)) &&
    !this->VolumeProperty)
  {
    vtkErrorMacro("ScalarOpacityUnitDistance must be positive, not " << this->ScalarOpacityUnitDistance << ".");
    return false;
  }
  // (Here, before any work, so that every rank of a distributed render
  // agrees before it communicates.)
  const std::string view = tetflow::VolumeRenderEngine::CheckView(
    this->GetActiveVolumeProperty(), this->GetActiveCamera(), this->ModelMatrix, !this->ResetClippingRange);
  if (!view.empty())
  {
    vtkErrorMacro("Cannot render this view: " << view << ".");
    return false;
  }
  const std::string network = this->Engine->Network->ParameterError();
  if (!network.empty())
  {
    vtkErrorMacro(<< network);
    return false;
  }
  if (this->Size[0] < 1 || this->Size[1] < 1 || this->Size[0] > 16384 || this->Size[1] > 16384)
  {
    vtkErrorMacro("Image size " << this->Size[0] << " x " << this->Size[1]
                                << " is outside 1..16384.");
    return false;
  }
  if (this->NumberOfRenderers < 1 || this->NumberOfRenderers > 4096)
  {
    vtkErrorMacro("NumberOfRenderers " << this->NumberOfRenderers << " is outside 1..4096.");
    return false;
  }
  // Refuse, before allocating, what cannot fit: per pixel the output (16
  // bytes) and per board a layer (16) and the rasterizer's ray tables (~32).
  const double pixels = static_cast<double>(this->Size[0]) * this->Size[1];
  const double need = pixels * (16.0 + 48.0 * this->NumberOfRenderers);
  const double available = tetflow::AvailableMemory();
  if (available > 0.0 && need > 0.9 * available)
  {
    vtkErrorMacro("A " << this->Size[0] << " x " << this->Size[1] << " image on " << this->NumberOfRenderers
                       << " board(s) needs about " << need / 1e9 << " GB; " << available / 1e9
                       << " GB are available.");
    return false;
  }
  return true;
}

int vtkCompositionNetworkImageFilter::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  // (A failure leaves no image, nor the network's timeline: not the frame
  // before's, which would pass for this one's.)
  output->Initialize();
  this->Engine->Network->ClearResults();
  // Neither a property nor functions: the grey ramp, over the scalars'
  // range once step I has found it.
  // (Until then, the range of the frame before, or VTK's default functions.)
  this->UseDefaultProperty = !this->VolumeProperty && !this->ColorTransferFunction && !this->ScalarOpacityFunction;
  if (!this->CheckParameters())
  {
    return 0;
  }
  if (!input)
  {
    vtkErrorMacro("No input.");
    return 0;
  }
  vtkUnstructuredGrid* tets = this->PrepareTetrahedra(input);
  if (!tets)
  {
    return 0;
  }
  if (this->UseDefaultProperty)
  {
    vtkDataArray* scalars = this->Preprocessor->GetCellScalars() ? tets->GetCellData()->GetScalars()
                                                                 : tets->GetPointData()->GetScalars();
    double range[2];
    scalars->GetRange(range);
    this->SetDefaultProperty(range[0], range[1]);
  }
  double bounds[6];
  tets->GetBounds(bounds);
  try
  {
    return this->RenderTetrahedra(tets, this->Preprocessor->GetCellScalars(), bounds, nullptr, output) ? 1 : 0;
  }
  catch (const std::bad_alloc&)
  {
    // (The image's size is checked against the memory free; an address
    // space or cgroup limit, or the mesh's own tables, can still exceed it.)
    output->Initialize();
    vtkErrorMacro("Out of memory rendering a " << this->Size[0] << " x " << this->Size[1] << " image.");
    return 0;
  }
}

std::string vtkCompositionNetworkImageFilter::ArraySelectionKey()
{
  vtkInformation* request = this->GetInputArrayInformation(0);
  std::string key;
  if (request->Has(vtkDataObject::FIELD_NAME()))
  {
    key = std::string("name:") + request->Get(vtkDataObject::FIELD_NAME());
  }
  if (request->Has(vtkDataObject::FIELD_ATTRIBUTE_TYPE()))
  {
    key += ":attribute:" + std::to_string(request->Get(vtkDataObject::FIELD_ATTRIBUTE_TYPE()));
  }
  if (request->Has(vtkDataObject::FIELD_ASSOCIATION()))
  {
    key += ":association:" + std::to_string(request->Get(vtkDataObject::FIELD_ASSOCIATION()));
  }
  return key;
}

vtkUnstructuredGrid* vtkCompositionNetworkImageFilter::PrepareTetrahedra(vtkDataSet* input)
{
  // Step I (cached by the pipeline while the input and the array choice
  // stay the same).
  const auto start = std::chrono::steady_clock::now();
  vtkInformation* request = this->GetInputArrayInformation(0);
  const std::string key = this->ArraySelectionKey();
  if (key != this->ArrayRequestKey)
  {
    this->Preprocessor->GetInputArrayInformation(0)->Copy(request);
    this->Preprocessor->Modified();
    this->ArrayRequestKey = key;
  }
  if (this->Preprocessor->GetInput() != input)
  {
    this->Preprocessor->SetInputData(input);
  }
  const vtkMTimeType before = this->Preprocessor->GetOutput()->GetMTime();
  this->Preprocessor->Update();
  if (this->Preprocessor->GetErrorCode() ||
    this->Preprocessor->GetExecutive()->GetNumberOfOutputPorts() == 0)
  {
    vtkErrorMacro("Preprocessing failed.");
    return nullptr;
  }
  vtkUnstructuredGrid* tets = this->Preprocessor->GetOutput();
  vtkDataArray* scalars = this->Preprocessor->GetCellScalars()
    ? tets->GetCellData()->GetScalars()
    : tets->GetPointData()->GetScalars();
  if (!scalars || tets->GetNumberOfPoints() == 0)
  {
    vtkErrorMacro("The input has nothing to render (no 3D cells or no scalars).");
    return nullptr;
  }
  this->PreprocessTime = tets->GetMTime() != before
    ? std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()
    : 0.0;
  return tets;
}

bool vtkCompositionNetworkImageFilter::RenderTetrahedra(vtkUnstructuredGrid* tets, bool cellScalars,
  const double fitBounds[6], const double* clipBox, vtkImageData* output)
{
  const int w = this->Size[0], h = this->Size[1];
  output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  if (rgba->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h)
  {
    output->Initialize();
    vtkErrorMacro("Out of memory for a " << w << " x " << h << " image.");
    return false;
  }
  output->GetPointData()->SetScalars(rgba);
  vtkDataArray* scalars = cellScalars ? tets->GetCellData()->GetScalars() : tets->GetPointData()->GetScalars();
  if (tets->GetNumberOfCells() == 0)
  {
    // (A distributed board whose region is empty: its statistics are of
    // nothing rendered, not the frame before's.)
    std::fill(rgba->GetPointer(0), rgba->GetPointer(0) + 4 * static_cast<size_t>(w) * h, 0.0f);
    this->Engine->Stats = tetflow::FrameStatistics();
    this->Engine->BoardStats.assign(1, tetflow::FrameStatistics());
    return true;
  }
  std::string error;
  if (!scalars || !this->Engine->SetInput(tets, scalars, error))
  {
    output->Initialize();
    vtkErrorMacro("Cannot prepare the mesh: " << (scalars ? error : std::string("no scalars")));
    return false;
  }
  vtkNew<vtkCamera> camera;
  camera->DeepCopy(this->GetActiveCamera());
  if (this->FitCamera)
  {
    FitCameraTo(camera, fitBounds, this->ModelMatrix);
  }
  if (this->ResetClippingRange)
  {
    FitClippingRange(camera, fitBounds, this->ModelMatrix);
  }
  this->Engine->Method = static_cast<tetflow::SortMethod>(this->SortMethod);
  this->Engine->ReuseUnchangedView = this->ReuseUnchangedView;
  this->Engine->NumberOfRenderers = this->NumberOfRenderers;
  this->Engine->PartitionMethod = this->PartitionMethod;
  this->Engine->PartitionCost = this->PartitionCost;
  this->Engine->NetworkTiming = this->NetworkTiming;
  this->Engine->ClipBox.assign(clipBox, clipBox ? clipBox + 6 : clipBox);
  this->UpdateProgress(0.3);
  this->Engine->SetProgress([this](double p) { this->UpdateProgress(0.3 + 0.7 * p); });
  const bool rendered = this->Engine->Render(this->GetActiveVolumeProperty(), camera, this->ModelMatrix, w, h,
    nullptr, rgba->GetPointer(0), error);
  this->Engine->SetProgress(nullptr);
  this->Engine->ClipBox.clear();
  if (!rendered)
  {
    // (No image rather than one half drawn, or never drawn.)
    output->Initialize();
    vtkErrorMacro("Rendering failed: " << error);
    return false;
  }
  return true;
}

void vtkCompositionNetworkImageFilter::SetNetworkTopology(int topology)
{
  if (topology != this->Engine->Network->GetTopology())
  {
    this->Engine->Network->SetTopology(topology);
    this->Modified();
  }
}

int vtkCompositionNetworkImageFilter::GetNetworkTopology()
{
  return this->Engine->Network->GetTopology();
}

double vtkCompositionNetworkImageFilter::GetLoadBalance()
{
  return this->Engine->LoadBalance;
}
double vtkCompositionNetworkImageFilter::GetReplicationFactor()
{
  return this->Engine->ReplicationFactor;
}
int vtkCompositionNetworkImageFilter::GetBoardOrder(int i)
{
  return (i >= 0 && i < static_cast<int>(this->Engine->BoardOrder.size())) ? this->Engine->BoardOrder[i] : -1;
}
vtkIdType vtkCompositionNetworkImageFilter::GetBoardFragments(int r)
{
  return (r >= 0 && r < static_cast<int>(this->Engine->BoardStats.size()))
    ? this->Engine->BoardStats[r].Fragments
    : 0;
}
vtkIdType vtkCompositionNetworkImageFilter::GetBoardTetrahedra(int r)
{
  return (r >= 0 && r < static_cast<int>(this->Engine->BoardStats.size()))
    ? this->Engine->BoardStats[r].RenderedTetrahedra
    : 0;
}
double vtkCompositionNetworkImageFilter::GetBoardTime(int r)
{
  return (r >= 0 && r < static_cast<int>(this->Engine->BoardStats.size()))
    ? this->Engine->BoardStats[r].TotalSeconds
    : 0.0;
}

vtkCompositionNetworkSimulator* vtkCompositionNetworkImageFilter::GetNetwork()
{
  return this->Engine->Network;
}

bool vtkCompositionNetworkImageFilter::GetLayer(int board, vtkImageData* image)
{
  vtkImageData* output = this->GetOutput();
  vtkDataArray* composite = output ? output->GetPointData()->GetScalars() : nullptr;
  const int boards = static_cast<int>(this->Engine->BoardStats.size());
  if (!image || !composite || board < 0 || board >= boards)
  {
    return false;
  }
  // The size the last frame was rendered at (Size may have changed since).
  int dims[3];
  output->GetDimensions(dims);
  const int w = dims[0], h = dims[1];
  const float* layer = this->Engine->Layer(board);
  if (composite->GetNumberOfTuples() != static_cast<vtkIdType>(w) * h ||
    (layer && (this->Engine->LayerSize[0] != w || this->Engine->LayerSize[1] != h)))
  {
    return false;
  }
  image->SetDimensions(w, h, 1);
  vtkNew<vtkFloatArray> rgba;
  rgba->SetName("RGBA");
  rgba->SetNumberOfComponents(4);
  rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
  if (layer)
  {
    std::copy(layer, layer + 4 * static_cast<size_t>(w) * h, rgba->GetPointer(0));
  }
  else
  {
    rgba->DeepCopy(composite);
    rgba->SetName("RGBA");
  }
  image->GetPointData()->SetScalars(rgba);
  return true;
}

vtkIdType vtkCompositionNetworkImageFilter::GetNumberOfTetrahedra()
{
  return this->Engine->Stats.Tetrahedra;
}
vtkIdType vtkCompositionNetworkImageFilter::GetNumberOfRenderedTetrahedra()
{
  return this->Engine->Stats.RenderedTetrahedra;
}
vtkIdType vtkCompositionNetworkImageFilter::GetClassCount(int c)
{
  return (c >= 0 && c <= 4) ? this->Engine->Stats.ClassCounts[c] : 0;
}
vtkIdType vtkCompositionNetworkImageFilter::GetNumberOfTriangles()
{
  return this->Engine->Stats.Triangles;
}
vtkIdType vtkCompositionNetworkImageFilter::GetNumberOfFragments()
{
  return this->Engine->Stats.Fragments;
}
bool vtkCompositionNetworkImageFilter::UsesAVX2Kernels()
{
  return tetflow::UsesAVX2();
}
bool vtkCompositionNetworkImageFilter::GetReusedView()
{
  return this->Engine->Stats.ReusedView;
}
vtkIdType vtkCompositionNetworkImageFilter::GetNumberOfCycleBreaks()
{
  return this->Engine->Stats.CycleBreaks;
}
double vtkCompositionNetworkImageFilter::GetSortTime()
{
  return this->Engine->Stats.SortSeconds;
}
double vtkCompositionNetworkImageFilter::GetProjectionTime()
{
  return this->Engine->Stats.ProjectSeconds;
}
double vtkCompositionNetworkImageFilter::GetBinningTime()
{
  return this->Engine->Stats.BinSeconds;
}
double vtkCompositionNetworkImageFilter::GetRasterTime()
{
  return this->Engine->Stats.RasterSeconds;
}
double vtkCompositionNetworkImageFilter::GetCompositeTime()
{
  return this->Engine->Stats.CompositeSeconds;
}
double vtkCompositionNetworkImageFilter::GetFrameTime()
{
  return this->Engine->Stats.TotalSeconds;
}
vtkIdType vtkCompositionNetworkImageFilter::GetRendererMemory()
{
  return static_cast<vtkIdType>(this->Engine->MemoryBytes());
}
vtkIdType vtkCompositionNetworkImageFilter::GetPreprocessedMeshMemory()
{
  vtkDataObject* tets = this->GetPreprocessor()->GetOutputDataObject(0);
  return tets ? 1024 * static_cast<vtkIdType>(tets->GetActualMemorySize()) : 0;
}
const char* vtkCompositionNetworkImageFilter::GetSortName()
{
  this->SortNameCache = this->Engine->Stats.SortName;
  return this->SortNameCache.c_str();
}
const char* vtkCompositionNetworkImageFilter::GetSortReason()
{
  this->SortReasonCache = this->Engine->SortReason;
  return this->SortReasonCache.c_str();
}

void vtkCompositionNetworkImageFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Size: " << this->Size[0] << " x " << this->Size[1] << "\n";
  os << indent << "NumberOfRenderers: " << this->NumberOfRenderers << "\n";
  os << indent << "PartitionMethod: " << this->PartitionMethod << "\n";
  os << indent << "SortMethod: " << this->SortMethod << "\n";
  os << indent << "ResetClippingRange: " << this->ResetClippingRange << "\n";
  os << indent << "FitCamera: " << this->FitCamera << "\n";
  os << indent << "ReuseUnchangedView: " << this->ReuseUnchangedView << "\n";
  os << indent << "PartitionCost: " << this->PartitionCost << "\n";
  os << indent << "NetworkTiming: " << this->NetworkTiming << "\n";
  os << indent << "NetworkTopology: " << vtkCompositionNetworkSimulator::GetTopologyName(this->Engine->Network->GetTopology())
     << "\n";
  os << indent << "Camera: " << this->Camera << "\n";
  os << indent << "CameraPosition: (" << this->CameraPosition[0] << ", " << this->CameraPosition[1] << ", "
     << this->CameraPosition[2] << ")\n";
  os << indent << "CameraFocalPoint: (" << this->CameraFocalPoint[0] << ", " << this->CameraFocalPoint[1] << ", "
     << this->CameraFocalPoint[2] << ")\n";
  os << indent << "CameraViewUp: (" << this->CameraViewUp[0] << ", " << this->CameraViewUp[1] << ", "
     << this->CameraViewUp[2] << ")\n";
  os << indent << "CameraViewAngle: " << this->CameraViewAngle << "\n";
  os << indent << "CameraParallelProjection: " << this->CameraParallelProjection << "\n";
  os << indent << "CameraParallelScale: " << this->CameraParallelScale << "\n";
  os << indent << "VolumeProperty: " << this->VolumeProperty << "\n";
  os << indent << "ColorTransferFunction: " << this->ColorTransferFunction << "\n";
  os << indent << "ScalarOpacityFunction: " << this->ScalarOpacityFunction << "\n";
  os << indent << "ScalarOpacityUnitDistance: " << this->ScalarOpacityUnitDistance << "\n";
  os << indent << "ModelMatrix: " << this->ModelMatrix << "\n";
}
