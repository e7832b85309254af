#include "vtkCircumsphereVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

vtkStandardNewMacro(vtkCircumsphereVisibilitySort);

void vtkCircumsphereVisibilitySort::ComputeKeys(
  const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view, std::vector<float>& keys)
{
  const std::vector<double>& spheres = mesh.Circumspheres();
  keys.resize(mesh.NumberOfTets);
  vtkSMPTools::For(0, mesh.NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    if (view.Parallel)
    {
      const double* d = view.Direction;
      for (vtkIdType t = begin; t < end; ++t)
      {
        const double* s = &spheres[4 * t];
        keys[t] = static_cast<float>(d[0] * s[0] + d[1] * s[1] + d[2] * s[2]);
      }
      return;
    }
    const double* e = view.Eye;
    for (vtkIdType t = begin; t < end; ++t)
    {
      const double* s = &spheres[4 * t];
      const double dx = e[0] - s[0], dy = e[1] - s[1], dz = e[2] - s[2];
      keys[t] = static_cast<float>(dx * dx + dy * dy + dz * dz - s[3]);
    }
  });
}

void vtkCircumsphereVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  ComputeKeys(mesh, view, this->Keys);
  tetflow::RadixSortByKey(this->Keys, frontToBack, *this->RadixScratch);
  this->NumberOfCycleBreaks = 0;
}

size_t vtkCircumsphereVisibilitySort::MemoryBytes() const
{
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->Keys);
  return bytes;
}

void vtkCircumsphereVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
