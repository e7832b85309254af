#include "vtkDelaunayCheck.h"

#include "vtkCellType.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkSMPThreadLocal.h"
#include "vtkSMPTools.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

vtkStandardNewMacro(vtkDelaunayCheck);

vtkIdType vtkDelaunayCheck::CountViolations(const double* points, const int32_t* tets,
  vtkIdType numberOfTets, const int32_t* neighbors, vtkIdType& cospherical, vtkIdType& interior)
{
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  struct Counts
  {
    vtkIdType Violations = 0, Cospherical = 0, Interior = 0;
  };
  vtkSMPThreadLocal<Counts> local;
  vtkSMPTools::For(0, numberOfTets, [&](vtkIdType begin, vtkIdType end) {
    Counts& counts = local.Local();
    auto point = [&](int32_t i) { return K::Point_3(points[3 * i], points[3 * i + 1], points[3 * i + 2]); };
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* vt = &tets[4 * t];
      for (int k = 0; k < 4; ++k)
      {
        const int32_t u = neighbors[4 * t + k];
        if (u < t)
        {
          continue;  // boundary, or tested from the other side
        }
        const int32_t* vu = &tets[4 * u];
        int32_t apex = -1;
        for (int j = 0; j < 4 && apex < 0; ++j)
        {
          if (vu[j] != vt[(k + 1) % 4] && vu[j] != vt[(k + 2) % 4] && vu[j] != vt[(k + 3) % 4])
          {
            apex = vu[j];
          }
        }
        if (apex < 0)
        {
          continue;
        }
        ++counts.Interior;
        const CGAL::Bounded_side side = CGAL::side_of_bounded_sphere(
          point(vt[0]), point(vt[1]), point(vt[2]), point(vt[3]), point(apex));
        counts.Violations += side == CGAL::ON_BOUNDED_SIDE;
        counts.Cospherical += side == CGAL::ON_BOUNDARY;
      }
    }
  });
  vtkIdType violations = 0;
  cospherical = interior = 0;
  for (const Counts& c : local)
  {
    violations += c.Violations;
    cospherical += c.Cospherical;
    interior += c.Interior;
  }
  return violations;
}

bool vtkDelaunayCheck::Check(vtkDataSet* mesh)
{
  this->NumberOfInteriorFaces = this->NumberOfViolations = this->NumberOfCosphericalFaces = 0;
  this->Checked = false;
  if (!mesh)
  {
    vtkErrorMacro("No mesh.");
    return false;
  }
  // (The predicates need finite points, and the tetrahedra four ids each
  // among them; the arrays below are 32-bit.)
  const vtkIdType np = mesh->GetNumberOfPoints();
  if (np > INT32_MAX || mesh->GetNumberOfCells() > INT32_MAX / 4)
  {
    vtkErrorMacro("The mesh is too large to check (" << np << " points, " << mesh->GetNumberOfCells()
                                                     << " cells).");
    return false;
  }
  std::vector<double> points(3 * np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    mesh->GetPoint(i, &points[3 * i]);
    if (!std::isfinite(points[3 * i]) || !std::isfinite(points[3 * i + 1]) || !std::isfinite(points[3 * i + 2]))
    {
      vtkErrorMacro("Point " << i << " is not finite.");
      return false;
    }
  }
  std::vector<int32_t> tets;
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < mesh->GetNumberOfCells(); ++c)
  {
    if (mesh->GetCellType(c) == VTK_TETRA)
    {
      mesh->GetCellPoints(c, ids);
      if (ids->GetNumberOfIds() != 4)
      {
        vtkErrorMacro("Cell " << c << " is a tetrahedron with " << ids->GetNumberOfIds() << " points.");
        return false;
      }
      for (int k = 0; k < 4; ++k)
      {
        const vtkIdType id = ids->GetId(k);
        if (id < 0 || id >= np)
        {
          vtkErrorMacro("Cell " << c << " references point " << id << ", but the mesh has " << np << " points.");
          return false;
        }
        tets.push_back(static_cast<int32_t>(id));
      }
    }
  }
  const vtkIdType n = static_cast<vtkIdType>(tets.size() / 4);
  if (n == 0)
  {
    vtkErrorMacro("The mesh has no tetrahedra.");
    return false;
  }
  // Neighbours by sorting the faces' vertex triples.
  std::vector<std::pair<std::array<int32_t, 3>, int64_t>> faces(4 * n);
  for (vtkIdType t = 0; t < n; ++t)
  {
    for (int k = 0; k < 4; ++k)
    {
      std::array<int32_t, 3> key = { tets[4 * t + (k + 1) % 4], tets[4 * t + (k + 2) % 4],
        tets[4 * t + (k + 3) % 4] };
      std::sort(key.begin(), key.end());
      faces[4 * t + k] = { key, 4 * t + k };
    }
  }
  vtkSMPTools::Sort(faces.begin(), faces.end());
  std::vector<int32_t> neighbors(4 * n, -1);
  for (size_t i = 0; i + 1 < faces.size(); ++i)
  {
    if (faces[i].first == faces[i + 1].first && (i + 2 == faces.size() || faces[i + 2].first != faces[i].first) &&
      (i == 0 || faces[i - 1].first != faces[i].first))
    {
      neighbors[faces[i].second] = static_cast<int32_t>(faces[i + 1].second / 4);
      neighbors[faces[i + 1].second] = static_cast<int32_t>(faces[i].second / 4);
    }
  }
  this->NumberOfViolations = CountViolations(points.data(), tets.data(), n, neighbors.data(),
    this->NumberOfCosphericalFaces, this->NumberOfInteriorFaces);
  this->Checked = true;
  return true;
}

void vtkDelaunayCheck::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfInteriorFaces: " << this->NumberOfInteriorFaces << "\n";
  os << indent << "NumberOfViolations: " << this->NumberOfViolations << "\n";
  os << indent << "NumberOfCosphericalFaces: " << this->NumberOfCosphericalFaces << "\n";
  os << indent << "Checked: " << this->Checked << "\n";
}
