#include "tetflowFragmentBatch.h"
#include "tetflowTransferFunction.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <initializer_list>

#include "tetflowSIMD.h"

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
    b.Color[c][k] = static_cast<float>(acc[c]);
  }
}

#ifdef TETFLOW_AVX2_PATH
// Float versions, eight lanes.  exp(x), x <= 0: x = k ln 2 + y with k an
// integer and |y| <= ln(2)/2 (ln 2 split in two for an exact k ln 2), e^y
// by its Taylor series to y^7 (remainder below 4e-9), 2^k in the exponent.
TETFLOW_AVX2 inline __m256 Exp8(__m256 x)
{
  const __m256 k = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504f)),
    _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 y = _mm256_fnmadd_ps(k, _mm256_set1_ps(0.693145751953125f), x);
  y = _mm256_fnmadd_ps(k, _mm256_set1_ps(1.428606765330187e-06f), y);
  __m256 p = _mm256_fmadd_ps(y, _mm256_set1_ps(1.0f / 5040), _mm256_set1_ps(1.0f / 720));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(1.0f / 120));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(1.0f / 24));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(1.0f / 6));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(0.5f));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(1.0f));
  p = _mm256_fmadd_ps(p, y, _mm256_set1_ps(1.0f));
  const __m256i bits = _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(k), _mm256_set1_epi32(127)), 23);
  const __m256 r = _mm256_mul_ps(p, _mm256_castsi256_ps(bits));
  return _mm256_blendv_ps(r, _mm256_setzero_ps(), _mm256_cmp_ps(x, _mm256_set1_ps(-87.0f), _CMP_LT_OQ));
}

TETFLOW_AVX2 inline __m256 cf(float v)
{
  return _mm256_set1_ps(v);
}

// The transfer function's float tables as plain pointers, read once a
// flush (through the vectors the compiler would reload them after every
// store, not knowing that the batch does not alias them).
struct FloatTables
{
  const int32_t* First;
  const float *Node, *Start, *Next, *Value[4], *Piece;
  float Origin, Scale, LastBucket;
  int32_t LastInterval;
  explicit FloatTables(const TransferFunction& tf)
    : First(tf.BucketFirst.data())
    , Node(tf.BucketNodeF.data())
    , Start(tf.PadStartF.data())
    , Next(tf.PadNextF.data())
    , Piece(tf.PadPieceF.data())
    , Origin(static_cast<float>(tf.X[0]))
    , Scale(static_cast<float>(tf.BucketScale))
    , LastBucket(static_cast<float>(tf.Bucket.size() - 1))
    , LastInterval(static_cast<int32_t>(tf.PadStartF.size()) - 1)
  {
    for (int c = 0; c < 4; ++c)
    {
      this->Value[c] = tf.PadValueF[c].data();
    }
  }
};

// Thin segments (a, b <= 0.1): 1 - Psi = sum_n (-1)^(n+1)/n! int_0^1 g^n,
// g = a u + k u^2, k = (b - a)/2 (the series of ThinMeanTransmittance
// without its leading 1) to n = 5, multiplied out into a polynomial in a
// and b of degree 5 (exact rational coefficients) and evaluated by Horner's
// rule in a over polynomials in b: 20 multiply-adds.  1 - zeta = 1 - e^-m,
// m = (a + b)/2, to m^6 (remainder < 3e-11 m).  Each term is ten times the
// next at most, so Horner's rule loses no digits.
TETFLOW_AVX2 inline __m256 Poly(__m256 x, std::initializer_list<float> c)
{
  // c[0] + x (c[1] + x (c[2] + ...)).
  const float* k = c.end() - 1;
  __m256 p = _mm256_set1_ps(*k);
  while (k != c.begin())
  {
    --k;
    p = _mm256_fmadd_ps(p, x, _mm256_set1_ps(*k));
  }
  return p;
}

TETFLOW_AVX2 inline void ThinWeights8(__m256 a, __m256 b, __m256& oneMinusPsi, __m256& oneMinusZeta)
{
  const __m256 q0 = _mm256_mul_ps(b, Poly(b, { 1.0f / 6, -1.0f / 40, 1.0f / 336, -1.0f / 3456, 1.0f / 42240 }));
  const __m256 q1 = Poly(b, { 1.0f / 3, -3.0f / 40, 1.0f / 84, -5.0f / 3456, 1.0f / 7040 });
  const __m256 q2 = Poly(b, { -1.0f / 15, 29.0f / 1680, -23.0f / 8064, 67.0f / 190080 });
  const __m256 q3 = Poly(b, { 1.0f / 105, -65.0f / 24192, 29.0f / 63360 });
  const __m256 q4 = Poly(b, { -1.0f / 945, 281.0f / 887040 });
  __m256 p = _mm256_fmadd_ps(a, cf(1.0f / 10395), q4);
  p = _mm256_fmadd_ps(a, p, q3);
  p = _mm256_fmadd_ps(a, p, q2);
  p = _mm256_fmadd_ps(a, p, q1);
  oneMinusPsi = _mm256_fmadd_ps(a, p, q0);
  const __m256 m = _mm256_mul_ps(cf(0.5f), _mm256_add_ps(a, b));
  oneMinusZeta = _mm256_mul_ps(m, Poly(m, { 1.0f, -1.0f / 2, 1.0f / 6, -1.0f / 24, 1.0f / 120, -1.0f / 720 }));
}

