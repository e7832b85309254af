#include "tetflowScanConversion.h"
#include "tetflowFragmentBatch.h"

#include <cmath>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TETFLOW_AVX2_PATH 1
#define TETFLOW_AVX2 __attribute__((target("avx2,fma")))
#endif

namespace tetflow
{
namespace
{
constexpr float Opaque = 0.9999999f;

void ScanScalar(const ScanSetup& p, const ScanTarget& target, FragmentBatch& batch, int64_t& count)
{
  for (int j = p.Y0; j <= p.Y1; ++j)
  {
    const float dj = static_cast<float>(j - p.Y0);
    float rowNum[4], rowDen[4];
    for (int m = 0; m < 4; ++m)
    {
      rowNum[m] = p.Num[m][0] + p.Num[m][2] * dj;
      rowDen[m] = p.Den[m][0] + p.Den[m][2] * dj;
    }
    const float rowS = p.S[0] + p.S[2] * dj, rowT = p.T[0] + p.T[2] * dj;
    for (int i = p.X0; i <= p.X1; ++i)
    {
      const float di = static_cast<float>(i - p.X0);
      const int32_t pix = j * target.Width + i;
      float lo = (target.MinT ? target.MinT[pix] : 0.0f) - p.TRef;
      float hi = (target.MaxT ? target.MaxT[pix] : 1.0f) - p.TRef;
      bool empty = false;
      for (int m = 0; m < 4; ++m)
      {
        const float num = rowNum[m] + p.Num[m][1] * di;
        const float den = rowDen[m] + p.Den[m][1] * di;
        const float t = num / den;
        if (den > 0.0f)
        {
          hi = t < hi ? t : hi;
        }
        else if (den < 0.0f)
        {
          lo = t > lo ? t : lo;
        }
        else
        {
          empty = empty || num < 0.0f;
        }
      }
      if (empty || !(hi > lo) || target.RGBA[4 * static_cast<size_t>(pix) + 3] >= Opaque)
      {
        continue;
      }
      const float s = rowS + p.S[1] * di, ds = rowT + p.T[1] * di;
      const float front = s + lo * ds, back = s + hi * ds;
      const float length = (hi - lo) * target.RayLength[pix];
      if (!std::isfinite(front) || !std::isfinite(back) || !std::isfinite(length))
      {
        continue;  // overflowed view arithmetic (absurd coordinates): no fragment
      }
      if (batch.Count > FragmentBatch::Capacity - 8)
      {
        batch.Flush(*target.TF, target.RGBA);
      }
      batch.Add(pix, front, back, length);
      ++count;
    }
  }
}

#ifdef TETFLOW_AVX2_PATH
// Lane permutations that move the lanes set in a mask to the front.
struct CompressTable
{
  alignas(32) int32_t Lanes[256][8];
  CompressTable()
  {
    for (int mask = 0; mask < 256; ++mask)
    {
      int n = 0;
      for (int lane = 0; lane < 8; ++lane)
      {
        if (mask & (1 << lane))
        {
          this->Lanes[mask][n++] = lane;
        }
      }
      for (; n < 8; ++n)
      {
        this->Lanes[mask][n] = 0;
      }
    }
  }
};
const CompressTable Compress;

TETFLOW_AVX2 void ScanAVX2(const ScanSetup& p, const ScanTarget& target, FragmentBatch& batch, int64_t& count)
{
  const __m256 zero = _mm256_setzero_ps();
  const __m256 laneOffsets = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i laneIndex = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 tref = _mm256_set1_ps(p.TRef);
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 infinity = _mm256_set1_ps(INFINITY);
  const __m256 opaque = _mm256_set1_ps(Opaque);
  const int width = p.X1 - p.X0 + 1;
  for (int j = p.Y0; j <= p.Y1; ++j)
  {
    const float dj = static_cast<float>(j - p.Y0);
    __m256 rowNum[4], rowDen[4], stepNum[4], stepDen[4];
    for (int m = 0; m < 4; ++m)
    {
      rowNum[m] = _mm256_set1_ps(p.Num[m][0] + p.Num[m][2] * dj);
      rowDen[m] = _mm256_set1_ps(p.Den[m][0] + p.Den[m][2] * dj);
      stepNum[m] = _mm256_set1_ps(p.Num[m][1]);
      stepDen[m] = _mm256_set1_ps(p.Den[m][1]);
    }
    const __m256 rowS = _mm256_set1_ps(p.S[0] + p.S[2] * dj), rowT = _mm256_set1_ps(p.T[0] + p.T[2] * dj);
    const __m256 stepS = _mm256_set1_ps(p.S[1]), stepT = _mm256_set1_ps(p.T[1]);
    const int32_t rowPixel = j * target.Width + p.X0;
    for (int block = 0; block < width; block += 8)
    {
      const int lanes = width - block < 8 ? width - block : 8;
      const __m256i inRect = _mm256_cmpgt_epi32(_mm256_set1_epi32(lanes), laneIndex);
      const __m256i pix = _mm256_add_epi32(_mm256_set1_epi32(rowPixel + block), laneIndex);
      const __m256 di = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(block)), laneOffsets);
      __m256 lo, hi;
      if (target.MinT)
      {
        lo = _mm256_mask_i32gather_ps(zero, target.MinT, pix, _mm256_castsi256_ps(inRect), 4);
        lo = _mm256_sub_ps(lo, tref);
      }
      else
      {
        lo = _mm256_sub_ps(zero, tref);
      }
      if (target.MaxT)
      {
        hi = _mm256_mask_i32gather_ps(zero, target.MaxT, pix, _mm256_castsi256_ps(inRect), 4);
        hi = _mm256_sub_ps(hi, tref);
      }
      else
      {
        hi = _mm256_sub_ps(_mm256_set1_ps(1.0f), tref);
      }
      __m256 empty = zero;
      for (int m = 0; m < 4; ++m)
      {
        const __m256 num = _mm256_add_ps(rowNum[m], _mm256_mul_ps(stepNum[m], di));
        const __m256 den = _mm256_add_ps(rowDen[m], _mm256_mul_ps(stepDen[m], di));
        const __m256 t = _mm256_div_ps(num, den);
        const __m256 exits = _mm256_cmp_ps(den, zero, _CMP_GT_OQ);
        const __m256 enters = _mm256_cmp_ps(den, zero, _CMP_LT_OQ);
        hi = _mm256_blendv_ps(hi, _mm256_min_ps(t, hi), exits);
        lo = _mm256_blendv_ps(lo, _mm256_max_ps(t, lo), enters);
        empty = _mm256_or_ps(empty,
          _mm256_and_ps(_mm256_cmp_ps(den, zero, _CMP_EQ_OQ), _mm256_cmp_ps(num, zero, _CMP_LT_OQ)));
      }
      __m256 valid = _mm256_andnot_ps(empty, _mm256_cmp_ps(hi, lo, _CMP_GT_OQ));
      valid = _mm256_and_ps(valid, _mm256_castsi256_ps(inRect));
      if (!_mm256_movemask_ps(valid))
      {
        continue;
      }
      const __m256 alpha = _mm256_mask_i32gather_ps(
        zero, target.RGBA + 3, _mm256_slli_epi32(pix, 2), valid, 4);
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(alpha, opaque, _CMP_LT_OQ));
      const __m256 s = _mm256_add_ps(rowS, _mm256_mul_ps(stepS, di));
      const __m256 ds = _mm256_add_ps(rowT, _mm256_mul_ps(stepT, di));
      const __m256 front = _mm256_add_ps(s, _mm256_mul_ps(lo, ds));
      const __m256 back = _mm256_add_ps(s, _mm256_mul_ps(hi, ds));
      const __m256 rayLength = _mm256_mask_i32gather_ps(zero, target.RayLength, pix, valid, 4);
      const __m256 length = _mm256_mul_ps(_mm256_sub_ps(hi, lo), rayLength);
      // Overflowed view arithmetic (absurd coordinates): no fragment.
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(_mm256_and_ps(front, absMask), infinity, _CMP_LT_OQ));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(_mm256_and_ps(back, absMask), infinity, _CMP_LT_OQ));
      valid = _mm256_and_ps(valid, _mm256_cmp_ps(length, infinity, _CMP_LT_OQ));
      const int mask = _mm256_movemask_ps(valid);
      if (!mask)
      {
        continue;
      }
      if (batch.Count > FragmentBatch::Capacity - 8)
      {
        batch.Flush(*target.TF, target.RGBA);
      }
      const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(Compress.Lanes[mask]));
      const int at = batch.Count;
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(batch.Pixel + at), _mm256_permutevar8x32_epi32(pix, order));
      _mm256_storeu_ps(batch.Front + at, _mm256_permutevar8x32_ps(front, order));
      _mm256_storeu_ps(batch.Back + at, _mm256_permutevar8x32_ps(back, order));
      _mm256_storeu_ps(batch.Length + at, _mm256_permutevar8x32_ps(length, order));
      const int n = __builtin_popcount(static_cast<unsigned>(mask));
      batch.Count = at + n;
      count += n;
    }
  }
}
#endif
}

int64_t ScanConvert(const ScanSetup& setup, const ScanTarget& target, FragmentBatch& batch)
{
  int64_t count = 0;
#ifdef TETFLOW_AVX2_PATH
  if (FragmentBatchUsesAVX2())
  {
    ScanAVX2(setup, target, batch, count);
    return count;
  }
#endif
  ScanScalar(setup, target, batch, count);
  return count;
}
}
