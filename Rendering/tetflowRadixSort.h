// Stable LSD radix sort of float keys (passes of 11, 11 and 10 bits),
// returning the permutation: O(n), about 4x faster than std::sort on a
// million keys.
// Each pass scatters fixed chunks of the elements in parallel
// (vtkSMPTools); a chunk's elements go, in their order, after those of the
// chunks before it in each bucket, so the result is the stable order
// whatever the number of threads.  The buffers are kept between calls.
//
// Every pass's counts come from one read of the keys: pass p + 1's chunks
// are ranges of pass p's buckets (up to 8, contiguous in its output),
// so an element's chunk in pass p + 1 is known from its own digit p, and
// each chunk's count of each digit p + 1 can be taken before any pass
// runs.  The passes move (key, index) pairs packed in 64 bits, the first
// one taking the index from the position and the last writing the index
// alone: against a histogram read of the keys before each pass and keys
// and indices moved in separate arrays, about half the memory traffic.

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
  std::vector<uint64_t> Pairs, Pairs2;  // (key << 32) | index
  std::vector<uint32_t> Count;          // [pass][chunk][bucket]
};

/** Floats to unsigned integers of the same order; every NaN (whatever its
 *  sign bit: x86's inf - inf has it set) above +inf. */
inline uint32_t OrderedBits(float f)
{
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return f != f ? 0xFFFFFFFFu : u ^ (static_cast<uint32_t>(static_cast<int32_t>(u) >> 31) | 0x80000000u);
}

/** order <- indices 0..n-1 sorted by ascending keys[i] (NaN last).  With
 *  coarse, by the keys' top 22 bits only (two passes; keys within about
 *  1e-4 of each other keep their index order).  If sortedBits is given
 *  (n entries), it receives OrderedBits(keys[order[k]]) at k (equal
 *  exactly where the floats' bits are). */
inline void RadixSortByKey(const std::vector<float>& keys, std::vector<int32_t>& order, RadixSortScratch& scratch,
  bool coarse = false, uint32_t* sortedBits = nullptr)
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
  // Bits 0-10, 11-21, 22-31; coarse: 10-20, 21-31.
  const int passes = coarse ? 2 : 3;
  const int shift[3] = { coarse ? 10 : 0, coarse ? 21 : 11, 22 };
  const int bits[3] = { 11, 11, 10 };
  const size_t chunk = (n + chunks - 1) / chunks;
  scratch.Pairs.resize(n);
  if (passes == 3)
  {
    scratch.Pairs2.resize(n);
  }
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
  size_t from[3][maxChunks + 1];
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
    const bool last = p + 1 == passes;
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
        else if (!last)
        {
          for (size_t i = begin; i < end; ++i)
          {
            const uint64_t v = in[i];
            out[at[digit(static_cast<uint32_t>(v >> 32), p)]++] = v;
          }
        }
        if (last)
        {
          // (p > 0: a single pass is never the last.)
          int32_t* const o = order.data();
          if (sortedBits)
          {
            for (size_t i = begin; i < end; ++i)
            {
              const uint64_t v = in[i];
              const uint32_t u = static_cast<uint32_t>(v >> 32), slot = at[digit(u, p)]++;
              o[slot] = static_cast<int32_t>(static_cast<uint32_t>(v));
              sortedBits[slot] = u;
            }
          }
          else
          {
            for (size_t i = begin; i < end; ++i)
            {
              const uint64_t v = in[i];
              o[at[digit(static_cast<uint32_t>(v >> 32), p)]++] = static_cast<int32_t>(static_cast<uint32_t>(v));
            }
          }
        }
      }
    });
    in = out;
    out = out == scratch.Pairs.data() ? scratch.Pairs2.data() : scratch.Pairs.data();
  }
}

/** After a sort that returned sortedBits: each run of equal bits (up to
 *  `last` inclusive; runs beyond it keep their order) sorted again by
 *  secondary[order[k]], stably.  The runs that start in each chunk of
 *  65536 entries, in parallel: first found (16 neighbours compared at a
 *  time, which vectorizes: most have no tie), then sorted; pairs (most
 *  runs) without a branch, insertion for runs of up to 32, a stable sort
 *  beyond. */
inline void SortTies(const uint32_t* sortedBits, std::vector<int32_t>& order, const float* secondary, uint32_t last)
{
  const vtkIdType n = static_cast<vtkIdType>(order.size());
  const vtkIdType chunk = 65536;
  int32_t* const slots = order.data();
  vtkSMPTools::For(0, (n + chunk - 1) / chunk, [&](vtkIdType cb, vtkIdType ce) {
    std::vector<std::pair<float, int32_t>> run;
    for (vtkIdType c = cb; c < ce; ++c)
    {
      // (A run that starts before this chunk is its own chunk's.)
      vtkIdType k = c * chunk;
      const vtkIdType end = std::min(n, (c + 1) * chunk);
      while (k > 0 && k < end && sortedBits[k] == sortedBits[k - 1])
      {
        ++k;
      }
      while (k < end)
      {
        for (; k + 16 < n && k < end; k += 16)
        {
          unsigned tie = 0;
          for (int j = 0; j < 16; ++j)
          {
            tie |= sortedBits[k + j] == sortedBits[k + j + 1];
          }
          if (tie)
          {
            break;
          }
        }
        for (; k < end && k + 1 < n && sortedBits[k] != sortedBits[k + 1]; ++k)
        {
        }
        if (k >= end || k + 1 >= n)
        {
          break;
        }
        vtkIdType j = k + 2;
        while (j < n && sortedBits[j] == sortedBits[k])
        {
          ++j;
        }
        const vtkIdType i = k;
        k = j;
        if (sortedBits[i] > last)
        {
          continue;
        }
        if (j - i == 2)
        {
          // (Most runs: a pair, swapped without a branch.)
          const int32_t a = slots[i], b = slots[i + 1];
          const bool swap = secondary[b] < secondary[a];
          slots[i] = swap ? b : a;
          slots[i + 1] = swap ? a : b;
          continue;
        }
        run.clear();
        for (vtkIdType x = i; x < j; ++x)
        {
          run.emplace_back(secondary[slots[x]], slots[x]);
        }
        if (run.size() > 32)
        {
          std::stable_sort(run.begin(), run.end(),
            [](const std::pair<float, int32_t>& x, const std::pair<float, int32_t>& y) { return x.first < y.first; });
        }
        else
        {
          for (size_t x = 1; x < run.size(); ++x)
          {
            const std::pair<float, int32_t> v = run[x];
            size_t y = x;
            for (; y > 0 && v.first < run[y - 1].first; --y)
            {
              run[y] = run[y - 1];
            }
            run[y] = v;
          }
        }
        for (vtkIdType x = i; x < j; ++x)
        {
          slots[x] = run[x - i].second;
        }
      }
    }
  });
}

}

#endif