// Psi of moderate segments (a, b <= 2): the 6-point Gauss-Legendre rule.
TETFLOW_AVX2 inline __m256 GaussLegendre8(__m256 a, __m256 b)
{
  static const float x[3] = { 0.2386191860831969f, 0.6612093864662645f, 0.9324695142031521f };
  static const float w[3] = { 0.4679139345726910f, 0.3607615730481386f, 0.1713244923791704f };
  const __m256 k = _mm256_mul_ps(cf(0.5f), _mm256_sub_ps(b, a));
  const __m256 sign = cf(-0.0f);
  __m256 sum = _mm256_setzero_ps();
  for (int i = 0; i < 3; ++i)
  {
    const __m256 u0 = cf(0.5f * (1.0f - x[i])), u1 = cf(0.5f * (1.0f + x[i]));
    const __m256 e0 = Exp8(_mm256_xor_ps(_mm256_mul_ps(u0, _mm256_fmadd_ps(k, u0, a)), sign));
    const __m256 e1 = Exp8(_mm256_xor_ps(_mm256_mul_ps(u1, _mm256_fmadd_ps(k, u1, a)), sign));
    sum = _mm256_fmadd_ps(cf(w[i]), _mm256_add_ps(e0, e1), sum);
  }
  return _mm256_mul_ps(cf(0.5f), sum);
}

// The padded interval of each lane's scalar: the bucket's first interval,
// one up if the scalar is past the node that ends it (a bucket holds at
// most one node unless the nodes are closer than 2^-16 of the range).
// `settled` only where the float lookup is certain: the scalar lies in the
// interval found, [start, next) (below the first node, < next).
TETFLOW_AVX2 inline __m256i Interval8(
  const FloatTables& tf, __m256 s, __m256& settled, __m256& start, __m256& next)
{
  __m256 u = _mm256_mul_ps(_mm256_sub_ps(s, cf(tf.Origin)), cf(tf.Scale));
  u = _mm256_max_ps(u, cf(-1.0f));  // (a NaN becomes -1)
  u = _mm256_min_ps(u, cf(tf.LastBucket));
  const __m256i bucket = _mm256_cvttps_epi32(_mm256_add_ps(_mm256_floor_ps(u), cf(1.0f)));
  const __m256i first = _mm256_i32gather_epi32(tf.First, bucket, 4);
  const __m256 node = _mm256_i32gather_ps(tf.Node, bucket, 4);
  const __m256i index = _mm256_sub_epi32(first, _mm256_castps_si256(_mm256_cmp_ps(s, node, _CMP_GE_OQ)));
  start = _mm256_i32gather_ps(tf.Start, index, 4);
  next = _mm256_i32gather_ps(tf.Next, index, 4);
  const __m256 belowAll = _mm256_castsi256_ps(_mm256_cmpeq_epi32(index, _mm256_setzero_si256()));
  settled = _mm256_and_ps(_mm256_cmp_ps(s, next, _CMP_LT_OQ),
    _mm256_or_ps(belowAll, _mm256_cmp_ps(s, start, _CMP_GE_OQ)));
  return index;
}

// The weights of eight linear pieces of optical depths da (front) and db
// (back): wf = 1 - Psi and alpha = 1 - zeta, by the thin series where both
// are <= 0.1, by the Gauss-Legendre rule elsewhere (if any lane of `used`
// needs it).
TETFLOW_AVX2 inline void PieceWeights8(__m256 da, __m256 db, __m256 used, __m256& wf, __m256& alpha)
{
  const __m256 thin = _mm256_and_ps(_mm256_cmp_ps(da, cf(0.1f), _CMP_LE_OQ), _mm256_cmp_ps(db, cf(0.1f), _CMP_LE_OQ));
  ThinWeights8(da, db, wf, alpha);
  if (_mm256_movemask_ps(_mm256_andnot_ps(thin, used)))
  {
    const __m256 zeta = Exp8(_mm256_mul_ps(cf(-0.5f), _mm256_add_ps(da, db)));
    const __m256 psi = GaussLegendre8(da, db);
    wf = _mm256_blendv_ps(_mm256_sub_ps(cf(1.0f), psi), wf, thin);
    alpha = _mm256_blendv_ps(_mm256_sub_ps(cf(1.0f), zeta), alpha, thin);
  }
}

// Eight fragments' transfer-function interval, if both ends lie in one
// (the common case): the interval's index and start, and the lanes where
// it holds (the others are left to the walk).
TETFLOW_AVX2 inline int SinglePieceLookup8(const FloatTables& tf, __m256 sf, __m256 sb, __m256i& index, __m256& start)
{
  __m256 settled, next;
  index = Interval8(tf, sf, settled, start, next);
  // The back in the front's interval too.
  const __m256 belowAll = _mm256_castsi256_ps(_mm256_cmpeq_epi32(index, _mm256_setzero_si256()));
  const __m256 simple = _mm256_and_ps(_mm256_and_ps(settled, _mm256_cmp_ps(sb, next, _CMP_LT_OQ)),
    _mm256_or_ps(belowAll, _mm256_cmp_ps(sb, start, _CMP_GE_OQ)));
  return _mm256_movemask_ps(simple);
}

