#include "tetflowFragmentBatch.h"
#include "tetflowTransferFunction.h"

#include <algorithm>
#include <cstdlib>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define TETFLOW_AVX2_PATH 1
#define TETFLOW_AVX2 __attribute__((target("avx2,fma")))
#endif

namespace tetflow
{
namespace
{
void IntegrateOne(const TransferFunction& tf, FragmentBatch& b, int k)
{
  double acc[4] = { 0.0, 0.0, 0.0, 0.0 };
  tf.IntegrateSegment(b.Front[k], b.Back[k], b.Length[k], acc);
  for (int c = 0; c < 4; ++c)
  {
    b.Color[c][k] = acc[c];
  }
}

#ifdef TETFLOW_AVX2_PATH
// The kernels of tetflowRaySegmentIntegral.h, four lanes at a time, term for
// term (FastExp, ThinMeanTransmittance, the Gauss-Legendre rule).
TETFLOW_AVX2 inline __m256d Exp4(__m256d x)
{
  const __m256d round = _mm256_set1_pd(6755399441055744.0);
  const __m256d t = _mm256_mul_pd(x, _mm256_set1_pd(1.4426950408889634));
  const __m256d tr = _mm256_add_pd(t, round);
  const __m256d k = _mm256_sub_pd(tr, round);
  const __m256d y = _mm256_mul_pd(_mm256_sub_pd(t, k), _mm256_set1_pd(0.6931471805599453));
  const __m256d y2 = _mm256_mul_pd(y, y), y4 = _mm256_mul_pd(y2, y2);
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d p01 = _mm256_add_pd(one, y);
  const __m256d p23 = _mm256_fmadd_pd(y, _mm256_set1_pd(1.0 / 6), _mm256_set1_pd(0.5));
  const __m256d p45 = _mm256_fmadd_pd(y, _mm256_set1_pd(1.0 / 120), _mm256_set1_pd(1.0 / 24));
  const __m256d p67 = _mm256_fmadd_pd(y, _mm256_set1_pd(1.0 / 5040), _mm256_set1_pd(1.0 / 720));
  const __m256d p = _mm256_fmadd_pd(y4, _mm256_fmadd_pd(y2, p67, p45), _mm256_fmadd_pd(y2, p23, p01));
  // 2^k: the integer k sits in the low bits of tr's mantissa.
  const __m256i ki = _mm256_sub_epi64(_mm256_castpd_si256(tr), _mm256_castpd_si256(round));
  const __m256i bits = _mm256_slli_epi64(_mm256_add_epi64(ki, _mm256_set1_epi64x(1023)), 52);
  const __m256d r = _mm256_mul_pd(p, _mm256_castsi256_pd(bits));
  return _mm256_blendv_pd(r, _mm256_setzero_pd(), _mm256_cmp_pd(x, _mm256_set1_pd(-700.0), _CMP_LT_OQ));
}

TETFLOW_AVX2 inline __m256d c(double v)
{
  return _mm256_set1_pd(v);
}

TETFLOW_AVX2 inline __m256d mul(__m256d x, __m256d y)
{
  return _mm256_mul_pd(x, y);
}

TETFLOW_AVX2 inline __m256d Thin4(__m256d a, __m256d b)
{
  const __m256d k = _mm256_mul_pd(_mm256_set1_pd(0.5), _mm256_sub_pd(b, a));
  const __m256d a2 = _mm256_mul_pd(a, a), k2 = _mm256_mul_pd(k, k), ak = _mm256_mul_pd(a, k);
  const __m256d a3 = _mm256_mul_pd(a2, a), k3 = _mm256_mul_pd(k2, k);
  const __m256d g1 = _mm256_fmadd_pd(a, c(0.5), mul(k, c(1.0 / 3)));
  const __m256d g2 = _mm256_fmadd_pd(a2, c(1.0 / 3), _mm256_fmadd_pd(ak, c(0.5), mul(k2, c(0.2))));
  const __m256d g3 = _mm256_fmadd_pd(a3, c(0.25),
    _mm256_fmadd_pd(mul(a2, k), c(0.6), _mm256_fmadd_pd(mul(a, k2), c(0.5), mul(k3, c(1.0 / 7)))));
  const __m256d g4 = _mm256_fmadd_pd(mul(a2, a2), c(0.2),
    _mm256_fmadd_pd(mul(a3, k), c(2.0 / 3),
      _mm256_fmadd_pd(mul(a2, k2), c(6.0 / 7),
        _mm256_fmadd_pd(mul(a, k3), c(0.5), mul(mul(k2, k2), c(1.0 / 9))))));
  const __m256d g5 = _mm256_fmadd_pd(mul(mul(a2, a2), a), c(1.0 / 6),
    _mm256_fmadd_pd(mul(mul(a2, a2), k), c(5.0 / 7),
      _mm256_fmadd_pd(mul(a3, k2), c(1.25),
        _mm256_fmadd_pd(mul(a2, k3), c(10.0 / 9),
          _mm256_fmadd_pd(mul(a, mul(k2, k2)), c(0.5), mul(mul(k2, k3), c(1.0 / 11)))))));
  __m256d psi = _mm256_sub_pd(c(1.0), g1);
  psi = _mm256_fmadd_pd(g2, c(0.5), psi);
  psi = _mm256_fnmadd_pd(g3, c(1.0 / 6), psi);
  psi = _mm256_fmadd_pd(g4, c(1.0 / 24), psi);
  return _mm256_fnmadd_pd(g5, c(1.0 / 120), psi);
}

TETFLOW_AVX2 inline __m256d GaussLegendre4(__m256d a, __m256d b)
{
  static const double x[3] = { 0.2386191860831969, 0.6612093864662645, 0.9324695142031521 };
  static const double w[3] = { 0.4679139345726910, 0.3607615730481386, 0.1713244923791704 };
  const __m256d k = _mm256_mul_pd(_mm256_set1_pd(0.5), _mm256_sub_pd(b, a));
  __m256d sum = _mm256_setzero_pd();
  for (int i = 0; i < 3; ++i)
  {
    const __m256d u0 = _mm256_set1_pd(0.5 * (1.0 - x[i])), u1 = _mm256_set1_pd(0.5 * (1.0 + x[i]));
    const __m256d e0 = Exp4(_mm256_xor_pd(_mm256_mul_pd(u0, _mm256_fmadd_pd(k, u0, a)), _mm256_set1_pd(-0.0)));
    const __m256d e1 = Exp4(_mm256_xor_pd(_mm256_mul_pd(u1, _mm256_fmadd_pd(k, u1, a)), _mm256_set1_pd(-0.0)));
    sum = _mm256_fmadd_pd(_mm256_set1_pd(w[i]), _mm256_add_pd(e0, e1), sum);
  }
  return _mm256_mul_pd(_mm256_set1_pd(0.5), sum);
}

// Padded interval of each lane's scalar in one step: the bucket's first
// interval, one up if the scalar is past the node that ends it, and
// `settled` where the next node is not passed too (a bucket holds at most
// one node unless the nodes are closer than 2^-16 of the range).
TETFLOW_AVX2 inline __m128i Interval4(const TransferFunction& tf, __m256d s, __m256d& settled)
{
  __m256d u = _mm256_mul_pd(_mm256_sub_pd(s, _mm256_set1_pd(tf.X[0])), _mm256_set1_pd(tf.BucketScale));
  u = _mm256_max_pd(u, _mm256_set1_pd(-1.0));  // (a NaN becomes -1)
  u = _mm256_min_pd(u, _mm256_set1_pd(static_cast<double>(tf.Bucket.size() - 1)));
  const __m128i bucket = _mm256_cvttpd_epi32(_mm256_add_pd(_mm256_floor_pd(u), _mm256_set1_pd(1.0)));
  const __m128i first = _mm_i32gather_epi32(tf.BucketFirst.data(), bucket, 4);
  const __m256d node = _mm256_i32gather_pd(tf.BucketNode.data(), bucket, 8);
  settled = _mm256_cmp_pd(s, _mm256_i32gather_pd(tf.BucketSecondNode.data(), bucket, 8), _CMP_LT_OQ);
  const __m128i up = _mm256_cvtpd_epi32(_mm256_and_pd(_mm256_cmp_pd(s, node, _CMP_GE_OQ), _mm256_set1_pd(1.0)));
  return _mm_add_epi32(first, up);
}

TETFLOW_AVX2 inline void Gather4(const std::vector<double>* table, __m128i index, __m256d out[4])
{
  for (int c = 0; c < 4; ++c)
  {
    out[c] = _mm256_i32gather_pd(table[c].data(), index, 8);
  }
}

// The fragments of lanes k..k+3: the segment walked piece by piece (one
// linear piece of the transfer function each, all lanes in step), each
// piece integrated and composited front to back within the fragment.  A
// lane whose piece is deeper than 2 (outside the series and the
// Gauss-Legendre rule) is left to the scalar code.
TETFLOW_AVX2 int Integrate4(const TransferFunction& tf, __m256d sf, __m256d sb, __m256d length, __m256d acc[4])
{
  const __m256d one = _mm256_set1_pd(1.0), zero = _mm256_setzero_pd();
  const __m256d ds = _mm256_sub_pd(sb, sf);
  const __m256d up = _mm256_cmp_pd(ds, zero, _CMP_GT_OQ), down = _mm256_cmp_pd(ds, zero, _CMP_LT_OQ);
  __m256d settled;
  __m128i index = Interval4(tf, sf, settled);
  // This interval: its start, start value and slope.
  __m256d base[4], slope[4], value[4], next[4];
  Gather4(tf.PadValue, index, base);
  Gather4(tf.PadSlope, index, slope);
  __m256d start = _mm256_i32gather_pd(tf.PadStart.data(), index, 8);
  for (int c = 0; c < 4; ++c)
  {
    value[c] = _mm256_fmadd_pd(_mm256_sub_pd(sf, start), slope[c], base[c]);
  }
  acc[0] = acc[1] = acc[2] = acc[3] = zero;
  __m256d u0 = zero;
  __m256d active = settled;
  __m256d fail = _mm256_andnot_pd(settled, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)));
  for (;;)
  {
    // The node that ends this piece in the ray's direction, if before sb.
    const __m256d above = _mm256_i32gather_pd(tf.PadNext.data(), index, 8);
    const __m256d crossUp = _mm256_and_pd(up, _mm256_cmp_pd(sb, above, _CMP_GT_OQ));
    const __m256d notFirst =
      _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpgt_epi32(index, _mm_setzero_si128())));
    const __m256d crossDown = _mm256_and_pd(_mm256_and_pd(down, notFirst), _mm256_cmp_pd(sb, start, _CMP_LT_OQ));
    const __m256d cross = _mm256_and_pd(active, _mm256_or_pd(crossUp, crossDown));
    // The value where the piece ends: at sb within this interval, or the
    // node's (up: the next interval's start value; down: this one's).
    for (int c = 0; c < 4; ++c)
    {
      next[c] = _mm256_fmadd_pd(_mm256_sub_pd(sb, start), slope[c], base[c]);
    }
    __m256d u1 = one;
    __m128i nextIndex = index;
    if (_mm256_movemask_pd(cross))
    {
      const __m256d node = _mm256_blendv_pd(start, above, crossUp);
      u1 = _mm256_blendv_pd(one, _mm256_div_pd(_mm256_sub_pd(node, sf), _mm256_blendv_pd(one, ds, cross)), cross);
      const __m128i stepUp = _mm256_cvtpd_epi32(_mm256_and_pd(_mm256_and_pd(cross, crossUp), one));
      const __m128i stepDown = _mm256_cvtpd_epi32(_mm256_and_pd(_mm256_and_pd(cross, crossDown), one));
      nextIndex = _mm_sub_epi32(_mm_add_epi32(index, stepUp), stepDown);
      __m256d nodeValue[4];
      Gather4(tf.PadValue, _mm_max_epi32(index, nextIndex), nodeValue);
      for (int c = 0; c < 4; ++c)
      {
        next[c] = _mm256_blendv_pd(next[c], nodeValue[c], cross);
      }
    }
    const __m256d piece = _mm256_mul_pd(length, _mm256_sub_pd(u1, u0));
    const __m256d da = _mm256_mul_pd(value[3], piece), db = _mm256_mul_pd(next[3], piece);
    const __m256d thin = _mm256_and_pd(_mm256_cmp_pd(da, _mm256_set1_pd(0.1), _CMP_LE_OQ),
      _mm256_cmp_pd(db, _mm256_set1_pd(0.1), _CMP_LE_OQ));
    const __m256d moderate = _mm256_and_pd(_mm256_cmp_pd(da, _mm256_set1_pd(2.0), _CMP_LE_OQ),
      _mm256_cmp_pd(db, _mm256_set1_pd(2.0), _CMP_LE_OQ));
    fail = _mm256_or_pd(fail, _mm256_andnot_pd(moderate, active));
    const __m256d live = _mm256_and_pd(active, moderate);
    const __m256d zeta = Exp4(_mm256_mul_pd(_mm256_set1_pd(-0.5), _mm256_add_pd(da, db)));
    __m256d psi = Thin4(da, db);
    if (_mm256_movemask_pd(_mm256_andnot_pd(thin, live)))
    {
      psi = _mm256_blendv_pd(GaussLegendre4(da, db), psi, thin);
    }
    // Under what the fragment's earlier pieces left; lanes not live add 0.
    const __m256d remaining = _mm256_sub_pd(one, acc[3]);
    const __m256d wf = _mm256_mul_pd(remaining, _mm256_sub_pd(one, psi));
    const __m256d wb = _mm256_mul_pd(remaining, _mm256_sub_pd(psi, zeta));
    for (int c = 0; c < 3; ++c)
    {
      acc[c] = _mm256_add_pd(acc[c], _mm256_and_pd(live, _mm256_fmadd_pd(value[c], wf, _mm256_mul_pd(next[c], wb))));
    }
    acc[3] = _mm256_add_pd(acc[3], _mm256_and_pd(live, _mm256_mul_pd(remaining, _mm256_sub_pd(one, zeta))));
    active = _mm256_and_pd(cross, live);
    if (!_mm256_movemask_pd(active))
    {
      break;
    }
    index = nextIndex;
    u0 = u1;
    for (int c = 0; c < 4; ++c)
    {
      value[c] = next[c];
    }
    Gather4(tf.PadValue, index, base);
    Gather4(tf.PadSlope, index, slope);
    start = _mm256_i32gather_pd(tf.PadStart.data(), index, 8);
  }
  return _mm256_movemask_pd(fail);
}

