// tetflow::RadixSortByKey, which orders the circumscribing-sphere and
// centroid sorts' tetrahedra (and the topological sort's ties), against
// std::stable_sort of the same keys: the permutation must be the stable
// order exactly (equal keys in index order), NaN last (either sign), -0 before +0 as
// their bits say, and in coarse mode the stable order of the keys' top 22
// bits.  Sizes on both sides of the one-chunk limit (65536), keys spread
// over the whole float range, few distinct values (long runs of ties),
// a narrow range (the bulk of a view's power distances: only low bits
// differ), and special values; every case in both modes, twice over with
// one scratch (the buffers are reused).  And, in full mode, the same with
// a second key, which must order each run of equal keys but NaN's (the
// circumscribing-sphere sort's rounding residuals; NaN after every number):
// buckets of a few keys
// (insertion), of hundreds (passes of 7 bits) and of thousands (of 11),
// and buckets split first (over 32768 keys); also with the keys' range
// given, exact or wider.
#include "tetflowRadixSort.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

namespace
{
// The order the sort must give: by value, -0 before +0, every NaN (either
// sign) last; ties by index.
uint32_t OrderedBits(float f)
{
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return f != f ? 0xFFFFFFFFu : (u & 0x80000000u) ? ~u : (u | 0x80000000u);
}

std::vector<int32_t> Reference(const std::vector<float>& keys, bool coarse)
{
  std::vector<int32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const uint32_t ka = OrderedBits(keys[a]) >> (coarse ? 10 : 0);
    const uint32_t kb = OrderedBits(keys[b]) >> (coarse ? 10 : 0);
    return ka < kb;
  });
  return order;
}

// With a second key: runs of equal keys (but NaN's) by it (NaN after every
// number), then by index.
std::vector<int32_t> Reference(const std::vector<float>& keys, const std::vector<float>& second)
{
  std::vector<int32_t> order(keys.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int32_t a, int32_t b) {
    const uint32_t ka = OrderedBits(keys[a]), kb = OrderedBits(keys[b]);
    const bool nan = ka == 0xFFFFFFFFu;
    // (Second keys by value, every NaN after every number.)
    const auto sa = std::make_pair(second[a] != second[a], second[a] != second[a] ? 0.0f : second[a]);
    const auto sb = std::make_pair(second[b] != second[b], second[b] != second[b] ? 0.0f : second[b]);
    return ka != kb ? ka < kb : (!nan && sa < sb);
  });
  return order;
}

std::vector<float> Keys(size_t n, int kind, std::mt19937& random)
{
  std::vector<float> keys(n);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  for (float& k : keys)
  {
    switch (kind)
    {
      case 0:  // any magnitude and sign
      {
        uint32_t u = static_cast<uint32_t>(random());
        if ((u & 0x7F800000u) == 0x7F800000u)
        {
          u &= ~0x00800000u;  // (no NaN or infinity here)
        }
        std::memcpy(&k, &u, 4);
        break;
      }
      case 1:  // seven values
        k = static_cast<float>(random() % 7) - 3.0f;
        break;
      case 2:  // a narrow band, as a view's power distances are
        k = 2700.0f + 50.0f * unit(random);
        break;
      default:  // special values among ordinary ones
      {
        const int r = static_cast<int>(random() % 16);
        k = r == 0 ? std::numeric_limits<float>::quiet_NaN()
          : r == 1 ? std::numeric_limits<float>::infinity()
          : r == 2 ? -std::numeric_limits<float>::infinity()
          : r == 3 ? -0.0f
          : r == 4 ? 0.0f
          : r == 5 ? std::numeric_limits<float>::denorm_min()
          : r == 6 ? -std::numeric_limits<float>::quiet_NaN()  // (sign bit set, as x86's inf - inf)
                   : unit(random) - 0.5f;
      }
    }
  }
  return keys;
}
}

