#include "tetflowTransferFunction.h"
#include "tetflowRaySegmentIntegral.h"

#include "vtkColorTransferFunction.h"
#include "vtkPiecewiseFunction.h"
#include "vtkVolumeProperty.h"

#include <algorithm>
#include <cmath>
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
};

// Recursively splits [x0, x1] until the chord is within tol of the function
// at the midpoint (only used where VTK's interpolation is not linear).
void Refine(const Sampler& f, double x0, const float v0[4], double x1, const float v1[4],
  double tol, int depth, std::vector<double>& xs)
{
  const double xm = 0.5 * (x0 + x1);
  float vm[4];
  f(xm, vm);
  double err = 0.0;
  for (int c = 0; c < 3; ++c)
  {
    err = std::max(err, std::fabs(0.5 * (v0[c] + v1[c]) - vm[c]));
  }
  const double scale = std::max({ 1e-30, std::fabs(double(v0[3])), std::fabs(double(v1[3])), std::fabs(double(vm[3])) });
  err = std::max(err, std::fabs(0.5 * (v0[3] + v1[3]) - vm[3]) / scale);
  if (depth <= 0 || err <= tol)
  {
    return;
  }
  Refine(f, x0, v0, xm, vm, tol, depth - 1, xs);
  xs.push_back(xm);
  Refine(f, xm, vm, x1, v1, tol, depth - 1, xs);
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
  double node[6];
  if (property->GetColorChannels(0) == 3)
  {
    f.Color = property->GetRGBTransferFunction(0);
    linear = linear && f.Color->GetColorSpace() == VTK_CTF_RGB;
    for (int i = 0; i < f.Color->GetSize(); ++i)
    {
      f.Color->GetNodeValue(i, node);
      nodes.insert(node[0]);
      linear = linear && node[4] == 0.5 && node[5] == 0.0;
    }
  }
  else
  {
    f.Gray = property->GetGrayTransferFunction(0);
    linear = linear && IsLinearBetweenNodes(f.Gray);
    for (int i = 0; i < f.Gray->GetSize(); ++i)
    {
      f.Gray->GetNodeValue(i, node);
      nodes.insert(node[0]);
    }
  }
  for (int i = 0; i < f.Opacity->GetSize(); ++i)
  {
    f.Opacity->GetNodeValue(i, node);
    nodes.insert(node[0]);
  }

  std::vector<double> base(nodes.begin(), nodes.end());
  this->X.clear();
  this->RGBT.clear();
  std::vector<double> xs;
  for (size_t i = 0; i < base.size(); ++i)
  {
    xs.push_back(base[i]);
    if (!linear && i + 1 < base.size())
    {
      float v0[4], v1[4];
      f(base[i], v0);
      f(base[i + 1], v1);
      Refine(f, base[i], v0, base[i + 1], v1, 1e-4, 10, xs);
    }
  }
  this->X = xs;
  const size_t n = xs.size();
  this->RGBT.resize(4 * n);
  this->AllZeroAttenuation = true;
  for (size_t i = 0; i < n; ++i)
  {
    f(xs[i], &this->RGBT[4 * i]);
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
