#include "vtkTopologicalVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"
#include "vtkCircumsphereVisibilitySort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <climits>
#include <functional>
#include <limits>
#include <thread>

vtkStandardNewMacro(vtkTopologicalVisibilitySort);

namespace
{
// A priority queue of integers 0..n-1: a bitmap with one summary level per
// 64 words, so that the smallest member is found by descending the levels
// with one count-trailing-zeros each.
struct RankQueue
{
  std::vector<std::vector<uint64_t>>& Levels;  // [0]: one bit per member

  void Reset(size_t n)
  {
    Levels.clear();
    do
    {
      n = (n + 63) / 64;
      Levels.emplace_back(n, 0);
    } while (n > 1);
  }
  void Push(uint32_t r)
  {
    for (auto& level : Levels)
    {
      uint64_t& word = level[r >> 6];
      const bool wasEmpty = word == 0;
      word |= uint64_t(1) << (r & 63);
      if (!wasEmpty)
      {
        return;
      }
      r >>= 6;
    }
  }
  /** The smallest member, if any. */
  bool Peek(uint32_t& r) const
  {
    if (Levels.back()[0] == 0)
    {
      return false;
    }
    uint32_t index = 0;
    for (size_t l = Levels.size(); l-- > 0;)
    {
      index = (index << 6) | static_cast<uint32_t>(__builtin_ctzll(Levels[l][index]));
    }
    r = index;
    return true;
  }
  void Remove(uint32_t r)
  {
    for (auto& level : Levels)
    {
      uint64_t& word = level[r >> 6];
      word &= ~(uint64_t(1) << (r & 63));
      if (word != 0)
      {
        break;
      }
      r >>= 6;
    }
  }
};

// Kahn's ready cells, nearest first to within a depth bucket: the keys'
// range cut into up to 2^16 equal buckets, the non-empty ones in a
// RankQueue, each bucket a stack linked through its cells' Link fields
// (a cell is pushed once; its bucket, kept in Link until then, is read at
// the push).  Any order that the relations allow is exact; depth decides
// only where they say nothing (rays through an edge or a vertex, where no
// face is crossed), and there a bucket's resolution is enough.  No sort of
// the keys: the ranks cost a radix sort a frame.  The nearest non-empty
// bucket is kept while it stays non-empty (a push below it takes its
// place), so that the bitmap is descended only when it empties: Kahn's
// loop waits on that descent's chain of loads.
template <typename Cell>
struct DepthQueue
{
  RankQueue Buckets;
  std::vector<int32_t>& Head;
  Cell* Cells;
  uint32_t Nearest = NoBucket;  // the nearest non-empty bucket, or NoBucket: find it
  static constexpr uint32_t NoBucket = UINT32_MAX;

  void Reset(size_t buckets)
  {
    Buckets.Reset(buckets);
    Head.assign(buckets, -1);
    this->Nearest = NoBucket;
  }
  void Push(int32_t cell)
  {
    const uint32_t b = static_cast<uint32_t>(Cells[cell].Link);
    if (Head[b] < 0)
    {
      Buckets.Push(b);
      // (Unknown stays unknown: the bitmap holds b now.)
      this->Nearest = this->Nearest != NoBucket && b < this->Nearest ? b : this->Nearest;
    }
    Cells[cell].Link = Head[b];
    Head[b] = cell;
  }
  bool Pop(int32_t& cell)
  {
    uint32_t b = this->Nearest;
    if (b == NoBucket && !Buckets.Peek(b))
    {
      return false;
    }
    cell = Head[b];
    Head[b] = Cells[cell].Link;
    if (Head[b] < 0)
    {
      Buckets.Remove(b);
      b = NoBucket;
    }
    this->Nearest = b;
    return true;
  }
};
}

void vtkTopologicalVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  const vtkIdType n = mesh.NumberOfTets;
  const std::vector<int32_t>& nb = mesh.Neighbors();
  const std::vector<uint8_t>& faces = mesh.InteriorFaces();
  this->KahnCells.resize(n);
  this->Side.resize(4 * n);
  this->Source.resize(n);
  KahnCell* cells = this->KahnCells.data();

  // Classify each interior face for this view: is the eye on the outer
  // side of it as seen from a tetrahedron (the neighbour is in front) or
  // the inner side (the neighbour is behind)?  Each face's plane and the
  // eye's side of it are evaluated once, by the tetrahedron of lower index,
  // for both (no spurious two-cycles from rounding); which side of the
  // plane each one's opposite vertex lies on, which orients the sides, does
  // not depend on the view (PreparedMesh::InteriorFaces).
  using tetflow::PreparedMesh;
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* v = &mesh.Tets[4 * t];
      for (int k = 0; k < 4; ++k)
      {
        const int32_t u = nb[4 * t + k];
        if (u <= t)
        {
          continue;  // boundary, or the neighbour's to evaluate
        }
        double nrm[3];
        const double* a;
        PreparedMesh::FaceNormal(mesh.Points.data(), v, k, nrm, a);
        double eyeSide;
        if (view.Parallel)
        {
          eyeSide = -(nrm[0] * view.Direction[0] + nrm[1] * view.Direction[1] +
            nrm[2] * view.Direction[2]);
        }
        else
        {
          eyeSide = nrm[0] * (view.Eye[0] - a[0]) + nrm[1] * (view.Eye[1] - a[1]) +
            nrm[2] * (view.Eye[2] - a[2]);
        }
        // Each side oriented by its own opposite vertex, far from the plane
        // (> 0: the eye is on the outer side of the face as that
        // tetrahedron sees it).  Folded cells, both on one side of their
        // face, then see each other in front: a cycle, broken below.
        auto sideFrom = [eyeSide](int opposite) {
          const double side = opposite == PreparedMesh::FaceSidePositive
            ? -eyeSide
            : (opposite == PreparedMesh::FaceSideNegative ? eyeSide : 0.0);
          return static_cast<int8_t>(side > 0.0 ? 1 : (side < 0.0 ? -1 : 0));
        };
        const uint8_t code = faces[4 * t + k];
        this->Side[4 * t + k] = sideFrom((code >> 2) & 3);
        this->Side[4 * u + (code & 3)] = sideFrom((code >> 4) & 3);
      }
    }
  });
  // The depth keys (power distances) and their buckets for the ready queue.
  vtkCircumsphereVisibilitySort::ComputeKeys(mesh, view, this->Keys);
  float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
  for (const float key : this->Keys)
  {
    lowest = std::min(lowest, key);
    highest = std::max(highest, key);
  }
  const size_t buckets = static_cast<size_t>(std::min<vtkIdType>(65536, std::max<vtkIdType>(64, n)));
  const double toBucket = highest > lowest ? static_cast<double>(buckets - 1) / (double(highest) - lowest) : 0.0;
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      KahnCell& cell = cells[t];
      const double b = (this->Keys[t] - double(lowest)) * toBucket;  // (a NaN key: bucket 0)
      cell.Link = b >= 0.0 ? static_cast<int32_t>(std::min<double>(b, static_cast<double>(buckets - 1))) : 0;
      int32_t front = 0;
      uint8_t behind = 0, inFront = 0;
      for (int k = 0; k < 4; ++k)
      {
        cell.Neighbor[k] = nb[4 * t + k];
        const int8_t s = nb[4 * t + k] >= 0 ? this->Side[4 * t + k] : 0;
        if (s > 0)
        {
          ++front;
          inFront |= static_cast<uint8_t>(1u << k);
        }
        else if (s < 0)
        {
          behind |= static_cast<uint8_t>(1u << k);
        }
      }
      cell.InDegree = front;
      cell.Behind = static_cast<uint8_t>(behind | (inFront << 4));
      cell.Flags = 0;
      this->Source[t] = front == 0;
    }
  });

  // The ray constraints: each adds one to the in-degree of its second
  // cell; kept by first and by second cell for the lookups below.
  this->ExtraByFirst.clear();
  this->ExtraBySecond.clear();
  if (this->RayConstraints)
  {
    for (const auto& e : *this->RayConstraints)
    {
      this->ExtraByFirst.emplace_back(e.first, e.second);
      this->ExtraBySecond.emplace_back(e.second, e.first);
      ++cells[e.second].InDegree;
      cells[e.first].Flags |= HasNext;
      cells[e.second].Flags |= HasPrev;
    }
    std::sort(this->ExtraByFirst.begin(), this->ExtraByFirst.end());
    std::sort(this->ExtraBySecond.begin(), this->ExtraBySecond.end());
  }
  // The other cells of the constraints whose first (in ExtraByFirst) or
  // second (in ExtraBySecond) cell is c.
  auto extraOf = [](const std::vector<std::pair<int32_t, int32_t>>& list, int32_t c) {
    const auto lo = std::lower_bound(list.begin(), list.end(), std::make_pair(c, INT32_MIN));
    const auto hi = std::lower_bound(lo, list.end(), std::make_pair(c + 1, INT32_MIN));
    return std::make_pair(lo, hi);
  };

  // Kahn's algorithm, the nearest ready cell (by power distance, to within
  // a depth bucket) first: where the relations leave the order open (rays
  // through an edge or a vertex, where no face is crossed) depth decides.
  // The non-empty buckets are a bitmap: the nearest is found in three word
  // lookups, as a binary heap would give it but without its O(log n) cache
  // misses.
  DepthQueue<KahnCell> ready{ RankQueue{ this->ReadyBits }, this->ReadyHead, cells };
  ready.Reset(buckets);
  // (Found from the bytes of Source, not from the records' 28: the
  // serial loop waits on this pass.  A ray constraint may have given one
  // an in-degree.)
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (this->Source[t] && cells[t].InDegree == 0)
    {
      ready.Push(static_cast<int32_t>(t));
    }
  }
  // Every cell's slot now, written through a plain pointer (a vector's
  // end would be reloaded after each store to the cells), the prefix
  // published as it grows for the concurrent work (WaitForOrder()).
  frontToBack.resize(n);
  int32_t* emitted = frontToBack.data();
  vtkIdType count = 0;
  this->Published.store(0, std::memory_order_relaxed);
  // The loop below is serial: the caller's concurrent work on the other core.
  std::thread alongside;
  if (this->ConcurrentWork)
  {
    alongside = std::thread(std::move(this->ConcurrentWork));
    this->ConcurrentWork = nullptr;
  }
  this->NumberOfCycleBreaks = 0;
  bool haveVisit = false;
  size_t cursor = 0;
  while (count < n)
  {
    int32_t t = -1;
    int32_t c;
    while (ready.Pop(c))
    {
      if (!(cells[c].Flags & Done))
      {
        t = c;
        break;
      }
    }
    if (t < 0)
    {
      // No cell is ready: the remaining cells wait on a cycle.  Walk back
      // from the nearest waiting cell along not-yet-emitted cells in front
      // of it until a cell repeats: that closes a cycle.  Force out the
      // cycle's nearest cell, so that only a relation inside the cycle is
      // broken.
      if (!haveVisit)
      {
        // The cells by depth, for the nearest waiting one (the keys' top
        // 22 bits are enough for that).
        haveVisit = true;
        this->Visit.assign(n, 0);
        tetflow::RadixSortByKey(this->Keys, this->ByKey, *this->RadixScratch, true);
      }
      while (cells[this->ByKey[cursor]].Flags & Done)
      {
        ++cursor;
      }
      ++this->NumberOfCycleBreaks;
      const int32_t stamp = static_cast<int32_t>(this->NumberOfCycleBreaks);
      // A cell in front of c not yet emitted (and, if `onCycle`, visited).
      auto inFrontOf = [&](int32_t c, bool onCycle) {
        for (int k = 0; k < 4; ++k)
        {
          const int32_t u = cells[c].Neighbor[k];
          if ((cells[c].Behind & (1u << (4 + k))) && !(cells[u].Flags & Done) &&
            (!onCycle || this->Visit[u] == stamp))
          {
            return u;
          }
        }
        if (cells[c].Flags & HasPrev)
        {
          const auto range = extraOf(this->ExtraBySecond, c);
          for (auto e = range.first; e != range.second; ++e)
          {
            if (!(cells[e->second].Flags & Done) && (!onCycle || this->Visit[e->second] == stamp))
            {
              return e->second;
            }
          }
        }
        return -1;
      };
      int32_t c = this->ByKey[cursor];
      while (this->Visit[c] != stamp)
      {
        this->Visit[c] = stamp;
        const int32_t next = inFrontOf(c, false);
        if (next < 0)
        {
          break;  // cannot happen while c waits; guard against it anyway
        }
        c = next;
      }
      // c is on the cycle: go round it once, keeping the nearest cell.
      t = c;
      int32_t d = c;
      for (vtkIdType guard = 0; guard < n; ++guard)
      {
        const int32_t next = inFrontOf(d, true);
        if (next < 0 || next == c)
        {
          break;
        }
        d = next;
        if (this->Keys[d] < this->Keys[t])
        {
          t = d;
        }
      }
    }
    KahnCell& cell = cells[t];
    cell.Flags |= Done;
    emitted[count++] = t;
    if ((count & 4095) == 0)
    {
      this->Published.store(count, std::memory_order_release);
    }
    for (int k = 0; k < 4; ++k)
    {
      if (cell.Behind & (1u << k))
      {
        KahnCell& u = cells[cell.Neighbor[k]];
        // u is emitted soon (it is just behind t): fetch its neighbours,
        // which its emission decrements, while its other cells in front
        // are emitted.
        for (int m = 0; m < 4; ++m)
        {
          __builtin_prefetch(&cells[std::max(0, u.Neighbor[m])]);
        }
        if (--u.InDegree == 0 && !(u.Flags & Done))
        {
          ready.Push(cell.Neighbor[k]);
        }
      }
    }
    if (cell.Flags & HasNext)
    {
      const auto range = extraOf(this->ExtraByFirst, t);
      for (auto e = range.first; e != range.second; ++e)
      {
        KahnCell& u = cells[e->second];
        if (--u.InDegree == 0 && !(u.Flags & Done))
        {
          ready.Push(e->second);
        }
      }
    }
  }
  this->Published.store(n, std::memory_order_release);
  if (alongside.joinable())
  {
    alongside.join();
  }
}

size_t vtkTopologicalVisibilitySort::MemoryBytes() const
{
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->KahnCells, this->Side,
    this->Source, this->Keys, this->ByKey, this->Visit, this->ExtraByFirst, this->ExtraBySecond, this->ReadyHead);
  for (const auto& level : this->ReadyBits)
  {
    bytes += tetflow::VectorBytes(level);
  }
  return bytes;
}

void vtkTopologicalVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