// One linear piece per lane (the common case): front and back in the same
// interval, found in an earlier pass.  Returns the lanes that are not
// (several pieces, or deeper than 2): those are left to Integrate4.
TETFLOW_AVX2 int IntegrateSinglePiece4(const TransferFunction& tf, __m128i index, __m256d simple,
  __m256d sf, __m256d sb, __m256d length, __m256d out[4])
{
  const __m256d one = _mm256_set1_pd(1.0);
  const __m256d w = _mm256_sub_pd(sf, _mm256_i32gather_pd(tf.PadStart.data(), index, 8));
  const __m256d ds = _mm256_sub_pd(sb, sf);
  __m256d front[4], back[4];
  for (int c = 0; c < 4; ++c)
  {
    const __m256d slope = _mm256_i32gather_pd(tf.PadSlope[c].data(), index, 8);
    front[c] = _mm256_fmadd_pd(w, slope, _mm256_i32gather_pd(tf.PadValue[c].data(), index, 8));
    back[c] = _mm256_fmadd_pd(ds, slope, front[c]);
  }
  const __m256d da = _mm256_mul_pd(front[3], length), db = _mm256_mul_pd(back[3], length);
  const __m256d thin = _mm256_and_pd(_mm256_cmp_pd(da, _mm256_set1_pd(0.1), _CMP_LE_OQ),
    _mm256_cmp_pd(db, _mm256_set1_pd(0.1), _CMP_LE_OQ));
  const __m256d moderate = _mm256_and_pd(_mm256_cmp_pd(da, _mm256_set1_pd(2.0), _CMP_LE_OQ),
    _mm256_cmp_pd(db, _mm256_set1_pd(2.0), _CMP_LE_OQ));
  const __m256d ok = _mm256_and_pd(simple, moderate);
  const __m256d zeta = Exp4(_mm256_mul_pd(_mm256_set1_pd(-0.5), _mm256_add_pd(da, db)));
  __m256d psi = Thin4(da, db);
  if (_mm256_movemask_pd(_mm256_andnot_pd(thin, ok)))
  {
    psi = _mm256_blendv_pd(GaussLegendre4(da, db), psi, thin);
  }
  const __m256d wf = _mm256_sub_pd(one, psi), wb = _mm256_sub_pd(psi, zeta);
  for (int c = 0; c < 3; ++c)
  {
    out[c] = _mm256_fmadd_pd(front[c], wf, _mm256_mul_pd(back[c], wb));
  }
  out[3] = _mm256_sub_pd(one, zeta);
  return 0xF & ~_mm256_movemask_pd(ok);
}

