#include "vtkTopologicalVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"
#include "tetflowSIMD.h"
#include "vtkCircumsphereVisibilitySort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <climits>
#include <cstring>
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

// What the face sides read: the mesh and the view.
struct FaceSideInputs
{
  const tetflow::PreparedMesh* Mesh;
  const double* Points;
  const int32_t* Tets;
  const uint8_t* Codes;  // PreparedMesh::InteriorFaces
  double Eye[3], Direction[3];
  bool Parallel;
};
constexpr int FaceSideChunk = 256;

// The sides of cells t0 .. t1 - 1 for the view, as KahnCell::Behind takes
// them: bit k, neighbour k behind (the eye on the inner side of face k as
// the cell sees it); bit 4 + k, in front.  A face without a neighbour, or
// with the opposite vertex on its plane, or the eye on it: neither.
void FaceSides(const FaceSideInputs& in, vtkIdType t0, vtkIdType t1, uint8_t* sides)
{
  using tetflow::PreparedMesh;
  for (vtkIdType t = t0; t < t1; ++t)
  {
    const int32_t* v = &in.Tets[4 * t];
    double p[4][3];
    in.Mesh->TetPoints(t, p);
    unsigned behind = 0, inFront = 0;
    for (int k = 0; k < 4; ++k)
    {
      double nrm[3];
      const double* a = p[PreparedMesh::FaceNormal(p, v, k, nrm)];
      const double eyeSide = in.Parallel
        ? -(nrm[0] * in.Direction[0] + nrm[1] * in.Direction[1] + nrm[2] * in.Direction[2])
        : nrm[0] * (in.Eye[0] - a[0]) + nrm[1] * (in.Eye[1] - a[1]) + nrm[2] * (in.Eye[2] - a[2]);
      // > 0: the eye on the outer side of the face as this cell sees it
      // (its opposite vertex on the other side).  Folded cells, both on one
      // side of their face, then see each other in front: a cycle, broken
      // in Kahn's loop.
      const int opposite = (in.Codes[4 * t + k] >> 2) & 3;
      const double side = opposite == PreparedMesh::FaceSidePositive ? -eyeSide : eyeSide;
      const bool oriented = opposite == PreparedMesh::FaceSidePositive || opposite == PreparedMesh::FaceSideNegative;
      inFront |= static_cast<unsigned>(oriented & (side > 0.0)) << k;
      behind |= static_cast<unsigned>(oriented & (side < 0.0)) << k;
    }
    sides[t - t0] = static_cast<uint8_t>(behind | inFront << 4);
  }
}

#ifdef TETFLOW_AVX2_PATH
// For each arrangement of a tet's vertex ranks by id (r0 | r1 << 2 | r2 << 4,
// bits 6-7 of InteriorFaces), the vertices of face k in FaceNormal's order,
// first, second and third, as double-lane permutations of
// _mm256_permutevar8x32 (lane k: face k).
struct FaceVertexTable
{
  alignas(32) int32_t Lanes[64][3][8];
  FaceVertexTable()
  {
    for (int code = 0; code < 64; ++code)
    {
      int rank[4] = { code & 3, (code >> 2) & 3, (code >> 4) & 3, 0 };
      rank[3] = 6 - rank[0] - rank[1] - rank[2];  // (any value for codes that are no arrangement)
      for (int k = 0; k < 4; ++k)
      {
        int order[3], m = 0;
        for (int r = 0; r < 4; ++r)
        {
          for (int j = 0; j < 4; ++j)
          {
            if (j != k && rank[j] == r && m < 3)
            {
              order[m++] = j;
            }
          }
        }
        for (; m < 3; ++m)
        {
          order[m] = (k + 1 + m) & 3;
        }
        for (int c = 0; c < 3; ++c)
        {
          this->Lanes[code][c][2 * k] = 2 * order[c];
          this->Lanes[code][c][2 * k + 1] = 2 * order[c] + 1;
        }
      }
    }
  }
};
const FaceVertexTable FaceVertices;

// One coordinate of a face vertex in each lane (FaceVertexTable's lanes).
__attribute__((target("avx2"))) inline __m256d PickLanes(__m256 c, __m256i lanes)
{
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(c, lanes));
}

