#include "vtkCircumsphereVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkCircumsphereVisibilitySort);

namespace
{
// The power distance of the view point to sphere s (centre, squared
// radius), in double; under parallel projection d . c, its order as the
// eye recedes along -d.
inline double PowerDistance(const double* s, const tetflow::ViewPoint& view)
{
  if (view.Parallel)
  {
    const double* d = view.Direction;
    return d[0] * s[0] + d[1] * s[1] + d[2] * s[2];
  }
  const double* e = view.Eye;
  const double dx = e[0] - s[0], dy = e[1] - s[1], dz = e[2] - s[2];
  return dx * dx + dy * dy + dz * dz - s[3];
}

// The median of up to 1024 keys sampled across the mesh: keys less it
// have float's finest steps where most keys are.
double KeyOffset(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view)
{
  const double* spheres = mesh.Circumspheres().data();
  std::array<double, 1024> sample;
  size_t m = 0;
  const vtkIdType stride = std::max<vtkIdType>(1, (mesh.NumberOfTets + 1023) / 1024);
  for (vtkIdType t = 0; t < mesh.NumberOfTets && m < sample.size(); t += stride)
  {
    const double d = PowerDistance(&spheres[4 * t], view);
    if (std::isfinite(d))
    {
      sample[m++] = d;
    }
  }
  if (m == 0)
  {
    return 0.0;
  }
  std::nth_element(sample.begin(), sample.begin() + m / 2, sample.begin() + m);
  return sample[m / 2];
}
}

void vtkCircumsphereVisibilitySort::ComputeKeys(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
  std::vector<float>& keys, std::vector<float>* residuals, tetflow::KeyBitsRange* range)
{
  keys.resize(mesh.NumberOfTets);
  float* rest = nullptr;
  if (residuals)
  {
    residuals->resize(mesh.NumberOfTets);
    rest = residuals->data();
  }
  const double* spheres = mesh.Circumspheres().data();
  const double offset = rest ? KeyOffset(mesh, view) : 0.0;
  vtkSMPThreadLocal<tetflow::KeyBitsRange> ranges;
  vtkSMPTools::For(0, mesh.NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const double d = PowerDistance(&spheres[4 * t], view) - offset;
      const float f = static_cast<float>(d);
      keys[t] = f;
      if (rest)
      {
        // d - f is exact in double (f is d rounded); its rounding to float
        // keeps the order of keys that tie in float.
        rest[t] = std::isfinite(f) ? static_cast<float>(d - static_cast<double>(f)) : 0.0f;
      }
    }
    if (range)
    {
      // (The keys just written, still in cache.)
      ranges.Local().Add(keys.data() + begin, keys.data() + end);
    }
  });
  if (range)
  {
    *range = tetflow::KeyBitsRange();
    for (const tetflow::KeyBitsRange& r : ranges)
    {
      range->Add(r);
    }
  }
}

void vtkCircumsphereVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  // The radix sort orders the keys in float.  Rounding to float is
  // monotonic (a < b in double gives float(a) <= float(b)), so the order
  // is the double keys' order except within runs of equal float keys: those
  // are sorted again by their rounding residuals, d - float(d), which order
  // them as their double keys d do to 2^-24 of a float ulp (48 bits in all:
  // keys closer than that keep their index order).  Neighbours of nearly
  // equal power, as near-cospherical points give, share a float key often
  // enough to misorder pixels by 1e-4 otherwise.  (Cells of one sphere,
  // each computed from its own points, then differ by the spheres'
  // rounding alone: an order as good as any for true ties.)
  tetflow::KeyBitsRange range;
  ComputeKeys(mesh, view, this->Keys, &this->Residuals, &range);
  tetflow::RadixSortByKey(this->Keys, frontToBack, *this->RadixScratch, false, this->Residuals.data(), &range);
  this->NumberOfCycleBreaks = 0;
}

size_t vtkCircumsphereVisibilitySort::MemoryBytes() const
{
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->Keys, this->Residuals);
  return bytes;
}

void vtkCircumsphereVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
