#include "vtkTetGenTetrahedralizer.h"
#include "tetflowAvailableMemory.h"

#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCellLocator.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkInformation.h"
#include "vtkMath.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkProbeFilter.h"
#include "vtkTriangleFilter.h"
#include "vtkUnstructuredGrid.h"

#define TETLIBRARY
#include <tetgen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

vtkStandardNewMacro(vtkTetGenTetrahedralizer);

namespace
{
// A triangulated surface's triangles and each edge's triangles: (low id,
// high id, triangle) for every side of every triangle, sorted, so that an
// edge's triangles are consecutive (the closure check counts them, the
// shells' walk crosses to the other one).
struct SurfaceEdges
{
  std::vector<std::array<vtkIdType, 3>> Triangles;
  std::vector<std::array<vtkIdType, 3>> Sides;

  explicit SurfaceEdges(vtkPolyData* surface)
  {
    const vtkIdType nt = surface->GetNumberOfPolys();
    this->Triangles.resize(nt);
    vtkCellArray* polys = surface->GetPolys();
    polys->InitTraversal();
    vtkIdType n;
    const vtkIdType* ids;
    for (vtkIdType t = 0; polys->GetNextCell(n, ids); ++t)
    {
      this->Triangles[t] = { ids[0], ids[1], ids[2] };
    }
    this->Sides.reserve(3 * nt);
    for (vtkIdType t = 0; t < nt; ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const vtkIdType a = this->Triangles[t][k], b = this->Triangles[t][(k + 1) % 3];
        this->Sides.push_back({ std::min(a, b), std::max(a, b), t });
      }
    }
    std::sort(this->Sides.begin(), this->Sides.end());
  }
};

