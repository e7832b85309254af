// Stable radix sort of float keys, returning the permutation: O(n), about
// 4x faster than std::sort on a million keys.  Optionally the runs of equal
// keys are ordered by a second float (the circumscribing-sphere sort's
// rounding residuals) in the same call.
//
// Most significant digit first: one pass through memory scatters (key,
// index) pairs by a 13-bit top digit (fixed chunks in parallel, each
// chunk's elements after the chunks' before it in every bucket: the stable
// order whatever the number of threads); then each bucket (a few hundred
// to a few thousand keys, in cache) is sorted by its low bits on its own,
// the buckets in parallel.  On this project's machine a pass through
// memory costs its stores' line fills, so three least-significant-digit
// passes over all the keys (the earlier algorithm) took ~25 % longer on
// the power distances of a million cells, and refining the ties after
// them gathered the second keys at random from memory (~5 ns each); here
// they travel with the pairs and are read from the bucket's copy in
// cache.  The buffers are kept between calls.

#ifndef tetflowRadixSort_h
#define tetflowRadixSort_h

#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

namespace tetflow
{

struct RadixSortScratch
{
  std::vector<uint64_t> Pairs;  // (key bits less the least's << 32) | index, by top digit
  std::vector<float> Second;    // the second keys, at the pairs' positions
  std::vector<uint32_t> Count;  // [chunk][bucket], then each bucket's start ([pass][chunk][bucket] for 22 bits)
  // A thread's buffers for its buckets, as large as its largest bucket.
  struct Bucket
  {
    std::vector<uint64_t> Items, Moved;  // (low bits << 32) | position in the bucket
    std::vector<uint32_t> Tie;           // the positions that tie with the one before
    std::vector<float> Second;           // the sorted keys' second keys
    std::vector<std::pair<float, int32_t>> Run;
    std::vector<uint64_t> Split;     // a large bucket's pairs by the next 8 bits
    std::vector<float> SplitSecond;  // and their second keys
  };
  vtkSMPThreadLocal<Bucket> Buckets;

  size_t MemoryBytes()
  {
    size_t bytes = Pairs.capacity() * 8 + Second.capacity() * 4 + Count.capacity() * 4;
    for (Bucket& b : Buckets)
    {
      bytes += (b.Items.capacity() + b.Moved.capacity() + b.Split.capacity()) * 8 +
        (b.Tie.capacity() + b.Second.capacity() + b.SplitSecond.capacity()) * 4 + b.Run.capacity() * sizeof(b.Run[0]);
    }
    return bytes;
  }
};

/** Floats to unsigned integers of the same order; every NaN (whatever its
 *  sign bit: x86's inf - inf has it set) above +inf. */
inline uint32_t OrderedBits(float f)
{
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return f != f ? 0xFFFFFFFFu : u ^ (static_cast<uint32_t>(static_cast<int32_t>(u) >> 31) | 0x80000000u);
}

/** The least and most OrderedBits of keys but NaN (Least > Most: none). */
struct KeyBitsRange
{
  uint32_t Least = 0xFFFFFFFFu, Most = 0;

