#include "tetflowTransferFunction.h"
#include "tetflowRaySegmentIntegral.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <set>

namespace tetflow
{
namespace
{
struct Sampler
{
  vtkColorTransferFunction* Color = nullptr;
  vtkPiecewiseFunction* Gray = nullptr;
  vtkPiecewiseFunction* Opacity = nullptr;
  double UnitDistance = 1.0;
  void operator()(double s, float out[4]) const
  {
    double rgb[3] = { 1.0, 1.0, 1.0 };
    if (this->Color)
    {
      this->Color->GetColor(s, rgb);
    }
    else if (this->Gray)
    {
      rgb[0] = rgb[1] = rgb[2] = this->Gray->GetValue(s);
    }
    const double opacity = this->Opacity ? this->Opacity->GetValue(s) : 1.0;
    out[0] = static_cast<float>(rgb[0]);
    out[1] = static_cast<float>(rgb[1]);
    out[2] = static_cast<float>(rgb[2]);
    out[3] = static_cast<float>(std::max(0.0, opacity) / this->UnitDistance);
  }
  /** The same at n >= 2 points evenly from s0 to s1, 4 floats each: one
   *  call of VTK's table functions (a CIEDE2000 map builds its path once a
   *  call, which a call per point would repeat). */
  void Table(double s0, double s1, int n, float* out) const
  {
    std::vector<double> rgb(3 * n, 1.0), opacity(n, 1.0);
    if (this->Color)
    {
      this->Color->GetTable(s0, s1, n, rgb.data());
    }
    else if (this->Gray)
    {
      this->Gray->GetTable(s0, s1, n, rgb.data(), 3);
      for (int k = 0; k < n; ++k)
      {
        rgb[3 * k + 1] = rgb[3 * k + 2] = rgb[3 * k];
      }
    }
    if (this->Opacity)
    {
      this->Opacity->GetTable(s0, s1, n, opacity.data());
    }
    for (int k = 0; k < n; ++k)
    {
      for (int c = 0; c < 3; ++c)
      {
        out[4 * k + c] = static_cast<float>(rgb[3 * k + c]);
      }
      out[4 * k + 3] = static_cast<float>(std::max(0.0, opacity[k]) / this->UnitDistance);
    }
  }
};

// x0 and the nodes inside (x0, x1), with their values, of a piecewise-
// linear curve within tol of VTK's function there (colour absolutely,
// attenuation relative to its size) at every point of a grid of 4096
// steps, where VTK's interpolation is not linear: each chord made as long
// as the tolerance allows (doubling, then bisecting its end; only chords
// checked at every grid point they span are taken).  Halving intervals
// until the chord holds at the midpoint instead spends nodes where the
// error is a fraction of the tolerance (Cool to Warm: 144 nodes against
// 100, each crossed node a step of the integral's walk) and trusts the
// midpoint alone.
void AddNodesWithin(const Sampler& f, double x0, double x1, double tol, std::vector<double>& xs,
  std::vector<float>& values)
{
  constexpr int Steps = 4096;
  std::vector<float> v(4 * (Steps + 1));
  f.Table(x0, x1, Steps + 1, v.data());
  xs.push_back(x0);
  values.insert(values.end(), v.begin(), v.begin() + 4);
  // Whether the chord from grid point a to grid point b is within tol.
  auto within = [&](int a, int b) {
    const float* va = &v[4 * a];
    const float* vb = &v[4 * b];
    for (int k = a + 1; k < b; ++k)
    {
      const double w = double(k - a) / (b - a);
      const float* vk = &v[4 * k];
      for (int c = 0; c < 3; ++c)
      {
        if (std::fabs(va[c] + w * (vb[c] - va[c]) - vk[c]) > tol)
        {
          return false;
        }
      }
      const double scale = std::max({ 1e-30, std::fabs(double(va[3])), std::fabs(double(vb[3])), std::fabs(double(vk[3])) });
      if (std::fabs(va[3] + w * (vb[3] - va[3]) - vk[3]) > tol * scale)
      {
        return false;
      }
    }
    return true;
  };
  int a = 0;
  while (a < Steps)
  {
    int good = a + 1, step = 1;
    while (good < Steps && within(a, std::min(Steps, a + 2 * step)))
    {
      step *= 2;
      good = std::min(Steps, a + step);
    }
    int bad = std::min(Steps, a + 2 * step);
    if (good < Steps && bad > good)
    {
      while (bad - good > 1)
      {
        const int mid = (good + bad) / 2;
        (within(a, mid) ? good : bad) = mid;
      }
    }
    if (good < Steps)
    {
      // Its value from the table, as checked (and a CIEDE2000 map's
      // GetColor costs a path search a call).
      xs.push_back(x0 + (x1 - x0) * good / Steps);
      values.insert(values.end(), &v[4 * good], &v[4 * good] + 4);
    }
    a = good;
  }
}

bool IsLinearBetweenNodes(vtkPiecewiseFunction* pf)
{
  double node[4];
  for (int i = 0; pf && i < pf->GetSize(); ++i)
  {
    pf->GetNodeValue(i, node);
    if (node[2] != 0.5 || node[3] != 0.0)
    {
      return false;
    }
  }
  return true;
}
}

void TransferFunction::Build(vtkVolumeProperty* property, const double range[2])
{
  Sampler f;
  f.Opacity = property->GetScalarOpacity(0);
  f.UnitDistance = std::max(1e-30, property->GetScalarOpacityUnitDistance(0));
  bool linear = IsLinearBetweenNodes(f.Opacity);
  std::set<double> nodes = { range[0], range[1] };
  // VTK's nodes, and where a node's midpoint or sharpness shapes the curve
  // to the next node, the midpoint too: the two halves of VTK's curve meet
  // there with a kink, which a node must carry.  `shape`: where the node's
  // (midpoint, sharpness) sit in GetNodeValue's output.
  double node[6], next[6];
  auto addNodes = [&](int size, const std::function<void(int, double*)>& get, int shape) {
    for (int i = 0; i < size; ++i)
    {
      get(i, node);
      nodes.insert(node[0]);
      if (i + 1 < size && (node[shape] != 0.5 || node[shape + 1] != 0.0))
      {
        get(i + 1, next);
        nodes.insert(node[0] + node[shape] * (next[0] - node[0]));
      }
    }
  };
  if (property->GetColorChannels(0) == 3)
  {
    f.Color = property->GetRGBTransferFunction(0);
    linear = linear && f.Color->GetColorSpace() == VTK_CTF_RGB;
    for (int i = 0; i < f.Color->GetSize(); ++i)
    {
      f.Color->GetNodeValue(i, node);
      linear = linear && node[4] == 0.5 && node[5] == 0.0;
    }
    addNodes(f.Color->GetSize(), [&](int i, double* v) { f.Color->GetNodeValue(i, v); }, 4);
  }
  else
  {
    f.Gray = property->GetGrayTransferFunction(0);
    linear = linear && IsLinearBetweenNodes(f.Gray);
    addNodes(f.Gray->GetSize(), [&](int i, double* v) { f.Gray->GetNodeValue(i, v); }, 2);
  }
  addNodes(f.Opacity->GetSize(), [&](int i, double* v) { f.Opacity->GetNodeValue(i, v); }, 2);

  std::vector<double> base(nodes.begin(), nodes.end());
  this->X.clear();
  this->RGBT.clear();
  std::vector<double> xs;
  for (size_t i = 0; i < base.size(); ++i)
  {
    if (!linear && i + 1 < base.size())
    {
      AddNodesWithin(f, base[i], base[i + 1], 1e-4, xs, this->RGBT);
    }
    else
    {
      xs.push_back(base[i]);
      this->RGBT.resize(this->RGBT.size() + 4);
      f(base[i], &this->RGBT[this->RGBT.size() - 4]);
    }
  }
  this->X = xs;
  const size_t n = xs.size();
  this->AllZeroAttenuation = true;
  for (size_t i = 0; i < n; ++i)
  {
    this->AllZeroAttenuation = this->AllZeroAttenuation && this->RGBT[4 * i + 3] <= 0.0f;
  }
  this->Slope.assign(4 * n, 0.0f);
  for (size_t i = 0; i + 1 < n; ++i)
  {
    const double width = xs[i + 1] - xs[i];
    for (int c = 0; c < 4; ++c)
    {
      this->Slope[4 * i + c] =
        static_cast<float>((this->RGBT[4 * i + 4 + c] - this->RGBT[4 * i + c]) / width);
    }
  }
  // 4 buckets a node, at least 256, and (up to 2^16) narrower than the
  // closest two nodes: a bucket then holds at most one node, and the
  // lookup steps at most once.
  double closest = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k + 1 < n; ++k)
  {
    closest = std::min(closest, xs[k + 1] - xs[k]);
  }
  size_t buckets = std::max<size_t>(256, 4 * n);
  const double whole = xs.back() - xs.front();
  if (whole > 0.0 && closest > 0.0)
  {
    buckets = std::max(buckets, static_cast<size_t>(std::min(65536.0, std::ceil(1.01 * whole / closest))));
  }
  const double span = xs.back() - xs.front();
  this->BucketScale = span > 0.0 ? static_cast<double>(buckets) / span : 0.0;
  this->Bucket.resize(buckets + 1);
  size_t i = 0;
  for (size_t k = 0; k <= buckets; ++k)
  {
    const double x = xs.front() + static_cast<double>(k) / this->BucketScale;
    while (i + 1 < n && xs[i + 1] <= x)
    {
      ++i;
    }
    this->Bucket[k] = static_cast<int32_t>(span > 0.0 ? i : 0);
  }

