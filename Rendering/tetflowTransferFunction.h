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

#include <vector>

class vtkVolumeProperty;

namespace tetflow
{

struct TransferFunction
{
  std::vector<double> X;    // ascending node scalars
  std::vector<float> RGBT;  // per node: r, g, b, attenuation (opacity / unit distance)

  /** Samples component 0 of the property over [range[0], range[1]]. */
  void Build(vtkVolumeProperty* property, const double range[2]);

  /** Value at scalar s (4 floats), constant beyond the end nodes. */
  void Evaluate(double s, float out[4]) const;

  /** Index i with X[i] <= s < X[i+1], clamped to [0, n-2]; -1 below X[0]. */
  int Interval(double s) const;

  /** Integrates the segment whose scalar goes linearly from sf (front) to
   *  sb (back) over the given length, compositing under rgba. */
  void IntegrateSegment(double sf, double sb, double length, double rgba[4]) const;

  bool IsTransparent() const { return AllZeroAttenuation; }

  bool AllZeroAttenuation = true;
};

}

#endif