// A lower bound on the tetrahedra TetGen makes inside a closed 2-manifold
// surface that does not intersect itself (both checked before): each
// region it meshes, over the smallest volume bound there (the global one,
// or its region's), summed; a region without a bound counts none.
//   The surface's edge-connected shells are oriented each by a walk across
// its edges; a shell's volume is its triangles' signed volumes about its
// first point (precise far from the origin).  A point is inside a shell
// where its winding number (the solid angles of the shell's triangles, van
// Oosterom and Strackee's formula, over 4 pi) is +-1, outside where it is
// 0 (on a triangle it is either, by the sign of a zero: a point there is
// found by its distance to the triangle).  Shells cannot cross, so they nest: the regions
// TetGen meshes are each shell's inside less its children's, the region of
// a point is that of the smallest shell around it, and a hole empties its
// region.  The quality bound only adds cells.  Returns 0 where no bound
// applies or the shells cannot be oriented; enclosed: the volume meshed;
// problem: why the holes and seeds cannot be placed (one on a surface,
// which TetGen may take for either side), else empty.
// edges: the surface's (SurfaceEdges).
double MeshedCellsAtLeast(vtkPolyData* surface, const SurfaceEdges& edges, double maximumVolume,
  const std::vector<double>& holes, const std::vector<double>& regions, double& enclosed, std::string& problem)
{
  enclosed = 0.0;
  problem.clear();
  bool bounded = maximumVolume > 0.0;
  for (size_t r = 0; r + 5 <= regions.size(); r += 5)
  {
    bounded = bounded || regions[r + 4] > 0.0;
  }
  if (!bounded && holes.empty() && regions.empty())
  {
    return 0.0;
  }
  const std::vector<std::array<vtkIdType, 3>>& tri = edges.Triangles;
  const std::vector<std::array<vtkIdType, 3>>& sides = edges.Sides;
  const vtkIdType nt = static_cast<vtkIdType>(tri.size());
  // (Every edge in two triangles: checked before.)
  auto other = [&](vtkIdType t, vtkIdType a, vtkIdType b) {
    const std::array<vtkIdType, 3> key = { std::min(a, b), std::max(a, b), -1 };
    auto it = std::lower_bound(sides.begin(), sides.end(), key);
    return (*it)[2] == t ? (*(it + 1))[2] : (*it)[2];
  };
  // Whether triangle t runs from a to b (as given).
  auto runs = [&](vtkIdType t, vtkIdType a, vtkIdType b) {
    for (int k = 0; k < 3; ++k)
    {
      if (tri[t][k] == a && tri[t][(k + 1) % 3] == b)
      {
        return true;
      }
    }
    return false;
  };
  std::vector<int> shellOf(nt, -1);
  std::vector<char> flipped(nt, 0);
  std::vector<std::vector<vtkIdType>> shells;
  for (vtkIdType seed = 0; seed < nt; ++seed)
  {
    if (shellOf[seed] >= 0)
    {
      continue;
    }
    const int s = static_cast<int>(shells.size());
    shells.emplace_back(1, seed);
    shellOf[seed] = s;
    for (size_t i = 0; i < shells[s].size(); ++i)
    {
      const vtkIdType t = shells[s][i];
      for (int k = 0; k < 3; ++k)
      {
        // t runs from a to b as oriented; its neighbour must run b to a.
        vtkIdType a = tri[t][k], b = tri[t][(k + 1) % 3];
        if (flipped[t])
        {
          std::swap(a, b);
        }
        const vtkIdType u = other(t, a, b);
        const char flip = runs(u, a, b) ? 1 : 0;
        if (shellOf[u] < 0)
        {
          shellOf[u] = s;
          flipped[u] = flip;
          shells[s].push_back(u);
        }
        else if (flipped[u] != flip)
        {
          return 0.0;  // not orientable (cannot be embedded without crossing itself)
        }
      }
    }
  }
  const int ns = static_cast<int>(shells.size());
  auto corners = [&](vtkIdType t, double (&p)[3][3]) {
    surface->GetPoint(tri[t][0], p[0]);
    surface->GetPoint(tri[t][flipped[t] ? 2 : 1], p[1]);
    surface->GetPoint(tri[t][flipped[t] ? 1 : 2], p[2]);
  };
  std::vector<double> volume(ns, 0.0), box(6 * ns);
  for (int s = 0; s < ns; ++s)
  {
    double o[3], p[3][3];
    surface->GetPoint(tri[shells[s][0]][0], o);
    double* b = &box[6 * s];
    b[0] = b[2] = b[4] = std::numeric_limits<double>::max();
    b[1] = b[3] = b[5] = -std::numeric_limits<double>::max();
    double six = 0.0;
    for (const vtkIdType t : shells[s])
    {
      corners(t, p);
      for (int k = 0; k < 3; ++k)
      {
        for (int d = 0; d < 3; ++d)
        {
          b[2 * d] = std::min(b[2 * d], p[k][d]);
          b[2 * d + 1] = std::max(b[2 * d + 1], p[k][d]);
          p[k][d] -= o[d];
        }
      }
      six += p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) - p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) +
        p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
    }
    volume[s] = std::fabs(six) / 6.0;
  }
  // Whether x is inside shell s (s listed in onShells where x is on it).
  std::vector<int> onShells;
  std::vector<double> tolerance(ns);
  for (int s = 0; s < ns; ++s)
  {
    const double* b = &box[6 * s];
    tolerance[s] = 1e-12 * std::sqrt((b[1] - b[0]) * (b[1] - b[0]) + (b[3] - b[2]) * (b[3] - b[2]) +
                                 (b[5] - b[4]) * (b[5] - b[4]));
  }
  auto inside = [&](const double x[3], int s) {
    const double* b = &box[6 * s];
    if (x[0] < b[0] || x[0] > b[1] || x[1] < b[2] || x[1] > b[3] || x[2] < b[4] || x[2] > b[5])
    {
      return false;
    }
    double angle = 0.0;
    for (const vtkIdType t : shells[s])
    {
      double p[3][3], len[3];
      corners(t, p);
      for (int k = 0; k < 3; ++k)
      {
        for (int d = 0; d < 3; ++d)
        {
          p[k][d] -= x[d];
        }
        len[k] = std::sqrt(p[k][0] * p[k][0] + p[k][1] * p[k][1] + p[k][2] * p[k][2]);
      }
      auto dot = [&](int i, int j) { return p[i][0] * p[j][0] + p[i][1] * p[j][1] + p[i][2] * p[j][2]; };
      const double det = p[0][0] * (p[1][1] * p[2][2] - p[1][2] * p[2][1]) -
        p[0][1] * (p[1][0] * p[2][2] - p[1][2] * p[2][0]) + p[0][2] * (p[1][0] * p[2][1] - p[1][1] * p[2][0]);
      // On the triangle (within 1e-12 of the shell's size of its plane, its
      // barycentric coordinates not below -1e-9): the winding number there
      // is 0 or 1 by the sign of a zero, not 1/2.
      double e1[3], e2[3], nrm[3];
      for (int d = 0; d < 3; ++d)
      {
        e1[d] = p[1][d] - p[0][d];
        e2[d] = p[2][d] - p[0][d];
      }
      vtkMath::Cross(e1, e2, nrm);
      const double nn = vtkMath::Dot(nrm, nrm);
      if (det * det <= tolerance[s] * tolerance[s] * nn && nn > 0.0)
      {
        bool within = true;
        for (int k = 0; k < 3; ++k)
        {
          double c[3];
          vtkMath::Cross(p[k], p[(k + 1) % 3], c);
          within = within && vtkMath::Dot(c, nrm) >= -1e-9 * nn;
        }
        if (within && (onShells.empty() || onShells.back() != s))
        {
          onShells.push_back(s);
        }
      }
      angle += 2.0 * std::atan2(det, len[0] * len[1] * len[2] + dot(0, 1) * len[2] + dot(0, 2) * len[1] +
                                       dot(1, 2) * len[0]);
    }
    return std::fabs(angle / (4.0 * vtkMath::Pi())) > 0.5;
  };
  // The smallest shell around x other than `except`, or -1: the first
  // around it by increasing volume (shells nest, so it is the innermost).
  std::vector<int> bySize(ns);
  std::iota(bySize.begin(), bySize.end(), 0);
  std::sort(bySize.begin(), bySize.end(), [&](int a, int b) { return volume[a] < volume[b]; });
  auto around = [&](const double x[3], int except) {
    for (const int s : bySize)
    {
      if (s != except && inside(x, s))
      {
        return s;
      }
    }
    return -1;
  };
  std::vector<double> regionVolume = volume;
  std::vector<int> parentOf(ns, -1);
  for (int s = 0; s < ns; ++s)
  {
    // A point of the shell that no other shell passes through: the centre
    // of its first triangle (a vertex may be another shell's too, where
    // the winding number is a corner's solid angle; a triangle's inside
    // on another shell would be a crossing, refused before).
    double p[3][3], x[3];
    corners(shells[s][0], p);
    for (int d = 0; d < 3; ++d)
    {
      x[d] = (p[0][d] + p[1][d] + p[2][d]) / 3.0;
    }
    const int parent = around(x, s);
    parentOf[s] = parent;
    if (parent >= 0)
    {
      regionVolume[parent] -= volume[s];
    }
  }
  // A hole or seed on a surface: TetGen may take either side; refused.
  auto regionOf = [&](const double* x, const char* what, size_t index) {
    onShells.clear();
    const int s = around(x, -1);
    if (!onShells.empty() && problem.empty())
    {
      problem = std::string(what) + " " + std::to_string(index) + " (" + std::to_string(x[0]) + ", " +
        std::to_string(x[1]) + ", " + std::to_string(x[2]) +
        ") lies on the surface, where TetGen may take either side";
    }
    return s;
  };
  std::vector<char> hole(ns, 0);
  for (size_t h = 0; h + 3 <= holes.size(); h += 3)
  {
    const int s = regionOf(&holes[h], "Hole", h / 3);
    if (s >= 0)
    {
      hole[s] = 1;
    }
  }
  // A region's bound: its first seed's, in the list's order (TetGen 1.5
  // floods the region from the first seed in it and no later one changes
  // it: TestMeshing checks both orders of two seeds); none if that seed
  // has none.
  std::vector<double> seeded(ns, 0.0);  // 0: no seed yet
  for (size_t r = 0; r + 5 <= regions.size(); r += 5)
  {
    const int s = regionOf(&regions[r], "Region seed", r / 5);
    if (s >= 0 && seeded[s] == 0.0)
    {
      seeded[s] = regions[r + 4] > 0.0 ? regions[r + 4] : HUGE_VAL;
    }
  }
  if (!problem.empty() || !bounded)
  {
    return 0.0;
  }
  std::vector<double> limit(ns, maximumVolume > 0.0 ? maximumVolume : HUGE_VAL);
  for (int s = 0; s < ns; ++s)
  {
    if (seeded[s] > 0.0)
    {
      limit[s] = std::min(limit[s], seeded[s]);
    }
  }
  double cells = 0.0;
  for (int s = 0; s < ns; ++s)
  {
    if (!hole[s])
    {
      enclosed += std::max(0.0, regionVolume[s]);
      cells += std::max(0.0, regionVolume[s]) / limit[s];
    }
  }
  return cells;
}
}

