// Piecewise-linear transfer function in flat arrays, the form in which the
// ray-segment integral is exact (see tetflowRaySegmentIntegral.h).
//
// Nodes are the union of the colour and scalar-opacity nodes and the ends of
// the data range.  Where VTK's functions are not linear in RGB between nodes
// (HSV/Lab/diverging colour spaces, midpoint/sharpness != 0.5/0), the
// interval is subdivided until the piecewise-linear curve is within 1e-4 of
// VTK's.  Beyond the first and last node the function is constant, as VTK's
// clamping functions are.  Note that vtkUnstructuredGridLinearRayIntegrator
// keeps only the first opacity node (it stops its node loop at the range
// minimum), so it is exact only where opacity and colour share their nodes.

#ifndef tetflowTransferFunction_h
#define tetflowTransferFunction_h

#include "tetflowRaySegmentIntegral.h"

#include <algorithm>
#include <cstdint>
#include <vector>

class vtkVolumeProperty;

namespace tetflow
{

struct TransferFunction
{
  std::vector<double> X;    // ascending node scalars
  std::vector<float> RGBT;  // per node: r, g, b, attenuation (opacity / unit distance)
  std::vector<float> Slope; // per interval i: (RGBT[i+1] - RGBT[i]) / (X[i+1] - X[i])
  // Uniform buckets over [X.front(), X.back()]: the interval at each bucket's start.
  std::vector<int32_t> Bucket;
  double BucketScale = 0.0;

  // The same function padded for branch-free (vector) lookups: padded
  // interval 0 is the constant below X[0], interval k (1..n-1) is
  // [X[k-1], X[k]), interval n the constant from X[n-1] on.  The value in
  // interval k is PadValue[c][k] + (s - PadStart[k]) PadSlope[c][k];
  // PadNext[k] is where interval k + 1 starts (+inf for the last), and
  // PadBucket[b + 1] is the padded interval at bucket b's start (PadBucket[0]:
  // below X[0]).
  std::vector<double> PadStart, PadNext, PadValue[4], PadSlope[4];
  std::vector<int32_t> PadBucket;
  // Per padded bucket (as PadBucket): its first padded interval and the
  // node that ends it; a scalar in the bucket is in BucketFirst + (s >=
  // BucketNode) if it is below the next node.
  std::vector<int32_t> BucketFirst;
  std::vector<double> BucketNode;
  // The same in float, for the 8-lane integrals (their lookups are checked
  // against PadStartF and PadNextF, and any lane in doubt takes the scalar
  // double path).
  std::vector<float> PadStartF, PadNextF, PadValueF[4], BucketNodeF;
  // Per padded interval k, its value and slope together: PadValue[0..3][k]
  // then PadSlope[0..3][k], in float (eight lanes' intervals read with
  // eight loads and a transpose instead of eight gathers).
  std::vector<float> PadPieceF;

  /** Samples component 0 of the property over [range[0], range[1]]. */
  void Build(vtkVolumeProperty* property, const double range[2]);

  /** Value at scalar s (4 floats), constant beyond the end nodes. */
  void Evaluate(double s, float out[4]) const;

  /** Index i with X[i] <= s < X[i+1]; -1 below X[0], n-1 at or above X[n-1]. */
  int Interval(double s) const;

  /** Value at s, known to lie in interval i (as Interval() returns it). */
  void ValueIn(int i, double s, float out[4]) const;

  /** Integrates the segment whose scalar goes linearly from sf (front) to
   *  sb (back) over the given length, compositing under rgba. */
  void IntegrateSegment(double sf, double sb, double length, double rgba[4]) const;

  bool IsTransparent() const { return AllZeroAttenuation; }

  bool AllZeroAttenuation = true;
};

inline int TransferFunction::Interval(double s) const
{
  const int n = static_cast<int>(this->X.size());
  if (!(s >= this->X[0]))
  {
    return -1;
  }
  if (s >= this->X[n - 1])
  {
    return n - 1;
  }
  int i = this->Bucket[static_cast<size_t>((s - this->X[0]) * this->BucketScale)];
  while (this->X[i + 1] <= s)
  {
    ++i;
  }
  return i;
}

inline void TransferFunction::ValueIn(int i, double s, float out[4]) const
{
  const int n = static_cast<int>(this->X.size());
  if (i < 0 || i >= n - 1)
  {
    const float* v = &this->RGBT[4 * (i < 0 ? 0 : n - 1)];
    out[0] = v[0];
    out[1] = v[1];
    out[2] = v[2];
    out[3] = v[3];
    return;
  }
  const float w = static_cast<float>(s - this->X[i]);
  const float* v = &this->RGBT[4 * i];
  const float* d = &this->Slope[4 * i];
  for (int c = 0; c < 4; ++c)
  {
    out[c] = v[c] + w * d[c];
  }
}

inline void TransferFunction::Evaluate(double s, float out[4]) const
{
  this->ValueIn(this->Interval(s), s, out);
}

inline void TransferFunction::IntegrateSegment(double sf, double sb, double length, double rgba[4]) const
{
  float front[4], back[4];
  const int n = static_cast<int>(this->X.size());
  int k = this->Interval(sf);
  this->ValueIn(k, sf, front);
  const double ds = sb - sf;
  if (ds == 0.0 || n < 2)
  {
    IntegrateLinearPiece(length, front, front, rgba);
    return;
  }
  // Walk the nodes strictly between sf and sb, in the ray's direction; each
  // piece between them is linear.
  double u0 = 0.0;
  const double inv = 1.0 / ds;
  if (ds > 0.0)
  {
    for (++k; k < n && this->X[k] < sb; ++k)
    {
      const double u1 = (this->X[k] - sf) * inv;
      const float* node = &this->RGBT[4 * k];
      IntegrateLinearPiece(length * (u1 - u0), front, node, rgba);
      std::copy(node, node + 4, front);
      u0 = u1;
    }
    if (u0 == 0.0)
    {
      // No node crossed: the back value is on the front's line.
      const float dsf = static_cast<float>(ds);
      const bool inside = k - 1 >= 0 && k - 1 < n - 1;
      for (int c = 0; c < 4; ++c)
      {
        back[c] = inside ? front[c] + dsf * this->Slope[4 * (k - 1) + c] : front[c];
      }
    }
    else
    {
      this->ValueIn(k - 1, sb, back);
    }
  }
  else
  {
    if (k >= 0 && this->X[k] == sf)
    {
      --k;
    }
    for (; k >= 0 && this->X[k] > sb; --k)
    {
      const double u1 = (this->X[k] - sf) * inv;
      const float* node = &this->RGBT[4 * k];
      IntegrateLinearPiece(length * (u1 - u0), front, node, rgba);
      std::copy(node, node + 4, front);
      u0 = u1;
    }
    this->ValueIn(k, sb, back);
  }
  IntegrateLinearPiece(length * (1.0 - u0), front, back, rgba);
}

}

#endif