// The value and slope of eight lanes' intervals (index[0..7]): one load of
// each lane's eight floats (PadPieceF) and a transpose, cheaper than eight
// gathers.
TETFLOW_AVX2 inline void Pieces8(const FloatTables& tf, const int32_t* index, __m256 value[4], __m256 slope[4])
{
  __m256 r[8];
  for (int lane = 0; lane < 8; ++lane)
  {
    r[lane] = _mm256_loadu_ps(tf.Piece + 8 * static_cast<size_t>(index[lane]));
  }
  const __m256 t0 = _mm256_unpacklo_ps(r[0], r[1]), t1 = _mm256_unpackhi_ps(r[0], r[1]);
  const __m256 t2 = _mm256_unpacklo_ps(r[2], r[3]), t3 = _mm256_unpackhi_ps(r[2], r[3]);
  const __m256 t4 = _mm256_unpacklo_ps(r[4], r[5]), t5 = _mm256_unpackhi_ps(r[4], r[5]);
  const __m256 t6 = _mm256_unpacklo_ps(r[6], r[7]), t7 = _mm256_unpackhi_ps(r[6], r[7]);
  const __m256 u0 = _mm256_shuffle_ps(t0, t2, 0x44), u1 = _mm256_shuffle_ps(t0, t2, 0xEE);
  const __m256 u2 = _mm256_shuffle_ps(t1, t3, 0x44), u3 = _mm256_shuffle_ps(t1, t3, 0xEE);
  const __m256 u4 = _mm256_shuffle_ps(t4, t6, 0x44), u5 = _mm256_shuffle_ps(t4, t6, 0xEE);
  const __m256 u6 = _mm256_shuffle_ps(t5, t7, 0x44), u7 = _mm256_shuffle_ps(t5, t7, 0xEE);
  value[0] = _mm256_permute2f128_ps(u0, u4, 0x20);
  value[1] = _mm256_permute2f128_ps(u1, u5, 0x20);
  value[2] = _mm256_permute2f128_ps(u2, u6, 0x20);
  value[3] = _mm256_permute2f128_ps(u3, u7, 0x20);
  slope[0] = _mm256_permute2f128_ps(u0, u4, 0x31);
  slope[1] = _mm256_permute2f128_ps(u1, u5, 0x31);
  slope[2] = _mm256_permute2f128_ps(u2, u6, 0x31);
  slope[3] = _mm256_permute2f128_ps(u3, u7, 0x31);
}

// The integral of eight fragments within their intervals (found by
// SinglePieceLookup8; `simple` its lanes).  Returns the lanes it could not
// do (not simple, or deeper than 2): those are left to the walk.
TETFLOW_AVX2 int SinglePieceIntegral8(const FloatTables& tf, __m256 sf, __m256 sb, __m256 length, const int32_t* index,
  __m256 start, int simple, __m256 out[4])
{
  const __m256 w = _mm256_sub_ps(sf, start);
  const __m256 ds = _mm256_sub_ps(sb, sf);
  __m256 front[4], back[4], value[4], slope[4];
  // Eight lanes in one interval (most groups of a fine mesh: one
  // tetrahedron's pixels): its eight values broadcast, no transpose.
  const __m256i at = _mm256_load_si256(reinterpret_cast<const __m256i*>(index));
  if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(at, _mm256_set1_epi32(index[0]))) == -1)
  {
    const float* piece = tf.Piece + 8 * static_cast<size_t>(index[0]);
    for (int c = 0; c < 4; ++c)
    {
      value[c] = _mm256_broadcast_ss(piece + c);
      slope[c] = _mm256_broadcast_ss(piece + 4 + c);
    }
  }
  else
  {
    Pieces8(tf, index, value, slope);
  }
  for (int c = 0; c < 4; ++c)
  {
    front[c] = _mm256_fmadd_ps(w, slope[c], value[c]);
    back[c] = _mm256_fmadd_ps(ds, slope[c], front[c]);
  }
  const __m256 da = _mm256_mul_ps(front[3], length), db = _mm256_mul_ps(back[3], length);
  const __m256 moderate = _mm256_and_ps(_mm256_cmp_ps(da, cf(2.0f), _CMP_LE_OQ), _mm256_cmp_ps(db, cf(2.0f), _CMP_LE_OQ));
  const int ok = simple & _mm256_movemask_ps(moderate);
  const __m256i bits = _mm256_setr_epi32(1, 2, 4, 8, 16, 32, 64, 128);
  const __m256 okLanes = _mm256_castsi256_ps(
    _mm256_cmpeq_epi32(_mm256_and_si256(_mm256_set1_epi32(ok), bits), bits));
  __m256 wf, alpha;
  PieceWeights8(da, db, okLanes, wf, alpha);
  const __m256 wb = _mm256_sub_ps(alpha, wf);
  for (int c = 0; c < 3; ++c)
  {
    out[c] = _mm256_fmadd_ps(front[c], wf, _mm256_mul_ps(back[c], wb));
  }
  out[3] = alpha;
  return 0xFF & ~ok;
}

