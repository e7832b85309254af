// The piecewise-linear transfer function (tetflowTransferFunction.cxx)
// against VTK's own functions, where VTK's interpolation is not linear in
// RGB (diverging, Lab, HSV colour spaces; midpoint and sharpness on the
// colour and opacity nodes):
//  - every node of VTK's functions is a node of ours, with VTK's value, and
//    so is every shaped interval's midpoint (where its curve has a kink);
//  - between nodes, ours is within 1e-4 of VTK's at 400,001 points of the
//    range (colour absolutely, attenuation relative to its size), plus
//    1e-6: the nodes are placed on a grid of 4096 steps per interval and
//    the tolerance is checked at its points, between which the chord's
//    error can grow by at most h^2 max|f''| / 8 (h a 4096th of the
//    interval, f'' of order 1 over the interval squared: below 1e-8), and
//    the values are floats (6e-8);
//  - no refined node is redundant: the chord from the node before it to
//    the node after it is beyond the tolerance somewhere, so the greedy
//    placement spends no node the bound does not need (each node costs the
//    fragments that cross it a step of the integral's walk);
//  - the segment integral built on it (IntegrateSegment: colour and
//    attenuation linear between nodes, the scalar linear along the
//    segment, integrated exactly piece by piece) against a quadrature of
//    the emission-absorption integral's definition, on random segments.
#include "tetflowTransferFunction.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <vector>

namespace
{
constexpr double Tolerance = 1e-4;
constexpr double Slack = 1e-6;

// VTK's colour and attenuation at n >= 2 points evenly from s0 to s1, 4
// each (through VTK's table functions: a CIEDE2000 map builds its path
// once a call).
std::vector<double> Reference(vtkVolumeProperty* p, double s0, double s1, int n)
{
  std::vector<double> rgb(3 * n), opacity(n), out(4 * n);
  p->GetRGBTransferFunction(0)->GetTable(s0, s1, n, rgb.data());
  p->GetScalarOpacity(0)->GetTable(s0, s1, n, opacity.data());
  for (int k = 0; k < n; ++k)
  {
    std::copy(&rgb[3 * k], &rgb[3 * k] + 3, &out[4 * k]);
    out[4 * k + 3] = std::max(0.0, opacity[k]) / p->GetScalarOpacityUnitDistance(0);
  }
  return out;
}

// The error of a straight line from (a, value va) to (b, value vb) against
// VTK's values ref at the points xs strictly between a and b, in the
// tolerance's measure (colour absolutely, attenuation relative to the
// largest of the three sizes).
double ChordError(const std::vector<double>& xs, const std::vector<double>& ref, double a, const float* va,
  double b, const float* vb, double* where = nullptr)
{
  double worst = 0.0;
  for (size_t k = std::upper_bound(xs.begin(), xs.end(), a) - xs.begin(); k < xs.size() && xs[k] < b; ++k)
  {
    const double w = (xs[k] - a) / (b - a);
    const double* r = &ref[4 * k];
    const double scale = std::max({ 1e-30, std::fabs(r[3]), std::fabs(double(va[3])), std::fabs(double(vb[3])) });
    for (int c = 0; c < 4; ++c)
    {
      const double line = va[c] + w * (vb[c] - va[c]);
      const double e = std::fabs(line - r[c]) / (c == 3 ? scale : 1.0);
      if (e > worst && where)
      {
        *where = xs[k];
      }
      worst = std::max(worst, e);
    }
  }
  return worst;
}

// The function's value at s in double, between its (float) node values.
void ValueInDouble(const tetflow::TransferFunction& tf, double s, double v[4])
{
  const int n = static_cast<int>(tf.X.size());
  const int i = tf.Interval(s);
  if (i < 0 || i >= n - 1)
  {
    std::copy(&tf.RGBT[4 * (i < 0 ? 0 : n - 1)], &tf.RGBT[4 * (i < 0 ? 0 : n - 1)] + 4, v);
    return;
  }
  const double w = (s - tf.X[i]) / (tf.X[i + 1] - tf.X[i]);
  for (int c = 0; c < 4; ++c)
  {
    v[c] = tf.RGBT[4 * i + c] + w * (double(tf.RGBT[4 * i + 4 + c]) - tf.RGBT[4 * i + c]);
  }
}

// The segment's colour and opacity from the definition, C = int c tau T
// and alpha = 1 - T(length), T the transmittance from the front: the
// midpoint rule on `steps` steps, each step's own attenuation exact
// (c (1 - e^-d) T), so that it converges as h^2 where the function is
// smooth and as h at each node crossed.
void QuadratureOfSegment(const tetflow::TransferFunction& tf, double sf, double sb, double length, int steps,
  double out[4])
{
  double depth = 0.0;
  out[0] = out[1] = out[2] = 0.0;
  for (int k = 0; k < steps; ++k)
  {
    double v[4];
    ValueInDouble(tf, sf + (sb - sf) * (k + 0.5) / steps, v);
    const double d = v[3] * length / steps, weight = -std::expm1(-d) * std::exp(-depth);
    for (int c = 0; c < 3; ++c)
    {
      out[c] += v[c] * weight;
    }
    depth += d;
  }
  out[3] = -std::expm1(-depth);
}

struct Case
{
  const char* Name;
  vtkNew<vtkVolumeProperty> Property;
};

void Build(vtkVolumeProperty* p, int colorSpace, bool shaped, double lo, double hi)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->SetColorSpace(colorSpace);
  const double mid = lo + 0.4 * (hi - lo);
  if (shaped)
  {
    ctf->AddRGBPoint(lo, 0.1, 0.2, 0.9, 0.3, 0.4);
    ctf->AddRGBPoint(mid, 0.9, 0.9, 0.2, 0.6, 0.2);
  }
  else
  {
    ctf->AddRGBPoint(lo, 0.231373, 0.298039, 0.752941);
    ctf->AddRGBPoint(mid, 0.865003, 0.865003, 0.865003);
  }
  ctf->AddRGBPoint(hi, 0.705882, 0.0156863, 0.14902);
  vtkNew<vtkPiecewiseFunction> otf;
  otf->AddPoint(lo, 0.0);
  if (shaped)
  {
    otf->AddPoint(lo + 0.7 * (hi - lo), 0.6, 0.35, 0.3);
  }
  otf->AddPoint(hi, 1.0);
  p->SetColor(ctf);
  p->SetScalarOpacity(otf);
  p->SetScalarOpacityUnitDistance(0.5);
}
}

