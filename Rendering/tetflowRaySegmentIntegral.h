// The exact emission-absorption integral over one ray segment through a
// linear tetrahedron (Shirley-Tuchman step V, done per pixel instead of per
// thick vertex).
//
// Along a segment of length D the scalar is linear, so between two transfer
// function nodes the colour C and the attenuation tau are linear too.  With
// the emission C*tau of Max's model and u = s/D in [0,1]:
//
//   T(u)  = exp(-a u - (b - a) u^2 / 2),   a = tau_f D,  b = tau_b D
//   I     = int_0^D C tau T = C_f (1 - Psi) + C_b (Psi - zeta)
//   zeta  = T(1) = exp(-(a + b) / 2),      Psi = int_0^1 T(u) du
//
// (integrate -C dT by parts; Moreland and Angel 2004).  Psi has a closed form
// in erfcx (b > a) or in Dawson's integral D (b < a).  With k = (b - a)/2:
//
//   k > 0:  Psi = sqrt(pi)/(2 sqrt k) [erfcx(x0) - zeta erfcx(x0 + sqrt k)],
//           x0 = a/(2 sqrt k)
//   k < 0:  Psi = 1/sqrt(-k) [D(a/(2 sqrt(-k))) - zeta D(b/(2 sqrt(-k)))]
//
// For thin segments (a, b <= 0.1) the exponential itself is expanded, for
// moderate ones (<= 2) Psi is integrated by Gauss-Legendre to 1e-8.  The
// closed forms lose digits as k -> 0, where instead exp(-m u + k u(1-u))
// with m = (a + b)/2 is expanded to first order in k:
//
//   Psi = (1 - e^-m)/m + k J(m) + O(k^2/60),  J(m) = int_0^1 u(1-u) e^{-mu} du
//
// The transfer function's attenuation is opacity / ScalarOpacityUnitDistance,
// the convention of vtkUnstructuredGridLinearRayIntegrator.

#ifndef tetflowRaySegmentIntegral_h
#define tetflowRaySegmentIntegral_h

#include <cmath>
#include <cstdint>
#include <cstring>

