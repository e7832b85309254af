// Step V's set-up: a tetrahedron's four face planes and its scalar as
// functions of the pixel, in the form the scan conversion takes
// (tetflowScanConversion.h): relative to a rectangle's corner (x0, y0) and
// to TRef, the ray parameter of the centroid on the rectangle's middle ray.
//
// The arithmetic is written once, for a "lane" type R: double (one
// tetrahedron) or Lanes4 (four at once, AVX2).  Both do the same IEEE
// operations in the same order (the file that instantiates them is built
// without fused multiply-adds), so they give the same bits.

#ifndef tetflowScanSetup_h
#define tetflowScanSetup_h

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "tetflowSIMD.h"

namespace tetflow
{
// The view: pixel (i, j)'s ray is o(i, j) + t d(i, j), t in [0, 1] from the
// near to the far plane, both affine in (i, j), in model coordinates.
struct RayFrame
{
  double O[3][3];  // [axis][C, X, Y]
  double D[3][3];
  bool Parallel;
  /** Float error's reach (see ComputeScanPlanes): 2^-22 over the largest
   *  error in a segment's end tolerated, in model units. */
  double ExactScale;
};

// The lane operations of the double type.
inline bool Greater(double a, double b)
{
  return a > b;
}
inline double Select(bool mask, double a, double b)
{
  return mask ? a : b;
}
inline bool And(bool a, bool b)
{
  return a && b;
}
inline double Abs(double x)
{
  return std::abs(x);
}
/** std::max(a, b): b where a < b, else a (a NaN b is dropped). */
inline double Max(double a, double b)
{
  return a < b ? b : a;
}
/** std::min(a, b): b where b < a, else a. */
inline double Min(double a, double b)
{
  return b < a ? b : a;
}
inline bool Or(bool a, bool b)
{
  return a || b;
}
inline double Sqrt(double x)
{
  return std::sqrt(x);
}
inline bool IsFinite(double x)
{
  return std::abs(x) < std::numeric_limits<double>::infinity();
}
inline double RoundToFloat(double x)
{
  return static_cast<float>(x);
}
/** 2^-floor(log2 x), exact (no division), for finite x > 0; 1/x when x
 *  is denormal. */
inline double PowerOfTwoScale(double x)
{
  uint64_t bits;
  std::memcpy(&bits, &x, sizeof(bits));
  const uint64_t exponent = bits >> 52;
  if (exponent == 0 || exponent >= 2046)
  {
    return 1.0 / x;
  }
  bits = (2046 - exponent) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return scale;
}

#ifdef TETFLOW_AVX2_PATH
// Four doubles; as a mask, all bits set in the lanes where it holds.
struct Lanes4
{
  __m256d V;
  Lanes4() = default;
  TETFLOW_AVX2 explicit Lanes4(double x)
    : V(_mm256_set1_pd(x))
  {
  }
  TETFLOW_AVX2 Lanes4(__m256d v)
    : V(v)
  {
  }
};
TETFLOW_AVX2 inline Lanes4 operator+(Lanes4 a, Lanes4 b)
{
  return _mm256_add_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 operator-(Lanes4 a, Lanes4 b)
{
  return _mm256_sub_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 operator*(Lanes4 a, Lanes4 b)
{
  return _mm256_mul_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 operator/(Lanes4 a, Lanes4 b)
{
  return _mm256_div_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 operator-(Lanes4 a)
{
  return _mm256_xor_pd(a.V, _mm256_set1_pd(-0.0));
}
TETFLOW_AVX2 inline Lanes4 Greater(Lanes4 a, Lanes4 b)
{
  return _mm256_cmp_pd(a.V, b.V, _CMP_GT_OQ);
}
TETFLOW_AVX2 inline Lanes4 Select(Lanes4 mask, Lanes4 a, Lanes4 b)
{
  return _mm256_blendv_pd(b.V, a.V, mask.V);
}
TETFLOW_AVX2 inline Lanes4 And(Lanes4 a, Lanes4 b)
{
  return _mm256_and_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 Abs(Lanes4 x)
{
  return _mm256_andnot_pd(_mm256_set1_pd(-0.0), x.V);
}
// maxpd(x, y) is x > y ? x : y, y if either is NaN: with the operands
// swapped, exactly the double Max (and minpd the double Min), in one
// instruction instead of a compare and a blend.
TETFLOW_AVX2 inline Lanes4 Max(Lanes4 a, Lanes4 b)
{
  return _mm256_max_pd(b.V, a.V);
}
TETFLOW_AVX2 inline Lanes4 Min(Lanes4 a, Lanes4 b)
{
  return _mm256_min_pd(b.V, a.V);
}
TETFLOW_AVX2 inline Lanes4 Or(Lanes4 a, Lanes4 b)
{
  return _mm256_or_pd(a.V, b.V);
}
TETFLOW_AVX2 inline Lanes4 Sqrt(Lanes4 x)
{
  return _mm256_sqrt_pd(x.V);
}
TETFLOW_AVX2 inline Lanes4 IsFinite(Lanes4 x)
{
  return _mm256_cmp_pd(Abs(x).V, _mm256_set1_pd(std::numeric_limits<double>::infinity()), _CMP_LT_OQ);
}
TETFLOW_AVX2 inline Lanes4 RoundToFloat(Lanes4 x)
{
  return _mm256_cvtps_pd(_mm256_cvtpd_ps(x.V));
}
TETFLOW_AVX2 inline Lanes4 PowerOfTwoScale(Lanes4 x)
{
  const __m256i exponent = _mm256_srli_epi64(_mm256_castpd_si256(x.V), 52);
  const __m256i normal = _mm256_andnot_si256(_mm256_cmpeq_epi64(exponent, _mm256_setzero_si256()),
    _mm256_cmpgt_epi64(_mm256_set1_epi64x(2046), exponent));
  const __m256d power =
    _mm256_castsi256_pd(_mm256_slli_epi64(_mm256_sub_epi64(_mm256_set1_epi64x(2046), exponent), 52));
  return _mm256_blendv_pd(_mm256_div_pd(_mm256_set1_pd(1.0), x.V), power, _mm256_castsi256_pd(normal));
}
#endif

/** The plane of face (a, b, c), its normal n pointing away from the
 *  opposite vertex o, as the ray parameter t = num / den of its crossing
 *  with pixel (i, j)'s ray: num = n.(a - o(i, j)), den = n.d(i, j), each
 *  affine, {C, X, Y}. */
template <typename R>
TETFLOW_ALWAYS_INLINE void FacePlaneOf(
  const R* a, const R* b, const R* c, const R* o, const RayFrame& rf, R num[3], R den[3])
{
  const R ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const R ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  R n[3] = { ab[1] * ac[2] - ab[2] * ac[1], ab[2] * ac[0] - ab[0] * ac[2], ab[0] * ac[1] - ab[1] * ac[0] };
  const auto flip = Greater(n[0] * (o[0] - a[0]) + n[1] * (o[1] - a[1]) + n[2] * (o[2] - a[2]), R(0.0));
  for (int d = 0; d < 3; ++d)
  {
    n[d] = Select(flip, -n[d], n[d]);
  }
  num[0] = n[0] * (a[0] - R(rf.O[0][0])) + n[1] * (a[1] - R(rf.O[1][0])) + n[2] * (a[2] - R(rf.O[2][0]));
  for (int k = 1; k < 3; ++k)
  {
    num[k] = -(n[0] * R(rf.O[0][k]) + n[1] * R(rf.O[1][k]) + n[2] * R(rf.O[2][k]));
  }
  for (int k = 0; k < 3; ++k)
  {
    den[k] = n[0] * R(rf.D[0][k]) + n[1] * R(rf.D[1][k]) + n[2] * R(rf.D[2][k]);
  }
}

/** The scan conversion's planes and scalar of a tetrahedron (or of four). */
template <typename R>
struct ScanPlanes
{
  R Num[4][3], Den[4][3];  // per face, {C, X, Y} at pixel (x0 + di, y0 + dj)
  R S[3], T[3];
  R TRef;
  /** Where float is not enough for the faces' crossings (a mask). */
  decltype(Greater(R(0.0), R(0.0))) Exact;
};

/** p: the vertices; s0 and g: the scalar at p[0] and its gradient;
 *  (x0, y0) the rectangle's corner and (ic, jc) its middle.  Each face's
 *  (numerator, denominator) is scaled by a power of two to below 2 (t is
 *  their ratio).  Returns where the view arithmetic stayed finite and
 *  below 1e30 (absurd coordinates do not). */
template <typename R>
TETFLOW_ALWAYS_INLINE auto ComputeScanPlanes(const RayFrame& rf, const R p[4][3], R s0, const R g[3], R x0,
  R y0, R ic, R jc, ScanPlanes<R>& out)
{
  // t at the centroid, on the middle ray.
  R od(0.0), dd(0.0);
  for (int d = 0; d < 3; ++d)
  {
    const R c = R(0.25) * (p[0][d] + p[1][d] + p[2][d] + p[3][d]);
    const R o = R(rf.O[d][0]) + R(rf.O[d][1]) * ic + R(rf.O[d][2]) * jc;
    const R dir = R(rf.D[d][0]) + R(rf.D[d][1]) * ic + R(rf.D[d][2]) * jc;
    od = od + (c - o) * dir;
    dd = dd + dir * dir;
  }
  const R tref = od / dd;
  auto valid = IsFinite(tref);
  // The scan evaluates each face's t = num / den in float: num's terms
  // round to ~2^-24 of their sizes, so t is off by up to ~2^-22 M / |den|
  // (M: num's terms summed over the rectangle), M / |den| times the ray's
  // length in model units.  For most faces that is far below a pixel's
  // worth of anything; a face nearly edge-on to the rays (den near 0 in the
  // rectangle, or changing sign there) can shift a segment's end by a
  // visible part of it (seen as 2e-4 of opacity in held-out views).  Such
  // tetrahedra are scanned in double: Exact where any face's error could
  // exceed the frame's tolerance.
  const R w = (ic - x0) * R(2.0), h = (jc - y0) * R(2.0);
  const R reach = Sqrt(dd) * R(rf.ExactScale);
  auto exact = Greater(R(0.0), R(1.0));
  const R tr = RoundToFloat(tref);  // what the kernel subtracts from MinT and MaxT
  out.TRef = tr;
  for (int m = 0; m < 4; ++m)
  {
    R num[3], den[3];
    FacePlaneOf(p[(m + 1) % 4], p[(m + 2) % 4], p[(m + 3) % 4], p[m], rf, num, den);
    const R den0 = (den[0] + den[2] * y0) + den[1] * x0;
    const R num0 = (num[0] + num[2] * y0) + num[1] * x0;
    const R f[6] = { num0 - tr * den0, num[1] - tr * den[1], num[2] - tr * den[2], den0, den[1], den[2] };
    R largest(0.0);
    for (const R& c : f)
    {
      largest = Max(largest, Abs(c));
    }
    valid = And(valid, And(Greater(largest, R(0.0)), IsFinite(largest)));
    const R d10 = f[3] + f[4] * w, d01 = f[3] + f[5] * h, d11 = d10 + f[5] * h;
    const R dlo = Min(Min(f[3], d10), Min(d01, d11)), dhi = Max(Max(f[3], d10), Max(d01, d11));
    const R dmin = Select(Greater(dlo, R(0.0)), dlo, Select(Greater(R(0.0), dhi), -dhi, R(0.0)));
    const R terms = (Abs(f[0]) + Abs(f[1]) * w) + Abs(f[2]) * h;
    exact = Or(exact, Greater(terms * reach, dmin));
    const R scale = PowerOfTwoScale(Select(valid, largest, R(1.0)));
    for (int c = 0; c < 3; ++c)
    {
      out.Num[m][c] = f[c] * scale;
      out.Den[m][c] = f[c + 3] * scale;
    }
  }
  // The scalar along the ray: s0 + g.(o + t d - p0).
  const R sC = s0 + g[0] * (R(rf.O[0][0]) - p[0][0]) + g[1] * (R(rf.O[1][0]) - p[0][1]) +
    g[2] * (R(rf.O[2][0]) - p[0][2]);
  const R sX = g[0] * R(rf.O[0][1]) + g[1] * R(rf.O[1][1]) + g[2] * R(rf.O[2][1]);
  const R sY = g[0] * R(rf.O[0][2]) + g[1] * R(rf.O[1][2]) + g[2] * R(rf.O[2][2]);
  const R tC = g[0] * R(rf.D[0][0]) + g[1] * R(rf.D[1][0]) + g[2] * R(rf.D[2][0]);
  const R tX = g[0] * R(rf.D[0][1]) + g[1] * R(rf.D[1][1]) + g[2] * R(rf.D[2][1]);
  const R tY = g[0] * R(rf.D[0][2]) + g[1] * R(rf.D[1][2]) + g[2] * R(rf.D[2][2]);
  const R t0 = (tC + tY * y0) + tX * x0;
  const R s[6] = { ((sC + sY * y0) + sX * x0) + tr * t0, sX + tr * tX, sY + tr * tY, t0, tX, tY };
  for (int c = 0; c < 3; ++c)
  {
    valid = And(valid, And(Greater(R(1e30), Abs(s[c])), Greater(R(1e30), Abs(s[c + 3]))));
    out.S[c] = s[c];
    out.T[c] = s[c + 3];
  }
  out.Exact = exact;
  return valid;
}
}

#endif
