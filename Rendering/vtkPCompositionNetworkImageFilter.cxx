#include "vtkPCompositionNetworkImageFilter.h"
#include "tetflowVolumeRenderEngine.h"

#include "vtkAppendFilter.h"
#include "vtkCamera.h"
#include "vtkCellData.h"
#include "vtkCompositionNetworkSimulator.h"
#include "vtkDataSet.h"
#include "vtkExtractCells.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkImageData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkLayerVisibilityOrder.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkObjectSpacePartitioner.h"
#include "vtkPointData.h"
#include "vtkSmartPointer.h"
#include "vtkTetFlowVisibilitySort.h"
#include "vtkTetrahedralMeshPreprocessor.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <chrono>
#include <cstring>

vtkStandardNewMacro(vtkPCompositionNetworkImageFilter);

void vtkPCompositionNetworkImageFilter::SetController(vtkMultiProcessController* controller)
{
  if (controller == this->Controller)
  {
    return;
  }
  this->Last = Distribution();  // (another controller may number the ranks otherwise)
  vtkMultiProcessController* old = this->Controller;
  this->Controller = controller;
  if (controller)
  {
    controller->Register(this);
  }
  if (old)
  {
    old->UnRegister(this);
  }
  this->Modified();
}

namespace
{
enum Tags
{
  TAG_PIECE = 48710,
  TAG_REGION_PIECE = 48711,
  TAG_NETWORK = 48800  // + screen region
};

double Now()
{
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

struct Region
{
  int X0, Y0, X1, Y1;  // pixels [X0, X1) x [Y0, Y1)
  vtkIdType Floats() const { return 4 * static_cast<vtkIdType>(X1 - X0) * (Y1 - Y0); }
};

// The layer's pixels of a region, contiguous (and back).
void Pack(const float* image, const Region& r, int width, float* out)
{
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    const size_t n = 4 * static_cast<size_t>(r.X1 - r.X0);
    std::memcpy(out, image + 4 * (static_cast<size_t>(y) * width + r.X0), n * sizeof(float));
    out += n;
  }
}

// image = incoming over image (incoming in front) or image over incoming,
// over one region; incoming is packed.
void Merge(float* image, const float* incoming, const Region& r, int width, bool incomingInFront)
{
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    float* row = image + 4 * (static_cast<size_t>(y) * width + r.X0);
    for (int x = 0; x < r.X1 - r.X0; ++x, row += 4, incoming += 4)
    {
      const float* front = incomingInFront ? incoming : row;
      const float* back = incomingInFront ? row : incoming;
      const float remaining = 1.0f - front[3];
      float out[4];
      for (int c = 0; c < 4; ++c)
      {
        out[c] = front[c] + remaining * back[c];
      }
      std::memcpy(row, out, sizeof(out));
    }
  }
}
}

vtkPCompositionNetworkImageFilter::vtkPCompositionNetworkImageFilter()
{
  this->SetController(vtkMultiProcessController::GetGlobalController());
}

vtkPCompositionNetworkImageFilter::~vtkPCompositionNetworkImageFilter()
{
  this->SetController(nullptr);
}

std::string vtkPCompositionNetworkImageFilter::DistributionKey(int ranks)
{
  // This rank's number, the ranks, the partition, the preprocessor's time
  // as the distribution left it (step I runs again if its settings
  // change) and the array.  (SetController forgets the distribution.)
  return std::to_string(this->Controller->GetLocalProcessId()) + " " + std::to_string(ranks) + " " +
    std::to_string(this->PartitionMethod) + " " + std::to_string(this->PartitionCost) + " " +
    std::to_string(this->GetPreprocessor()->GetMTime()) + " " + this->ArraySelectionKey();
}

bool vtkPCompositionNetworkImageFilter::Agree(bool ok)
{
  int mine = ok ? 1 : 0, all = 0;
  this->Controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  return all == 1;
}

