// PreparedMesh::InteriorFaces and FaceNormal, which the topological sort
// reads instead of recomputing each frame which side of a face's plane each
// of its two tetrahedra's opposite vertices lies on:
//  - every face with a neighbour names the neighbour's face that points
//    back at it (bits 0-1), and faces without one have bits 0-5 set;
//  - bits 2-3 are the side of the tetrahedron's own opposite vertex against
//    the face's normal from its vertices in increasing id order (recomputed
//    here independently, from the points);
//  - bits 6-7 of face k are the rank of vertex k among the four by id;
//  - FaceNormal gives both tetrahedra of a face the same plane, bit for bit;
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

#include <algorithm>
#include <cstdio>
#include <cstring>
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
      // Bits 6-7: the rank of vertex k among the four by id.
      const int rank = (v[0] < v[k]) + (v[1] < v[k]) + (v[2] < v[k]) + (v[3] < v[k]);
      errors += (code >> 6) != rank;
      if (u < 0)
      {
        errors += (code & 0x3F) != PreparedMesh::NoNeighbor;
        continue;
      }
      const int kk = code & 3;
      errors += nb[4 * u + kk] != t;
      // The normal from the face's vertices in increasing id order,
      // written out here.
      int32_t f[3] = { v[(k + 1) % 4], v[(k + 2) % 4], v[(k + 3) % 4] };
      std::sort(f, f + 3);
      const double* a = &mesh.Points[3 * f[0]];
      const double* b = &mesh.Points[3 * f[1]];
      const double* c = &mesh.Points[3 * f[2]];
      const double nrm[3] = { (b[1] - a[1]) * (c[2] - a[2]) - (b[2] - a[2]) * (c[1] - a[1]),
        (b[2] - a[2]) * (c[0] - a[0]) - (b[0] - a[0]) * (c[2] - a[2]),
        (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]) };
      const int own = SideOf(nrm, a, &mesh.Points[3 * v[k]]);
      errors += ((code >> 2) & 3) != own;
      errors += ((code >> 4) & 3) != 0;
      // The neighbour's plane of the face: the same bits.
      double mine[3], theirs[3], pt[4][3], pu[4][3];
      mesh.TetPoints(t, pt);
      mesh.TetPoints(u, pu);
      const int fa = PreparedMesh::FaceNormal(pt, v, k, mine);
      const int fb = PreparedMesh::FaceNormal(pu, &mesh.Tets[4 * u], kk, theirs);
      errors += std::memcmp(mine, theirs, sizeof(mine)) != 0 || v[fa] != mesh.Tets[4 * u + fb];
      errors += std::memcmp(mine, nrm, sizeof(mine)) != 0 || v[fa] != f[0];
      if (u < t)
      {
        continue;
      }
      ++interior;
      const int other = SideOf(nrm, a, &mesh.Points[3 * mesh.Tets[4 * u + kk]]);
      errors += ((faces[4 * u + kk] >> 2) & 3) != other;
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