  this->PadStart.assign(n + 1, xs.front());
  this->PadNext.assign(n + 1, std::numeric_limits<double>::infinity());
  for (int c = 0; c < 4; ++c)
  {
    this->PadValue[c].assign(n + 1, this->RGBT[c]);
    this->PadSlope[c].assign(n + 1, 0.0);
    this->PadValue[c][n] = this->RGBT[4 * (n - 1) + c];
  }
  this->PadNext[0] = xs.front();
  this->PadStart[n] = xs.back();
  for (size_t k = 1; k < n; ++k)
  {
    this->PadStart[k] = xs[k - 1];
    this->PadNext[k] = xs[k];
    for (int c = 0; c < 4; ++c)
    {
      this->PadValue[c][k] = this->RGBT[4 * (k - 1) + c];
      this->PadSlope[c][k] = this->Slope[4 * (k - 1) + c];
    }
  }
  this->PadBucket.resize(this->Bucket.size() + 1);
  this->PadBucket[0] = 0;
  for (size_t k = 0; k < this->Bucket.size(); ++k)
  {
    this->PadBucket[k + 1] = this->Bucket[k] + 1;
  }
  this->BucketFirst = this->PadBucket;
  this->BucketNode.resize(this->PadBucket.size());
  for (size_t b = 0; b < this->PadBucket.size(); ++b)
  {
    this->BucketNode[b] = this->PadNext[static_cast<size_t>(this->PadBucket[b])];
  }
  auto toFloat = [](const std::vector<double>& in, std::vector<float>& out) {
    out.assign(in.begin(), in.end());
  };
  toFloat(this->PadStart, this->PadStartF);
  toFloat(this->PadNext, this->PadNextF);
  toFloat(this->BucketNode, this->BucketNodeF);
  this->PadPieceF.resize(8 * this->PadStart.size());
  for (int c = 0; c < 4; ++c)
  {
    toFloat(this->PadValue[c], this->PadValueF[c]);
    for (size_t k = 0; k < this->PadStart.size(); ++k)
    {
      this->PadPieceF[8 * k + c] = this->PadValueF[c][k];
      this->PadPieceF[8 * k + 4 + c] = static_cast<float>(this->PadSlope[c][k]);
    }
  }
}


}