int vtkPCompositionNetworkImageFilter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const int P = this->Controller ? this->Controller->GetNumberOfProcesses() : 1;
  if (P <= 1)
  {
    this->RankTimes.assign(4, -1.0);
    this->RankBytes.assign(1, 0.0);
    this->RankMessages.assign(1, 0.0);
    this->RankTets.assign(1, 0.0);
    return this->Superclass::RequestData(request, inputVector, outputVector);
  }
  vtkMultiProcessController* c = this->Controller;
  const int rank = c->GetLocalProcessId();
  vtkDataSet* input = vtkDataSet::GetData(inputVector[0]);
  vtkImageData* output = vtkImageData::GetData(outputVector);
  output->Initialize();  // (a failure leaves no image, not the frame before's)
  this->UseDefaultProperty = false;  // (each rank would see its own part's range)
  const double t0 = Now();
  double times[4] = { 0, 0, 0, 0 };

  // Parameters are the same everywhere (set by the same script or proxy).
  if (!this->Agree(this->CheckParameters()))
  {
    if (rank == 0)
    {
      vtkErrorMacro("Invalid parameters on some rank.");
    }
    return 0;
  }

  // The last distribution again, if nothing it came from changed on any
  // rank (a frame that edits the maps or moves the camera).
  const std::string key = this->DistributionKey(P);
  const bool same = this->Agree(this->Last.Valid && this->Last.Input == input &&
    (!input || input->GetMTime() == this->Last.InputTime) && this->Last.Key == key);
  std::vector<double> boxes(6 * P), bounds(6);
  vtkSmartPointer<vtkUnstructuredGrid> mine;
  int cellScalars = 0;
  bool ok = true;
  if (same)
  {
    this->PreprocessTime = 0.0;  // (step I did not run, as when the serial filter's is cached)
    mine = this->Last.Region;
    boxes = this->Last.Boxes;
    bounds = this->Last.Bounds;
    cellScalars = this->Last.CellScalars;
  }
  else
  {
    this->Last = Distribution();
    // Gather the pieces on rank 0 (step I runs there on the whole, so that
    // the partition is the in-process one).
    vtkSmartPointer<vtkUnstructuredGrid> tets;
    if (rank != 0)
    {
      vtkSmartPointer<vtkDataObject> piece;
      if (input)
      {
        piece.TakeReference(input->NewInstance());
        piece->ShallowCopy(input);
      }
      else
      {
        piece = vtkSmartPointer<vtkUnstructuredGrid>::New();
      }
      c->Send(piece, 0, TAG_PIECE);
    }
    else
    {
      vtkNew<vtkAppendFilter> append;
      append->MergePointsOn();
      if (input && input->GetNumberOfCells() > 0)
      {
        append->AddInputData(input);
      }
      for (int r = 1; r < P; ++r)
      {
        vtkSmartPointer<vtkDataObject> piece;
        piece.TakeReference(c->ReceiveDataObject(r, TAG_PIECE));
        auto* ds = vtkDataSet::SafeDownCast(piece);
        if (ds && ds->GetNumberOfCells() > 0)
        {
          append->AddInputData(ds);
        }
      }
      vtkSmartPointer<vtkUnstructuredGrid> whole;
      if (append->GetNumberOfInputConnections(0) > 0)
      {
        append->Update();
        whole = append->GetOutput();
      }
      ok = whole != nullptr;
      if (!ok)
      {
        vtkErrorMacro("No rank has cells to render.");
      }
      else
      {
        tets = this->PrepareTetrahedra(whole);
        ok = tets != nullptr;
        cellScalars = ok && this->Preprocessor->GetCellScalars() ? 1 : 0;
      }
    }
    if (!this->Agree(ok))
    {
      return 0;
    }

    // Partition into P regions on rank 0; rank r gets region r's cells.
    if (rank == 0)
    {
      vtkNew<vtkObjectSpacePartitioner> partition;
      partition->SetInputData(tets);
      partition->SetNumberOfRegions(P);
      partition->SetMethod(this->PartitionMethod);
      partition->SetCostModel(this->PartitionCost);
      partition->Update();
      tets->GetBounds(bounds.data());
      vtkMultiBlockDataSet* blocks = partition->GetOutput();
      ok = blocks && static_cast<int>(blocks->GetNumberOfBlocks()) == P;
      for (int r = 0; ok && r < P; ++r)
      {
        partition->GetRegionBox(r, &boxes[6 * r]);
        auto* block = vtkUnstructuredGrid::SafeDownCast(blocks->GetBlock(r));
        // The block shares all points: send only the region's.
        vtkNew<vtkExtractCells> extract;
        extract->SetInputData(tets);
        vtkNew<vtkIdList> ids;
        auto* original = block
          ? vtkIdTypeArray::SafeDownCast(block->GetCellData()->GetArray("vtkOriginalCellIds"))
          : nullptr;
        for (vtkIdType k = 0; original && k < original->GetNumberOfTuples(); ++k)
        {
          ids->InsertNextId(original->GetValue(k));
        }
        extract->SetCellList(ids);
        extract->Update();
        vtkNew<vtkUnstructuredGrid> region;
        region->ShallowCopy(extract->GetOutput());
        if (r == 0)
        {
          mine = region;
        }
        else
        {
          c->Send(region, r, TAG_REGION_PIECE);
        }
      }
      if (!ok)
      {
        vtkErrorMacro("The partition failed.");
      }
    }
    else
    {
      vtkSmartPointer<vtkDataObject> piece;
      piece.TakeReference(c->ReceiveDataObject(0, TAG_REGION_PIECE));
      mine = vtkUnstructuredGrid::SafeDownCast(piece);
      ok = mine != nullptr;
    }
    if (!this->Agree(ok))
    {
      return 0;
    }
    c->Broadcast(boxes.data(), 6 * P, 0);
    c->Broadcast(bounds.data(), 6, 0);
    c->Broadcast(&cellScalars, 1, 0);
    // The scalar array by name (the active-attribute flag may not travel).
    char name[256] = { 0 };
    if (rank == 0)
    {
      vtkDataArray* s = cellScalars ? tets->GetCellData()->GetScalars() : tets->GetPointData()->GetScalars();
      if (s && s->GetName())
      {
        std::strncpy(name, s->GetName(), sizeof(name) - 1);
      }
    }
    c->Broadcast(name, sizeof(name), 0);
    vtkDataSetAttributes* attributes =
      cellScalars ? static_cast<vtkDataSetAttributes*>(mine->GetCellData()) : mine->GetPointData();
    if (name[0] && attributes->GetArray(name))
    {
      attributes->SetActiveScalars(name);
    }
    this->Last.Valid = true;
    this->Last.Input = input;
    this->Last.InputTime = input ? input->GetMTime() : 0;
    this->Last.Key = this->DistributionKey(P);  // (step I touched the preprocessor)
    this->Last.Region = mine;
    this->Last.Boxes = boxes;
    this->Last.Bounds = bounds;
    this->Last.CellScalars = cellScalars;
  }
  times[PHASE_DISTRIBUTE] = Now() - t0;

  // This rank's layer: its region, every segment clipped to its box.
  const double t1 = Now();
  vtkNew<vtkImageData> layer;
  const int savedRenderers = this->NumberOfRenderers;
  this->NumberOfRenderers = 1;
  ok = this->RenderTetrahedra(mine, cellScalars != 0, bounds.data(), &boxes[6 * rank], layer);
  this->NumberOfRenderers = savedRenderers;
  if (!this->Agree(ok))
  {
    return 0;
  }
  // Every rank is a board: the frame reused the view if every rank with
  // cells did (an empty region has nothing to make or to keep).
  this->Engine->Stats.ReusedView = this->Agree(mine->GetNumberOfCells() == 0 || this->Engine->Stats.ReusedView);
  times[PHASE_RENDER] = Now() - t1;

  // The network: the regions' order for this view, then the schedule.
  const double t2 = Now();
  vtkNew<vtkLayerVisibilityOrder> order;
  order->SetRegionBoxes(P, boxes.data());
  vtkNew<vtkCamera> camera;
  camera->DeepCopy(this->GetActiveCamera());
  const tetflow::ViewPoint view = vtkTetFlowVisibilitySort::MakeViewPoint(camera, this->ModelMatrix);
  ok = order->ComputeOrder(view.Parallel, view.Eye, view.Direction);
  if (!this->Agree(ok))
  {
    if (rank == 0)
    {
      vtkErrorMacro("The regions admit no visibility order.");
    }
    return 0;
  }
  const int w = this->Size[0], h = this->Size[1];
  auto* layerArray = vtkFloatArray::SafeDownCast(layer->GetPointData()->GetScalars());
  std::vector<float> image(rank == 0 ? 4 * static_cast<size_t>(w) * h : 0);
  double bytes = 0.0;
  int messages = 0;
  ok = this->RunNetwork(order->GetOrderVector(), w, h, layerArray->GetPointer(0), image.data(), bytes, messages);
  times[PHASE_COMPOSITE] = Now() - t2;
  times[PHASE_TOTAL] = Now() - t0;
  this->Predict(order->GetOrderVector(), w, h);

  // Every rank's measurements to rank 0.
  double mineStats[7] = { times[0], times[1], times[2], times[3], bytes, static_cast<double>(messages),
    static_cast<double>(mine->GetNumberOfCells()) };
  std::vector<double> all(7 * P);
  c->Gather(mineStats, all.data(), 7, 0);
  this->RankTimes.assign(4 * P, -1.0);
  this->RankBytes.assign(P, 0.0);
  this->RankMessages.assign(P, 0.0);
  this->RankTets.assign(P, 0.0);
  if (rank == 0)
  {
    for (int r = 0; r < P; ++r)
    {
      std::copy(&all[7 * r], &all[7 * r] + 4, &this->RankTimes[4 * r]);
      this->RankBytes[r] = all[7 * r + 4];
      this->RankMessages[r] = all[7 * r + 5];
      this->RankTets[r] = all[7 * r + 6];
    }
  }
  if (!this->Agree(ok))
  {
    return 0;
  }
  if (rank == 0)
  {
    output->SetExtent(0, w - 1, 0, h - 1, 0, 0);
    vtkNew<vtkFloatArray> rgba;
    rgba->SetName("RGBA");
    rgba->SetNumberOfComponents(4);
    rgba->SetNumberOfTuples(static_cast<vtkIdType>(w) * h);
    std::copy(image.begin(), image.end(), rgba->GetPointer(0));
    output->GetPointData()->SetScalars(rgba);
  }
  else
  {
    output->SetExtent(0, -1, 0, -1, 0, -1);
  }
  return 1;
}