int main()
{
  const double lo = -3.0, hi = 7.0;
  // (Not CIEDE2000: VTK 9.1's values of such a map depend on the table it
  // is sampled into, by up to 0.02 between one table over the range and
  // one per interval, so it has no one function to be within 1e-4 of.)
  Case cases[4] = { { "diverging (Cool to Warm)" }, { "Lab" }, { "HSV" }, { "RGB, midpoint and sharpness" } };
  Build(cases[0].Property, VTK_CTF_DIVERGING, false, lo, hi);
  Build(cases[1].Property, VTK_CTF_LAB, false, lo, hi);
  Build(cases[2].Property, VTK_CTF_HSV, false, lo, hi);
  Build(cases[3].Property, VTK_CTF_RGB, true, lo, hi);
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  int failures = 0;
  for (Case& c : cases)
  {
    vtkVolumeProperty* p = c.Property;
    tetflow::TransferFunction tf;
    const double range[2] = { lo, hi };
    tf.Build(p, range);
    const size_t n = tf.X.size();

    // VTK's nodes are ours, with VTK's values; so are the midpoints where
    // a midpoint or sharpness shapes the curve (its halves meet there with
    // a kink).
    std::set<double> vtkNodes;
    double node[6], next[6];
    // size nodes, node i read by get(i, values), its (midpoint, sharpness)
    // at values[shape].
    auto addNodes = [&](int size, auto&& get, int shape) {
      for (int i = 0; i < size; ++i)
      {
        get(i, node);
        vtkNodes.insert(node[0]);
        if (i + 1 < size && (node[shape] != 0.5 || node[shape + 1] != 0.0))
        {
          get(i + 1, next);
          vtkNodes.insert(node[0] + node[shape] * (next[0] - node[0]));
        }
      }
    };
    vtkColorTransferFunction* ctf = p->GetRGBTransferFunction(0);
    vtkPiecewiseFunction* otf = p->GetScalarOpacity(0);
    addNodes(ctf->GetSize(), [&](int i, double* v) { ctf->GetNodeValue(i, v); }, 4);
    addNodes(otf->GetSize(), [&](int i, double* v) { otf->GetNodeValue(i, v); }, 2);
    bool nodesKept = true;
    double nodeError = 0.0;
    for (const double x : vtkNodes)
    {
      const auto at = std::find(tf.X.begin(), tf.X.end(), x);
      nodesKept = nodesKept && at != tf.X.end();
      if (at != tf.X.end())
      {
        const std::vector<double> ref = Reference(p, x, x, 2);
        const size_t k = at - tf.X.begin();
        for (int ch = 0; ch < 4; ++ch)
        {
          nodeError = std::max(nodeError, std::fabs(tf.RGBT[4 * k + ch] - ref[ch]) / std::max(1.0, std::fabs(ref[ch])));
        }
      }
    }

    // Within the tolerance everywhere (VTK's values at 400,001 points); each
    // refined node needed.
    const int samples = 400000;
    std::vector<double> xs(samples + 1);
    for (int k = 0; k <= samples; ++k)
    {
      xs[k] = lo + (hi - lo) * k / samples;
    }
    const std::vector<double> ref = Reference(p, lo, hi, samples + 1);
    double worst = 0.0, worstAt = lo;
    int redundant = 0;
    for (size_t j = 0; j + 1 < n; ++j)
    {
      double at = lo;
      const double e = ChordError(xs, ref, tf.X[j], &tf.RGBT[4 * j], tf.X[j + 1], &tf.RGBT[4 * j + 4], &at);
      if (e > worst)
      {
        worst = e;
        worstAt = at;
      }
      if (j > 0 && !vtkNodes.count(tf.X[j]) &&
        ChordError(xs, ref, tf.X[j - 1], &tf.RGBT[4 * j - 4], tf.X[j + 1], &tf.RGBT[4 * j + 4]) <= Tolerance)
      {
        ++redundant;
      }
    }
    // The segment integral: random segments within and beyond the range
    // (constant there), crossing no node to all of them, both ways, of
    // optical depth up to ~40; and constant-scalar ones.  The quadrature
    // has converged (50,000 steps give the same worst error to two digits);
    // what remains is IntegrateSegment's: its closed forms within 1e-8
    // (TestRaySegmentIntegral), its values in float (the back value on the
    // front's line when no node is crossed: ~6e-8 relative).  Seen: 3e-8.
    std::mt19937 rng(1217);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    double segmentError = 0.0;
    for (int k = 0; k < 120; ++k)
    {
      const double sf = lo - 1.0 + (hi - lo + 2.0) * uniform(rng);
      const double sb = k % 10 == 0 ? sf : (k % 3 == 0 ? sf + 0.05 * (uniform(rng) - 0.5) : lo - 1.0 + (hi - lo + 2.0) * uniform(rng));
      const double length = k % 4 == 0 ? 0.01 * uniform(rng) : 20.0 * uniform(rng);
      double got[4] = { 0, 0, 0, 0 }, want[4];
      tf.IntegrateSegment(sf, sb, length, got);
      QuadratureOfSegment(tf, sf, sb, length, 200000, want);
      for (int ch = 0; ch < 4; ++ch)
      {
        segmentError = std::max(segmentError, std::fabs(got[ch] - want[ch]));
      }
    }
    const double segmentBound = 1e-7;
    const bool ok = nodesKept && nodeError <= 1e-6 && worst <= Tolerance + Slack && redundant == 0 &&
      segmentError <= segmentBound;
    std::printf("%-30s segment integral = quadrature within %.2g (bound %.2g)\n", c.Name, segmentError, segmentBound);
    std::printf("%-30s %4zu nodes  worst error %.3g at %.6g (bound %.3g)  VTK's nodes %s (value error %.2g)  "
                "redundant nodes %d  %s\n",
      c.Name, n, worst, worstAt, Tolerance + Slack, nodesKept ? "kept" : "MISSING", nodeError, redundant, ok ? "ok" : "FAILED");
    failures += ok ? 0 : 1;
  }
  return failures == 0 ? 0 : 1;
}