// The fragments of eight lanes walked piece by piece (one linear piece of
// the transfer function each, all lanes in step), each piece integrated
// and composited front to back within its fragment.  A lane still walking
// at piece k is in interval i0 + k (up) or i0 - k (down), so each piece's
// tables are read from that index, which does not wait on the previous
// piece's crossing (-2 to -3 % of the flush in the replay, the same bits).
// Returns the lanes left to the scalar code: a piece deeper than 2
// (outside the series and the Gauss-Legendre rule), or a float lookup in
// doubt.
TETFLOW_AVX2 int Integrate8(const FloatTables& tf, __m256 sf, __m256 sb, __m256 length, __m256 acc[4])
{
  const __m256 one = cf(1.0f), zero = _mm256_setzero_ps();
  const __m256 ds = _mm256_sub_ps(sb, sf);
  const __m256 up = _mm256_cmp_ps(ds, zero, _CMP_GT_OQ), down = _mm256_cmp_ps(ds, zero, _CMP_LT_OQ);
  // The step from a piece's interval to the next (+1 up, -1 down), and
  // where the node ending an up piece sits (one past its interval).
  const __m256i step = _mm256_sub_epi32(_mm256_castps_si256(down), _mm256_castps_si256(up));
  const __m256i upOne = _mm256_srli_epi32(_mm256_castps_si256(up), 31);
  const __m256i lastInterval = _mm256_set1_epi32(tf.LastInterval);
  __m256 settled, start, above;
  __m256i index = Interval8(tf, sf, settled, start, above);
  // This interval: its start, start value and slope.
  __m256 base[4], slope[4], value[4], next[4];
  alignas(32) int32_t lanes[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), index);
  Pieces8(tf, lanes, base, slope);
  for (int c = 0; c < 4; ++c)
  {
    value[c] = _mm256_fmadd_ps(_mm256_sub_ps(sf, start), slope[c], base[c]);
    acc[c] = zero;
  }
  __m256 u0 = zero;
  __m256 active = settled;
  __m256 fail = _mm256_andnot_ps(settled, _mm256_castsi256_ps(_mm256_set1_epi32(-1)));
  for (;;)
  {
    // The node that ends this piece in the ray's direction, if before sb.
    const __m256 crossUp = _mm256_and_ps(up, _mm256_cmp_ps(sb, above, _CMP_GT_OQ));
    const __m256 notFirst = _mm256_castsi256_ps(_mm256_cmpgt_epi32(index, _mm256_setzero_si256()));
    const __m256 crossDown = _mm256_and_ps(_mm256_and_ps(down, notFirst), _mm256_cmp_ps(sb, start, _CMP_LT_OQ));
    const __m256 cross = _mm256_and_ps(active, _mm256_or_ps(crossUp, crossDown));
    // The value where the piece ends: at sb within this interval, or the
    // node's (up: the next interval's start value; down: this one's).
    for (int c = 0; c < 4; ++c)
    {
      next[c] = _mm256_fmadd_ps(_mm256_sub_ps(sb, start), slope[c], base[c]);
    }
    __m256 u1 = one;
    if (_mm256_movemask_ps(cross))
    {
      const __m256 node = _mm256_blendv_ps(start, above, crossUp);
      u1 = _mm256_blendv_ps(one, _mm256_div_ps(_mm256_sub_ps(node, sf), _mm256_blendv_ps(one, ds, cross)), cross);
      const __m256i atNode = _mm256_min_epi32(_mm256_add_epi32(index, upOne), lastInterval);
      for (int c = 0; c < 4; ++c)
      {
        next[c] = _mm256_blendv_ps(next[c], _mm256_i32gather_ps(tf.Value[c], atNode, 4), cross);
      }
    }
    const __m256 piece = _mm256_mul_ps(length, _mm256_sub_ps(u1, u0));
    const __m256 da = _mm256_mul_ps(value[3], piece), db = _mm256_mul_ps(next[3], piece);
    const __m256 moderate = _mm256_and_ps(_mm256_cmp_ps(da, cf(2.0f), _CMP_LE_OQ), _mm256_cmp_ps(db, cf(2.0f), _CMP_LE_OQ));
    fail = _mm256_or_ps(fail, _mm256_andnot_ps(moderate, active));
    const __m256 live = _mm256_and_ps(active, moderate);
    __m256 wf, alpha;
    PieceWeights8(da, db, live, wf, alpha);
    const __m256 wb = _mm256_sub_ps(alpha, wf);
    // Under what the fragment's earlier pieces left; lanes not live add 0.
    const __m256 remaining = _mm256_sub_ps(one, acc[3]);
    for (int c = 0; c < 3; ++c)
    {
      acc[c] = _mm256_add_ps(acc[c],
        _mm256_and_ps(live, _mm256_mul_ps(remaining, _mm256_fmadd_ps(value[c], wf, _mm256_mul_ps(next[c], wb)))));
    }
    acc[3] = _mm256_add_ps(acc[3], _mm256_and_ps(live, _mm256_mul_ps(remaining, alpha)));
    active = _mm256_and_ps(cross, live);
    if (!_mm256_movemask_ps(active))
    {
      break;
    }
    // The next piece's interval (where a lane still walks, the one it
    // crossed into; elsewhere any valid one).
    index = _mm256_max_epi32(_mm256_setzero_si256(), _mm256_min_epi32(_mm256_add_epi32(index, step), lastInterval));
    u0 = u1;
    _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), index);
    Pieces8(tf, lanes, base, slope);
    for (int c = 0; c < 4; ++c)
    {
      value[c] = next[c];
    }
    start = _mm256_i32gather_ps(tf.Start, index, 4);
    above = _mm256_i32gather_ps(tf.Next, index, 4);
  }
  return _mm256_movemask_ps(fail);
}

