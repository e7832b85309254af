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
// Both lose digits as k -> 0, where instead exp(-m u + k u(1-u)) with
// m = (a + b)/2 is expanded to first order in k:
//
//   Psi = (1 - e^-m)/m + k J(m) + O(k^2/60),  J(m) = int_0^1 u(1-u) e^{-mu} du
//
// The transfer function's attenuation is opacity / ScalarOpacityUnitDistance,
// the convention of vtkUnstructuredGridLinearRayIntegrator.

#ifndef tetflowRaySegmentIntegral_h
#define tetflowRaySegmentIntegral_h

#include <cmath>
#include <vector>

namespace tetflow
{

/** Dawson's integral D(x) = exp(-x^2) int_0^x exp(t^2) dt, x >= 0, by
 *  Rybicki's exponentially convergent sum (absolute error below 2e-7). */
inline double Dawson(double x)
{
  if (x < 0.2)
  {
    const double x2 = x * x;
    return x * (1.0 - (2.0 / 3.0) * x2 * (1.0 - 0.4 * x2 * (1.0 - (2.0 / 7.0) * x2)));
  }
  constexpr double h = 0.4;
  // c_i = exp(-((2i - 1) h)^2)
  static const double c[6] = { std::exp(-0.16), std::exp(-1.44), std::exp(-4.0), std::exp(-7.84),
    std::exp(-12.96), std::exp(-19.36) };
  const int n0 = 2 * static_cast<int>(0.5 * x / h + 0.5);
  const double xp = x - n0 * h;
  double e1 = std::exp(2.0 * xp * h);
  const double e2 = e1 * e1;
  double d1 = n0 + 1.0;
  double d2 = d1 - 2.0;
  double sum = 0.0;
  for (int i = 0; i < 6; ++i)
  {
    sum += c[i] * (e1 / d1 + 1.0 / (d2 * e1));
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
inline double MeanTransmittance(double a, double b, double zeta)
{
  const double k = 0.5 * (b - a);
  const double m = 0.5 * (a + b);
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

/** Psi tabulated for speed: bilinear in (a/(1+a), b/(1+b)) on a 1025^2
 *  grid of exact values; absolute error below 2e-6 (checked by the tests
 *  against MeanTransmittance). */
class MeanTransmittanceTable
{
public:
  static constexpr int N = 1024;
  static const MeanTransmittanceTable& Get()
  {
    static const MeanTransmittanceTable table;
    return table;
  }
  double operator()(double a, double b) const
  {
    const double u = a / (1.0 + a) * N, v = b / (1.0 + b) * N;
    int i = static_cast<int>(u), j = static_cast<int>(v);
    i = i < N ? i : N - 1;
    j = j < N ? j : N - 1;
    const double fu = u - i, fv = v - j;
    const float* row = &this->Values[static_cast<size_t>(i) * (N + 1) + j];
    const double p00 = row[0], p01 = row[1], p10 = row[N + 1], p11 = row[N + 2];
    return (1.0 - fu) * ((1.0 - fv) * p00 + fv * p01) + fu * ((1.0 - fv) * p10 + fv * p11);
  }

private:
  MeanTransmittanceTable()
    : Values(static_cast<size_t>(N + 1) * (N + 1))
  {
    for (int i = 0; i <= N; ++i)
    {
      for (int j = 0; j <= N; ++j)
      {
        // u = a/(1+a): a = u/(1-u); the last row and column are the limit a -> infinity.
        const double u = static_cast<double>(i) / N, v = static_cast<double>(j) / N;
        const double a = i == N ? 1e12 : u / (1.0 - u);
        const double b = j == N ? 1e12 : v / (1.0 - v);
        this->Values[static_cast<size_t>(i) * (N + 1) + j] =
          static_cast<float>(MeanTransmittance(a, b, std::exp(-0.5 * (a + b))));
      }
    }
  }
  std::vector<float> Values;
};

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
  const double zeta = std::exp(-0.5 * (a + b));
  const double psi = MeanTransmittanceTable::Get()(a, b);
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
