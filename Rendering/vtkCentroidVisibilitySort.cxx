#include "vtkCentroidVisibilitySort.h"
#include "tetflowPreparedMesh.h"
#include "tetflowRadixSort.h"

#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

vtkStandardNewMacro(vtkCentroidVisibilitySort);

void vtkCentroidVisibilitySort::ComputeOrder(const tetflow::PreparedMesh& mesh,
  const tetflow::ViewPoint& view, std::vector<int32_t>& frontToBack)
{
  const std::vector<double>& centroids = mesh.Centroids();
  this->Keys.resize(mesh.NumberOfTets);
  vtkSMPTools::For(0, mesh.NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const double* c = &centroids[3 * t];
      double key;
      if (view.Parallel)
      {
        key = view.Direction[0] * c[0] + view.Direction[1] * c[1] + view.Direction[2] * c[2];
      }
      else
      {
        const double dx = c[0] - view.Eye[0], dy = c[1] - view.Eye[1], dz = c[2] - view.Eye[2];
        key = dx * dx + dy * dy + dz * dz;
      }
      this->Keys[t] = static_cast<float>(key);
    }
  });
  tetflow::RadixSortByKey(this->Keys, frontToBack, *this->RadixScratch);
  this->NumberOfCycleBreaks = 0;
}

size_t vtkCentroidVisibilitySort::MemoryBytes() const
{
  size_t bytes = this->Superclass::MemoryBytes() + tetflow::VectorBytes(this->Keys);
  return bytes;
}

void vtkCentroidVisibilitySort::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