// Integrate8 for lanes whose fragment ends at most one node past its first
// interval (most walked fragments of a fine mesh), from the first pass's
// interval and start: the same operations on the same values (so the same
// bits) without looking the interval up again, and the node's values taken
// from the two intervals' pieces, which the walk gathers.  Returns the
// lanes that fail (to the scalar code, as Integrate8's) in bits 0-7, and
// in bits 8-15 those that cross a second node (to Integrate8).
TETFLOW_AVX2 int TwoPiece8(const FloatTables& tf, __m256 sf, __m256 sb, __m256 length, __m256i index,
  __m256 start, __m256 acc[4])
{
  const __m256 one = cf(1.0f), zero = _mm256_setzero_ps();
  const __m256 ds = _mm256_sub_ps(sb, sf);
  const __m256 up = _mm256_cmp_ps(ds, zero, _CMP_GT_OQ), down = _mm256_cmp_ps(ds, zero, _CMP_LT_OQ);
  const __m256i step = _mm256_sub_epi32(_mm256_castps_si256(down), _mm256_castps_si256(up));
  const __m256i lastInterval = _mm256_set1_epi32(tf.LastInterval);
  const __m256 above = _mm256_i32gather_ps(tf.Next, index, 4);
  const __m256 belowAll = _mm256_castsi256_ps(_mm256_cmpeq_epi32(index, _mm256_setzero_si256()));
  const __m256 settled = _mm256_and_ps(_mm256_cmp_ps(sf, above, _CMP_LT_OQ),
    _mm256_or_ps(belowAll, _mm256_cmp_ps(sf, start, _CMP_GE_OQ)));
  // Both intervals' pieces: this one's, and the next's in the ray's direction.
  const __m256i index2 =
    _mm256_max_epi32(_mm256_setzero_si256(), _mm256_min_epi32(_mm256_add_epi32(index, step), lastInterval));
  alignas(32) int32_t lanes[8], lanes2[8];
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes), index);
  _mm256_store_si256(reinterpret_cast<__m256i*>(lanes2), index2);
  __m256 base[4], slope[4], base2[4], slope2[4], value[4], next[4];
  Pieces8(tf, lanes, base, slope);
  Pieces8(tf, lanes2, base2, slope2);
  for (int c = 0; c < 4; ++c)
  {
    value[c] = _mm256_fmadd_ps(_mm256_sub_ps(sf, start), slope[c], base[c]);
  }
  // The first piece: to sb, or to the node (up: the next interval's start
  // value; down: this one's).
  const __m256 crossUp = _mm256_and_ps(up, _mm256_cmp_ps(sb, above, _CMP_GT_OQ));
  const __m256 notFirst = _mm256_castsi256_ps(_mm256_cmpgt_epi32(index, _mm256_setzero_si256()));
  const __m256 crossDown = _mm256_and_ps(_mm256_and_ps(down, notFirst), _mm256_cmp_ps(sb, start, _CMP_LT_OQ));
  const __m256 cross = _mm256_and_ps(settled, _mm256_or_ps(crossUp, crossDown));
  const __m256 node = _mm256_blendv_ps(start, above, crossUp);
  const __m256 u1 =
    _mm256_blendv_ps(one, _mm256_div_ps(_mm256_sub_ps(node, sf), _mm256_blendv_ps(one, ds, cross)), cross);
  for (int c = 0; c < 4; ++c)
  {
    next[c] = _mm256_blendv_ps(_mm256_fmadd_ps(_mm256_sub_ps(sb, start), slope[c], base[c]),
      _mm256_blendv_ps(base[c], base2[c], crossUp), cross);
  }
  // (u1 - 0, 1 - 0 and 0 + x below are Integrate8's first piece's
  // operations, kept so that the bits are its bits.)
  __m256 piece = _mm256_mul_ps(length, _mm256_sub_ps(u1, zero));
  __m256 da = _mm256_mul_ps(value[3], piece), db = _mm256_mul_ps(next[3], piece);
  __m256 moderate = _mm256_and_ps(_mm256_cmp_ps(da, cf(2.0f), _CMP_LE_OQ), _mm256_cmp_ps(db, cf(2.0f), _CMP_LE_OQ));
  __m256 fail = _mm256_or_ps(_mm256_andnot_ps(settled, _mm256_castsi256_ps(_mm256_set1_epi32(-1))),
    _mm256_andnot_ps(moderate, settled));
  __m256 live = _mm256_and_ps(settled, moderate);
  __m256 wf, alpha;
  PieceWeights8(da, db, live, wf, alpha);
  __m256 wb = _mm256_sub_ps(alpha, wf);
  __m256 remaining = _mm256_sub_ps(one, zero);
  for (int c = 0; c < 3; ++c)
  {
    acc[c] = _mm256_add_ps(zero,
      _mm256_and_ps(live, _mm256_mul_ps(remaining, _mm256_fmadd_ps(value[c], wf, _mm256_mul_ps(next[c], wb)))));
  }
  acc[3] = _mm256_add_ps(zero, _mm256_and_ps(live, _mm256_mul_ps(remaining, alpha)));
  const __m256 active = _mm256_and_ps(cross, live);
  if (!_mm256_movemask_ps(active))
  {
    return _mm256_movemask_ps(fail);
  }
  // The second piece, in the next interval, to sb (a lane that crosses
  // another node there is left to Integrate8).
  const __m256 start2 = _mm256_i32gather_ps(tf.Start, index2, 4), above2 = _mm256_i32gather_ps(tf.Next, index2, 4);
  const __m256 crossUp2 = _mm256_and_ps(up, _mm256_cmp_ps(sb, above2, _CMP_GT_OQ));
  const __m256 notFirst2 = _mm256_castsi256_ps(_mm256_cmpgt_epi32(index2, _mm256_setzero_si256()));
  const __m256 crossDown2 = _mm256_and_ps(_mm256_and_ps(down, notFirst2), _mm256_cmp_ps(sb, start2, _CMP_LT_OQ));
  const __m256 again = _mm256_and_ps(active, _mm256_or_ps(crossUp2, crossDown2));
  for (int c = 0; c < 4; ++c)
  {
    value[c] = next[c];
    next[c] = _mm256_fmadd_ps(_mm256_sub_ps(sb, start2), slope2[c], base2[c]);
  }
  piece = _mm256_mul_ps(length, _mm256_sub_ps(one, u1));
  da = _mm256_mul_ps(value[3], piece);
  db = _mm256_mul_ps(next[3], piece);
  moderate = _mm256_and_ps(_mm256_cmp_ps(da, cf(2.0f), _CMP_LE_OQ), _mm256_cmp_ps(db, cf(2.0f), _CMP_LE_OQ));
  fail = _mm256_or_ps(fail, _mm256_andnot_ps(moderate, active));
  live = _mm256_and_ps(active, moderate);
  PieceWeights8(da, db, live, wf, alpha);
  wb = _mm256_sub_ps(alpha, wf);
  remaining = _mm256_sub_ps(one, acc[3]);
  for (int c = 0; c < 3; ++c)
  {
    acc[c] = _mm256_add_ps(acc[c],
      _mm256_and_ps(live, _mm256_mul_ps(remaining, _mm256_fmadd_ps(value[c], wf, _mm256_mul_ps(next[c], wb)))));
  }
  acc[3] = _mm256_add_ps(acc[3], _mm256_and_ps(live, _mm256_mul_ps(remaining, alpha)));
  return _mm256_movemask_ps(_mm256_andnot_ps(again, fail)) | (_mm256_movemask_ps(again) << 8);
}

