#include "vtkCircumsphereVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>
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
}

void vtkCircumsphereVisibilitySort::ComputeKeys(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
  std::vector<float>& keys, std::vector<float>* residuals)
{
  const double* spheres = mesh.Circumspheres().data();
  keys.resize(mesh.NumberOfTets);
  float* rest = nullptr;
  if (residuals)
  {
    residuals->resize(mesh.NumberOfTets);
    rest = residuals->data();
  }
  double offset = 0.0;
  if (rest && mesh.NumberOfTets > 0)
  {
    std::vector<double> sample;
    for (vtkIdType t = 0; t < mesh.NumberOfTets; t += 256)
    {
      const double d = PowerDistance(&spheres[4 * t], view);
      if (std::isfinite(d))
      {
        sample.push_back(d);
      }
    }
    if (!sample.empty())
    {
      std::nth_element(sample.begin(), sample.begin() + sample.size() / 2, sample.end());
      offset = sample[sample.size() / 2];
    }
  }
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
        rest[t] = f == f && std::isfinite(f) ? static_cast<float>(d - static_cast<double>(f)) : 0.0f;
      }
    }
  });
}

void vtkCircumsphereVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  // The radix sort orders the keys in float.  Rounding to float is
  // monotonic (a < b in double gives float(a) <= float(b)), so the order
  // is the double keys' order except within runs of equal float keys: those
  // are sorted again by their rounding residuals, d - float(d), which order
  // them as their double keys d do (to 2^-24 of a float ulp).  Neighbours
  // of nearly equal power, as near-cospherical points give, share a float
  // key often enough to misorder pixels by 1e-4 otherwise.  (Cells of one
  // sphere, each computed from its own points, then differ by the spheres'
  // rounding alone: an order as good as any for true ties.)
  ComputeKeys(mesh, view, this->Keys, &this->Residuals);
  const vtkIdType n = mesh.NumberOfTets;
  this->SortedBits.resize(n);
  tetflow::RadixSortByKey(this->Keys, frontToBack, *this->RadixScratch, false, this->SortedBits.data());
  const uint32_t* bits = this->SortedBits.data();
  const float* residual = this->Residuals.data();
  int32_t* order = frontToBack.data();
  // (NaN keys, last, have no order to refine: above +inf's bits.)
  constexpr uint32_t infinityBits = 0xFF800000u;
  const vtkIdType chunk = 65536;
  vtkSMPTools::For(0, (n + chunk - 1) / chunk, [&](vtkIdType cb, vtkIdType ce) {
    std::vector<std::pair<float, int32_t>> run;
    for (vtkIdType c = cb; c < ce; ++c)
    {
      // The runs that start in this chunk (one that starts before it is
      // its chunk's), each to its end.
      vtkIdType i = c * chunk;
      const vtkIdType end = std::min(n, (c + 1) * chunk);
      while (i > 0 && i < end && bits[i] == bits[i - 1])
      {
        ++i;
      }
      while (i < end)
      {
        vtkIdType j = i + 1;
        while (j < n && bits[j] == bits[i])
        {
          ++j;
        }
        if (j - i > 1 && bits[i] <= infinityBits)
        {
          run.clear();
          for (vtkIdType k = i; k < j; ++k)
          {
            run.emplace_back(residual[order[k]], order[k]);
          }
          if (run.size() > 32)
          {
            // A long run (keys that tie in double too, e.g. a flat mesh
            // seen edge-on in parallel projection).
            std::stable_sort(run.begin(), run.end(),
              [](const std::pair<float, int32_t>& x, const std::pair<float, int32_t>& y) { return x.first < y.first; });
          }
          else
          {
            // (Insertion: most runs are a few cells, stable, no allocation.)
            for (size_t x = 1; x < run.size(); ++x)
            {
              const std::pair<float, int32_t> r = run[x];
              size_t y = x;
              for (; y > 0 && r.first < run[y - 1].first; --y)
              {
                run[y] = run[y - 1];
              }
              run[y] = r;
            }
          }
          for (vtkIdType k = i; k < j; ++k)
          {
            order[k] = run[k - i].second;
          }
        }
        i = j;
      }
    }
  });
  this->NumberOfCycleBreaks = 0;
}

size_t vtkCircumsphereVisibilitySort::MemoryBytes() const
{
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->Keys, this->Residuals, this->SortedBits);
  return bytes;
}

void vtkCircumsphereVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