void vtkTetGenTetrahedralizer::AddHole(double x, double y, double z)
{
  this->Holes.insert(this->Holes.end(), { x, y, z });
  this->Modified();
}

void vtkTetGenTetrahedralizer::AddRegion(double x, double y, double z, double attribute, double maximumVolume)
{
  this->Regions.insert(this->Regions.end(), { x, y, z, attribute, maximumVolume > 0 ? maximumVolume : -1.0 });
  this->Modified();
}

void vtkTetGenTetrahedralizer::RemoveAllHolesAndRegions()
{
  this->Holes.clear();
  this->Regions.clear();
  this->Modified();
}

int vtkTetGenTetrahedralizer::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
  return 1;
}

int vtkTetGenTetrahedralizer::RequestData(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  vtkPolyData* input = vtkPolyData::GetData(inputVector[0]);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outputVector);
  // (Written so that NaN fails too.  TetGen's refinement does not end for
  // a radius-edge bound of 1 or less.)
  if (!(this->RadiusEdgeRatio == 0.0 || (this->RadiusEdgeRatio > 1.0 && std::isfinite(this->RadiusEdgeRatio))))
  {
    vtkErrorMacro("RadiusEdgeRatio must be 0 (no quality bound) or above 1, not " << this->RadiusEdgeRatio << ".");
    return 0;
  }
  if (!(this->MaximumVolume >= 0.0 && std::isfinite(this->MaximumVolume)))
  {
    vtkErrorMacro("MaximumVolume must be 0 (no bound) or positive, not " << this->MaximumVolume << ".");
    return 0;
  }
  if (this->MaximumSteinerPoints < 0)
  {
    vtkErrorMacro("MaximumSteinerPoints must be 0 (what memory holds) or positive, not "
      << this->MaximumSteinerPoints << ".");
    return 0;
  }
  for (size_t h = 0; h < this->Holes.size(); ++h)
  {
    if (!std::isfinite(this->Holes[h]))
    {
      vtkErrorMacro("Hole " << h / 3 << " has a coordinate that is not finite.");
      return 0;
    }
  }
  for (size_t r = 0; r < this->Regions.size(); ++r)
  {
    if (r % 5 < 4 && !std::isfinite(this->Regions[r]))
    {
      vtkErrorMacro("Region " << r / 5 << " has a " << (r % 5 < 3 ? "coordinate" : "attribute")
                              << " that is not finite.");
      return 0;
    }
  }
  if (!input || input->GetNumberOfPoints() < 4 || input->GetNumberOfPolys() < 4)
  {
    vtkErrorMacro("A closed surface needs at least 4 points and 4 triangles.");
    return 0;
  }
  vtkNew<vtkTriangleFilter> triangles;
  triangles->SetInputData(input);
  triangles->PassVertsOff();
  triangles->PassLinesOff();
  triangles->Update();
  vtkPolyData* surface = triangles->GetOutput();
  const vtkIdType np = surface->GetNumberOfPoints();
  const vtkIdType nf = surface->GetNumberOfPolys();

  // Closed and manifold: every edge in exactly two triangles.
  const SurfaceEdges edges(surface);
  vtkIdType open = 0, nonManifold = 0;
  for (size_t i = 0; i < edges.Sides.size();)
  {
    size_t j = i + 1;
    while (j < edges.Sides.size() && edges.Sides[j][0] == edges.Sides[i][0] && edges.Sides[j][1] == edges.Sides[i][1])
    {
      ++j;
    }
    open += j - i == 1;
    nonManifold += j - i > 2;
    i = j;
  }
  if (open || nonManifold)
  {
    vtkErrorMacro("The surface is not closed: " << open << " boundary edges and " << nonManifold
                                                << " edges in more than two triangles.");
    return 0;
  }

  // TetGen's input: points, one facet per triangle, holes, regions.
  std::vector<vtkDataArray*> arrays;
  for (int a = 0; a < surface->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = surface->GetPointData()->GetArray(a);
    if (array && array->GetName())
    {
      arrays.push_back(array);
    }
  }
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = static_cast<int>(np);
  in.pointlist = new REAL[3 * np];
  for (vtkIdType i = 0; i < np; ++i)
  {
    double x[3];
    surface->GetPoint(i, x);
    if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
    {
      vtkErrorMacro("Point " << i << " has a non-finite coordinate.");
      return 0;
    }
    std::copy(x, x + 3, in.pointlist + 3 * i);
  }
  in.numberoffacets = static_cast<int>(nf);
  in.facetlist = new tetgenio::facet[nf];
  vtkCellArray* polys = surface->GetPolys();
  polys->InitTraversal();
  vtkIdType n;
  const vtkIdType* ids;
  for (vtkIdType f = 0; polys->GetNextCell(n, ids); ++f)
  {
    tetgenio::facet& facet = in.facetlist[f];
    tetgenio::init(&facet);
    facet.numberofpolygons = 1;
    facet.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&facet.polygonlist[0]);
    facet.polygonlist[0].numberofvertices = 3;
    facet.polygonlist[0].vertexlist = new int[3];
    for (int k = 0; k < 3; ++k)
    {
      facet.polygonlist[0].vertexlist[k] = static_cast<int>(ids[k]);
    }
  }
  if (!this->Holes.empty())
  {
    in.numberofholes = static_cast<int>(this->Holes.size() / 3);
    in.holelist = new REAL[this->Holes.size()];
    std::copy(this->Holes.begin(), this->Holes.end(), in.holelist);
  }
  if (!this->Regions.empty())
  {
    in.numberofregions = static_cast<int>(this->Regions.size() / 5);
    in.regionlist = new REAL[this->Regions.size()];
    std::copy(this->Regions.begin(), this->Regions.end(), in.regionlist);
  }

  // A surface that intersects itself makes TetGen 1.5 free its memory and
  // then throw, and the unwinding frees it again: a crash, not an exception
  // to catch.  TetGen's own check (-d) finds such faces and returns.
  {
    tetgenio intersecting;
    std::string check = "pzdQ";
    tetrahedralize(&check[0], &in, &intersecting);
    if (intersecting.numberoftrifaces > 0)
    {
      vtkErrorMacro("The surface intersects itself (" << intersecting.numberoftrifaces
                                                      << " of its triangles cross others).");
      return 0;
    }
  }

  // A volume bound that asks for more cells than memory holds (or than
  // TetGen's int counts) is refused here: TetGen out of memory frees its
  // memory and throws, as on a self-intersecting surface (above), and the
  // unwinding frees it again.  TetGen and the output take ~300 bytes a cell.
  // (Not with PreserveSurface: TetGen then splits no boundary face, and a
  // thin region meets no volume bound: a 10 x 10 x 0.05 box, 6 cells at
  // any bound, where its volume over 1e-3 is 5000.)
  {
    double enclosed = 0.0;
    std::string problem;
    const double bound =
      MeshedCellsAtLeast(surface, edges, this->MaximumVolume, this->Holes, this->Regions, enclosed, problem);
    if (!problem.empty())
    {
      vtkErrorMacro(<< problem << ".");
      return 0;
    }
    const double cells = this->PreserveSurface ? 0.0 : bound;
    const double need = 300.0 * cells, available = tetflow::AvailableMemory();
    if (cells > std::numeric_limits<int>::max() || (available > 0.0 && need > 0.8 * available))
    {
      vtkErrorMacro("The volume bounds ask for at least " << cells << " tetrahedra (the regions meshed enclose "
                                                           << enclosed << "): about " << need / 1e9 << " GB, with "
                                                           << available / 1e9
                                                           << " GB available (and TetGen counts to 2^31).");
      return 0;
    }
  }

  // (Fixed notation at full precision: TetGen reads the numbers glued to
  // the switch letters.)
  std::ostringstream switches;
  switches << std::fixed << std::setprecision(17);
  switches << "pzQ";  // PLC, zero-based, quiet
  if (this->RadiusEdgeRatio > 0.0)
  {
    switches << "q" << this->RadiusEdgeRatio;
  }
  if (this->MaximumVolume > 0.0)
  {
    switches << "a" << this->MaximumVolume;
  }
  if (!this->Regions.empty())
  {
    switches << "Aa";  // region attributes, per-region volume limits
  }
  if (this->PreserveSurface)
  {
    switches << "Y";
  }
  // The points TetGen may add: what memory holds (as the bound above, at
  // ~7 cells a point), the user's limit, and few enough that the cells
  // stay below 2^31.
  double steiner = static_cast<double>(std::numeric_limits<int>::max() / 8);
  const double available = tetflow::AvailableMemory();
  if (available > 0.0)
  {
    steiner = std::min(steiner, std::floor(0.8 * available / (300.0 * 7.0)));
  }
  if (this->MaximumSteinerPoints > 0)
  {
    steiner = std::min(steiner, static_cast<double>(this->MaximumSteinerPoints));
  }
  const int steinerLimit = std::max(1, static_cast<int>(steiner));
  switches << "S" << steinerLimit;
  std::string options = switches.str();
  try
  {
    tetrahedralize(&options[0], &in, &out);
  }
  catch (int code)
  {
    const char* why = code == 1 ? "out of memory"
      : code == 3             ? "the surface intersects itself"
      : code == 4 || code == 5 ? "the surface has features too small (or overlapping facets)"
                                : "TetGen failed";
    vtkErrorMacro("TetGen (switches " << options << ") stopped with code " << code << ": " << why << ".");
    return 0;
  }
  if (out.numberoftetrahedra == 0)
  {
    vtkErrorMacro("TetGen produced no tetrahedra.");
    return 0;
  }
  if (out.numberofpoints - in.numberofpoints >= steinerLimit)
  {
    vtkErrorMacro("TetGen reached its limit of " << steinerLimit << " added points ("
      << (this->MaximumSteinerPoints > 0 && steinerLimit == this->MaximumSteinerPoints
             ? "MaximumSteinerPoints"
             : "what the memory available holds")
      << ") before the volume and quality bounds were met.");
    return 0;
  }

  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(out.numberofpoints);
  for (int i = 0; i < out.numberofpoints; ++i)
  {
    points->SetPoint(i, out.pointlist + 3 * i);
  }
  output->SetPoints(points);
  vtkNew<vtkCellArray> cells;
  cells->AllocateExact(out.numberoftetrahedra, 4 * out.numberoftetrahedra);
  for (int t = 0; t < out.numberoftetrahedra; ++t)
  {
    const int* v = out.tetrahedronlist + out.numberofcorners * t;
    vtkIdType tet[4] = { v[0], v[1], v[2], v[3] };
    // Positive orientation: (p1 - p0) . ((p2 - p0) x (p3 - p0)) > 0.
    const double* p0 = out.pointlist + 3 * v[0];
    double e[3][3];
    for (int k = 0; k < 3; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        e[k][d] = out.pointlist[3 * v[k + 1] + d] - p0[d];
      }
    }
    const double sixV = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    if (sixV < 0.0)
    {
      std::swap(tet[1], tet[2]);
    }
    cells->InsertNextCell(4, tet);
  }
  output->SetCells(VTK_TETRA, cells);
  if (!arrays.empty())
  {
    this->InterpolatePointData(surface, in, output);
  }
  if (out.numberoftetrahedronattributes > 0)
  {
    vtkNew<vtkDoubleArray> region;
    region->SetName("RegionAttribute");
    region->SetNumberOfTuples(out.numberoftetrahedra);
    for (int t = 0; t < out.numberoftetrahedra; ++t)
    {
      region->SetValue(t, out.tetrahedronattributelist[out.numberoftetrahedronattributes * t]);
    }
    output->GetCellData()->AddArray(region);
  }
  return 1;
}