// Eight lanes of a list of fragments from k on (a short last group padded
// with its first); how many are real.
inline int GroupOf(const int* list, int k, int n, int32_t f[8])
{
  const int lanes = std::min(8, n - k);
  for (int lane = 0; lane < 8; ++lane)
  {
    f[lane] = list[k + (lane < lanes ? lane : 0)];
  }
  return lanes;
}

// A walk's results for the real lanes of group f: the scalar code's where
// the lane failed, none where it is left for later, else out's.
TETFLOW_AVX2 inline void StoreGroup(const TransferFunction& tf, FragmentBatch& b, const int32_t f[8], int lanes,
  const __m256 out[4], int failed, int later)
{
  alignas(32) float result[4][8];
  for (int c = 0; c < 4; ++c)
  {
    _mm256_store_ps(result[c], out[c]);
  }
  for (int lane = 0; lane < lanes; ++lane)
  {
    if (later & (1 << lane))
    {
      continue;
    }
    if (failed & (1 << lane))
    {
      IntegrateOne(tf, b, f[lane]);
      continue;
    }
    for (int c = 0; c < 4; ++c)
    {
      b.Color[c][f[lane]] = result[c][lane];
    }
  }
}

// In passes over the batch, each a short loop whose iterations do not
// depend on each other (so that the processor overlaps them): the
// intervals of every fragment's ends; the one-piece integral of every
// fragment; then the general walk for the few left, compacted.
TETFLOW_AVX2 void IntegrateAVX2(const TransferFunction& tf, FragmentBatch& b)
{
  // Nearly transparent segments make float powers below 2^-126 (a^5 of the
  // thin series), whose denormal arithmetic costs a hundred cycles each:
  // flush them to zero (they are far below what a pixel can show).
  const unsigned csr = _mm_getcsr();
  _mm_setcsr(csr | 0x8040);  // FTZ and DAZ
  const FloatTables tables(tf);
  // Whole groups of eight, the last one padded with empty fragments (their
  // lanes then dropped): each fragment takes the path its own values pick,
  // wherever its batch began.
  const int n8 = (b.Count + 7) & ~7;
  for (int k = b.Count; k < n8; ++k)
  {
    b.Front[k] = b.Back[k] = b.Length[k] = 0.0f;
  }
  int left[FragmentBatch::Capacity + 8];
  int nleft = 0;
  // First every group's lookup (short iterations whose dependent gathers
  // the processor overlaps), then the integrals.
  alignas(32) int32_t index[FragmentBatch::Capacity];
  alignas(32) float start[FragmentBatch::Capacity];
  uint8_t simple[FragmentBatch::Capacity / 8];
  // A group's fragments mostly lie in the interval of the group before's
  // last (one tetrahedron's pixels, in one interval of the function): that
  // interval is tried first, its ends broadcast (no gathers); where any
  // lane is outside it, the group is looked up.
  int32_t guess = 0;
  for (int k = 0; k < n8; k += 8)
  {
    const __m256 sf = _mm256_loadu_ps(b.Front + k), sb = _mm256_loadu_ps(b.Back + k);
    const __m256 gs = _mm256_broadcast_ss(tables.Start + guess), gn = _mm256_broadcast_ss(tables.Next + guess);
    const __m256 below = guess == 0 ? _mm256_castsi256_ps(_mm256_set1_epi32(-1)) : _mm256_setzero_ps();
    const __m256 in = _mm256_and_ps(_mm256_and_ps(_mm256_cmp_ps(sf, gn, _CMP_LT_OQ), _mm256_cmp_ps(sb, gn, _CMP_LT_OQ)),
      _mm256_or_ps(below, _mm256_and_ps(_mm256_cmp_ps(sf, gs, _CMP_GE_OQ), _mm256_cmp_ps(sb, gs, _CMP_GE_OQ))));
    if (_mm256_movemask_ps(in) == 0xFF)
    {
      simple[k / 8] = 0xFF;
      _mm256_store_si256(reinterpret_cast<__m256i*>(index + k), _mm256_set1_epi32(guess));
      _mm256_store_ps(start + k, gs);
      continue;
    }
    __m256i i8;
    __m256 s8;
    simple[k / 8] = static_cast<uint8_t>(SinglePieceLookup8(tables, sf, sb, i8, s8));
    _mm256_store_si256(reinterpret_cast<__m256i*>(index + k), i8);
    _mm256_store_ps(start + k, s8);
    guess = index[k + 7];
  }
  for (int k = 0; k < n8; k += 8)
  {
    __m256 out[4];
    const int rest = SinglePieceIntegral8(tables, _mm256_loadu_ps(b.Front + k), _mm256_loadu_ps(b.Back + k),
      _mm256_loadu_ps(b.Length + k), index + k, _mm256_load_ps(start + k), simple[k / 8], out) &
      ((1 << std::min(8, b.Count - k)) - 1);
    for (int c = 0; c < 4; ++c)
    {
      _mm256_storeu_ps(b.Color[c] + k, out[c]);
    }
    // The lanes left, appended without branches (a branch a lane, taken
    // at random, cost more than the integral).
    const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(LaneCompress.Lanes[rest]));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(left + nleft), _mm256_add_epi32(_mm256_set1_epi32(k), order));
    nleft += __builtin_popcount(static_cast<unsigned>(rest));
  }
  // The lanes left: those within two pieces of the first pass's interval
  // walked by TwoPiece8, the others by Integrate8.  Where most walked
  // lanes lately crossed a second node (SPX's large tetrahedra: ~4.7
  // pieces a walked fragment), TwoPiece8 would only add to Integrate8's
  // work: then the batch's lanes go to Integrate8 alone, but for one batch
  // in eight, which tries TwoPiece8 whatever the counts say, so that they
  // follow the mesh and the view.  (Either way the same bits.)
  int again[FragmentBatch::Capacity + 8];
  int nagain = 0;
  const bool sampled = (++b.Flushes & 7) == 0;
  for (int k = 0; k < nleft; k += 8)
  {
    if ((k > 0 || !sampled) && b.TwoPieceLanesCrossingTwice * 4 > b.TwoPieceLanes + 64)
    {
      std::copy(left + k, left + nleft, again + nagain);
      nagain += nleft - k;
      break;
    }
    alignas(32) int32_t f[8];
    const int lanes = GroupOf(left, k, nleft, f);
    const __m256i at = _mm256_load_si256(reinterpret_cast<const __m256i*>(f));
    __m256 out[4];
    const int bits = TwoPiece8(tables, _mm256_i32gather_ps(b.Front, at, 4), _mm256_i32gather_ps(b.Back, at, 4),
      _mm256_i32gather_ps(b.Length, at, 4), _mm256_i32gather_epi32(index, at, 4), _mm256_i32gather_ps(start, at, 4),
      out);
    const int twice = (bits >> 8) & ((1 << lanes) - 1);
    b.TwoPieceLanes += lanes;
    b.TwoPieceLanesCrossingTwice += __builtin_popcount(static_cast<unsigned>(twice));
    if (b.TwoPieceLanes > 8192)
    {
      b.TwoPieceLanes /= 2;
      b.TwoPieceLanesCrossingTwice /= 2;
    }
    for (int lane = 0; lane < lanes; ++lane)
    {
      if (twice & (1 << lane))
      {
        again[nagain++] = f[lane];
      }
    }
    StoreGroup(tf, b, f, lanes, out, bits & 0xFF, twice);
  }
  for (int k = 0; k < nagain; k += 8)
  {
    alignas(32) int32_t f[8];
    const int lanes = GroupOf(again, k, nagain, f);
    const __m256i at = _mm256_load_si256(reinterpret_cast<const __m256i*>(f));
    __m256 out[4];
    const int failed = Integrate8(tables, _mm256_i32gather_ps(b.Front, at, 4), _mm256_i32gather_ps(b.Back, at, 4),
      _mm256_i32gather_ps(b.Length, at, 4), out);
    StoreGroup(tf, b, f, lanes, out, failed, 0);
  }
  _mm_setcsr(csr);
}

