// PreparedMesh::InteriorFaces, which the topological sort reads instead of
// recomputing each frame which side of a face's plane each of its two
// tetrahedra's opposite vertices lies on:
//  - every face with a neighbour names the neighbour's face that points
//    back at it (bits 0-1), and faces without one are 255;
//  - for the tetrahedron of lower index, bits 2-3 and 4-5 are the sides of
//    its own and the neighbour's opposite vertex, against the face's normal
//    from that tetrahedron's vertex order, as the sort computed them per
//    frame (recomputed here independently, from the points);
//  - on a well-formed mesh the two opposite vertices lie on opposite sides.
// On the Delaunay tetrahedralization of random points (in the tests' usual
// random mesh) and on a mesh with a folded pair of cells, whose opposite
// vertices lie on one side.
#include "tetflowPreparedMesh.h"

#include <vtkCellArray.h>
#include <vtkDelaunay3D.h>
#include <vtkNew.h>
#include <vtkPoints.h>
#include <vtkUnstructuredGrid.h>

#include <cstdio>
#include <random>
#include <string>

namespace
{
using tetflow::PreparedMesh;

int SideOf(const double* nrm, const double* a, const double* o)
{
  const double d = nrm[0] * (o[0] - a[0]) + nrm[1] * (o[1] - a[1]) + nrm[2] * (o[2] - a[2]);
  return d > 0.0 ? PreparedMesh::FaceSidePositive : (d < 0.0 ? PreparedMesh::FaceSideNegative : 0);
}

// Checks the faces; returns the number of errors, and counts the pairs whose
// opposite vertices lie on one side of their face (folded).
int Check(const char* name, vtkUnstructuredGrid* grid, int expectFolded)
{
  PreparedMesh mesh;
  std::string error;
  if (!mesh.Build(grid, nullptr, error))
  {
    std::printf("%s: cannot build: %s\n", name, error.c_str());
    return 1;
  }
  const std::vector<int32_t>& nb = mesh.Neighbors();
  const std::vector<uint8_t>& faces = mesh.InteriorFaces();
  int errors = 0, folded = 0, interior = 0;
  for (vtkIdType t = 0; t < mesh.NumberOfTets; ++t)
  {
    const int32_t* v = &mesh.Tets[4 * t];
    for (int k = 0; k < 4; ++k)
    {
      const int32_t u = nb[4 * t + k];
      const uint8_t code = faces[4 * t + k];
      if (u < 0)
      {
        errors += code != 255;
        continue;
      }
      const int kk = code & 3;
      errors += nb[4 * u + kk] != t;
      if (u < t)
      {
        continue;
      }
      ++interior;
      // The normal from vertices k+1, k+2, k+3 of t, written out here.
      const double* a = &mesh.Points[3 * v[(k + 1) % 4]];
      const double* b = &mesh.Points[3 * v[(k + 2) % 4]];
      const double* c = &mesh.Points[3 * v[(k + 3) % 4]];
      const double nrm[3] = { (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
        (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) };
      const int own = SideOf(nrm, a, &mesh.Points[3 * v[k]]);
      const int other = SideOf(nrm, a, &mesh.Points[3 * mesh.Tets[4 * u + kk]]);
      errors += ((code >> 2) & 3) != own;
      errors += ((code >> 4) & 3) != other;
      errors += (code >> 6) != 0;
      folded += own == other;
    }
  }
  const bool ok = errors == 0 && folded == expectFolded;
  std::printf("%-22s %6lld tets %6d interior faces  folded pairs %d (expected %d)  errors %d  %s\n", name,
    static_cast<long long>(mesh.NumberOfTets), interior, folded, expectFolded, errors, ok ? "ok" : "FAILED");
  return ok ? 0 : 1;
}
}

int main()
{
  int failures = 0;
  {
    std::mt19937 random(2026);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    vtkNew<vtkPoints> points;
    for (int i = 0; i < 3000; ++i)
    {
      points->InsertNextPoint(unit(random), unit(random), unit(random));
    }
    vtkNew<vtkUnstructuredGrid> cloud;
    cloud->SetPoints(points);
    vtkNew<vtkDelaunay3D> delaunay;
    delaunay->SetInputData(cloud);
    delaunay->Update();
    failures += Check("Delaunay, random", delaunay->GetOutput(), 0);
  }
  {
    // Two tetrahedra on the face (0, 1, 2), both apexes above it: folded.
    vtkNew<vtkPoints> points;
    points->InsertNextPoint(0, 0, 0);
    points->InsertNextPoint(1, 0, 0);
    points->InsertNextPoint(0, 1, 0);
    points->InsertNextPoint(0.2, 0.2, 1);
    points->InsertNextPoint(0.3, 0.3, 2);
    vtkNew<vtkUnstructuredGrid> grid;
    grid->SetPoints(points);
    const vtkIdType first[4] = { 0, 1, 2, 3 }, second[4] = { 0, 2, 1, 4 };
    grid->InsertNextCell(VTK_TETRA, 4, first);
    grid->InsertNextCell(VTK_TETRA, 4, second);
    failures += Check("folded pair", grid, 1);
  }
  return failures == 0 ? 0 : 1;
}