// In passes over the batch, each a short loop whose iterations do not
// depend on each other (so that the processor overlaps them): the
// intervals of every fragment's ends; the one-piece integral of every
// fragment; then the general walk for the few left, compacted.
TETFLOW_AVX2 void IntegrateAVX2(const TransferFunction& tf, FragmentBatch& b)
{
  const int n4 = b.Count & ~3;
  alignas(32) int32_t index[FragmentBatch::Capacity];
  alignas(32) double simple[FragmentBatch::Capacity];
  for (int k = 0; k < n4; k += 4)
  {
    __m256d settledFront, settledBack;
    const __m128i inf = Interval4(tf, _mm256_cvtps_pd(_mm_loadu_ps(b.Front + k)), settledFront);
    const __m128i inb = Interval4(tf, _mm256_cvtps_pd(_mm_loadu_ps(b.Back + k)), settledBack);
    const __m256d same = _mm256_castsi256_pd(_mm256_cvtepi32_epi64(_mm_cmpeq_epi32(inf, inb)));
    _mm_store_si128(reinterpret_cast<__m128i*>(index + k), inf);
    _mm256_store_pd(simple + k, _mm256_and_pd(same, _mm256_and_pd(settledFront, settledBack)));
  }
  int left[FragmentBatch::Capacity];
  int nleft = 0;
  for (int k = 0; k < n4; k += 4)
  {
    __m256d out[4];
    const int rest = IntegrateSinglePiece4(tf, _mm_load_si128(reinterpret_cast<const __m128i*>(index + k)),
      _mm256_load_pd(simple + k), _mm256_cvtps_pd(_mm_loadu_ps(b.Front + k)), _mm256_cvtps_pd(_mm_loadu_ps(b.Back + k)),
      _mm256_cvtps_pd(_mm_loadu_ps(b.Length + k)), out);
    for (int c = 0; c < 4; ++c)
    {
      _mm256_storeu_pd(b.Color[c] + k, out[c]);
    }
    for (int lane = 0; rest && lane < 4; ++lane)
    {
      if (rest & (1 << lane))
      {
        left[nleft++] = k + lane;
      }
    }
  }
  for (int k = n4; k < b.Count; ++k)
  {
    left[nleft++] = k;
  }
  int k = 0;
  for (; k + 4 <= nleft; k += 4)
  {
    const int* f = left + k;
    __m256d out[4];
    const int failed = Integrate4(tf, _mm256_setr_pd(b.Front[f[0]], b.Front[f[1]], b.Front[f[2]], b.Front[f[3]]),
      _mm256_setr_pd(b.Back[f[0]], b.Back[f[1]], b.Back[f[2]], b.Back[f[3]]),
      _mm256_setr_pd(b.Length[f[0]], b.Length[f[1]], b.Length[f[2]], b.Length[f[3]]), out);
    alignas(32) double lanes[4][4];
    for (int c = 0; c < 4; ++c)
    {
      _mm256_store_pd(lanes[c], out[c]);
    }
    for (int lane = 0; lane < 4; ++lane)
    {
      if (failed & (1 << lane))
      {
        IntegrateOne(tf, b, f[lane]);
      }
      else
      {
        for (int c = 0; c < 4; ++c)
        {
          b.Color[c][f[lane]] = lanes[c][lane];
        }
      }
    }
  }
  for (; k < nleft; ++k)
  {
    IntegrateOne(tf, b, left[k]);
  }
}
#endif