  void Add(const float* begin, const float* end)
  {
    uint32_t lo = Least, hi = Most;
    for (const float* k = begin; k < end; ++k)
    {
      const uint32_t u = OrderedBits(*k);
      lo = std::min(lo, u);                   // (NaN's bits are above all)
      hi = std::max(hi, u == 0xFFFFFFFFu ? 0 : u);
    }
    Least = lo;
    Most = hi;
  }
  void Add(const KeyBitsRange& other)
  {
    Least = std::min(Least, other.Least);
    Most = std::max(Most, other.Most);
  }
};

/** The order of second keys: by value, NaN after every number (a strict
 *  weak order, as the stable sort needs; -0 and +0 equal). */
inline bool SecondBefore(float x, float y)
{
  return x < y || (x == x && y != y);
}

/** The runs of equal keys in a sorted bucket sorted again by second[],
 *  stably, moving index[] (and second[]) with them.  tie[0..ties) lists,
 *  in order, each position whose key equals the one before (so a run of
 *  r keys is r - 1 consecutive positions): pairs (most runs) are swapped
 *  without a branch, runs of up to 32 sorted by insertion, longer ones by
 *  a stable sort. */
inline void SortTiesInBucket(const uint32_t* tie, uint32_t ties, float* second, int32_t* index,
  std::vector<std::pair<float, int32_t>>& run)
{
  for (uint32_t t = 0; t < ties;)
  {
    const uint32_t i = tie[t] - 1;
    uint32_t u = t + 1;
    while (u < ties && tie[u] == tie[u - 1] + 1)
    {
      ++u;
    }
    const uint32_t j = tie[u - 1] + 1;  // the run is [i, j)
    t = u;
    if (j - i == 2)
    {
      const bool swap = SecondBefore(second[i + 1], second[i]);
      const int32_t a = index[i], b = index[i + 1];
      const float sa = second[i], sb = second[i + 1];
      index[i] = swap ? b : a;
      index[i + 1] = swap ? a : b;
      second[i] = swap ? sb : sa;
      second[i + 1] = swap ? sa : sb;
      continue;
    }
    run.clear();
    for (uint32_t x = i; x < j; ++x)
    {
      run.emplace_back(second[x], index[x]);
    }
    if (run.size() > 32)
    {
      std::stable_sort(run.begin(), run.end(),
        [](const std::pair<float, int32_t>& x, const std::pair<float, int32_t>& y) {
          return SecondBefore(x.first, y.first);
        });
    }
    else
    {
      for (size_t x = 1; x < run.size(); ++x)
      {
        const std::pair<float, int32_t> v = run[x];
        size_t y = x;
        for (; y > 0 && SecondBefore(v.first, run[y - 1].first); --y)
        {
          run[y] = run[y - 1];
        }
        run[y] = v;
      }
    }
    for (uint32_t x = i; x < j; ++x)
    {
      index[x] = run[x - i].second;
      second[x] = run[x - i].first;
    }
  }
}

/** The pairs p[0..m) (one bucket: their keys' bits from width up equal)
 *  sorted stably by their keys' low width bits (at most 19), the indices
 *  written to out: insertion for up to 32 keys, else passes of 7 bits
 *  below 2048 keys (the counts' set-up small), of 11 above, on items of
 *  (those bits, position in the bucket), so that the last pass takes each
 *  index (and the second key, which the ties need) from the pairs in
 *  cache.  With second, the runs of equal keys are then ordered by it. */
inline void SortBucket(const uint64_t* p, const float* second, uint32_t m, int32_t* out, int width,
  RadixSortScratch::Bucket& mine)
{
  if (m == 0)
  {
    return;
  }
  if (mine.Items.size() < m)
  {
    mine.Items.resize(m);
    mine.Moved.resize(m);
  }
  if (second && mine.Tie.size() < m)
  {
    mine.Tie.resize(m);
    mine.Second.resize(m);
  }
  uint64_t* items = mine.Items.data();
  uint64_t* moved = mine.Moved.data();
  uint32_t* const tie = mine.Tie.data();
  float* const secs = mine.Second.data();
  const uint32_t mask = (1u << width) - 1;  // (width <= 19)
  auto low = [&](uint64_t v) { return static_cast<uint32_t>(v >> 32) & mask; };
  // The sorted items in order: each index (and second key) taken from the
  // pairs in cache, and the positions whose key ties with the one before
  // listed without a branch.
  uint32_t ties = 0;
  auto emit = [&](uint32_t slot, uint64_t item, uint64_t before) {
    const uint32_t x = static_cast<uint32_t>(item);
    out[slot] = static_cast<int32_t>(static_cast<uint32_t>(p[x]));
    if (second)
    {
      secs[slot] = second[x];
      tie[ties] = slot;
      ties += (item >> 32) == (before >> 32);
    }
  };
  if (m <= 32 || width == 0)
  {
    for (uint32_t x = 0; x < m; ++x)
    {
      const uint64_t v = (static_cast<uint64_t>(low(p[x])) << 32) | x;
      uint32_t y = x;
      for (; y > 0 && (v >> 32) < (items[y - 1] >> 32); --y)
      {
        items[y] = items[y - 1];
      }
      items[y] = v;
    }
    for (uint32_t x = 0; x < m; ++x)
    {
      emit(x, items[x], x ? items[x - 1] : ~items[0]);
    }
  }
  else
  {
    const int digit = m < 2048 ? 7 : 11, passes = (width + digit - 1) / digit;
    const uint32_t digitMask = (1u << digit) - 1;
    uint32_t count[3][2048];
    for (int q = 0; q < passes; ++q)
    {
      std::memset(count[q], 0, sizeof(uint32_t) << digit);
    }
    for (uint32_t x = 0; x < m; ++x)
    {
      const uint32_t l = low(p[x]);
      items[x] = (static_cast<uint64_t>(l) << 32) | x;
      for (int q = 0; q < passes; ++q)
      {
        ++count[q][(l >> (q * digit)) & digitMask];
      }
    }
    for (int q = 0; q < passes; ++q)
    {
      uint32_t total = 0;
      for (uint32_t d = 0; d <= digitMask; ++d)
      {
        const uint32_t c = count[q][d];
        count[q][d] = total;
        total += c;
      }
    }
    for (int q = 0; q < passes; ++q)
    {
      uint32_t* const at = count[q];
      const int from = 32 + q * digit;
      for (uint32_t x = 0; x < m; ++x)
      {
        const uint64_t v = items[x];
        moved[at[(v >> from) & digitMask]++] = v;
      }
      std::swap(items, moved);
    }
    // (Written in order: the output's lines are not in cache, and stores
    // scattered over them stall on their fills.)
    for (uint32_t x = 0; x < m; ++x)
    {
      emit(x, items[x], x ? items[x - 1] : ~items[0]);
    }
  }
  if (second)
  {
    SortTiesInBucket(tie, ties, secs, out, mine.Run);
  }
}

/** Buckets of more keys than this are split by their next 8 bits before
 *  they are sorted (once: a part may stay larger), so that a bucket's
 *  pairs, items and moved items (24 bytes a key, 36 with second keys)
 *  fit the 2 MB cache of a core; buckets whose keys differ in 8 bits or
 *  fewer are not split (one pass sorts them). */
constexpr uint32_t SplitAbove = 32768;

/** order <- indices 0..n-1 sorted by the keys' top 22 bits (keys within
 *  about 1e-4 of each other keep their index order; NaN last), stably: two
 *  passes of 11 bits, least significant first, through memory.  (With only
 *  22 bits to sort this is faster than the buckets above: ~6 against ~9 ms
 *  on a million keys, whose buckets each cost a read and a write through
 *  memory too.)  Every pass's counts come from one read of the keys: pass
 *  2's chunks are ranges of pass 1's buckets (up to 8, contiguous in its
 *  output), so an element's chunk there is known from its own first digit.
 *  The first pass moves (key, index) pairs packed in 64 bits, taking the
 *  index from the position; the second writes the index alone. */
inline void RadixSortTop22(const std::vector<float>& keys, std::vector<int32_t>& order, RadixSortScratch& scratch)
{
  constexpr int buckets = 2048, maxChunks = 8;
  const size_t n = keys.size();
  const float* const key = keys.data();
  // (Small inputs in one chunk: the counts' set-up would outweigh them.)
  const int chunkBits = n < 65536 ? 0 : 3, chunks = 1 << chunkBits;
  order.resize(n);
  if (n == 0)
  {
    return;
  }
  // Bits 10-20, then 21-31.
  constexpr int passes = 2;
  const int shift[2] = { 10, 21 };
  const int bits[2] = { 11, 11 };
  const size_t chunk = (n + chunks - 1) / chunks;
  scratch.Pairs.resize(n);
  scratch.Count.assign(static_cast<size_t>(passes) * chunks * buckets, 0);
  uint32_t* const count = scratch.Count.data();
  auto countsOf = [count, chunks](int pass, int c) {
    return count + (static_cast<size_t>(pass) * chunks + c) * buckets;
  };
  auto digit = [&](uint32_t u, int pass) { return (u >> shift[pass]) & ((1u << bits[pass]) - 1); };

  // Counts: pass 0's by the keys' own chunks; pass p's (p > 0) by the
  // chunk digit p - 1 puts them in, per thread, summed after.
  struct Later
  {
    std::vector<uint32_t> Count;
  };
  vtkSMPThreadLocal<Later> later;
  vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
    Later& mine = later.Local();
    mine.Count.resize(static_cast<size_t>(passes - 1) * chunks * buckets);
    uint32_t* const own = mine.Count.data();
    for (vtkIdType c = cb; c < ce; ++c)
    {
      uint32_t* const first = countsOf(0, static_cast<int>(c));
      const size_t end = std::min(n, static_cast<size_t>(c + 1) * chunk);
      for (size_t i = static_cast<size_t>(c) * chunk; i < end; ++i)
      {
        const uint32_t u = OrderedBits(key[i]);
        uint32_t d = digit(u, 0);
        ++first[d];
        for (int p = 1; p < passes; ++p)
        {
          const uint32_t next = digit(u, p);
          ++own[((static_cast<size_t>(p - 1) * chunks) + (d >> (bits[p - 1] - chunkBits))) * buckets + next];
          d = next;
        }
      }
    }
  });
  for (Later& l : later)
  {
    if (l.Count.empty())
    {
      continue;  // a thread that took no chunk
    }
    uint32_t* const to = countsOf(1, 0);
    for (size_t i = 0; i < l.Count.size(); ++i)
    {
      to[i] += l.Count[i];
    }
  }
  // Each (chunk, bucket)'s first position: the buckets in order, within a
  // bucket the chunks in order; and where each chunk of the next pass
  // starts (its first bucket's first position, chunk 0's).
  size_t from[2][maxChunks + 1];
  for (int p = 0; p < passes; ++p)
  {
    uint32_t sum = 0;
    for (int b = 0; b < buckets; ++b)
    {
      for (int c = 0; c < chunks; ++c)
      {
        uint32_t& v = countsOf(p, c)[b];
        const uint32_t here = v;
        v = sum;
        sum += here;
      }
    }
    if (p + 1 < passes)
    {
      for (int c = 0; c < chunks; ++c)
      {
        from[p + 1][c] = countsOf(p, 0)[c << (bits[p] - chunkBits)];
      }
      from[p + 1][chunks] = n;
    }
  }
  for (int c = 0; c <= chunks; ++c)
  {
    from[0][c] = std::min(n, static_cast<size_t>(c) * chunk);
  }

  uint64_t* in = nullptr;
  uint64_t* out = scratch.Pairs.data();
  for (int p = 0; p < passes; ++p)
  {
    vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
      for (vtkIdType c = cb; c < ce; ++c)
      {
        uint32_t* const at = countsOf(p, static_cast<int>(c));
        const size_t begin = from[p][c], end = from[p][c + 1];
        if (p == 0)
        {
          for (size_t i = begin; i < end; ++i)
          {
            const uint32_t u = OrderedBits(key[i]);
            out[at[digit(u, 0)]++] = (static_cast<uint64_t>(u) << 32) | static_cast<uint32_t>(i);
          }
        }
        else
        {
          int32_t* const o = order.data();
          for (size_t i = begin; i < end; ++i)
          {
            const uint64_t v = in[i];
            o[at[digit(static_cast<uint32_t>(v >> 32), p)]++] = static_cast<int32_t>(static_cast<uint32_t>(v));
          }
        }
      }
    });
    in = out;
  }
}


