#include "vtkCompositionNetworkSimulator.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

vtkStandardNewMacro(vtkCompositionNetworkSimulator);

const char* vtkCompositionNetworkSimulator::GetTopologyName(int topology)
{
  static const char* names[] = { "sequential-send", "linear-chain", "binary-tree", "binary-swap",
    "direct-send" };
  return (topology >= 0 && topology <= DIRECT_SEND) ? names[topology] : "unknown";
}

namespace
{
struct Region
{
  int X0, Y0, X1, Y1;  // pixels [X0, X1) x [Y0, Y1)
  double Pixels() const { return static_cast<double>(X1 - X0) * (Y1 - Y0); }
};

// dst = front + (1 - front.alpha) back over a region (dst may alias either).
void Over(float* dst, const float* front, const float* back, const Region& r, int width)
{
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    for (int x = r.X0; x < r.X1; ++x)
    {
      const size_t p = 4 * (static_cast<size_t>(y) * width + x);
      const float remaining = 1.0f - front[p + 3];
      for (int c = 0; c < 4; ++c)
      {
        dst[p + c] = front[p + c] + remaining * back[p + c];
      }
    }
  }
}

void Copy(float* dst, const float* src, const Region& r, int width)
{
  for (int y = r.Y0; y < r.Y1; ++y)
  {
    const size_t p = 4 * (static_cast<size_t>(y) * width + r.X0);
    std::memcpy(dst + p, src + p, 4 * sizeof(float) * (r.X1 - r.X0));
  }
}
}

std::vector<int> vtkCompositionNetworkSimulator::BinarySwapBoards(const std::vector<int>& order, int& folds)
{
  const int R = static_cast<int>(order.size());
  int P = 1;
  while (2 * P <= R)
  {
    P *= 2;
  }
  folds = R - P;
  std::vector<int> boards;
  for (int i = 0; i < folds; ++i)
  {
    boards.push_back(order[2 * i]);
  }
  for (int p = 2 * folds; p < R; ++p)
  {
    boards.push_back(order[p]);
  }
  return boards;
}

void vtkCompositionNetworkSimulator::BinarySwapStep(
  const std::vector<std::vector<int>>& share, int bit, std::vector<std::vector<int>>& next)
{
  const int P = static_cast<int>(share.size());
  next.assign(P, std::vector<int>());
  for (int q = 0; q < P; ++q)
  {
    const int partner = q ^ bit;
    const size_t half = share[q].size() / 2;
    // The lower of the two keeps the first half.
    const bool lower = q < partner;
    next[q].assign(lower ? share[q].begin() : share[q].begin() + half,
      lower ? share[q].begin() + half : share[q].end());
  }
}

void vtkCompositionNetworkSimulator::ClearResults()
{
  this->Events.clear();
  this->BytesSent = 0.0;
  this->NumberOfMessages = 0;
  this->FrameTime = 0.0;
}

std::string vtkCompositionNetworkSimulator::ParameterError()
{
  // (Written so that NaN fails too.)
  if (!(this->LinkBandwidth > 0.0 && std::isfinite(this->LinkBandwidth)) ||
    !(this->CompositeRate > 0.0 && std::isfinite(this->CompositeRate)) || this->RegionSize[0] < 1 ||
    this->RegionSize[1] < 1 || !(this->LinkLatency >= 0.0 && std::isfinite(this->LinkLatency)) ||
    !(this->BytesPerPixel >= 0.0 && std::isfinite(this->BytesPerPixel)))
  {
    return "The network's bandwidth, composite rate and region size must be positive and finite, its latency and "
           "bytes a pixel finite and not negative.";
  }
  return std::string();
}

