#include "vtkTopologicalVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"
#include "vtkCircumsphereVisibilitySort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <functional>

vtkStandardNewMacro(vtkTopologicalVisibilitySort);

namespace
{
// A priority queue of integers 0..n-1: a bitmap with one summary level per
// 64 words, so that the smallest member is found by descending the levels
// with one count-trailing-zeros each.
struct RankQueue
{
  std::vector<std::vector<uint64_t>>& Levels;  // [0]: one bit per rank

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
  bool Pop(uint32_t& r)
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
    for (auto& level : Levels)
    {
      uint64_t& word = level[index >> 6];
      word &= ~(uint64_t(1) << (index & 63));
      if (word != 0)
      {
        break;
      }
      index >>= 6;
    }
    return true;
  }
};
}

void vtkTopologicalVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  const vtkIdType n = mesh.NumberOfTets;
  const std::vector<int32_t>& nb = mesh.Neighbors();
  this->Behind.assign(n, 0);
  this->InDegree.assign(n, 0);

  // Classify each face of each tetrahedron for this view: is the eye on the
  // outer side of the face (the neighbour is in front) or the inner side
  // (the neighbour is behind)?
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* v = &mesh.Tets[4 * t];
      int32_t front = 0;
      uint8_t behind = 0, inFront = 0;
      for (int k = 0; k < 4; ++k)
      {
        if (nb[4 * t + k] < 0)
        {
          continue;
        }
        // The face's plane from its vertices in ascending id order, so that
        // both tetrahedra sharing it evaluate the eye's side bit for bit
        // alike (no spurious two-cycles from rounding); each then orients it
        // by its own opposite vertex, which is far from the plane.
        int32_t f[3] = { v[(k + 1) % 4], v[(k + 2) % 4], v[(k + 3) % 4] };
        std::sort(f, f + 3);
        const double* a = &mesh.Points[3 * f[0]];
        const double* b = &mesh.Points[3 * f[1]];
        const double* c = &mesh.Points[3 * f[2]];
        const double* o = &mesh.Points[3 * v[k]];
        const double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
        const double ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
        const double nrm[3] = { ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2],
          ab[0] * ac[1] - ab[1] * ac[0] };
        const double opposite =
          nrm[0] * (o[0] - a[0]) + nrm[1] * (o[1] - a[1]) + nrm[2] * (o[2] - a[2]);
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
        // > 0: the eye is on the outer side of this face of t.
        const double side = opposite > 0.0 ? -eyeSide : (opposite < 0.0 ? eyeSide : 0.0);
        if (side > 0.0)
        {
          ++front;
          inFront |= static_cast<uint8_t>(1u << k);
        }
        else if (side < 0.0)
        {
          behind |= static_cast<uint8_t>(1u << k);
        }
      }
      this->InDegree[t] = front;
      this->Behind[t] = static_cast<uint8_t>(behind | (inFront << 4));
    }
  });

  // The ray constraints: each adds one to the in-degree of its second cell.
  this->ExtraNextStart.assign(n + 1, 0);
  this->ExtraPrevStart.assign(n + 1, 0);
  const auto* extra = this->RayConstraints;
  if (extra)
  {
    for (const auto& e : *extra)
    {
      ++this->ExtraNextStart[e.first + 1];
      ++this->ExtraPrevStart[e.second + 1];
      ++this->InDegree[e.second];
    }
    for (vtkIdType t = 0; t < n; ++t)
    {
      this->ExtraNextStart[t + 1] += this->ExtraNextStart[t];
      this->ExtraPrevStart[t + 1] += this->ExtraPrevStart[t];
    }
    this->ExtraNext.resize(extra->size());
    this->ExtraPrev.resize(extra->size());
    std::vector<int32_t> fillNext(this->ExtraNextStart.begin(), this->ExtraNextStart.end() - 1);
    std::vector<int32_t> fillPrev(this->ExtraPrevStart.begin(), this->ExtraPrevStart.end() - 1);
    for (const auto& e : *extra)
    {
      this->ExtraNext[fillNext[e.first]++] = e.second;
      this->ExtraPrev[fillPrev[e.second]++] = e.first;
    }
  }

  // Kahn's algorithm, the nearest ready cell (by power distance) first:
  // where the relations leave the order open (rays through an edge or a
  // vertex, where no face is crossed) depth decides.  The ready cells wait
  // in a bitmap over their distance ranks: the nearest is found in four
  // word lookups, as a binary heap would give it but without its O(log n)
  // cache misses.
  vtkCircumsphereVisibilitySort::ComputeKeys(mesh, view, this->Keys);
  tetflow::RadixSortByKey(this->Keys, this->ByKey, *this->RadixScratch);
  this->Rank.resize(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    this->Rank[this->ByKey[i]] = static_cast<int32_t>(i);
  }
  RankQueue ready{ this->ReadyBits };
  ready.Reset(static_cast<size_t>(n));
  for (vtkIdType t = 0; t < n; ++t)
  {
    if (this->InDegree[t] == 0)
    {
      ready.Push(this->Rank[t]);
    }
  }
  std::vector<uint8_t> done(n, 0);
  frontToBack.clear();
  frontToBack.reserve(n);
  this->NumberOfCycleBreaks = 0;
  bool haveByKey = false;
  size_t cursor = 0;
  while (static_cast<vtkIdType>(frontToBack.size()) < n)
  {
    int32_t t = -1;
    uint32_t rank;
    while (ready.Pop(rank))
    {
      const int32_t c = this->ByKey[rank];
      if (!done[c])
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
      if (!haveByKey)
      {
        haveByKey = true;
        this->Visit.assign(n, 0);
      }
      while (done[this->ByKey[cursor]])
      {
        ++cursor;
      }
      ++this->NumberOfCycleBreaks;
      const int32_t stamp = static_cast<int32_t>(this->NumberOfCycleBreaks);
      int32_t c = this->ByKey[cursor];
      while (this->Visit[c] != stamp)
      {
        this->Visit[c] = stamp;
        int32_t next = -1;
        for (int k = 0; k < 4 && next < 0; ++k)
        {
          const int32_t u = nb[4 * c + k];
          if ((this->Behind[c] & (1u << (4 + k))) && !done[u])
          {
            next = u;
          }
        }
        for (int32_t e = this->ExtraPrevStart[c]; e < this->ExtraPrevStart[c + 1] && next < 0; ++e)
        {
          if (!done[this->ExtraPrev[e]])
          {
            next = this->ExtraPrev[e];
          }
        }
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
        int32_t next = -1;
        for (int k = 0; k < 4 && next < 0; ++k)
        {
          const int32_t u = nb[4 * d + k];
          if ((this->Behind[d] & (1u << (4 + k))) && !done[u] && this->Visit[u] == stamp)
          {
            next = u;
          }
        }
        for (int32_t e = this->ExtraPrevStart[d]; e < this->ExtraPrevStart[d + 1] && next < 0; ++e)
        {
          const int32_t u = this->ExtraPrev[e];
          if (!done[u] && this->Visit[u] == stamp)
          {
            next = u;
          }
        }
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
    done[t] = 1;
    frontToBack.push_back(t);
    const uint8_t behind = this->Behind[t];
    for (int k = 0; k < 4; ++k)
    {
      if (behind & (1u << k))
      {
        const int32_t u = nb[4 * t + k];
        if (--this->InDegree[u] == 0 && !done[u])
        {
          ready.Push(this->Rank[u]);
        }
      }
    }
    for (int32_t e = this->ExtraNextStart[t]; e < this->ExtraNextStart[t + 1]; ++e)
    {
      const int32_t u = this->ExtraNext[e];
      if (--this->InDegree[u] == 0 && !done[u])
      {
        ready.Push(this->Rank[u]);
      }
    }
  }
}

void vtkTopologicalVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
