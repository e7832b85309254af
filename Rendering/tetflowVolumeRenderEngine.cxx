#include "tetflowVolumeRenderEngine.h"

#include "vtkCentroidVisibilitySort.h"
#include "vtkCircumsphereVisibilitySort.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkSMPTools.h"
#include "vtkCompositionNetworkSimulator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkLayerVisibilityOrder.h"
#include "vtkMatrix4x4.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectSpacePartitioner.h"
#include "vtkPointData.h"
#include "vtkUnstructuredGrid.h"
#include "vtkDataSet.h"
#include "vtkTopologicalVisibilitySort.h"
#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>

namespace tetflow
{

VolumeRenderEngine::VolumeRenderEngine()
  : Prepared(new PreparedMesh)
{
  this->Network = vtkSmartPointer<vtkCompositionNetworkSimulator>::New();
  this->Sorts[1] = vtkSmartPointer<vtkCircumsphereVisibilitySort>::New();
  this->Sorts[2] = vtkSmartPointer<vtkTopologicalVisibilitySort>::New();
  this->Sorts[3] = vtkSmartPointer<vtkCentroidVisibilitySort>::New();
}

VolumeRenderEngine::~VolumeRenderEngine() = default;

bool VolumeRenderEngine::SetInput(vtkDataSet* input, vtkDataArray* scalars, std::string& error)
{
  if (!input)
  {
    error = "no input";
    return false;
  }
  if (!scalars)
  {
    error = "the input has no scalars to render";
    return false;
  }
  const vtkMTimeType time = std::max(input->GetMTime(), scalars->GetMTime());
  if (input == this->PreparedInput && scalars == this->PreparedScalars && time <= this->PreparedTime)
  {
    return true;
  }
  this->PreparedInput = nullptr;
  if (!this->Prepared->Build(input, scalars, error))
  {
    return false;
  }
  this->PreparedInput = input;
  this->PreparedScalars = scalars;
  this->PreparedTime = time;
  this->TFProperty = nullptr;  // the scalar range may have changed
  this->SortReason.clear();
  this->Boards.clear();
  this->BoardsFor = 0;
  return true;
}

bool VolumeRenderEngine::PreparePartition(std::string& error)
{
  const int R = this->NumberOfRenderers;
  if (this->BoardsFor == R && this->BoardsMethod == this->PartitionMethod &&
    this->BoardsCost == this->PartitionCost &&
    this->BoardsTime == this->PreparedTime && !this->Boards.empty())
  {
    return true;
  }
  this->Boards.clear();
  vtkNew<vtkObjectSpacePartitioner> partition;
  partition->SetInputData(this->PreparedInput);
  partition->SetNumberOfRegions(R);
  partition->SetMethod(this->PartitionMethod);
  partition->SetCostModel(this->PartitionCost);
  partition->Update();
  vtkMultiBlockDataSet* blocks = partition->GetOutput();
  if (!blocks || static_cast<int>(blocks->GetNumberOfBlocks()) != R)
  {
    error = "the object-space partition failed";
    return false;
  }
  this->RegionBoxes.assign(6 * R, 0.0);
  const char* name = this->PreparedScalars->GetName();
  for (int r = 0; r < R; ++r)
  {
    auto* block = vtkUnstructuredGrid::SafeDownCast(blocks->GetBlock(r));
    double box[6];
    partition->GetRegionBox(r, box);
    std::copy(box, box + 6, &this->RegionBoxes[6 * r]);
    vtkDataArray* scalars = this->Prepared->CellScalars
      ? (name ? block->GetCellData()->GetArray(name) : block->GetCellData()->GetScalars())
      : (name ? block->GetPointData()->GetArray(name) : block->GetPointData()->GetScalars());
    std::unique_ptr<Board> board(new Board);
    board->Mesh.reset(new PreparedMesh);
    if (!scalars || !board->Mesh->Build(block, scalars, error))
    {
      error = "board " + std::to_string(r) + ": " + (error.empty() ? "no scalars" : error);
      this->Boards.clear();
      return false;
    }
    board->Sorts[1] = vtkSmartPointer<vtkCircumsphereVisibilitySort>::New();
    board->Sorts[2] = vtkSmartPointer<vtkTopologicalVisibilitySort>::New();
    board->Sorts[3] = vtkSmartPointer<vtkCentroidVisibilitySort>::New();
    board->Camera = vtkSmartPointer<vtkCamera>::New();
    this->Boards.push_back(std::move(board));
  }
  this->LoadBalance = partition->GetLoadBalance();
  this->ReplicationFactor = partition->GetReplicationFactor();
  this->BoardsFor = R;
  this->BoardsMethod = this->PartitionMethod;
  this->BoardsCost = this->PartitionCost;
  this->BoardsTime = this->PreparedTime;
  return true;
}

size_t VolumeRenderEngine::MemoryBytes() const
{
  size_t bytes = this->Prepared->MemoryBytes() + this->Rasterizer.MemoryBytes() + VectorBytes(this->Layers);
  for (int m = 1; m < 4; ++m)
  {
    bytes += this->Sorts[m]->MemoryBytes();
  }
  for (const auto& board : this->Boards)
  {
    bytes += board->Mesh->MemoryBytes() + board->Rasterizer.MemoryBytes();
    for (int m = 1; m < 4; ++m)
    {
      bytes += board->Sorts[m]->MemoryBytes();
    }
  }
  return bytes;
}

int VolumeRenderEngine::SortFor(const PreparedMesh& mesh, std::string& reason) const
{
  if (this->Method != SortMethod::Automatic)
  {
    reason = "chosen by the user";
    return static_cast<int>(this->Method);
  }
  const vtkIdType violations = mesh.DelaunayViolations();
  reason = violations == 0
    ? std::string("the mesh is Delaunay (exact empty-sphere test: no interior face violates it)")
    : std::to_string(violations) +
      " interior faces fail the exact empty-sphere test (inside or on a circumsphere): not Delaunay";
  return violations == 0 ? 1 : 2;
}

std::string VolumeRenderEngine::CheckView(
  vtkVolumeProperty* property, vtkCamera* camera, vtkMatrix4x4* modelToWorld, bool checkClipping)
{
  // (Each test written so that NaN fails it.)
  auto finite3 = [](const double* v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); };
  if (!camera)
  {
    return "no camera";
  }
  const double* position = camera->GetPosition();
  const double* focal = camera->GetFocalPoint();
  if (!finite3(position) || !finite3(focal) || !finite3(camera->GetViewUp()))
  {
    return "the camera's position, focal point or view up is not finite";
  }
  if (position[0] == focal[0] && position[1] == focal[1] && position[2] == focal[2])
  {
    return "the camera's position is its focal point (no view direction)";
  }
  if (camera->GetParallelProjection() ? !(camera->GetParallelScale() > 0.0 && std::isfinite(camera->GetParallelScale()))
                                      : !(camera->GetViewAngle() > 0.0 && camera->GetViewAngle() < 180.0))
  {
    return camera->GetParallelProjection() ? "the camera's parallel scale must be positive and finite"
                                           : "the camera's view angle must be between 0 and 180 degrees";
  }
  const double* range = camera->GetClippingRange();
  if (checkClipping && !(std::isfinite(range[0]) && std::isfinite(range[1]) && range[0] < range[1]))
  {
    return "the camera's clipping range must be finite, near before far";
  }
  if (modelToWorld)
  {
    for (int k = 0; k < 16; ++k)
    {
      if (!std::isfinite(modelToWorld->GetElement(k / 4, k % 4)))
      {
        return "the model matrix is not finite";
      }
    }
    if (!(std::fabs(modelToWorld->Determinant()) > 0.0))
    {
      return "the model matrix is singular";
    }
  }
  if (!property)
  {
    return "no volume property";
  }
  const double unit = property->GetScalarOpacityUnitDistance(0);
  if (!(unit > 0.0 && std::isfinite(unit)))
  {
    return "the volume property's ScalarOpacityUnitDistance must be positive and finite, not " + std::to_string(unit);
  }
  vtkPiecewiseFunction* opacity = property->GetScalarOpacity(0);
  for (int i = 0; opacity && i < opacity->GetSize(); ++i)
  {
    double node[4];
    opacity->GetNodeValue(i, node);
    if (!std::isfinite(node[0]) || !std::isfinite(node[1]))
    {
      return "the scalar opacity function has a node that is not finite";
    }
  }
  vtkColorTransferFunction* colour =
    property->GetColorChannels(0) == 3 ? property->GetRGBTransferFunction(0) : nullptr;
  for (int i = 0; colour && i < colour->GetSize(); ++i)
  {
    double node[6];
    colour->GetNodeValue(i, node);
    if (!std::isfinite(node[0]) || !std::isfinite(node[1]) || !std::isfinite(node[2]) || !std::isfinite(node[3]))
    {
      return "the colour transfer function has a node that is not finite";
    }
  }
  return std::string();
}