namespace tetflow
{

/** exp(x) for x <= 0 to a relative 1e-8: x log2(e) = k + f with k an
 *  integer (rounded by the 1.5 * 2^52 trick: no call) and |f| <= 1/2,
 *  e^{f ln 2} by its Taylor series to the 7th power (remainder below 5e-9)
 *  evaluated in Estrin's scheme (a dependency chain of 4, not 14), and 2^k
 *  put straight into the exponent bits. */
inline double FastExp(double x)
{
  if (x < -700.0)
  {
    return 0.0;
  }
  constexpr double round = 6755399441055744.0;  // 1.5 * 2^52
  const double t = x * 1.4426950408889634;
  const double k = (t + round) - round;
  const double y = (t - k) * 0.6931471805599453;
  const double y2 = y * y, y4 = y2 * y2;
  const double p01 = 1.0 + y, p23 = 0.5 + y * (1.0 / 6), p45 = 1.0 / 24 + y * (1.0 / 120),
               p67 = 1.0 / 720 + y * (1.0 / 5040);
  const double p = (p01 + y2 * p23) + y4 * (p45 + y2 * p67);
  const int64_t bits = (static_cast<int64_t>(k) + 1023) << 52;
  double scale;
  std::memcpy(&scale, &bits, sizeof(scale));
  return p * scale;
}

/** Dawson's integral D(x) = exp(-x^2) int_0^x exp(t^2) dt, x >= 0: its
 *  Taylor series to x^11 below 0.2 (remainder < 1e-11), elsewhere Rybicki's
 *  sum D(x) = lim_{h->0} pi^-1/2 sum_{n odd} exp(-(x - nh)^2)/n with h = 0.2
 *  (discretization error ~exp(-(pi/2h)^2) = 1e-27) truncated after 16 terms
 *  (the next weight is exp(-6.2^2) = 2e-17). */
inline double Dawson(double x)
{
  if (x < 0.2)
  {
    const double x2 = x * x;
    return x *
      (1.0 + x2 * (-2.0 / 3 + x2 * (4.0 / 15 + x2 * (-8.0 / 105 + x2 * (16.0 / 945 + x2 * (-32.0 / 10395))))));
  }
  constexpr double h = 0.2;
  constexpr int terms = 16;
  struct Weights
  {
    double c[terms];
    Weights()
    {
      for (int i = 0; i < terms; ++i)
      {
        const double t = (2 * i + 1) * h;
        c[i] = std::exp(-t * t);
      }
    }
  };
  static const Weights w;
  const int n0 = 2 * static_cast<int>(0.5 * x / h + 0.5);
  const double xp = x - n0 * h;
  double e1 = std::exp(2.0 * xp * h);
  const double e2 = e1 * e1;
  double d1 = n0 + 1.0;
  double d2 = d1 - 2.0;
  double sum = 0.0;
  for (int i = 0; i < terms; ++i)
  {
    sum += w.c[i] * (e1 / d1 + 1.0 / (d2 * e1));
    d1 += 2.0;
    d2 -= 2.0;
    e1 *= e2;
  }
  return 0.5641895835477563 * std::exp(-xp * xp) * sum;
}

/** Scaled complementary error function erfcx(x) = exp(x^2) erfc(x), x >= 0. */
inline double Erfcx(double x)
{
  if (x < 25.0)
  {
    return std::exp(x * x) * std::erfc(x);
  }
  const double ix2 = 1.0 / (x * x);
  return 0.5641895835477563 / x * (1.0 - 0.5 * ix2 * (1.0 - 1.5 * ix2 * (1.0 - 2.5 * ix2)));
}

/** Mean transmittance Psi over a segment with optical depths a (front
 *  density times length) and b (back), see the comment above. */
/** Psi of a thin segment (a, b <= 0.1): sum_n (-1)^n/n! int_0^1 g^n with
 *  g = a u + k u^2, k = (b - a)/2, to n = 5 (remainder below 0.1^6/720). */
inline double ThinMeanTransmittance(double a, double b)
{
  const double k = 0.5 * (b - a);
  // (Multiplications by constant reciprocals: divisions are far slower.)
  const double a2 = a * a, k2 = k * k;
  const double g1 = a * 0.5 + k * (1.0 / 3);
  const double g2 = a2 * (1.0 / 3) + a * k * 0.5 + k2 * 0.2;
  const double g3 = a2 * a * 0.25 + a2 * k * 0.6 + a * k2 * 0.5 + k2 * k * (1.0 / 7);
  const double g4 = a2 * a2 * 0.2 + a2 * a * k * (2.0 / 3) + a2 * k2 * (6.0 / 7) + a * k2 * k * 0.5 +
    k2 * k2 * (1.0 / 9);
  const double g5 = a2 * a2 * a * (1.0 / 6) + a2 * a2 * k * (5.0 / 7) + a2 * a * k2 * 1.25 +
    a2 * k2 * k * (10.0 / 9) + a * k2 * k2 * 0.5 + k2 * k2 * k * (1.0 / 11);
  return 1.0 - g1 + g2 * 0.5 - g3 * (1.0 / 6) + g4 * (1.0 / 24) - g5 * (1.0 / 120);
}

inline double MeanTransmittance(double a, double b, double zeta)
{
  const double k = 0.5 * (b - a);
  const double m = 0.5 * (a + b);
  if (a <= 0.1 && b <= 0.1)
  {
    return ThinMeanTransmittance(a, b);
  }
  if (a <= 2.0 && b <= 2.0)
  {
    // Moderate depths: 6-point Gauss-Legendre.  The integrand is entire and
    // its 12th derivative is at most (a + |b - a|)^12 <= 4^12, so the error
    // is below 2e-16 * 4^12 = 3e-9.
    static const double x[3] = { 0.2386191860831969, 0.6612093864662645, 0.9324695142031521 };
    static const double w[3] = { 0.4679139345726910, 0.3607615730481386, 0.1713244923791704 };
    double sum = 0.0;
    for (int i = 0; i < 3; ++i)
    {
      const double u0 = 0.5 * (1.0 - x[i]), u1 = 0.5 * (1.0 + x[i]);
      sum += w[i] * (FastExp(-u0 * (a + k * u0)) + FastExp(-u1 * (a + k * u1)));
    }
    return 0.5 * sum;
  }
  if (std::fabs(k) <= 1e-3)
  {
    double psi0, j;
    if (m < 1e-2)
    {
      psi0 = 1.0 - m * (0.5 - m * (1.0 / 6.0 - m / 24.0));
      j = 1.0 / 6.0 - m * (1.0 / 12.0 - m * (1.0 / 40.0 - m / 180.0));
    }
    else
    {
      psi0 = -std::expm1(-m) / m;
      j = (m - 2.0 + (m + 2.0) * zeta) / (m * m * m);
    }
    return psi0 + k * j;
  }
  if (k > 0.0)
  {
    const double sk = std::sqrt(k);
    const double x0 = 0.5 * a / sk;
    return 0.886226925452758 / sk * (Erfcx(x0) - zeta * Erfcx(x0 + sk));
  }
  const double sk = std::sqrt(-k);
  return (Dawson(0.5 * a / sk) - zeta * Dawson(0.5 * b / sk)) / sk;
}

/** Premultiplied colour and opacity of one linear piece, composited
 *  front-to-back under the accumulator rgba. */
inline void IntegrateLinearPiece(double length, const float front[4], const float back[4],
  double rgba[4])
{
  const double a = front[3] * length;
  const double b = back[3] * length;
  if (a <= 0.0 && b <= 0.0)
  {
    return;
  }
  const double zeta = FastExp(-0.5 * (a + b));
  const double psi = MeanTransmittance(a, b, zeta);
  const double wf = 1.0 - psi;
  const double wb = psi - zeta;
  const double remaining = 1.0 - rgba[3];
  rgba[0] += remaining * (front[0] * wf + back[0] * wb);
  rgba[1] += remaining * (front[1] * wf + back[1] * wb);
  rgba[2] += remaining * (front[2] * wf + back[2] * wb);
  rgba[3] += remaining * (1.0 - zeta);
}

}

#endif