// FaceSides with the four faces of a cell in the four lanes, the same
// operations in the same order as FaceNormal's and without fused
// multiply-adds (target "avx2" only), so the same bits as the scalar code.
__attribute__((target("avx2"))) void FaceSidesAVX2(
  const FaceSideInputs& in, vtkIdType t0, vtkIdType t1, uint8_t* sides)
{
  const __m256i xyz = _mm256_setr_epi64x(-1, -1, -1, 0);
  const __m256d eyeX = _mm256_set1_pd(in.Eye[0]), eyeY = _mm256_set1_pd(in.Eye[1]), eyeZ = _mm256_set1_pd(in.Eye[2]);
  const __m256d dirX = _mm256_set1_pd(in.Direction[0]), dirY = _mm256_set1_pd(in.Direction[1]),
                dirZ = _mm256_set1_pd(in.Direction[2]);
  const __m256d zero = _mm256_setzero_pd(), sign = _mm256_set1_pd(-0.0);
  const __m256i positive = _mm256_set1_epi64x(tetflow::PreparedMesh::FaceSidePositive),
                negative = _mm256_set1_epi64x(tetflow::PreparedMesh::FaceSideNegative),
                three = _mm256_set1_epi64x(3);
  for (vtkIdType t = t0; t < t1; ++t)
  {
    const int32_t* v = &in.Tets[4 * t];
    // The four points, one a lane, then one coordinate a vector.
    const __m256d p0 = _mm256_maskload_pd(&in.Points[3 * static_cast<size_t>(v[0])], xyz);
    const __m256d p1 = _mm256_maskload_pd(&in.Points[3 * static_cast<size_t>(v[1])], xyz);
    const __m256d p2 = _mm256_maskload_pd(&in.Points[3 * static_cast<size_t>(v[2])], xyz);
    const __m256d p3 = _mm256_maskload_pd(&in.Points[3 * static_cast<size_t>(v[3])], xyz);
    const __m256d xz01 = _mm256_unpacklo_pd(p0, p1), y01 = _mm256_unpackhi_pd(p0, p1);
    const __m256d xz23 = _mm256_unpacklo_pd(p2, p3), y23 = _mm256_unpackhi_pd(p2, p3);
    const __m256 x = _mm256_castpd_ps(_mm256_permute2f128_pd(xz01, xz23, 0x20));
    const __m256 y = _mm256_castpd_ps(_mm256_permute2f128_pd(y01, y23, 0x20));
    const __m256 z = _mm256_castpd_ps(_mm256_permute2f128_pd(xz01, xz23, 0x31));
    uint32_t word;
    std::memcpy(&word, &in.Codes[4 * t], 4);
    const unsigned code = ((word >> 6) & 3) | ((word >> 12) & 0xC) | ((word >> 18) & 0x30);
    const __m256i first = _mm256_load_si256(reinterpret_cast<const __m256i*>(FaceVertices.Lanes[code][0]));
    const __m256i second = _mm256_load_si256(reinterpret_cast<const __m256i*>(FaceVertices.Lanes[code][1]));
    const __m256i third = _mm256_load_si256(reinterpret_cast<const __m256i*>(FaceVertices.Lanes[code][2]));
    const __m256d ax = PickLanes(x, first), ay = PickLanes(y, first), az = PickLanes(z, first);
    const __m256d abx = _mm256_sub_pd(PickLanes(x, second), ax), aby = _mm256_sub_pd(PickLanes(y, second), ay),
                  abz = _mm256_sub_pd(PickLanes(z, second), az);
    const __m256d acx = _mm256_sub_pd(PickLanes(x, third), ax), acy = _mm256_sub_pd(PickLanes(y, third), ay),
                  acz = _mm256_sub_pd(PickLanes(z, third), az);
    const __m256d nx = _mm256_sub_pd(_mm256_mul_pd(aby, acz), _mm256_mul_pd(abz, acy));
    const __m256d ny = _mm256_sub_pd(_mm256_mul_pd(abz, acx), _mm256_mul_pd(abx, acz));
    const __m256d nz = _mm256_sub_pd(_mm256_mul_pd(abx, acy), _mm256_mul_pd(aby, acx));
    __m256d eyeSide;
    if (in.Parallel)
    {
      eyeSide = _mm256_xor_pd(sign, _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, dirX), _mm256_mul_pd(ny, dirY)),
        _mm256_mul_pd(nz, dirZ)));
    }
    else
    {
      eyeSide = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(nx, _mm256_sub_pd(eyeX, ax)),
        _mm256_mul_pd(ny, _mm256_sub_pd(eyeY, ay))), _mm256_mul_pd(nz, _mm256_sub_pd(eyeZ, az)));
    }
    const __m256i opposite = _mm256_and_si256(
      _mm256_srli_epi64(_mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(word))), 2), three);
    const __m256d isPositive = _mm256_castsi256_pd(_mm256_cmpeq_epi64(opposite, positive));
    const __m256d oriented = _mm256_or_pd(isPositive, _mm256_castsi256_pd(_mm256_cmpeq_epi64(opposite, negative)));
    const __m256d side = _mm256_xor_pd(eyeSide, _mm256_and_pd(isPositive, sign));
    const unsigned inFront = static_cast<unsigned>(_mm256_movemask_pd(_mm256_and_pd(oriented, _mm256_cmp_pd(side, zero, _CMP_GT_OQ))));
    const unsigned behind = static_cast<unsigned>(_mm256_movemask_pd(_mm256_and_pd(oriented, _mm256_cmp_pd(side, zero, _CMP_LT_OQ))));
    sides[t - t0] = static_cast<uint8_t>(behind | inFront << 4);
  }
}
#endif
}

void vtkTopologicalVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  const vtkIdType n = mesh.NumberOfTets;
  const std::vector<int32_t>& nb = mesh.Neighbors();
  const std::vector<uint8_t>& faces = mesh.InteriorFaces();
  this->KahnCells.resize(n);
  this->Source.resize(n);
  KahnCell* cells = this->KahnCells.data();

  // The depth keys (power distances) and their buckets for the ready queue.
  vtkCircumsphereVisibilitySort::ComputeKeys(mesh, view, this->Keys);
  float lowest = std::numeric_limits<float>::infinity(), highest = -lowest;
  // (In parallel: a serial pass over a million keys is a millisecond.)
  vtkSMPThreadLocal<std::array<float, 2>> ranges(std::array<float, 2>{ lowest, highest });
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    std::array<float, 2>& range = ranges.Local();
    for (vtkIdType t = begin; t < end; ++t)
    {
      range[0] = std::min(range[0], this->Keys[t]);
      range[1] = std::max(range[1], this->Keys[t]);
    }
  });
  for (const std::array<float, 2>& range : ranges)
  {
    lowest = std::min(lowest, range[0]);
    highest = std::max(highest, range[1]);
  }
  const size_t buckets = static_cast<size_t>(std::min<vtkIdType>(65536, std::max<vtkIdType>(64, n)));
  const double toBucket = highest > lowest ? static_cast<double>(buckets - 1) / (double(highest) - lowest) : 0.0;

  // Each cell's record: which neighbours are in front for this view (the
  // eye on the outer side of their shared face, as this cell sees it) and
  // which behind.  Each cell evaluates its own four faces: the plane of a
  // face (FaceNormal) is the same to the last bit from both of its cells,
  // so the two agree (no spurious two-cycles from rounding), and no cell
  // writes another's record.  Which side of the plane the cell's opposite
  // vertex lies on, which orients its side, does not depend on the view
  // (PreparedMesh::InteriorFaces).  Without branches on the sides (they
  // follow the mesh, which a mesher leaves in no order the processor can
  // predict).
  FaceSideInputs in;
  in.Mesh = &mesh;
  in.Points = mesh.Points.data();
  in.Tets = mesh.Tets.data();
  in.Codes = faces.data();
  in.Parallel = view.Parallel;
  for (int d = 0; d < 3; ++d)
  {
    in.Eye[d] = view.Eye[d];
    in.Direction[d] = view.Direction[d];
  }
  const bool vector = tetflow::UsesAVX2();
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    const int32_t* neighbors = nb.data();
    const float* keys = this->Keys.data();
    uint8_t* source = this->Source.data();
    for (vtkIdType t0 = begin; t0 < end; t0 += FaceSideChunk)
    {
      const vtkIdType t1 = std::min<vtkIdType>(end, t0 + FaceSideChunk);
      uint8_t sides[FaceSideChunk];
#ifdef TETFLOW_AVX2_PATH
      if (vector)
      {
        FaceSidesAVX2(in, t0, t1, sides);
      }
      else
#endif
      {
        FaceSides(in, t0, t1, sides);
      }
      for (vtkIdType t = t0; t < t1; ++t)
      {
        KahnCell& cell = cells[t];
        const double b = (keys[t] - double(lowest)) * toBucket;  // (a NaN key: bucket 0)
        cell.Link = b >= 0.0 ? static_cast<int32_t>(std::min<double>(b, static_cast<double>(buckets - 1))) : 0;
        std::copy(neighbors + 4 * t, neighbors + 4 * t + 4, cell.Neighbor);
        const uint8_t side = sides[t - t0];
        const int32_t front = static_cast<int32_t>((0x4332322132212110ULL >> (4 * (side >> 4))) & 15);  // (bits set)
        cell.InDegree = front;
        cell.Behind = side;
        cell.Flags = 0;
        source[t] = front == 0;
      }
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
  // (Found from the bytes of Source, not from the 32-byte records: the
  // serial loop waits on this pass.  A ray constraint may have given one
  // an in-degree.)
  // Eight bytes at a time: most words hold no first cell.
  const uint8_t* source = this->Source.data();
  for (vtkIdType t0 = 0; t0 < n; t0 += 8)
  {
    uint64_t word = 0;
    std::memcpy(&word, source + t0, static_cast<size_t>(std::min<vtkIdType>(8, n - t0)));
    if (word == 0)
    {
      continue;
    }
    for (vtkIdType t = t0; t < std::min<vtkIdType>(n, t0 + 8); ++t)
    {
      if (source[t] && cells[t].InDegree == 0)
      {
        ready.Push(static_cast<int32_t>(t));
      }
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
    // The neighbours behind, by their bits: one branch a face would be one
    // the processor cannot predict (a mesher leaves the sides in no
    // order), this loop's exit is one a cell.
    for (unsigned behind = cell.Behind & 15u; behind != 0; behind &= behind - 1)
    {
      const int32_t next = cell.Neighbor[__builtin_ctz(behind)];
      KahnCell& u = cells[next];
      // u is emitted soon (it is just behind t): fetch its neighbours,
      // which its emission decrements, while its other cells in front are
      // emitted.
      for (int m = 0; m < 4; ++m)
      {
        __builtin_prefetch(&cells[std::max(0, u.Neighbor[m])]);
      }
      if (--u.InDegree == 0 && !(u.Flags & Done))
      {
        ready.Push(next);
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
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->KahnCells,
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