bool vtkPCompositionNetworkImageFilter::RunNetwork(const std::vector<int>& order, int width, int height,
  float* layer, float* image, double& bytes, int& messages)
{
  vtkMultiProcessController* c = this->Controller;
  const int P = c->GetNumberOfProcesses();
  const int rank = c->GetLocalProcessId();
  vtkCompositionNetworkSimulator* network = this->GetNetwork();
  int size[2];
  network->GetRegionSize(size);
  std::vector<Region> regions;
  for (int y = 0; y < height; y += size[1])
  {
    for (int x = 0; x < width; x += size[0])
    {
      regions.push_back({ x, y, std::min(width, x + size[0]), std::min(height, y + size[1]) });
    }
  }
  const int G = static_cast<int>(regions.size());
  std::vector<int> position(P);
  for (int p = 0; p < P; ++p)
  {
    position[order[p]] = p;
  }
  std::vector<float> buffer(4 * static_cast<size_t>(size[0]) * size[1]);
  auto send = [&](int to, int g) {
    Pack(layer, regions[g], width, buffer.data());
    c->Send(buffer.data(), regions[g].Floats(), to, TAG_NETWORK + g);
    bytes += 4.0 * regions[g].Floats();
    ++messages;
  };
  auto receive = [&](int from, int g, bool incomingInFront) {
    c->Receive(buffer.data(), regions[g].Floats(), from, TAG_NETWORK + g);
    Merge(layer, buffer.data(), regions[g], width, incomingInFront);
  };
  const int me = position[rank];
  // Which rank holds region g at the end (before it goes to rank 0).
  std::vector<int> owner(G, order[0]);
  switch (network->GetTopology())
  {
    case vtkCompositionNetworkSimulator::SEQUENTIAL_SEND:
      // Every board sends its layer to rank 0 (the shader board), which
      // composites them front to back (its own layer where it falls).
      if (rank != 0)
      {
        for (int g = 0; g < G; ++g)
        {
          send(0, g);
        }
        std::fill(owner.begin(), owner.end(), 0);
      }
      else
      {
        std::vector<float> mine(layer, layer + 4 * static_cast<size_t>(width) * height);
        std::fill(layer, layer + mine.size(), 0.0f);
        for (int p = 0; p < P; ++p)
        {
          const int b = order[p];
          for (int g = 0; g < G; ++g)
          {
            if (b == 0)
            {
              Pack(mine.data(), regions[g], width, buffer.data());
              Merge(layer, buffer.data(), regions[g], width, false);
            }
            else
            {
              receive(b, g, false);
            }
          }
        }
        std::fill(owner.begin(), owner.end(), 0);
      }
      break;
    case vtkCompositionNetworkSimulator::LINEAR_CHAIN:
      // Front to back along the chain, a region at a time.
      for (int g = 0; g < G; ++g)
      {
        if (me > 0)
        {
          receive(order[me - 1], g, true);
        }
        if (me < P - 1)
        {
          send(order[me + 1], g);
        }
      }
      std::fill(owner.begin(), owner.end(), order[P - 1]);
      break;
    case vtkCompositionNetworkSimulator::BINARY_TREE:
      for (int step = 1; step < P; step *= 2)
      {
        if (me % (2 * step) == 0 && me + step < P)
        {
          for (int g = 0; g < G; ++g)
          {
            receive(order[me + step], g, false);
          }
        }
        else if (me % (2 * step) == step)
        {
          for (int g = 0; g < G; ++g)
          {
            send(order[me - step], g);
          }
          break;  // this board is done
        }
      }
      std::fill(owner.begin(), owner.end(), order[0]);
      break;
    case vtkCompositionNetworkSimulator::BINARY_SWAP:
    {
      // Fold the first P - P2 pairs of neighbours (in view order).
      int folds = 0;
      const std::vector<int> boards = vtkCompositionNetworkSimulator::BinarySwapBoards(order, folds);
      const int P2 = static_cast<int>(boards.size());
      for (int i = 0; i < folds; ++i)
      {
        if (me == 2 * i)
        {
          for (int g = 0; g < G; ++g)
          {
            receive(order[2 * i + 1], g, false);
          }
        }
        else if (me == 2 * i + 1)
        {
          for (int g = 0; g < G; ++g)
          {
            send(order[2 * i], g);
          }
        }
      }
      const int q = static_cast<int>(std::find(boards.begin(), boards.end(), rank) - boards.begin());
      std::vector<std::vector<int>> share(P2);
      for (int k = 0; k < P2; ++k)
      {
        for (int g = 0; g < G; ++g)
        {
          share[k].push_back(g);
        }
      }
      for (int bit = 1; bit < P2; bit *= 2)
      {
        std::vector<std::vector<int>> next;
        vtkCompositionNetworkSimulator::BinarySwapStep(share, bit, next);
        if (q < P2)
        {
          const int partner = q ^ bit;
          // Give the partner what it keeps, take what this board keeps;
          // the lower sends first (blocking sends never wait on each other).
          auto give = [&]() {
            for (int g : next[partner])
            {
              send(boards[partner], g);
            }
          };
          auto take = [&]() {
            for (int g : next[q])
            {
              receive(boards[partner], g, partner < q);
            }
          };
          if (q < partner)
          {
            give();
            take();
          }
          else
          {
            take();
            give();
          }
        }
        share.swap(next);
      }
      for (int k = 0; k < P2; ++k)
      {
        for (int g : share[k])
        {
          owner[g] = boards[k];
        }
      }
      break;
    }
    case vtkCompositionNetworkSimulator::DIRECT_SEND:
    default:
    {
      // Region g belongs to the board order[g % P]; keepers take their
      // regions in turn (everyone sends to one keeper at a time).
      for (int g = 0; g < G; ++g)
      {
        owner[g] = order[g % P];
      }
      std::vector<float> mine(layer, layer + 4 * static_cast<size_t>(width) * height);
      for (int keeper = 0; keeper < P; ++keeper)
      {
        for (int g = 0; g < G; ++g)
        {
          if (owner[g] != keeper)
          {
            continue;
          }
          if (rank == keeper)
          {
            // Front to back: clear the region, then every board's part.
            for (int y = regions[g].Y0; y < regions[g].Y1; ++y)
            {
              std::fill(layer + 4 * (static_cast<size_t>(y) * width + regions[g].X0),
                layer + 4 * (static_cast<size_t>(y) * width + regions[g].X1), 0.0f);
            }
            for (int p = 0; p < P; ++p)
            {
              if (order[p] == rank)
              {
                Pack(mine.data(), regions[g], width, buffer.data());
                Merge(layer, buffer.data(), regions[g], width, false);
              }
              else
              {
                receive(order[p], g, false);
              }
            }
          }
          else
          {
            Pack(mine.data(), regions[g], width, buffer.data());
            c->Send(buffer.data(), regions[g].Floats(), keeper, TAG_NETWORK + g);
            bytes += 4.0 * regions[g].Floats();
            ++messages;
          }
        }
      }
      break;
    }
  }
  // The final regions to rank 0 (the display).
  for (int g = 0; g < G; ++g)
  {
    if (owner[g] == 0)
    {
      continue;
    }
    if (rank == owner[g])
    {
      send(0, g);
    }
    else if (rank == 0)
    {
      c->Receive(buffer.data(), regions[g].Floats(), owner[g], TAG_NETWORK + g);
      // (Rank 0's own copy of this region is stale: replace it.)
      for (int y = regions[g].Y0; y < regions[g].Y1; ++y)
      {
        std::fill(layer + 4 * (static_cast<size_t>(y) * width + regions[g].X0),
          layer + 4 * (static_cast<size_t>(y) * width + regions[g].X1), 0.0f);
      }
      Merge(layer, buffer.data(), regions[g], width, true);
    }
  }
  if (rank == 0)
  {
    std::copy(layer, layer + 4 * static_cast<size_t>(width) * height, image);
  }
  return true;
}