int main()
{
  std::mt19937 random(20261216);
  tetflow::RadixSortScratch scratch;
  int failures = 0, cases = 0;
  for (int round = 0; round < 2; ++round)
  {
    for (size_t n : { size_t(0), size_t(1), size_t(2), size_t(17), size_t(4096), size_t(65535), size_t(65536),
           size_t(65537), size_t(250001) })
    {
      for (int kind = 0; kind < 4; ++kind)
      {
        const std::vector<float> keys = Keys(n, kind, random);
        for (bool coarse : { false, true })
        {
          std::vector<int32_t> order(3, 7);  // (stale contents: resized and overwritten)
          tetflow::RadixSortByKey(keys, order, scratch, coarse);
          ++cases;
          if (order != Reference(keys, coarse))
          {
            std::printf("FAIL: n = %zu, keys of kind %d, %s: not the stable order\n", n, kind,
              coarse ? "coarse" : "full");
            ++failures;
          }
          if (coarse)
          {
            continue;
          }
          // With a second key in few values, so that it ties as well.
          std::vector<float> second(n);
          for (float& v : second)
          {
            v = static_cast<float>(random() % 5) * 0.25f;
          }
          std::vector<int32_t> bySecond;
          tetflow::RadixSortByKey(keys, bySecond, scratch, false, second.data());
          ++cases;
          const std::vector<int32_t> reference = Reference(keys, second);
          if (bySecond != reference)
          {
            std::printf("FAIL: n = %zu, keys of kind %d: not the stable order by key and second key\n", n, kind);
            ++failures;
          }
          // With the keys' range given (as the circumscribing-sphere sort
          // finds it while making them), and a wider one (all but NaN).
          tetflow::KeyBitsRange exact, wide;
          exact.Add(keys.data(), keys.data() + n);
          wide.Least = 0;
          wide.Most = OrderedBits(std::numeric_limits<float>::infinity());
          for (const tetflow::KeyBitsRange* range : { &exact, &wide })
          {
            tetflow::RadixSortByKey(keys, bySecond, scratch, false, second.data(), range);
            ++cases;
            if (bySecond != reference)
            {
              std::printf("FAIL: n = %zu, keys of kind %d, the %s range given: not the stable order\n", n, kind,
                range == &exact ? "exact" : "wide");
              ++failures;
            }
          }
        }
      }
    }
  }
  // Ties by the second key where runs are short (pairs), long (over 32)
  // or rare (most blocks of 16 neighbours without one), NaN's run left in
  // index order; second keys NaN too (of either sign), after the numbers.
  for (size_t n : { size_t(3), size_t(70000), size_t(200003) })
  {
    // (0.01: ties rare, most blocks of 16 neighbours without one.)
    for (double spread : { 0.01, 2.0, 40.0, 3000.0 })
    {
      std::vector<float> keys(n), secondary(n);
      for (size_t i = 0; i < n; ++i)
      {
        // About `spread` keys a value; the secondary in few values too, so
        // that it ties as well.
        keys[i] = static_cast<float>(random() % (static_cast<long>(n / spread) + 1));
        const long v = random() % 6;  // (a NaN of either sign among them)
        secondary[i] = v < 5 ? static_cast<float>(v) * 0.25f
                             : std::copysign(std::numeric_limits<float>::quiet_NaN(), (random() & 1) ? 1.0f : -1.0f);
        if (random() % 97 == 0)
        {
          keys[i] = std::numeric_limits<float>::quiet_NaN();
        }
      }
      std::vector<int32_t> order;
      tetflow::RadixSortByKey(keys, order, scratch, false, secondary.data());
      const std::vector<int32_t> reference = Reference(keys, secondary);
      ++cases;
      if (order != reference)
      {
        std::printf("FAIL: n = %zu, ties of ~%g: not the stable order by key and secondary\n", n, spread);
        ++failures;
      }
    }
  }
  // Keys spanning exactly 8192 << k of float's steps (the top digit's
  // buckets, times a power of two): the largest must not land in NaN's
  // bucket, after a NaN that comes before it in index order.
  for (int k = 0; k < 4; ++k)
  {
    for (size_t n : { size_t(3), size_t(70001) })
    {
      std::vector<float> keys(n), second(n, 0.0f);
      const float base = 1.5f;
      uint32_t u;
      std::memcpy(&u, &base, 4);
      for (size_t i = 0; i < n; ++i)
      {
        const uint32_t v = u + static_cast<uint32_t>(random() % ((8192u << k) + 1));
        std::memcpy(&keys[i], &v, 4);
      }
      const uint32_t top = u + (8192u << k);
      keys[0] = std::numeric_limits<float>::quiet_NaN();
      std::memcpy(&keys[1], &top, 4);
      std::memcpy(&keys[2], &u, 4);
      std::vector<int32_t> order;
      tetflow::RadixSortByKey(keys, order, scratch, false, second.data());
      ++cases;
      if (order != Reference(keys, second))
      {
        std::printf("FAIL: n = %zu, keys over 8192 << %d steps: not the stable order\n", n, k);
        ++failures;
      }
    }
  }
  std::printf("%d of %d cases the stable order\n", cases - failures, cases);
  return failures == 0 ? 0 : 1;
}
