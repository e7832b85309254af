// The fragment batch (step VI in batches: tetflowFragmentBatch.cxx) against
// the double-precision segment integral it must reproduce
// (TransferFunction::IntegrateSegment, itself checked against quadrature
// in TestTransferFunction): random fragments over and beyond the scalar
// range, transparent to opaque, crossing no node or dozens, both ways, in
// batches of every remainder modulo eight, and pairs composited front to
// back on one pixel.  On a processor with AVX2 this checks the float
// kernels (thin series, Gauss-Legendre, the walk over the nodes); without
// (or with TETFLOW_NO_SIMD=1) the batch runs the reference itself, so the
// test reports itself skipped (exit code 77) rather than passed.
#include "tetflowFragmentBatch.h"
#include "tetflowSIMD.h"
#include "tetflowTransferFunction.h"

#include <vtkColorTransferFunction.h>
#include <vtkNew.h>
#include <vtkPiecewiseFunction.h>
#include <vtkVolumeProperty.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <random>
#include <vector>

namespace
{
struct Case
{
  const char* Name;
  vtkNew<vtkVolumeProperty> Property;
};

// ParaView's Cool to Warm (diverging: refined into 100 nodes) with an
// opacity ramp, as the command line's default.
void CoolToWarm(vtkVolumeProperty* p, double lo, double hi, double unit)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->SetColorSpaceToDiverging();
  ctf->AddRGBPoint(lo, 0.231373, 0.298039, 0.752941);
  ctf->AddRGBPoint(0.5 * (lo + hi), 0.865003, 0.865003, 0.865003);
  ctf->AddRGBPoint(hi, 0.705882, 0.0156863, 0.14902);
  vtkNew<vtkPiecewiseFunction> otf;
  otf->AddPoint(lo, 0.0);
  otf->AddPoint(hi, 1.0);
  p->SetColor(ctf);
  p->SetScalarOpacity(otf);
  p->SetScalarOpacityUnitDistance(unit);
}

// Linear in RGB with a narrow opacity spike: few nodes, thick pieces.
void Spike(vtkVolumeProperty* p, double lo, double hi, double unit)
{
  vtkNew<vtkColorTransferFunction> ctf;
  ctf->AddRGBPoint(lo, 0.0, 0.2, 1.0);
  ctf->AddRGBPoint(hi, 1.0, 0.8, 0.0);
  vtkNew<vtkPiecewiseFunction> otf;
  const double w = hi - lo;
  otf->AddPoint(lo, 0.0);
  otf->AddPoint(lo + 0.40 * w, 0.02);
  otf->AddPoint(lo + 0.45 * w, 1.0);
  otf->AddPoint(lo + 0.47 * w, 0.0);
  otf->AddPoint(hi, 0.3);
  p->SetColor(ctf);
  p->SetScalarOpacity(otf);
  p->SetScalarOpacityUnitDistance(unit);
}
}

