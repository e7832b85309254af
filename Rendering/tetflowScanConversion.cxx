#include "tetflowScanConversion.h"
#include "tetflowFragmentBatch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "tetflowSIMD.h"

namespace tetflow
{
namespace
{
constexpr float Opaque = FragmentBatch::Opaque;

// The pixels to test, row by row: within the rectangle and, where the
// projection is known, within its convex hull, whose intersection with a
// row is spanned by the crossings of the six vertex-to-vertex segments
// (the hull's edges are among them, and every crossing lies in the hull).
// A segment crosses row y if y is within its ends' y; at x = u + (y - u_y)
// slope (a horizontal one: both ends).  A rectangle of 32 pixels or fewer
// (most tile items of a fine mesh) is tested whole, in row order: the hull
// would spare a vector of eight or two at most, for the price of its
// set-up (the plane test alone decides which pixels the tetrahedron
// covers; the hull only spares testing pixels it does not).  Measured
// against 8, 16, 64 and 128: 32 was fastest or tied on Blunt Fin, Oxygen
// Post and SPX (-1.5 to -2.3 % a frame against 8), with the same
// fragments.  The scalar and AVX2 versions do the same arithmetic, so both
// kernels test the same list and find the same fragments.
struct Segments
{
  // Other: the far end's x if horizontal, else NaN (a row's span takes
  // min(Other, x) and max(Other, x): x alone, the crossing, when Other is
  // NaN).  (Room for eight: the vector version writes four at a time.)
  double Low[8], High[8], X[8], Y[8], Slope[8], Other[8];
  int Count = 0;
};

TETFLOW_ALWAYS_INLINE void SilhouetteSegments(const ScanSetup& p, Segments& seg)
{
  seg.Count = 0;
  for (int a = 0; a < 4; ++a)
  {
    for (int b = a + 1; b < 4; ++b)
    {
      const bool flip = p.Q[b][1] < p.Q[a][1];
      const double* u = p.Q[flip ? b : a];
      const double* v = p.Q[flip ? a : b];
      if (v[1] < p.Y0 || u[1] > p.Y1)
      {
        continue;  // crosses no row of the rectangle
      }
      const int k = seg.Count++;
      const bool horizontal = u[1] == v[1];
      seg.Low[k] = u[1];
      seg.High[k] = v[1];
      seg.X[k] = u[0];
      seg.Y[k] = u[1];
      seg.Slope[k] = horizontal ? 0.0 : (v[0] - u[0]) / (v[1] - u[1]);
      seg.Other[k] = horizontal ? v[0] : std::numeric_limits<double>::quiet_NaN();
    }
  }
}

inline void ReserveCandidates(const ScanSetup& p, ScanScratch& scratch)
{
  const int rows = p.Y1 - p.Y0 + 1, columns = p.X1 - p.X0 + 1;
  const size_t room = static_cast<size_t>(rows) * columns + 8;
  if (scratch.Pixel.size() < room)
  {
    scratch.DI.resize(room);
    scratch.DJ.resize(room);
    scratch.Pixel.resize(room);
  }
}

constexpr int SmallRectangle = 32;

int CandidatePixels(const ScanSetup& p, int width, ScanScratch& scratch)
{
  ReserveCandidates(p, scratch);
  const int columns = p.X1 - p.X0 + 1, area = columns * (p.Y1 - p.Y0 + 1);
  if (area <= SmallRectangle)
  {
    for (int k = 0; k < area; ++k)
    {
      const int dj = k / columns, di = k - dj * columns;
      scratch.DI[k] = static_cast<float>(di);
      scratch.DJ[k] = static_cast<float>(dj);
      scratch.Pixel[k] = (p.Y0 + dj) * width + p.X0 + di;
    }
    return std::max(0, area);
  }
  Segments seg;
  if (p.HasSilhouette)
  {
    SilhouetteSegments(p, seg);
  }
  int n = 0;
  for (int j = p.Y0; j <= p.Y1; ++j)
  {
    const double y = j;
    double xmin = p.HasSilhouette ? INFINITY : static_cast<double>(p.X0);
    double xmax = p.HasSilhouette ? -INFINITY : static_cast<double>(p.X1);
    for (int k = 0; k < seg.Count; ++k)
    {
      if (y >= seg.Low[k] && y <= seg.High[k])
      {
        const double x = seg.X[k] + (y - seg.Y[k]) * seg.Slope[k];
        const double lo = seg.Other[k] < x ? seg.Other[k] : x;
        const double hi = x < seg.Other[k] ? seg.Other[k] : x;
        xmin = lo < xmin ? lo : xmin;
        xmax = xmax < hi ? hi : xmax;
      }
    }
    if (!(xmin <= xmax))
    {
      continue;
    }
    const int i0 = std::max(p.X0, static_cast<int>(std::ceil(xmin)));
    const int i1 = std::min(p.X1, static_cast<int>(std::floor(xmax)));
    const int32_t row = j * width;
    const float dj = static_cast<float>(j - p.Y0);
    for (int i = i0; i <= i1; ++i, ++n)
    {
      scratch.DI[n] = static_cast<float>(i - p.X0);
      scratch.DJ[n] = dj;
      scratch.Pixel[n] = row + i;
    }
  }
  return n;
}

// a * b + c as both kernels compute it: fused for the float planes (the
// AVX2 kernel's instruction; std::fma, correctly rounded on every
// processor, in the scalar one: the same bits), unfused for the double
// planes (as ScanExactAVX2, which runs where float cannot place a face).
inline float MulAdd(float a, float b, float c)
{
  return std::fma(a, b, c);
}
inline double MulAdd(double a, double b, double c)
{
  return a * b + c;
}

// The scalar kernel, over planes in float (the setup's: the same
// operations as the AVX2 kernel's, so the same fragments) or in double
// (ScanSetup::Exact, for the tetrahedra float cannot place).
template <typename Planes>
void ScanScalar(const Planes& p, const ScanTarget& target, const ScanScratch& scratch, int n,
  FragmentBatch& batch, int64_t& count)
{
  using Real = typename std::remove_cv<typename std::remove_reference<decltype(p.TRef)>::type>::type;
  // f[0] + f[2] dj + f[1] di, in the AVX2 kernels' order.
  auto Affine = [](const Real* f, Real di, Real dj) { return MulAdd(f[1], di, MulAdd(f[2], dj, f[0])); };
  for (int k = 0; k < n; ++k)
  {
    const Real di = scratch.DI[k], dj = scratch.DJ[k];
    const int32_t pix = scratch.Pixel[k];
    Real lo = (target.MinT ? Real(target.MinT[pix]) : Real(0)) - p.TRef;
    Real hi = (target.MaxT ? Real(target.MaxT[pix]) : Real(1)) - p.TRef;
    bool empty = false;
    for (int m = 0; m < 4; ++m)
    {
      const Real num = Affine(p.Num[m], di, dj);
      const Real den = Affine(p.Den[m], di, dj);
      const Real t = num / den;
      if (den > Real(0))
      {
        hi = t < hi ? t : hi;
      }
      else if (den < Real(0))
      {
        lo = t > lo ? t : lo;
      }
      else
      {
        empty = empty || num < Real(0);
      }
    }
    if (empty || !(hi > lo) || (batch.SawOpaque && target.RGBA[4 * static_cast<size_t>(pix) + 3] >= Opaque))
    {
      continue;
    }
    const Real s = Affine(p.S, di, dj);
    const Real ds = Affine(p.T, di, dj);
    const float front = static_cast<float>(MulAdd(lo, ds, s)), back = static_cast<float>(MulAdd(hi, ds, s));
    const float length = static_cast<float>((hi - lo) * target.RayLength[pix]);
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

#ifdef TETFLOW_AVX2_PATH
TETFLOW_AVX2 inline __m256 Affine8(const float* f, __m256 di, __m256 dj)
{
  return _mm256_fmadd_ps(_mm256_set1_ps(f[1]), di, _mm256_fmadd_ps(_mm256_set1_ps(f[2]), dj, _mm256_set1_ps(f[0])));
}

// SilhouetteSegments for all six pairs at once, without branches: the
// same values for the segments it keeps; the others cross no row of the
// rectangle, so they change no row's span.
TETFLOW_AVX2 inline void SilhouetteSegmentsAVX2(const ScanSetup& p, Segments& seg)
{
  static const int first[6] = { 0, 0, 0, 1, 1, 2 }, second[6] = { 1, 2, 3, 2, 3, 3 };
  for (int half = 0; half < 2; ++half)
  {
    double ax[4], ay[4], bx[4], by[4];
    for (int lane = 0; lane < 4; ++lane)
    {
      const int k = std::min(5, 4 * half + lane);
      ax[lane] = p.Q[first[k]][0];
      ay[lane] = p.Q[first[k]][1];
      bx[lane] = p.Q[second[k]][0];
      by[lane] = p.Q[second[k]][1];
    }
    const __m256d axv = _mm256_loadu_pd(ax), ayv = _mm256_loadu_pd(ay);
    const __m256d bxv = _mm256_loadu_pd(bx), byv = _mm256_loadu_pd(by);
    const __m256d flip = _mm256_cmp_pd(byv, ayv, _CMP_LT_OQ);
    const __m256d ux = _mm256_blendv_pd(axv, bxv, flip), uy = _mm256_blendv_pd(ayv, byv, flip);
    const __m256d vx = _mm256_blendv_pd(bxv, axv, flip), vy = _mm256_blendv_pd(byv, ayv, flip);
    const __m256d horizontal = _mm256_cmp_pd(uy, vy, _CMP_EQ_OQ);
    const __m256d slope = _mm256_blendv_pd(
      _mm256_div_pd(_mm256_sub_pd(vx, ux), _mm256_sub_pd(vy, uy)), _mm256_setzero_pd(), horizontal);
    _mm256_storeu_pd(seg.Low + 4 * half, uy);
    _mm256_storeu_pd(seg.High + 4 * half, vy);
    _mm256_storeu_pd(seg.X + 4 * half, ux);
    _mm256_storeu_pd(seg.Y + 4 * half, uy);
    _mm256_storeu_pd(seg.Slope + 4 * half, slope);
    const __m256d none = _mm256_set1_pd(std::numeric_limits<double>::quiet_NaN());
    _mm256_storeu_pd(seg.Other + 4 * half, _mm256_blendv_pd(none, vx, horizontal));
  }
  seg.Count = 6;
}

// CandidatePixels four rows at a time: each segment's span of the rows
// (the rows it does not cross: +-inf), reduced by a tree of min and max
// (the same values in any order: they are finite), so that the segments
// do not wait on each other; each row's first eight pixels written
// whatever the row's length, so that short rows take no branch.
TETFLOW_AVX2 int CandidatePixelsAVX2(const ScanSetup& p, int width, ScanScratch& scratch)
{
  ReserveCandidates(p, scratch);
  const int columns = p.X1 - p.X0 + 1, area = columns * (p.Y1 - p.Y0 + 1);
  if (area <= SmallRectangle)
  {
    // Lane k: row k / columns (exact in float: (k + 1/2) / columns is at
    // least 1/64 from an integer), column k - row * columns.
    const __m256 c = _mm256_set1_ps(static_cast<float>(columns));
    for (int k0 = 0; k0 < area; k0 += 8)
    {
      const __m256 k = _mm256_add_ps(_mm256_set1_ps(static_cast<float>(k0)), _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7));
      const __m256 dj = _mm256_floor_ps(_mm256_div_ps(_mm256_add_ps(k, _mm256_set1_ps(0.5f)), c));
      const __m256 di = _mm256_sub_ps(k, _mm256_mul_ps(dj, c));
      _mm256_storeu_ps(scratch.DI.data() + k0, di);
      _mm256_storeu_ps(scratch.DJ.data() + k0, dj);
      const __m256i pixel = _mm256_add_epi32(_mm256_set1_epi32(p.Y0 * width + p.X0),
        _mm256_add_epi32(_mm256_mullo_epi32(_mm256_cvttps_epi32(dj), _mm256_set1_epi32(width)), _mm256_cvttps_epi32(di)));
      _mm256_storeu_si256(reinterpret_cast<__m256i*>(scratch.Pixel.data() + k0), pixel);
    }
    return std::max(0, area);
  }
  Segments seg;
  if (p.HasSilhouette)
  {
    SilhouetteSegmentsAVX2(p, seg);
  }
  const __m256d rowOffsets = _mm256_setr_pd(0, 1, 2, 3);
  const __m256 laneOffsets = _mm256_setr_ps(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256i laneIndex = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256d infinity = _mm256_set1_pd(INFINITY), minusInfinity = _mm256_set1_pd(-INFINITY);
  float* di = scratch.DI.data();
  float* djs = scratch.DJ.data();
  int32_t* pixels = scratch.Pixel.data();
  int n = 0;
  for (int j0 = p.Y0; j0 <= p.Y1; j0 += 4)
  {
    const __m256d y = _mm256_add_pd(_mm256_set1_pd(j0), rowOffsets);
    __m256d xmin, xmax;
    if (p.HasSilhouette)
    {
      __m256d lo[6], hi[6];
      for (int k = 0; k < 6; ++k)
      {
        const __m256d in = _mm256_and_pd(_mm256_cmp_pd(y, _mm256_set1_pd(seg.Low[k]), _CMP_GE_OQ),
          _mm256_cmp_pd(y, _mm256_set1_pd(seg.High[k]), _CMP_LE_OQ));
        const __m256d x = _mm256_add_pd(_mm256_set1_pd(seg.X[k]),
          _mm256_mul_pd(_mm256_sub_pd(y, _mm256_set1_pd(seg.Y[k])), _mm256_set1_pd(seg.Slope[k])));
        const __m256d other = _mm256_set1_pd(seg.Other[k]);
        lo[k] = _mm256_blendv_pd(infinity, _mm256_min_pd(other, x), in);
        hi[k] = _mm256_blendv_pd(minusInfinity, _mm256_max_pd(other, x), in);
      }
      xmin = _mm256_min_pd(_mm256_min_pd(_mm256_min_pd(lo[0], lo[1]), _mm256_min_pd(lo[2], lo[3])),
        _mm256_min_pd(lo[4], lo[5]));
      xmax = _mm256_max_pd(_mm256_max_pd(_mm256_max_pd(hi[0], hi[1]), _mm256_max_pd(hi[2], hi[3])),
        _mm256_max_pd(hi[4], hi[5]));
    }
    else
    {
      xmin = _mm256_set1_pd(static_cast<double>(p.X0));
      xmax = _mm256_set1_pd(static_cast<double>(p.X1));
    }
    const __m256d has = _mm256_cmp_pd(xmin, xmax, _CMP_LE_OQ);
    const __m128i i0v = _mm_max_epi32(_mm_set1_epi32(p.X0),
      _mm256_cvttpd_epi32(_mm256_blendv_pd(_mm256_setzero_pd(), _mm256_ceil_pd(xmin), has)));
    const __m128i i1v = _mm_min_epi32(_mm_set1_epi32(p.X1),
      _mm256_cvttpd_epi32(_mm256_blendv_pd(_mm256_set1_pd(-1.0), _mm256_floor_pd(xmax), has)));
    // Rows past the rectangle's last take none.
    const __m128i rowsLeft = _mm_cmpgt_epi32(_mm_set1_epi32(p.Y1 - j0 + 1), _mm_setr_epi32(0, 1, 2, 3));
    const __m128i lengths = _mm_and_si128(rowsLeft, _mm_max_epi32(_mm_setzero_si128(), _mm_sub_epi32(
      _mm_add_epi32(i1v, _mm_set1_epi32(1)), i0v)));
    alignas(16) int32_t first[4], length[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(first), i0v);
    _mm_store_si128(reinterpret_cast<__m128i*>(length), lengths);
    for (int r = 0; r < 4; ++r)
    {
      const int32_t row = (j0 + r) * width;
      const __m256 dj = _mm256_set1_ps(static_cast<float>(j0 + r - p.Y0));
      for (int i = first[r], left = length[r];;)
      {
        _mm256_storeu_ps(di + n, _mm256_add_ps(_mm256_set1_ps(static_cast<float>(i - p.X0)), laneOffsets));
        _mm256_storeu_ps(djs + n, dj);
        _mm256_storeu_si256(
          reinterpret_cast<__m256i*>(pixels + n), _mm256_add_epi32(_mm256_set1_epi32(row + i), laneIndex));
        n += std::min(8, left);
        if (left <= 8)
        {
          break;
        }
        left -= 8;
        i += 8;
      }
    }
  }
  return n;
}

TETFLOW_AVX2 inline __m256d Affine4(const double* f, __m256d di, __m256d dj)
{
  return _mm256_add_pd(
    _mm256_add_pd(_mm256_set1_pd(f[0]), _mm256_mul_pd(_mm256_set1_pd(f[2]), dj)),
    _mm256_mul_pd(_mm256_set1_pd(f[1]), di));
}

// ScanScalar over the double planes (ScanSetup::Exact), four pixels at a
// time: the same operations in the same order, so the same fragments.
TETFLOW_AVX2 void ScanExactAVX2(const ScanSetup& setup, const ScanTarget& target, const ScanScratch& scratch,
  int n, FragmentBatch& batch, int64_t& count)
{
  const auto& p = setup.Exact;
  const __m256d zero = _mm256_setzero_pd();
  const __m128i laneIndex = _mm_setr_epi32(0, 1, 2, 3);
  const __m256d tref = _mm256_set1_pd(p.TRef);
  const __m128 absMask = _mm_castsi128_ps(_mm_set1_epi32(0x7fffffff));
  const __m128 infinity = _mm_set1_ps(INFINITY);
  for (int k = 0; k < n; k += 4)
  {
    const __m128i inList = _mm_cmpgt_epi32(_mm_set1_epi32(n - k), laneIndex);
    const __m256d di = _mm256_cvtps_pd(_mm_loadu_ps(scratch.DI.data() + k));
    const __m256d dj = _mm256_cvtps_pd(_mm_loadu_ps(scratch.DJ.data() + k));
    const __m128i pix = _mm_loadu_si128(reinterpret_cast<const __m128i*>(scratch.Pixel.data() + k));
    const __m128 inListPs = _mm_castsi128_ps(inList);
    __m256d lo = target.MinT ? _mm256_cvtps_pd(_mm_mask_i32gather_ps(_mm_setzero_ps(), target.MinT, pix, inListPs, 4))
                             : zero;
    __m256d hi = target.MaxT ? _mm256_cvtps_pd(_mm_mask_i32gather_ps(_mm_setzero_ps(), target.MaxT, pix, inListPs, 4))
                             : _mm256_set1_pd(1.0);
    lo = _mm256_sub_pd(lo, tref);
    hi = _mm256_sub_pd(hi, tref);
    const __m128 alpha = batch.SawOpaque
      ? _mm_mask_i32gather_ps(_mm_setzero_ps(), target.RGBA + 3, _mm_slli_epi32(pix, 2), inListPs, 4)
      : _mm_setzero_ps();
    const __m128 rayLength = _mm_mask_i32gather_ps(_mm_setzero_ps(), target.RayLength, pix, inListPs, 4);
    __m256d empty = zero;
    for (int m = 0; m < 4; ++m)
    {
      const __m256d num = Affine4(p.Num[m], di, dj);
      const __m256d den = Affine4(p.Den[m], di, dj);
      const __m256d t = _mm256_div_pd(num, den);
      hi = _mm256_blendv_pd(hi, _mm256_min_pd(t, hi), _mm256_cmp_pd(den, zero, _CMP_GT_OQ));
      lo = _mm256_blendv_pd(lo, _mm256_max_pd(t, lo), _mm256_cmp_pd(den, zero, _CMP_LT_OQ));
      empty = _mm256_or_pd(empty,
        _mm256_and_pd(_mm256_cmp_pd(den, zero, _CMP_EQ_OQ), _mm256_cmp_pd(num, zero, _CMP_LT_OQ)));
    }
    const int hits = _mm256_movemask_pd(_mm256_andnot_pd(empty, _mm256_cmp_pd(hi, lo, _CMP_GT_OQ)));
    const __m256d s = Affine4(p.S, di, dj);
    const __m256d ds = Affine4(p.T, di, dj);
    const __m128 front = _mm256_cvtpd_ps(_mm256_add_pd(s, _mm256_mul_pd(lo, ds)));
    const __m128 back = _mm256_cvtpd_ps(_mm256_add_pd(s, _mm256_mul_pd(hi, ds)));
    const __m128 length = _mm256_cvtpd_ps(_mm256_mul_pd(_mm256_sub_pd(hi, lo), _mm256_cvtps_pd(rayLength)));
    __m128 valid = _mm_and_ps(inListPs, _mm_cmplt_ps(alpha, _mm_set1_ps(Opaque)));
    // Overflowed view arithmetic (absurd coordinates): no fragment.
    valid = _mm_and_ps(valid, _mm_cmplt_ps(_mm_and_ps(front, absMask), infinity));
    valid = _mm_and_ps(valid, _mm_cmplt_ps(_mm_and_ps(back, absMask), infinity));
    valid = _mm_and_ps(valid, _mm_cmplt_ps(_mm_and_ps(length, absMask), infinity));
    int mask = hits & _mm_movemask_ps(valid);
    if (!mask)
    {
      continue;
    }
    alignas(16) float f[4], b[4], l[4];
    alignas(16) int32_t q[4];
    _mm_store_ps(f, front);
    _mm_store_ps(b, back);
    _mm_store_ps(l, length);
    _mm_store_si128(reinterpret_cast<__m128i*>(q), pix);
    // Flushed where ScanScalar flushes; after a flush, the pixels' opacity
    // as ScanScalar reads it (the flush may have made them opaque).
    bool flushed = false;
    for (; mask; mask &= mask - 1)
    {
      const int lane = __builtin_ctz(static_cast<unsigned>(mask));
      if (flushed && batch.SawOpaque && target.RGBA[4 * static_cast<size_t>(q[lane]) + 3] >= Opaque)
      {
        continue;
      }
      if (batch.Count > FragmentBatch::Capacity - 8)
      {
        batch.Flush(*target.TF, target.RGBA);
        flushed = true;
      }
      batch.Add(q[lane], f[lane], b[lane], l[lane]);
      ++count;
    }
  }
}

TETFLOW_AVX2 void ScanAVX2(const ScanSetup& p, const ScanTarget& target, ScanScratch& scratch,
  FragmentBatch& batch, int64_t& count)
{
  const int n = CandidatePixelsAVX2(p, target.Width, scratch);
  const __m256 zero = _mm256_setzero_ps();
  const __m256i laneIndex = _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7);
  const __m256 tref = _mm256_set1_ps(p.TRef);
  const __m256 absMask = _mm256_castsi256_ps(_mm256_set1_epi32(0x7fffffff));
  const __m256 infinity = _mm256_set1_ps(INFINITY);
  const __m256 opaque = _mm256_set1_ps(Opaque);
  for (int k = 0; k < n; k += 8)
  {
    const __m256 inList = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_set1_epi32(n - k), laneIndex));
    const __m256 di = _mm256_loadu_ps(scratch.DI.data() + k);
    const __m256 dj = _mm256_loadu_ps(scratch.DJ.data() + k);
    const __m256i pix = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(scratch.Pixel.data() + k));
    __m256 lo = target.MinT ? _mm256_mask_i32gather_ps(zero, target.MinT, pix, inList, 4) : zero;
    __m256 hi = target.MaxT ? _mm256_mask_i32gather_ps(zero, target.MaxT, pix, inList, 4)
                            : _mm256_set1_ps(1.0f);
    lo = _mm256_sub_ps(lo, tref);
    hi = _mm256_sub_ps(hi, tref);
    // Fetched first, so that their latency overlaps the divisions.
    const __m256 alpha = batch.SawOpaque
      ? _mm256_mask_i32gather_ps(zero, target.RGBA + 3, _mm256_slli_epi32(pix, 2), inList, 4)
      : zero;
    const __m256 rayLength = _mm256_mask_i32gather_ps(zero, target.RayLength, pix, inList, 4);
    __m256 empty = zero;
    for (int m = 0; m < 4; ++m)
    {
      const __m256 num = Affine8(p.Num[m], di, dj);
      const __m256 den = Affine8(p.Den[m], di, dj);
      const __m256 t = _mm256_div_ps(num, den);
      hi = _mm256_blendv_ps(hi, _mm256_min_ps(t, hi), _mm256_cmp_ps(den, zero, _CMP_GT_OQ));
      lo = _mm256_blendv_ps(lo, _mm256_max_ps(t, lo), _mm256_cmp_ps(den, zero, _CMP_LT_OQ));
      empty = _mm256_or_ps(empty,
        _mm256_and_ps(_mm256_cmp_ps(den, zero, _CMP_EQ_OQ), _mm256_cmp_ps(num, zero, _CMP_LT_OQ)));
    }
    __m256 valid = _mm256_and_ps(inList, _mm256_andnot_ps(empty, _mm256_cmp_ps(hi, lo, _CMP_GT_OQ)));
    valid = _mm256_and_ps(valid, _mm256_cmp_ps(alpha, opaque, _CMP_LT_OQ));
    const __m256 s = Affine8(p.S, di, dj);
    const __m256 ds = Affine8(p.T, di, dj);
    const __m256 front = _mm256_fmadd_ps(lo, ds, s);
    const __m256 back = _mm256_fmadd_ps(hi, ds, s);
    const __m256 length = _mm256_mul_ps(_mm256_sub_ps(hi, lo), rayLength);
    // Overflowed view arithmetic (absurd coordinates): no fragment.
    valid = _mm256_and_ps(valid, _mm256_cmp_ps(_mm256_and_ps(front, absMask), infinity, _CMP_LT_OQ));
    valid = _mm256_and_ps(valid, _mm256_cmp_ps(_mm256_and_ps(back, absMask), infinity, _CMP_LT_OQ));
    valid = _mm256_and_ps(valid, _mm256_cmp_ps(length, infinity, _CMP_LT_OQ));
    const int mask = _mm256_movemask_ps(valid);
    if (batch.Count > FragmentBatch::Capacity - 8)
    {
      batch.Flush(*target.TF, target.RGBA);
    }
    const __m256i order = _mm256_load_si256(reinterpret_cast<const __m256i*>(LaneCompress.Lanes[mask]));
    const int at = batch.Count;
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(batch.Pixel + at), _mm256_permutevar8x32_epi32(pix, order));
    _mm256_storeu_ps(batch.Front + at, _mm256_permutevar8x32_ps(front, order));
    _mm256_storeu_ps(batch.Back + at, _mm256_permutevar8x32_ps(back, order));
    _mm256_storeu_ps(batch.Length + at, _mm256_permutevar8x32_ps(length, order));
    const int found = __builtin_popcount(static_cast<unsigned>(mask));
    batch.Count = at + found;
    count += found;
  }
}
#endif
}

int64_t ScanConvert(
  const ScanSetup& setup, const ScanTarget& target, ScanScratch& scratch, FragmentBatch& batch)
{
  int64_t count = 0;
#ifdef TETFLOW_AVX2_PATH
  if (UsesAVX2())
  {
    if (setup.UseExact)
    {
      ScanExactAVX2(setup, target, scratch, CandidatePixelsAVX2(setup, target.Width, scratch), batch, count);
      return count;
    }
    ScanAVX2(setup, target, scratch, batch, count);
    return count;
  }
#endif
  const int n = CandidatePixels(setup, target.Width, scratch);
  if (setup.UseExact)
  {
    ScanScalar(setup.Exact, target, scratch, n, batch, count);
  }
  else
  {
    ScanScalar(setup, target, scratch, n, batch, count);
  }
  return count;
}
}