bool vtkCompositionNetworkSimulator::Run(int width, int height, const std::vector<const float*>& layers,
  const std::vector<int>& order, const double* renderTimes, float* out, const int* coveredBoxes)
{
  this->ClearResults();  // (a failed run leaves no result of the one before)
  const int R = static_cast<int>(layers.size());
  if (R < 1 || static_cast<int>(order.size()) != R || width < 1 || height < 1 || !out)
  {
    vtkErrorMacro("Run needs R >= 1 layers, their order and an output.");
    return false;
  }
  std::vector<char> seen(R, 0);
  for (int b = 0; b < R; ++b)
  {
    if (order[b] < 0 || order[b] >= R || seen[order[b]] || !layers[b])
    {
      vtkErrorMacro("Run needs the order to be a permutation of the " << R << " boards, each with a layer.");
      return false;
    }
    seen[order[b]] = 1;
    if (renderTimes && !(std::isfinite(renderTimes[b]) && renderTimes[b] >= 0.0))
    {
      vtkErrorMacro("Board " << b << "'s render time is " << renderTimes[b] << ": it must be finite, >= 0.");
      return false;
    }
  }
  const std::string why = this->ParameterError();
  if (!why.empty())
  {
    vtkErrorMacro(<< why);
    return false;
  }

  std::vector<Region> regions;
  for (int y = 0; y < height; y += this->RegionSize[1])
  {
    for (int x = 0; x < width; x += this->RegionSize[0])
    {
      regions.push_back({ x, y, std::min(width, x + this->RegionSize[0]),
        std::min(height, y + this->RegionSize[1]) });
    }
  }
  const int G = static_cast<int>(regions.size());
  const size_t npix = static_cast<size_t>(width) * height;

  // Working images per board, copied from its layer when it first
  // composites into it, and when each of their regions is ready.
  std::vector<std::vector<float>> image(R);
  auto view = [&](int b) { return image[b].empty() ? layers[b] : image[b].data(); };
  auto writable = [&](int b) {
    if (image[b].empty())
    {
      image[b].assign(layers[b], layers[b] + 4 * npix);
    }
    return image[b].data();
  };
  std::vector<std::vector<double>> ready(R, std::vector<double>(G, 0.0));
  for (int b = 0; b < R; ++b)
  {
    const double t = renderTimes ? renderTimes[b] : 0.0;
    std::fill(ready[b].begin(), ready[b].end(), t);
    this->Events.push_back({ b, 0, 0.0, t });
  }
  // A layer's part of a region that may hold anything (empty: X0 >= X1).
  auto covered = [&](int b, const Region& r) {
    if (!coveredBoxes)
    {
      return r;
    }
    const int* box = coveredBoxes + 4 * b;
    Region c{ std::max(r.X0, box[0]), std::max(r.Y0, box[1]), std::min(r.X1, box[2] + 1),
      std::min(r.Y1, box[3] + 1) };
    if (c.X0 >= c.X1 || c.Y0 >= c.Y1)
    {
      c.X1 = c.X0;
    }
    return c;
  };
  std::vector<double> sendFree(R, 0.0), receiveFree(R, 0.0), compositeFree(R, 0.0);
  // A region from board `from` to `to`, sent when ready; returns its arrival.
  auto send = [&](int from, int to, int g, double when) {
    const double start = std::max({ when, sendFree[from], receiveFree[to] });
    const double bytes = regions[g].Pixels() * this->BytesPerPixel;
    const double end = start + this->LinkLatency + bytes / this->LinkBandwidth;
    sendFree[from] = receiveFree[to] = end;
    this->Events.push_back({ from, 1, start, end });
    this->Events.push_back({ to, 2, start, end });
    this->BytesSent += bytes;
    ++this->NumberOfMessages;
    return end;
  };
  auto composite = [&](int board, int g, double when) {
    const double start = std::max(when, compositeFree[board]);
    const double end = start + regions[g].Pixels() / this->CompositeRate;
    compositeFree[board] = end;
    this->Events.push_back({ board, 3, start, end });
    return end;
  };
  // Receives region g of `back` (behind) into board `front`'s image, or of
  // `front` into `back`'s image (frontToBack false), and composites it.
  std::vector<float> incoming(4 * npix);
  auto merge = [&](int keeper, int sender, bool keeperInFront, int g) {
    const double arrival = send(sender, keeper, g, ready[sender][g]);
    Copy(incoming.data(), view(sender), regions[g], width);
    float* mine = writable(keeper);
    if (keeperInFront)
    {
      Over(mine, mine, incoming.data(), regions[g], width);
    }
    else
    {
      Over(mine, incoming.data(), mine, regions[g], width);
    }
    ready[keeper][g] = composite(keeper, g, std::max(arrival, ready[keeper][g]));
  };

  int display = order[0];
  std::vector<int> owner(G, order[0]);  // which board holds each final region
  switch (this->Topology)
  {
    case SEQUENTIAL_SEND:
    {
      // Every board sends its layer to the shader board (board 0), which
      // composites them front to back.
      const int shader = 0;
      display = shader;
      std::vector<std::vector<double>> arrival(R, std::vector<double>(G, 0.0));
      for (int b = 0; b < R; ++b)
      {
        for (int g = 0; g < G; ++g)
        {
          arrival[b][g] = b == shader ? ready[b][g] : send(b, shader, g, ready[b][g]);
        }
      }
      for (int g = 0; g < G; ++g)
      {
        double t = 0.0;
        for (int p = 0; p < R; ++p)
        {
          const int b = order[p];
          t = p == 0 ? std::max(t, arrival[b][g]) : composite(shader, g, std::max(t, arrival[b][g]));
        }
        ready[shader][g] = t;
      }
      // The shader's pixels: each region of the output front to back, the
      // regions in parallel, each layer only where it may hold anything.
      vtkSMPTools::For(0, G, 1, [&](vtkIdType gb, vtkIdType ge) {
        for (vtkIdType g = gb; g < ge; ++g)
        {
          const Region& r = regions[g];
          for (int y = r.Y0; y < r.Y1; ++y)
          {
            std::fill(out + 4 * (static_cast<size_t>(y) * width + r.X0),
              out + 4 * (static_cast<size_t>(y) * width + r.X1), 0.0f);
          }
          for (int p = 0; p < R; ++p)
          {
            const Region c = covered(order[p], r);
            if (c.X0 < c.X1)
            {
              Over(out, out, view(order[p]), c, width);
            }
          }
        }
      });
      std::fill(owner.begin(), owner.end(), -1);  // out holds the image
      break;
    }
    case LINEAR_CHAIN:
    {
      // Front to back along the chain; each region moves on when composited.
      for (int p = 1; p < R; ++p)
      {
        for (int g = 0; g < G; ++g)
        {
          merge(order[p], order[p - 1], false, g);
        }
      }
      display = order[R - 1];
      std::fill(owner.begin(), owner.end(), display);
      break;
    }
    case BINARY_TREE:
    {
      for (int step = 1; step < R; step *= 2)
      {
        for (int p = 0; p + step < R; p += 2 * step)
        {
          for (int g = 0; g < G; ++g)
          {
            merge(order[p], order[p + step], true, g);
          }
        }
      }
      display = order[0];
      std::fill(owner.begin(), owner.end(), display);
      break;
    }
    case BINARY_SWAP:
    {
      // Fold the first R - P pairs of neighbours so that P boards remain in order.
      int folds = 0;
      const std::vector<int> boards = BinarySwapBoards(order, folds);
      const int P = static_cast<int>(boards.size());
      for (int i = 0; i < folds; ++i)
      {
        for (int g = 0; g < G; ++g)
        {
          merge(order[2 * i], order[2 * i + 1], true, g);
        }
      }
      std::vector<std::vector<int>> share(P);
      for (int q = 0; q < P; ++q)
      {
        for (int g = 0; g < G; ++g)
        {
          share[q].push_back(g);
        }
      }
      for (int bit = 1; bit < P; bit *= 2)
      {
        std::vector<std::vector<int>> next;
        BinarySwapStep(share, bit, next);
        for (int q = 0; q < P; ++q)
        {
          const int partner = q ^ bit;
          for (int g : next[q])
          {
            merge(boards[q], boards[partner], q < partner, g);
          }
        }
        share.swap(next);
      }
      display = boards[0];
      for (int q = 0; q < P; ++q)
      {
        for (int g : share[q])
        {
          owner[g] = boards[q];
          if (boards[q] != display)
          {
            ready[display][g] = send(boards[q], display, g, ready[boards[q]][g]);
          }
        }
      }
      break;
    }
    case DIRECT_SEND:
    {
      display = order[0];
      for (int g = 0; g < G; ++g)
      {
        const int keeper = order[g % R];
        // The keeper composites every board's region g front to back.
        std::vector<float> acc(0);
        double t = 0.0;
        std::vector<double> arrival(R);
        for (int p = 0; p < R; ++p)
        {
          const int b = order[p];
          arrival[p] = b == keeper ? ready[b][g] : send(b, keeper, g, ready[b][g]);
        }
        std::fill(incoming.begin(), incoming.end(), 0.0f);
        for (int p = 0; p < R; ++p)
        {
          Over(incoming.data(), incoming.data(), view(order[p]), regions[g], width);
          t = p == 0 ? arrival[p] : composite(keeper, g, std::max(t, arrival[p]));
        }
        Copy(writable(keeper), incoming.data(), regions[g], width);
        ready[keeper][g] = t;
        owner[g] = keeper;
        if (keeper != display)
        {
          ready[display][g] = send(keeper, display, g, t);
        }
      }
      break;
    }
  }
  for (int g = 0; g < G; ++g)
  {
    if (owner[g] >= 0)
    {
      Copy(out, view(owner[g]), regions[g], width);
    }
  }
  this->FrameTime = 0.0;
  for (const Event& e : this->Events)
  {
    this->FrameTime = std::max(this->FrameTime, e.End);
  }
  return true;
}