bool DetectAVX2()
{
#ifdef TETFLOW_AVX2_PATH
  const char* off = std::getenv("TETFLOW_NO_SIMD");
  if (off && *off && *off != '0')
  {
    return false;
  }
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
#else
  return false;
#endif
}
}

bool FragmentBatchUsesAVX2()
{
  static const bool use = DetectAVX2();
  return use;
}

void FragmentBatch::Flush(const TransferFunction& tf, float* rgba)
{
  if (this->Count == 0)
  {
    return;
  }
#ifdef TETFLOW_AVX2_PATH
  if (FragmentBatchUsesAVX2())
  {
    IntegrateAVX2(tf, *this);
  }
  else
#endif
  {
    for (int k = 0; k < this->Count; ++k)
    {
      IntegrateOne(tf, *this, k);
    }
  }
  for (int k = 0; k < this->Count; ++k)
  {
    float* out = rgba + 4 * static_cast<size_t>(this->Pixel[k]);
    const double remaining = 1.0 - out[3];
    out[0] = static_cast<float>(out[0] + remaining * this->Color[0][k]);
    out[1] = static_cast<float>(out[1] + remaining * this->Color[1][k]);
    out[2] = static_cast<float>(out[2] + remaining * this->Color[2][k]);
    out[3] = static_cast<float>(std::min(1.0, out[3] + remaining * this->Color[3][k]));
  }
  this->Count = 0;
}
}