// Fragment k composited under its pixel with fused multiply-adds, as
// CompositeAVX2's vectors do; whether the pixel became opaque.
TETFLOW_AVX2 inline bool CompositeOne(const FragmentBatch& b, int k, float* rgba)
{
  float* out = rgba + 4 * static_cast<size_t>(b.Pixel[k]);
  const float remaining = out[3] >= FragmentBatch::Opaque ? 0.0f : 1.0f - out[3];
  out[0] = std::fma(remaining, b.Color[0][k], out[0]);
  out[1] = std::fma(remaining, b.Color[1][k], out[1]);
  out[2] = std::fma(remaining, b.Color[2][k], out[2]);
  out[3] = std::min(1.0f, std::fma(remaining, b.Color[3][k], out[3]));
  return out[3] >= FragmentBatch::Opaque;
}

// The composite of Flush, eight fragments at a time where their pixels are
// distinct: a tetrahedron's fragments come in row order, so eight whose
// pixel indices strictly increase are eight pixels (the others, where a
// tetrahedron ends and the next begins, go one by one).  Both ways with
// fused multiply-adds, so that a fragment's result does not depend on
// which way it went (that is, on where its batch began).  Returns whether
// a pixel became opaque.
TETFLOW_AVX2 bool CompositeAVX2(const FragmentBatch& b, float* rgba)
{
  const __m256 one = _mm256_set1_ps(1.0f), limit = _mm256_set1_ps(FragmentBatch::Opaque);
  __m256 seen = _mm256_setzero_ps();
  bool opaque = false;
  int k = 0;
  for (; k + 8 <= b.Count; k += 8)
  {
    const __m256i pix = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.Pixel + k));
    const __m256i next = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(b.Pixel + k + 1));
    // Lanes 0-6: pixel k + lane + 1 above pixel k + lane.
    if ((_mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpgt_epi32(next, pix))) & 0x7F) != 0x7F)
    {
      for (int m = k; m < k + 8; ++m)
      {
        opaque |= CompositeOne(b, m, rgba);
      }
      continue;
    }
    float* at[8];
    for (int lane = 0; lane < 8; ++lane)
    {
      at[lane] = rgba + 4 * static_cast<size_t>(b.Pixel[k + lane]);
    }
    // The eight pixels, one vector a component.
    const __m256 r0 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(at[0])), _mm_loadu_ps(at[4]), 1);
    const __m256 r1 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(at[1])), _mm_loadu_ps(at[5]), 1);
    const __m256 r2 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(at[2])), _mm_loadu_ps(at[6]), 1);
    const __m256 r3 = _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(at[3])), _mm_loadu_ps(at[7]), 1);
    const __m256 t0 = _mm256_unpacklo_ps(r0, r1), t1 = _mm256_unpackhi_ps(r0, r1);
    const __m256 t2 = _mm256_unpacklo_ps(r2, r3), t3 = _mm256_unpackhi_ps(r2, r3);
    const __m256 red = _mm256_shuffle_ps(t0, t2, 0x44), green = _mm256_shuffle_ps(t0, t2, 0xEE);
    const __m256 blue = _mm256_shuffle_ps(t1, t3, 0x44), alpha = _mm256_shuffle_ps(t1, t3, 0xEE);
    // (An opaque pixel takes nothing more.)
    const __m256 remaining =
      _mm256_andnot_ps(_mm256_cmp_ps(alpha, limit, _CMP_GE_OQ), _mm256_sub_ps(one, alpha));
    const __m256 c[4] = { _mm256_fmadd_ps(remaining, _mm256_loadu_ps(b.Color[0] + k), red),
      _mm256_fmadd_ps(remaining, _mm256_loadu_ps(b.Color[1] + k), green),
      _mm256_fmadd_ps(remaining, _mm256_loadu_ps(b.Color[2] + k), blue),
      _mm256_min_ps(_mm256_fmadd_ps(remaining, _mm256_loadu_ps(b.Color[3] + k), alpha), one) };
    seen = _mm256_or_ps(seen, _mm256_cmp_ps(c[3], limit, _CMP_GE_OQ));
    // And back, pixel by pixel.
    const __m256 u0 = _mm256_unpacklo_ps(c[0], c[1]), u1 = _mm256_unpackhi_ps(c[0], c[1]);
    const __m256 u2 = _mm256_unpacklo_ps(c[2], c[3]), u3 = _mm256_unpackhi_ps(c[2], c[3]);
    const __m256 p04 = _mm256_shuffle_ps(u0, u2, 0x44), p15 = _mm256_shuffle_ps(u0, u2, 0xEE);
    const __m256 p26 = _mm256_shuffle_ps(u1, u3, 0x44), p37 = _mm256_shuffle_ps(u1, u3, 0xEE);
    _mm_storeu_ps(at[0], _mm256_castps256_ps128(p04));
    _mm_storeu_ps(at[1], _mm256_castps256_ps128(p15));
    _mm_storeu_ps(at[2], _mm256_castps256_ps128(p26));
    _mm_storeu_ps(at[3], _mm256_castps256_ps128(p37));
    _mm_storeu_ps(at[4], _mm256_extractf128_ps(p04, 1));
    _mm_storeu_ps(at[5], _mm256_extractf128_ps(p15, 1));
    _mm_storeu_ps(at[6], _mm256_extractf128_ps(p26, 1));
    _mm_storeu_ps(at[7], _mm256_extractf128_ps(p37, 1));
  }
  for (; k < b.Count; ++k)
  {
    opaque |= CompositeOne(b, k, rgba);
  }
  return opaque || _mm256_movemask_ps(seen) != 0;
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

#ifdef TETFLOW_AVX2_PATH
LaneCompressTable::LaneCompressTable()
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
const LaneCompressTable LaneCompress;
#endif

bool UsesAVX2()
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
  if (UsesAVX2())
  {
    IntegrateAVX2(tf, *this);
    this->SawOpaque = CompositeAVX2(*this, rgba) || this->SawOpaque;
    this->Count = 0;
    return;
  }
#endif
  for (int k = 0; k < this->Count; ++k)
  {
    IntegrateOne(tf, *this, k);
  }
  bool opaque = false;
  for (int k = 0; k < this->Count; ++k)
  {
    float* out = rgba + 4 * static_cast<size_t>(this->Pixel[k]);
    const float remaining = out[3] >= Opaque ? 0.0f : 1.0f - out[3];
    out[0] += remaining * this->Color[0][k];
    out[1] += remaining * this->Color[1][k];
    out[2] += remaining * this->Color[2][k];
    out[3] = std::min(1.0f, out[3] + remaining * this->Color[3][k]);
    opaque |= out[3] >= Opaque;
  }
  this->SawOpaque = this->SawOpaque || opaque;
  this->Count = 0;
}
}
