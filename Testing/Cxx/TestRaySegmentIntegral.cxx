// The ray-segment kernels against independent numerics: the mean
// transmittance Psi (closed forms in erfcx and Dawson's integral, and the
// small-k expansion) against adaptive Simpson quadrature of its definition,
// and FastExp against std::exp.
#include "tetflowRaySegmentIntegral.h"

#include <cmath>
#include <cstdio>
#include <functional>

namespace
{
double Simpson(const std::function<double(double)>& f, double a, double b, double fa, double fm,
  double fb, double whole, double tol, int depth)
{
  const double m = 0.5 * (a + b), lm = 0.5 * (a + m), rm = 0.5 * (m + b);
  const double flm = f(lm), frm = f(rm);
  const double left = (m - a) / 6 * (fa + 4 * flm + fm), right = (b - m) / 6 * (fm + 4 * frm + fb);
  if (depth <= 0 || std::fabs(left + right - whole) <= 15 * tol)
  {
    return left + right + (left + right - whole) / 15;
  }
  return Simpson(f, a, m, fa, flm, fm, left, tol / 2, depth - 1) +
    Simpson(f, m, b, fm, frm, fb, right, tol / 2, depth - 1);
}

double Integrate(const std::function<double(double)>& f, double a, double b)
{
  const double fa = f(a), fb = f(b), fm = f(0.5 * (a + b));
  return Simpson(f, a, b, fa, fm, fb, (b - a) / 6 * (fa + 4 * fm + fb), 1e-13, 50);
}

int failures = 0;
void Expect(bool ok, const char* what, double value, double bound)
{
  std::printf("%s: %s (%.3g, bound %.3g)\n", ok ? "ok" : "FAILED", what, value, bound);
  failures += ok ? 0 : 1;
}
}

int main()
{
  // Optical depths from transparent to opaque, including a == b and the
  // neighbourhood of the small-k switch (|b - a| = 2e-3).
  const double depths[] = { 0.0, 1e-6, 1e-3, 0.0149, 0.05, 0.0999, 0.1001, 0.3, 0.999, 1.0, 1.001, 1.999, 2.0, 2.001, 5.0, 20.0,
    80.0, 400.0 };
  double worstClosed = 0.0;
  for (double a : depths)
  {
    for (double b : depths)
    {
      for (double db : { 0.0, 1.9e-3, 2.1e-3, -1.9e-3, -2.1e-3 })
      {
        const double bb = b + db;
        if (bb < 0.0)
        {
          continue;
        }
        auto T = [&](double u) { return std::exp(-a * u - (bb - a) * u * u / 2); };
        const double exact = Integrate(T, 0.0, 1.0);
        const double zeta = std::exp(-0.5 * (a + bb));
        const double closed = tetflow::MeanTransmittance(a, bb, zeta);
        worstClosed = std::max(worstClosed, std::fabs(closed - exact));
      }
    }
  }
  // (Seen: 6.6e-9.  The Gauss-Legendre rule's error is below 3e-9 on its
  // range and FastExp's 1e-8 relative on values <= 1.)
  Expect(worstClosed <= 2e-8, "closed-form Psi = quadrature", worstClosed, 2e-8);

  double worstExp = 0.0;
  for (double x = -745.0; x <= 0.0; x += 0.0137)
  {
    const double e = std::exp(x);
    if (e > 1e-300)
    {
      worstExp = std::max(worstExp, std::fabs(tetflow::FastExp(x) - e) / e);
    }
  }
  Expect(worstExp <= 1e-8, "FastExp relative error", worstExp, 1e-8);
  return failures ? 1 : 0;
}