bool VolumeRenderEngine::Render(vtkVolumeProperty* property, vtkCamera* camera,
  vtkMatrix4x4* modelToWorld, int width, int height, const float* depth, float* rgba,
  std::string& error)
{
  error = CheckView(property, camera, modelToWorld, true);
  if (!error.empty())
  {
    return false;
  }
  try
  {
    return this->RenderFrame(property, camera, modelToWorld, width, height, depth, rgba, error);
  }
  catch (const std::bad_alloc&)
  {
    // (The image's own size is checked against the memory beforehand; the
    // mesh's tables and an address-space or cgroup limit are not.)
    error = "out of memory while rendering a " + std::to_string(width) + " x " + std::to_string(height) + " frame";
    return false;
  }
}

bool VolumeRenderEngine::RenderFrame(vtkVolumeProperty* property, vtkCamera* camera,
  vtkMatrix4x4* modelToWorld, int width, int height, const float* depth, float* rgba,
  std::string& error)
{
  if (!this->PreparedInput)
  {
    error = "no prepared input";
    return false;
  }
  if (!property)
  {
    error = "no volume property";
    return false;
  }
  const PreparedMesh& mesh = *this->Prepared;
  if (this->TFProperty != property || this->TFTime < property->GetMTime() ||
    this->TFTime < property->GetScalarOpacity(0)->GetMTime() ||
    (property->GetColorChannels(0) == 3 &&
      this->TFTime < property->GetRGBTransferFunction(0)->GetMTime()) ||
    (property->GetColorChannels(0) == 1 &&
      this->TFTime < property->GetGrayTransferFunction(0)->GetMTime()))
  {
    this->TF.Build(property, mesh.ScalarRange);
    this->TFProperty = property;
    this->TFTime = std::max({ property->GetMTime(), property->GetScalarOpacity(0)->GetMTime(),
      property->GetColorChannels(0) == 3 ? property->GetRGBTransferFunction(0)->GetMTime()
                                         : property->GetGrayTransferFunction(0)->GetMTime() });
  }
  if (this->NumberOfRenderers <= 1)
  {
    this->BoardStats.assign(1, FrameStatistics());
    this->BoardOrder.assign(1, 0);
    this->LoadBalance = this->ReplicationFactor = 1.0;
    this->Rasterizer.ReuseUnchangedView = this->ReuseUnchangedView;
    const bool ok = this->Rasterizer.Render(mesh, this->TF, this->Sorts[this->SortFor(mesh, this->SortReason)], camera,
      modelToWorld, width, height, depth, rgba, this->BoardStats[0], error,
      this->ClipBox.size() == 6 ? this->ClipBox.data() : nullptr);
    this->Stats = this->BoardStats[0];
    return ok;
  }

  // Steps I-VII of the paper's Figure 6: each board renders its region's
  // cells, every ray segment clipped to the region's box, into a layer of
  // its own; the layers are composited in the view's order of the regions.
  if (!this->PreparePartition(error))
  {
    return false;
  }
  const int R = this->NumberOfRenderers;
  const size_t npix = static_cast<size_t>(width) * height;
  this->Layers.resize(4 * npix * R);
  this->LayerSize[0] = width;
  this->LayerSize[1] = height;
  this->BoardStats.assign(R, FrameStatistics());
  // The boards render side by side, one per core (each board's own loops
  // then run on the core it has); their cameras are copies, since a
  // vtkCamera caches its matrices.
  for (int r = 0; r < R; ++r)
  {
    this->Boards[r]->Camera->DeepCopy(camera);
    this->Boards[r]->Error.clear();
    this->Boards[r]->Rasterizer.ReuseUnchangedView = this->ReuseUnchangedView;
  }
  vtkSMPTools::For(0, R, 1, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType r = begin; r < end; ++r)
    {
      Board& board = *this->Boards[r];
      const int method = this->SortFor(*board.Mesh, board.SortReason);
      if (!board.Rasterizer.Render(*board.Mesh, this->TF, board.Sorts[method], board.Camera,
            modelToWorld, width, height, depth, &this->Layers[4 * npix * r], this->BoardStats[r],
            board.Error, &this->RegionBoxes[6 * r]))
      {
        if (board.Error.empty())
        {
          board.Error = "failed";
        }
      }
    }
  });
  for (int r = 0; r < R; ++r)
  {
    if (!this->Boards[r]->Error.empty())
    {
      error = "board " + std::to_string(r) + ": " + this->Boards[r]->Error;
      return false;
    }
  }
  this->SortReason = this->Boards[0]->SortReason;
  auto progress = this->Rasterizer.Progress;
  if (progress)
  {
    progress(0.95);
  }
  vtkNew<vtkLayerVisibilityOrder> order;
  order->SetRegionBoxes(R, this->RegionBoxes.data());
  const ViewPoint view = vtkTetFlowVisibilitySort::MakeViewPoint(camera, modelToWorld);
  if (!order->ComputeOrder(view.Parallel, view.Eye, view.Direction))
  {
    error = "the regions admit no visibility order";
    return false;
  }
  std::vector<const float*> layers(R);
  for (int r = 0; r < R; ++r)
  {
    layers[r] = &this->Layers[4 * npix * r];
  }
  this->BoardOrder = order->GetOrderVector();
  std::vector<double> renderTimes(R);
  for (int r = 0; r < R; ++r)
  {
    const FrameStatistics& b = this->BoardStats[r];
    renderTimes[r] = this->NetworkTiming == 1 ? b.Triangles / 1.0e6 : b.TotalSeconds;
  }
  std::vector<int> boxes(4 * R);
  for (int r = 0; r < R; ++r)
  {
    std::copy(this->BoardStats[r].CoveredBox, this->BoardStats[r].CoveredBox + 4, &boxes[4 * r]);
  }
  const auto compositeStart = std::chrono::steady_clock::now();
  if (!this->Network->Run(width, height, layers, this->BoardOrder, renderTimes.data(), rgba, boxes.data()))
  {
    error = "the composition network failed";
    return false;
  }
  const double compositeSeconds =
    std::chrono::duration<double>(std::chrono::steady_clock::now() - compositeStart).count();

  // Totals over the boards (replicated tetrahedra count once per board).
  FrameStatistics total;
  total.Tetrahedra = mesh.NumberOfTets;
  total.SortName = this->BoardStats[0].SortName;
  total.ReusedView = true;  // by every board with tetrahedra
  for (const FrameStatistics& b : this->BoardStats)
  {
    total.ReusedView = total.ReusedView && (b.ReusedView || b.Tetrahedra == 0);
    total.RenderedTetrahedra += b.RenderedTetrahedra;
    for (int c = 0; c < 5; ++c)
    {
      total.ClassCounts[c] += b.ClassCounts[c];
    }
    total.Triangles += b.Triangles;
    total.Fragments += b.Fragments;
    total.CycleBreaks += b.CycleBreaks;
    total.SortSeconds += b.SortSeconds;
    total.ProjectSeconds += b.ProjectSeconds;
    total.BinSeconds += b.BinSeconds;
    total.RasterSeconds += b.RasterSeconds;
    total.TotalSeconds += b.TotalSeconds;
  }
  total.CompositeSeconds = compositeSeconds;
  this->Stats = total;
  if (progress)
  {
    progress(1.0);
  }
  return true;
}

}
