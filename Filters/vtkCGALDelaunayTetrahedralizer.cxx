#include "vtkCGALDelaunayTetrahedralizer.h"

#include "vtkCellArray.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPointSet.h"
#include "vtkUnstructuredGrid.h"

#include <CGAL/Delaunay_triangulation_3.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_vertex_base_with_info_3.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

vtkStandardNewMacro(vtkCGALDelaunayTetrahedralizer);

namespace
{
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using VertexBase = CGAL::Triangulation_vertex_base_with_info_3<vtkIdType, Kernel>;
using DataStructure = CGAL::Triangulation_data_structure_3<VertexBase>;
using Delaunay = CGAL::Delaunay_triangulation_3<Kernel, DataStructure>;
}

int vtkCGALDelaunayTetrahedralizer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPointSet");
  return 1;
}

int vtkCGALDelaunayTetrahedralizer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPointSet* input = vtkPointSet::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  const vtkIdType n = input ? input->GetNumberOfPoints() : 0;
  if (n < 4)
  {
    vtkErrorMacro("A Delaunay tetrahedralization needs at least 4 points, not " << n << ".");
    return 0;
  }
  std::vector<std::array<double, 3>> xyz(n);
  for (vtkIdType i = 0; i < n; ++i)
  {
    double* x = xyz[i].data();
    input->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      vtkErrorMacro("Point " << i << " has a non-finite coordinate.");
      return 0;
    }
  }
  // Duplicates are left out here, the first of each kept: CGAL would keep
  // whichever its spatial sort meets first.
  std::vector<vtkIdType> byPosition(n);
  std::iota(byPosition.begin(), byPosition.end(), 0);
  std::stable_sort(byPosition.begin(), byPosition.end(), [&](vtkIdType a, vtkIdType b) { return xyz[a] < xyz[b]; });
  std::vector<std::pair<Kernel::Point_3, vtkIdType>> points;
  points.reserve(n);
  for (vtkIdType k = 0; k < n; ++k)
  {
    const vtkIdType i = byPosition[k];
    if (k == 0 || xyz[i] != xyz[byPosition[k - 1]])
    {
      points.emplace_back(Kernel::Point_3(xyz[i][0], xyz[i][1], xyz[i][2]), i);
    }
  }
  Delaunay delaunay(points.begin(), points.end());
  if (delaunay.dimension() < 3)
  {
    vtkErrorMacro("The " << n << " points are " << (delaunay.dimension() == 2 ? "coplanar" : "collinear")
                         << ": they span no tetrahedron.");
    return 0;
  }
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(delaunay.number_of_finite_cells(), 4 * delaunay.number_of_finite_cells());
  for (auto c = delaunay.finite_cells_begin(); c != delaunay.finite_cells_end(); ++c)
  {
    // CGAL's cells are positively oriented.
    vtkIdType tet[4];
    for (int k = 0; k < 4; ++k)
    {
      tet[k] = c->vertex(k)->info();
    }
    cells->InsertNextCell(4, tet);
  }
  output->SetPoints(input->GetPoints());
  output->GetPointData()->PassData(input->GetPointData());
  output->SetCells(VTK_TETRA, cells);
  return 1;
}

void vtkCGALDelaunayTetrahedralizer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
}