std::string vtkCompositionNetworkSimulator::GetTimelineJSON()
{
  static const char* kinds[] = { "render", "send", "receive", "composite" };
  std::ostringstream json;
  json.precision(9);
  int boards = 0;
  for (const Event& e : this->Events)
  {
    boards = std::max(boards, e.Board + 1);
  }
  json << "{\"topology\": \"" << GetTopologyName(this->Topology) << "\", \"frame_s\": " << this->FrameTime
       << ", \"bytes\": " << this->BytesSent << ", \"messages\": " << this->NumberOfMessages
       << ", \"boards\": [";
  for (int b = 0; b < boards; ++b)
  {
    json << (b ? ", " : "") << "[";
    bool first = true;
    // Merge consecutive events of one kind into spans, to keep it readable.
    double start = -1, end = -1;
    int kind = -1;
    auto flush = [&]() {
      if (kind >= 0)
      {
        json << (first ? "" : ", ") << "{\"kind\": \"" << kinds[kind] << "\", \"start\": " << start
             << ", \"end\": " << end << "}";
        first = false;
      }
    };
    std::vector<Event> mine;
    for (const Event& e : this->Events)
    {
      if (e.Board == b)
      {
        mine.push_back(e);
      }
    }
    std::stable_sort(mine.begin(), mine.end(), [](const Event& x, const Event& y) { return x.Start < y.Start; });
    for (const Event& e : mine)
    {
      if (e.Kind == kind && e.Start <= end + 1e-15)
      {
        end = std::max(end, e.End);
        continue;
      }
      flush();
      kind = e.Kind;
      start = e.Start;
      end = e.End;
    }
    flush();
    json << "]";
  }
  json << "]}";
  return json.str();
}

void vtkCompositionNetworkSimulator::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "Topology: " << GetTopologyName(this->Topology) << "\n";
  os << indent << "RegionSize: " << this->RegionSize[0] << " x " << this->RegionSize[1] << "\n";
  os << indent << "LinkBandwidth: " << this->LinkBandwidth << "\n";
  os << indent << "LinkLatency: " << this->LinkLatency << "\n";
  os << indent << "BytesPerPixel: " << this->BytesPerPixel << "\n";
  os << indent << "CompositeRate: " << this->CompositeRate << "\n";
  os << indent << "FrameTime: " << this->FrameTime << "\n";
  os << indent << "BytesSent: " << this->BytesSent << "\n";
  os << indent << "NumberOfMessages: " << this->NumberOfMessages << "\n";
}