void vtkPCompositionNetworkImageFilter::Predict(const std::vector<int>& order, int width, int height)
{
  vtkMultiProcessController* c = this->Controller;
  const int rank = c->GetLocalProcessId();
  const int P = c->GetNumberOfProcesses();
  vtkCompositionNetworkSimulator* network = this->GetNetwork();
  int size[2];
  network->GetRegionSize(size);
  const vtkIdType floats = 4 * static_cast<vtkIdType>(size[0]) * size[1];
  std::vector<float> message(floats, 0.0f);
  double latency = 0.0, bandwidth = 0.0;
  const int tag = TAG_NETWORK - 1;
  if (rank <= 1)
  {
    const int other = 1 - rank;
    for (int pass = 0; pass < 2; ++pass)
    {
      const vtkIdType n = pass == 0 ? 2 : floats;  // 8 bytes, then a region
      const int rounds = pass == 0 ? 50 : 10;
      c->Barrier();
      const double start = Now();
      for (int k = 0; k < rounds; ++k)
      {
        if (rank == 0)
        {
          c->Send(message.data(), n, other, tag);
          c->Receive(message.data(), n, other, tag);
        }
        else
        {
          c->Receive(message.data(), n, other, tag);
          c->Send(message.data(), n, other, tag);
        }
      }
      const double oneWay = (Now() - start) / (2.0 * rounds);
      if (pass == 0)
      {
        latency = oneWay;
      }
      else
      {
        bandwidth = 4.0 * floats / std::max(1e-9, oneWay - latency);
      }
    }
  }
  else
  {
    c->Barrier();
    c->Barrier();
  }
  if (rank != 0)
  {
    return;
  }
  // Compositing rate: one frame merged over another.
  std::vector<float> a(4 * static_cast<size_t>(width) * height, 0.25f), b(a.size(), 0.5f);
  const Region whole = { 0, 0, width, height };
  const double start = Now();
  Merge(a.data(), b.data(), whole, width, false);
  const double rate = width * static_cast<double>(height) / std::max(1e-9, Now() - start);

  const double saved[4] = { network->GetLinkLatency(), network->GetLinkBandwidth(),
    network->GetBytesPerPixel(), network->GetCompositeRate() };
  network->SetLinkLatency(latency);
  network->SetLinkBandwidth(bandwidth);
  network->SetBytesPerPixel(16.0);
  network->SetCompositeRate(rate);
  std::vector<float> zeros(4 * static_cast<size_t>(width) * height, 0.0f), out(zeros.size());
  std::vector<const float*> layers(P, zeros.data());
  network->Run(width, height, layers, order, nullptr, out.data());
  this->PredictedNetworkTime = network->GetFrameTime();
  this->PredictedTimeline = network->GetTimelineJSON();
  this->MeasuredLinkLatency = latency;
  this->MeasuredLinkBandwidth = bandwidth;
  this->MeasuredCompositeRate = rate;
  network->SetLinkLatency(saved[0]);
  network->SetLinkBandwidth(saved[1]);
  network->SetBytesPerPixel(saved[2]);
  network->SetCompositeRate(saved[3]);
}

double vtkPCompositionNetworkImageFilter::GetRankTime(int rank, int phase)
{
  const size_t i = 4 * static_cast<size_t>(rank) + phase;
  return (rank >= 0 && phase >= 0 && phase < 4 && i < this->RankTimes.size()) ? this->RankTimes[i] : -1.0;
}

double vtkPCompositionNetworkImageFilter::GetRankBytesSent(int rank)
{
  return (rank >= 0 && rank < static_cast<int>(this->RankBytes.size())) ? this->RankBytes[rank] : 0.0;
}

int vtkPCompositionNetworkImageFilter::GetRankMessages(int rank)
{
  return (rank >= 0 && rank < static_cast<int>(this->RankMessages.size()))
    ? static_cast<int>(this->RankMessages[rank])
    : 0;
}

vtkIdType vtkPCompositionNetworkImageFilter::GetRankTetrahedra(int rank)
{
  return (rank >= 0 && rank < static_cast<int>(this->RankTets.size()))
    ? static_cast<vtkIdType>(this->RankTets[rank])
    : 0;
}

void vtkPCompositionNetworkImageFilter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Controller: " << this->Controller << "\n";
}