void vtkTetGenTetrahedralizer::InterpolatePointData(
  vtkPolyData* surface, tetgenio& in, vtkUnstructuredGrid* output)
{
  // TetGen does not carry point data to the points it adds.  The input's
  // data lives on the surface only; it is extended linearly over the
  // constrained tetrahedralization of the input's own points ('pY': no
  // quality points), and each point of the output takes the value there
  // (barycentric, so a field linear in space is reproduced exactly).
  tetgenio coarse;
  std::string options = "pzQY";
  try
  {
    tetrahedralize(&options[0], &in, &coarse);
  }
  catch (int)
  {
    vtkWarningMacro("The point data could not be interpolated (TetGen failed on the coarse mesh).");
    return;
  }
  vtkNew<vtkUnstructuredGrid> source;
  vtkNew<vtkPoints> points;
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(coarse.numberofpoints);
  for (int i = 0; i < coarse.numberofpoints; ++i)
  {
    points->SetPoint(i, coarse.pointlist + 3 * i);
  }
  source->SetPoints(points);
  vtkNew<vtkCellArray> cells;
  for (int t = 0; t < coarse.numberoftetrahedra; ++t)
  {
    const int* v = coarse.tetrahedronlist + coarse.numberofcorners * t;
    const vtkIdType tet[4] = { v[0], v[1], v[2], v[3] };
    cells->InsertNextCell(4, tet);
  }
  source->SetCells(VTK_TETRA, cells);
  // The coarse mesh's points are the input's (plus, rarely, a few that
  // TetGen needs to recover the surface: they take their nearest input point's values).
  const vtkIdType np = surface->GetNumberOfPoints();
  for (int a = 0; a < surface->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* array = surface->GetPointData()->GetArray(a);
    if (!array || !array->GetName())
    {
      continue;
    }
    vtkNew<vtkDoubleArray> values;
    values->SetName(array->GetName());
    values->SetNumberOfComponents(array->GetNumberOfComponents());
    values->SetNumberOfTuples(coarse.numberofpoints);
    for (int i = 0; i < coarse.numberofpoints; ++i)
    {
      const vtkIdType from = i < np ? i : surface->FindPoint(coarse.pointlist + 3 * i);
      for (int c = 0; c < array->GetNumberOfComponents(); ++c)
      {
        values->SetComponent(i, c, array->GetComponent(from, c));
      }
    }
    source->GetPointData()->AddArray(values);
  }
  vtkNew<vtkUnstructuredGrid> target;
  target->SetPoints(output->GetPoints());
  vtkNew<vtkProbeFilter> probe;
  probe->SetInputData(target);
  probe->SetSourceData(source);
  vtkNew<vtkCellLocator> locator;  // sturdier than the default walk on slivers
  probe->SetCellLocatorPrototype(locator);
  probe->ComputeToleranceOff();
  probe->SetTolerance(1e-6 * output->GetLength());
  probe->Update();
  vtkDataSet* probed = probe->GetOutput();
  for (int a = 0; a < source->GetPointData()->GetNumberOfArrays(); ++a)
  {
    vtkDataArray* values = probed->GetPointData()->GetArray(source->GetPointData()->GetArrayName(a));
    if (values)
    {
      output->GetPointData()->AddArray(values);
    }
  }
  if (vtkDataArray* scalars = surface->GetPointData()->GetScalars())
  {
    if (scalars->GetName())
    {
      output->GetPointData()->SetActiveScalars(scalars->GetName());
    }
  }
}

void vtkTetGenTetrahedralizer::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "MaximumVolume: " << this->MaximumVolume << "\n";
  os << indent << "RadiusEdgeRatio: " << this->RadiusEdgeRatio << "\n";
  os << indent << "PreserveSurface: " << this->PreserveSurface << "\n";
  os << indent << "MaximumSteinerPoints: " << this->MaximumSteinerPoints << "\n";
  os << indent << "Holes: " << this->Holes.size() / 3 << ", Regions: " << this->Regions.size() / 5 << "\n";
}