int main()
{
  const double lo = -3.0, hi = 7.0, unit = 0.5;
  Case cases[2] = { { "Cool to Warm, opacity ramp" }, { "RGB, opacity spike" } };
  CoolToWarm(cases[0].Property, lo, hi, unit);
  Spike(cases[1].Property, lo, hi, unit);
  if (!tetflow::UsesAVX2())
  {
    std::printf("skipped: no AVX2 kernels in this process (the scalar path is the reference itself)\n");
    return 77;
  }
  std::printf("kernels: AVX2 (float)\n");
  std::mt19937 rng(1216);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  // The float kernels keep the nodes' scalars in float: a scalar within
  // half an ulp of a node (6e-8 relative) may fall on its other side, an
  // attenuation error of the slope there times that (spike: 10 per unit
  // scalar, ~1e-6 of optical depth over the longest fragments); elsewhere
  // the float arithmetic's own error is below 3e-7.
  const double bound = 2e-6;
  int failures = 0;
  auto batch = std::make_unique<tetflow::FragmentBatch>();
  for (Case& c : cases)
  {
    tetflow::TransferFunction tf;
    const double range[2] = { lo, hi };
    tf.Build(c.Property, range);
    const std::vector<double>& nodes = tf.X;
    double worst = 0.0;
    long fragments = 0;
    for (int round = 0; round < 400; ++round)
    {
      // Every remainder modulo eight, up to a full batch; in the second
      // half of the rounds each fragment shares its pixel with the next.
      const int n = round < 16 ? round + 1 : 1 + static_cast<int>(uniform(rng) * tetflow::FragmentBatch::Capacity);
      const bool pairs = round >= 200;
      std::vector<float> image(4 * static_cast<size_t>(n), 0.0f);
      std::vector<double> expected(4 * static_cast<size_t>(n), 0.0);
      batch->Count = 0;
      batch->SawOpaque = false;
      for (int k = 0; k < n; ++k)
      {
        auto scalar = [&]() -> double {
          const double u = uniform(rng);
          if (u < 0.1)
          {
            return nodes[static_cast<size_t>(uniform(rng) * nodes.size()) % nodes.size()];  // on a node
          }
          return lo - 0.1 * (hi - lo) + 1.2 * (hi - lo) * uniform(rng);
        };
        const float front = static_cast<float>(scalar());
        float back;
        const double kind = uniform(rng);
        if (kind < 0.1)
        {
          back = front;
        }
        else if (kind < 0.6)
        {
          back = static_cast<float>(front + (uniform(rng) - 0.5) * 0.02 * (hi - lo));  // near: 0-2 nodes
        }
        else
        {
          back = static_cast<float>(scalar());
        }
        // Lengths from 1e-5 to 10 unit distances: optical depths from
        // 1e-7 to beyond 10.
        const float length = static_cast<float>(unit * std::pow(10.0, -5.0 + 6.0 * uniform(rng)));
        const int pixel = pairs ? k / 2 : k;
        batch->Add(pixel, front, back, length);
        double* e = &expected[4 * static_cast<size_t>(pixel)];
        double own[4] = { 0.0, 0.0, 0.0, 0.0 };
        tf.IntegrateSegment(front, back, length, own);
        const double remaining = 1.0 - e[3];
        for (int ch = 0; ch < 4; ++ch)
        {
          e[ch] += remaining * own[ch];
        }
        e[3] = std::min(1.0, e[3]);
      }
      fragments += n;
      batch->Flush(tf, image.data());
      if (batch->Count != 0)
      {
        std::printf("FAILED: the batch is not empty after a flush\n");
        ++failures;
      }
      for (size_t i = 0; i < image.size(); ++i)
      {
        worst = std::max(worst, std::fabs(image[i] - expected[i]));
      }
    }
    const bool ok = worst <= bound;
    std::printf("%s: %s: %ld fragments, %zu nodes, worst |float - double| %.3g (bound %.3g)\n", ok ? "ok" : "FAILED",
      c.Name, fragments, nodes.size(), worst, bound);
    failures += ok ? 0 : 1;
  }

  // Opaque pixels take nothing more, so a pixel's value does not depend on
  // where the batches were flushed, nor on whether scan conversion already
  // knew a pixel opaque and left its fragments out: thick fragments on a
  // few pixels, all composited with flushes every k fragments, against a
  // flush after each and the fragments on opaque pixels not added at all.
  {
    tetflow::TransferFunction tf;
    const double range[2] = { lo, hi };
    tf.Build(cases[0].Property, range);
    const int pixels = 4, count = 400;
    std::vector<float> front(count), back(count), length(count);
    for (int k = 0; k < count; ++k)
    {
      front[k] = static_cast<float>(lo + (hi - lo) * uniform(rng));
      back[k] = static_cast<float>(lo + (hi - lo) * uniform(rng));
      length[k] = static_cast<float>(0.05 + 0.3 * uniform(rng));
    }
    auto composite = [&](int every, bool skipOpaque) {
      std::vector<float> image(4 * pixels, 0.0f);
      std::unique_ptr<tetflow::FragmentBatch> batch(new tetflow::FragmentBatch);
      for (int k = 0; k < count; ++k)
      {
        if (!(skipOpaque && image[4 * (k % pixels) + 3] >= tetflow::FragmentBatch::Opaque))
        {
          batch->Add(k % pixels, front[k], back[k], length[k]);
        }
        if ((k + 1) % every == 0 || batch->Full())
        {
          batch->Flush(tf, image.data());
        }
      }
      batch->Flush(tf, image.data());
      return image;
    };
    const std::vector<float> skipped = composite(1, true);
    bool same = true, opaque = false;
    for (const int every : { count, 7, 64 })
    {
      same = same && composite(every, false) == skipped;
    }
    for (int p = 0; p < pixels; ++p)
    {
      opaque = opaque || skipped[4 * p + 3] >= tetflow::FragmentBatch::Opaque;
    }
    const bool ok = same && opaque;
    std::printf("%s: opaque pixels take nothing more: the same bits whatever the flushes and skips (%s)\n",
      ok ? "ok" : "FAILED", opaque ? "pixels reached opacity" : "no pixel became opaque: nothing checked");
    failures += ok ? 0 : 1;
  }
  return failures ? 1 : 0;
}