/** order <- indices 0..n-1 sorted by ascending keys[i] (NaN last),
 *  stably.  With coarse, by the keys' top 22 bits only (keys within about
 *  1e-4 of each other keep their index order).  With second (not coarse),
 *  each run of equal keys but NaN's is ordered by second[i], stably
 *  (NaN after every number, as SecondBefore says).
 *  given, if the caller found it while making the keys, holds the keys'
 *  range (or a wider one); it saves a read of them. */
inline void RadixSortByKey(const std::vector<float>& keys, std::vector<int32_t>& order, RadixSortScratch& scratch,
  bool coarse = false, const float* second = nullptr, const KeyBitsRange* given = nullptr)
{
  // The top digit is 13 bits of the keys' offset from the least, from as
  // low a bit as spans them all (a view's distances lie in a binade or two,
  // whose top bits would make a few huge buckets); NaN has a bucket of its
  // own, after them.  (13 bits against 11, 12 and 14: 10-18 %, 2-7 % and
  // 8-9 % faster on a million power distances; against 11, 7-10 % on
  // distances.)
  constexpr int topBits = 13, buckets = 1 << topBits, nan = buckets;
  constexpr uint32_t nanBits = 0xFFFFFFFFu;
  const size_t n = keys.size();
  const float* const key = keys.data();
  order.resize(n);
  if (n == 0)
  {
    return;
  }
  if (coarse)
  {
    RadixSortTop22(keys, order, scratch);
    return;
  }
  // (Small inputs in one chunk: the counts' set-up would outweigh them.)
  const int chunks = n < 65536 ? 1 : 8;
  const size_t chunk = (n + chunks - 1) / chunks;
  KeyBitsRange range;
  if (given)
  {
    range = *given;
  }
  else
  {
    KeyBitsRange part[8];
    vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
      for (vtkIdType c = cb; c < ce; ++c)
      {
        part[c].Add(key + static_cast<size_t>(c) * chunk, key + std::min(n, static_cast<size_t>(c + 1) * chunk));
      }
    });
    for (int c = 0; c < chunks; ++c)
    {
      range.Add(part[c]);
    }
  }
  const uint32_t lo = range.Least, hi = std::max(range.Most, lo);  // (all NaN: lo > Most)
  int shift = 0;
  while (((hi - lo) >> shift) >= static_cast<uint32_t>(buckets))
  {
    ++shift;
  }
  // Relative keys u - lo, their digit above `shift` bits.
  auto relative = [lo](uint32_t u) { return u - lo; };
  auto bucketOf = [&](uint32_t u) { return u == nanBits ? static_cast<uint32_t>(nan) : relative(u) >> shift; };

  constexpr int slots = buckets + 1;
  scratch.Pairs.resize(n);
  scratch.Second.resize(second ? n : 0);
  scratch.Count.assign(static_cast<size_t>(chunks) * slots + slots + 1, 0);
  uint32_t* const count = scratch.Count.data();
  uint32_t* const start = count + static_cast<size_t>(chunks) * slots;
  vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
    for (vtkIdType c = cb; c < ce; ++c)
    {
      uint32_t* const h = count + c * slots;
      const size_t end = std::min(n, static_cast<size_t>(c + 1) * chunk);
      for (size_t i = static_cast<size_t>(c) * chunk; i < end; ++i)
      {
        ++h[bucketOf(OrderedBits(key[i]))];
      }
    }
  });
  // Each (chunk, bucket)'s first position: the buckets in order, within a
  // bucket the chunks in order.
  uint32_t sum = 0;
  for (int b = 0; b < slots; ++b)
  {
    start[b] = sum;
    for (int c = 0; c < chunks; ++c)
    {
      uint32_t& v = count[static_cast<size_t>(c) * slots + b];
      const uint32_t here = v;
      v = sum;
      sum += here;
    }
  }
  start[slots] = sum;
  uint64_t* const pairs = scratch.Pairs.data();
  float* const seconds = scratch.Second.data();
  vtkSMPTools::For(0, chunks, 1, [&](vtkIdType cb, vtkIdType ce) {
    for (vtkIdType c = cb; c < ce; ++c)
    {
      uint32_t* const at = count + c * slots;
      const size_t end = std::min(n, static_cast<size_t>(c + 1) * chunk);
      for (size_t i = static_cast<size_t>(c) * chunk; i < end; ++i)
      {
        const uint32_t u = OrderedBits(key[i]);
        const uint32_t slot = at[bucketOf(u)]++;
        pairs[slot] = (static_cast<uint64_t>(relative(u)) << 32) | static_cast<uint32_t>(i);
        if (second)
        {
          seconds[slot] = second[i];
        }
      }
    }
  });

  // Each bucket by its relative keys' low `shift` bits (NaN's in index
  // order).  A bucket of more than SplitAbove keys is split by its next 8
  // bits first.
  // The buckets go to the threads in 32 runs of about as many keys (one
  // task a bucket: the task overhead made two threads slower than one).
  int32_t* const o = order.data();
  constexpr int runs = 32;
  int first[runs + 1];
  for (int r = 0, b = 0; r <= runs; ++r)
  {
    const uint64_t target = static_cast<uint64_t>(n) * r / runs;
    while (b < slots && start[b] < target)
    {
      ++b;
    }
    first[r] = r == runs ? slots : b;
  }
  vtkSMPTools::For(0, runs, 1, [&](vtkIdType rb, vtkIdType re) {
    RadixSortScratch::Bucket& mine = scratch.Buckets.Local();
    for (int b = first[rb]; b < first[re]; ++b)
    {
      const uint32_t s = start[b], m = start[b + 1] - s;
      if (b == nan)
      {
        for (uint32_t x = 0; x < m; ++x)
        {
          o[s + x] = static_cast<int32_t>(static_cast<uint32_t>(pairs[s + x]));
        }
        continue;
      }
      const float* const sec = second ? seconds + s : nullptr;
      constexpr int splitBits = 8;
      if (m <= SplitAbove || shift <= splitBits)
      {
        SortBucket(pairs + s, sec, m, o + s, shift, mine);
        continue;
      }
      const int splitShift = shift - splitBits;
      constexpr uint32_t splitMask = (1u << splitBits) - 1;
      uint32_t at[(1 << splitBits) + 1] = {};
      for (uint32_t x = 0; x < m; ++x)
      {
        ++at[((pairs[s + x] >> (32 + splitShift)) & splitMask) + 1];
      }
      for (int d = 0; d < (1 << splitBits); ++d)
      {
        at[d + 1] += at[d];
      }
      uint32_t from[(1 << splitBits) + 1];
      std::copy(at, at + (1 << splitBits) + 1, from);
      mine.Split.resize(std::max<size_t>(mine.Split.size(), m));
      if (sec)
      {
        mine.SplitSecond.resize(std::max<size_t>(mine.SplitSecond.size(), m));
      }
      uint64_t* const split = mine.Split.data();
      float* const splitSecond = mine.SplitSecond.data();
      for (uint32_t x = 0; x < m; ++x)
      {
        const uint64_t v = pairs[s + x];
        const uint32_t slot = at[(v >> (32 + splitShift)) & splitMask]++;
        split[slot] = v;
        if (sec)
        {
          splitSecond[slot] = sec[x];
        }
      }
      for (int d = 0; d < (1 << splitBits); ++d)
      {
        const uint32_t ss = from[d];
        SortBucket(split + ss, sec ? splitSecond + ss : nullptr, from[d + 1] - ss, o + s + ss, splitShift, mine);
      }
    }
  });
}
}

#endif
