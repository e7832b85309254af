#include "tetflowPreparedMesh.h"
#include "vtkDelaunayCheck.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkDataSet.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPoints.h"
#include "vtkSMPTools.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <string>

namespace tetflow
{

namespace
{
// A tetrahedron's edges from its first vertex, e_k = p_{k+1} - p_0, and the
// cofactors of the matrix they form (c12 = e1 x e2, c20 = e2 x e0, c01 =
// e0 x e1): det = e0 . c12, and the x with e_k . x = b_k is
// (b0 c12 + b1 c20 + b2 c01) / det (Cramer's rule, relative to p0: no
// cancellation).
struct EdgeFrame
{
  double E[3][3], C12[3], C20[3], C01[3], Det;
};

void EdgeFrameOf(const double* points, const int32_t* v, EdgeFrame& f)
{
  const double* p0 = &points[3 * v[0]];
  for (int k = 0; k < 3; ++k)
  {
    for (int d = 0; d < 3; ++d)
    {
      f.E[k][d] = points[3 * v[k + 1] + d] - p0[d];
    }
  }
  const auto& e = f.E;
  for (int d = 0; d < 3; ++d)
  {
    const int a = (d + 1) % 3, b = (d + 2) % 3;
    f.C12[d] = e[1][a] * e[2][b] - e[1][b] * e[2][a];
    f.C20[d] = e[2][a] * e[0][b] - e[2][b] * e[0][a];
    f.C01[d] = e[0][a] * e[1][b] - e[0][b] * e[1][a];
  }
  f.Det = e[0][0] * f.C12[0] + e[0][1] * f.C12[1] + e[0][2] * f.C12[2];
}
}

bool PreparedMesh::Build(vtkDataSet* input, vtkDataArray* scalars, std::string& error)
{
  static std::atomic<uint64_t> builds{ 0 };
  this->Serial = ++builds;
  this->NumberOfPoints = this->NumberOfTets = 0;
  this->Points.clear();
  this->Tets.clear();
  this->CellIds.clear();
  this->Scalars.clear();
  this->CellScalars = false;
  this->ScalarRange[0] = 0.0;
  this->ScalarRange[1] = 1.0;
  {
    std::lock_guard<std::mutex> guard(this->Lock);
    this->SphereCache.clear();
    this->CentroidCache.clear();
    this->GradientCache.clear();
    this->NeighborCache.clear();
    this->InteriorFaceCache.clear();
    this->ViolationCache = -1;
  }
  if (!input)
  {
    error = "no input";
    return false;
  }
  const vtkIdType np = input->GetNumberOfPoints();
  const vtkIdType nc = input->GetNumberOfCells();
  if (np >= std::numeric_limits<int32_t>::max())
  {
    error = "more than 2^31 points";
    return false;
  }
  if (nc >= (vtkIdType(1) << 29))
  {
    error = "more than 2^29 cells";  // 4 faces a tetrahedron indexed in int32
    return false;
  }
  this->NumberOfPoints = np;
  this->Points.resize(3 * np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    input->GetPoint(i, &this->Points[3 * i]);
  }
  this->Tets.reserve(4 * nc);
  this->CellIds.reserve(nc);
  auto* ug = vtkUnstructuredGrid::SafeDownCast(input);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < nc; ++c)
  {
    if (input->GetCellType(c) != VTK_TETRA)
    {
      continue;
    }
    const vtkIdType* pts;
    vtkIdType n;
    if (ug)
    {
      ug->GetCellPoints(c, n, pts);
    }
    else
    {
      input->GetCellPoints(c, ids);
      n = ids->GetNumberOfIds();
      pts = ids->GetPointer(0);
    }
    if (n != 4)
    {
      continue;
    }
    int32_t v[4];
    for (int k = 0; k < 4; ++k)
    {
      // (The sorts build this straight from their input, with no
      // preprocessor in front to have checked it.)
      if (pts[k] < 0 || pts[k] >= np)
      {
        error = "cell " + std::to_string(c) + " references point " + std::to_string(pts[k]) + ", but there are " +
          std::to_string(np) + " points";
        this->Tets.clear();
        this->CellIds.clear();
        return false;
      }
      v[k] = static_cast<int32_t>(pts[k]);
    }
    // Positive orientation: (p1-p0) . ((p2-p0) x (p3-p0)) > 0.
    const double* p0 = &this->Points[3 * v[0]];
    double e[3][3];
    for (int k = 0; k < 3; ++k)
    {
      for (int d = 0; d < 3; ++d)
      {
        e[k][d] = this->Points[3 * v[k + 1] + d] - p0[d];
      }
    }
    const double sixV = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
      e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) +
      e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
    if (sixV < 0.0)
    {
      std::swap(v[1], v[2]);
    }
    this->Tets.insert(this->Tets.end(), v, v + 4);
    this->CellIds.push_back(static_cast<int32_t>(c));
  }
  this->NumberOfTets = static_cast<vtkIdType>(this->CellIds.size());
  input->GetBounds(this->Bounds);
  std::vector<int32_t> newPoint;  // old point id -> new
  this->SpatialOrder(newPoint);

  if (scalars)
  {
    const vtkIdType nt = scalars->GetNumberOfTuples();
    if (nt == np && !(nt == nc && np != nc))
    {
      this->CellScalars = false;
      this->Scalars.resize(np);
      for (vtkIdType i = 0; i < np; ++i)
      {
        this->Scalars[newPoint[i]] = static_cast<float>(scalars->GetComponent(i, 0));
      }
    }
    else if (nt == nc)
    {
      this->CellScalars = true;
      this->Scalars.resize(this->NumberOfTets);
      for (vtkIdType t = 0; t < this->NumberOfTets; ++t)
      {
        this->Scalars[t] = static_cast<float>(scalars->GetComponent(this->CellIds[t], 0));
      }
    }
    else
    {
      error = "the scalar array has " + std::to_string(nt) + " tuples for " +
        std::to_string(np) + " points and " + std::to_string(nc) + " cells";
      return false;
    }
    double lo = std::numeric_limits<double>::max(), hi = -lo;
    for (float s : this->Scalars)
    {
      if (std::isfinite(s))
      {
        lo = std::min<double>(lo, s);
        hi = std::max<double>(hi, s);
      }
    }
    if (lo > hi)
    {
      lo = 0.0;
      hi = 1.0;
    }
    this->ScalarRange[0] = lo;
    this->ScalarRange[1] = hi;
  }
  return true;
}

void PreparedMesh::SpatialOrder(std::vector<int32_t>& newPoint)
{
  // Where consecutive tetrahedra lie far apart (more than 4 edge lengths
  // on average: a mesher's output order; grids split cell by cell are at
  // ~0.75, and keep their order, which serves them better), tetrahedra are
  // renumbered by the Morton code of their centroids (21 bits an axis over
  // the bounds of the points) and points in order of first use: the
  // visibility order, the tiles and the face sweeps then walk memory about
  // as they walk space.
  const vtkIdType n = this->NumberOfTets, np = this->NumberOfPoints;
  auto centroid = [this](vtkIdType t, double c[3]) {
    for (int d = 0; d < 3; ++d)
    {
      c[d] = 0.0;
      for (int k = 0; k < 4; ++k)
      {
        c[d] += 0.25 * this->Points[3 * this->Tets[4 * t + k] + d];
      }
    }
  };
  double step = 0.0, edge = 0.0, previous[3] = { 0, 0, 0 };
  for (vtkIdType t = 0; t < n; ++t)
  {
    double c[3];
    centroid(t, c);
    const double* a = &this->Points[3 * this->Tets[4 * t]];
    const double* b = &this->Points[3 * this->Tets[4 * t + 1]];
    edge += std::sqrt((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]) + (b[2] - a[2]) * (b[2] - a[2]));
    if (t > 0)
    {
      step += std::sqrt((c[0] - previous[0]) * (c[0] - previous[0]) +
        (c[1] - previous[1]) * (c[1] - previous[1]) + (c[2] - previous[2]) * (c[2] - previous[2]));
    }
    std::copy(c, c + 3, previous);
  }
  if (!(step > 4.0 * edge))  // (also for NaN sums: keep the order)
  {
    newPoint.resize(np);
    for (vtkIdType i = 0; i < np; ++i)
    {
      newPoint[i] = static_cast<int32_t>(i);
    }
    return;
  }
  double lo[3], scale[3];
  for (int d = 0; d < 3; ++d)
  {
    double a = std::numeric_limits<double>::infinity(), b = -a;
    for (vtkIdType i = 0; i < np; ++i)
    {
      const double x = this->Points[3 * i + d];
      if (std::isfinite(x))
      {
        a = std::min(a, x);
        b = std::max(b, x);
      }
    }
    lo[d] = a;
    scale[d] = b > a ? 2097151.0 / (b - a) : 0.0;
  }
  auto spread = [](uint64_t x) {
    // The 21 bits of x to every third bit.
    x &= 0x1fffff;
    x = (x | x << 32) & 0x1f00000000ffffULL;
    x = (x | x << 16) & 0x1f0000ff0000ffULL;
    x = (x | x << 8) & 0x100f00f00f00f00fULL;
    x = (x | x << 4) & 0x10c30c30c30c30c3ULL;
    x = (x | x << 2) & 0x1249249249249249ULL;
    return x;
  };
  std::vector<std::pair<uint64_t, int32_t>> keys(n);
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      uint64_t code = 0;
      double c[3];
      centroid(t, c);
      for (int d = 0; d < 3; ++d)
      {
        const double u = (c[d] - lo[d]) * scale[d];
        const uint64_t q = u >= 0.0 && u <= 2097151.0 ? static_cast<uint64_t>(u) : 0;
        code |= spread(q) << d;
      }
      keys[t] = { code, static_cast<int32_t>(t) };
    }
  });
  vtkSMPTools::Sort(keys.begin(), keys.end());
  std::vector<int32_t> tets(4 * n);
  std::vector<int32_t> cellIds(n);
  newPoint.assign(np, -1);
  int32_t next = 0;
  for (vtkIdType t = 0; t < n; ++t)
  {
    const int32_t old = keys[t].second;
    cellIds[t] = this->CellIds[old];
    for (int k = 0; k < 4; ++k)
    {
      int32_t& p = newPoint[this->Tets[4 * old + k]];
      if (p < 0)
      {
        p = next++;
      }
      tets[4 * t + k] = p;
    }
  }
  for (int32_t& p : newPoint)
  {
    if (p < 0)
    {
      p = next++;  // used by no tetrahedron: after the others
    }
  }
  std::vector<double> points(3 * np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    std::copy(&this->Points[3 * i], &this->Points[3 * i] + 3, &points[3 * newPoint[i]]);
  }
  this->Tets.swap(tets);
  this->CellIds.swap(cellIds);
  this->Points.swap(points);
}

const std::vector<double>& PreparedMesh::Circumspheres() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  if (!this->SphereCache.empty() || this->NumberOfTets == 0)
  {
    return this->SphereCache;
  }
  this->SphereCache.resize(4 * this->NumberOfTets);
  vtkSMPTools::For(0, this->NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      // Centre c = p0 + x with 2 e_k . x = |e_k|^2 (k = 1..3), solved by
      // Cramer's rule in coordinates relative to p0 (no cancellation).
      const int32_t* v = &this->Tets[4 * t];
      const double* p0 = &this->Points[3 * v[0]];
      EdgeFrame f;
      EdgeFrameOf(this->Points.data(), v, f);
      const auto& e = f.E;
      const double det = f.Det;
      double r[3];
      for (int k = 0; k < 3; ++k)
      {
        r[k] = 0.5 * (e[k][0] * e[k][0] + e[k][1] * e[k][1] + e[k][2] * e[k][2]);
      }
      double* s = &this->SphereCache[4 * t];
      if (det == 0.0)
      {
        // Flat tetrahedron: use the centroid and the farthest vertex.
        for (int d = 0; d < 3; ++d)
        {
          s[d] = p0[d] + 0.25 * (e[0][d] + e[1][d] + e[2][d]);
        }
        s[3] = 0.0;
        for (int k = 0; k < 4; ++k)
        {
          const double* p = &this->Points[3 * v[k]];
          const double dx = p[0] - s[0], dy = p[1] - s[1], dz = p[2] - s[2];
          s[3] = std::max(s[3], dx * dx + dy * dy + dz * dz);
        }
        continue;
      }
      double x[3];
      for (int d = 0; d < 3; ++d)
      {
        x[d] = (r[0] * f.C12[d] + r[1] * f.C20[d] + r[2] * f.C01[d]) / det;
        s[d] = p0[d] + x[d];
      }
      s[3] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
    }
  });
  return this->SphereCache;
}

const std::vector<double>& PreparedMesh::Centroids() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  if (!this->CentroidCache.empty() || this->NumberOfTets == 0)
  {
    return this->CentroidCache;
  }
  this->CentroidCache.resize(3 * this->NumberOfTets);
  vtkSMPTools::For(0, this->NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      for (int d = 0; d < 3; ++d)
      {
        double sum = 0.0;
        for (int k = 0; k < 4; ++k)
        {
          sum += this->Points[3 * this->Tets[4 * t + k] + d];
        }
        this->CentroidCache[3 * t + d] = 0.25 * sum;
      }
    }
  });
  return this->CentroidCache;
}

const std::vector<float>& PreparedMesh::ScalarGradients() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  if (!this->GradientCache.empty() || this->NumberOfTets == 0)
  {
    return this->GradientCache;
  }
  this->GradientCache.assign(3 * this->NumberOfTets, 0.0f);
  if (this->CellScalars)
  {
    return this->GradientCache;
  }
  vtkSMPTools::For(0, this->NumberOfTets, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      // g from g . e_k = s_k - s_0 (Cramer's rule on the edges from p0).
      const int32_t* v = &this->Tets[4 * t];
      const double* p0 = &this->Points[3 * v[0]];
      const double s0 = this->Scalars[v[0]];
      EdgeFrame f;
      EdgeFrameOf(this->Points.data(), v, f);
      const double ds[3] = { this->Scalars[v[1]] - s0, this->Scalars[v[2]] - s0, this->Scalars[v[3]] - s0 };
      const double det = f.Det;
      if (det != 0.0)
      {
        for (int d = 0; d < 3; ++d)
        {
          this->GradientCache[3 * t + d] =
            static_cast<float>((ds[0] * f.C12[d] + ds[1] * f.C20[d] + ds[2] * f.C01[d]) / det);
        }
      }
    }
  });
  return this->GradientCache;
}

size_t PreparedMesh::MemoryBytes() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  return VectorBytes(this->Points, this->Tets, this->CellIds, this->Scalars, this->SphereCache,
    this->CentroidCache, this->GradientCache, this->NeighborCache, this->InteriorFaceCache, this->BoundaryFaceCache, this->GapFaceCache);
}

const std::vector<int32_t>& PreparedMesh::Neighbors() const
{
  std::lock_guard<std::mutex> guard(this->Lock);
  if (!this->NeighborCache.empty() || this->NumberOfTets == 0)
  {
    return this->NeighborCache;
  }
  // Sort the 4n faces by their sorted vertex triple; equal neighbours in the
  // sorted list are the two sides of an interior face.
  struct Face
  {
    std::array<int32_t, 3> Key;
    int64_t Slot;  // 4 * tet + opposite vertex
  };
  const vtkIdType n = this->NumberOfTets;
  std::vector<Face> faces(4 * n);
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* v = &this->Tets[4 * t];
      for (int k = 0; k < 4; ++k)
      {
        std::array<int32_t, 3> key;
        int m = 0;
        for (int j = 0; j < 4; ++j)
        {
          if (j != k)
          {
            key[m++] = v[j];
          }
        }
        std::sort(key.begin(), key.end());
        faces[4 * t + k] = { key, 4 * t + k };
      }
    }
  });
  vtkSMPTools::Sort(faces.begin(), faces.end(),
    [](const Face& a, const Face& b) { return a.Key < b.Key || (a.Key == b.Key && a.Slot < b.Slot); });
  this->NeighborCache.assign(4 * n, -1);
  for (size_t i = 0; i < faces.size();)
  {
    size_t j = i + 1;
    while (j < faces.size() && faces[j].Key == faces[i].Key)
    {
      ++j;
    }
    if (j - i == 2)
    {
      this->NeighborCache[faces[i].Slot] = static_cast<int32_t>(faces[i + 1].Slot / 4);
      this->NeighborCache[faces[i + 1].Slot] = static_cast<int32_t>(faces[i].Slot / 4);
    }
    i = j;
  }
  this->InteriorFaceCache.assign(4 * n, NoNeighbor);
  vtkSMPTools::For(0, n, [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType t = begin; t < end; ++t)
    {
      const int32_t* v = &this->Tets[4 * t];
      double p[4][3];
      this->TetPoints(t, p);
      for (int k = 0; k < 4; ++k)
      {
        const int rank = (v[0] < v[k]) + (v[1] < v[k]) + (v[2] < v[k]) + (v[3] < v[k]);
        uint8_t code = NoNeighbor;
        const int32_t u = this->NeighborCache[4 * t + k];
        for (int kk = 0; u >= 0 && kk < 4; ++kk)
        {
          if (this->NeighborCache[4 * u + kk] != t)
          {
            continue;
          }
          double nrm[3];
          const double* a = p[FaceNormal(p, v, k, nrm)];
          const double* o = p[k];
          const double d = nrm[0] * (o[0] - a[0]) + nrm[1] * (o[1] - a[1]) + nrm[2] * (o[2] - a[2]);
          const int side = d > 0.0 ? FaceSidePositive : (d < 0.0 ? FaceSideNegative : 0);
          code = static_cast<uint8_t>(kk | side << 2);
        }
        this->InteriorFaceCache[4 * t + k] = static_cast<uint8_t>(code | rank << 6);
      }
    }
  });
  this->BoundaryFaceCache.clear();
  for (vtkIdType f = 0; f < 4 * n; ++f)
  {
    if (this->NeighborCache[f] < 0)
    {
      this->BoundaryFaceCache.push_back(static_cast<int32_t>(f));
    }
  }
  this->BoundaryFaceCache.shrink_to_fit();
  // The boundary faces a gap can begin or end at: not those in a plane of
  // the points' bounding box.  Such a plane supports the convex hull, so a
  // face in it is on the hull's boundary, which a line crosses at most
  // twice: a ray enters the mesh there first or leaves it last, never
  // leaves and re-enters (exact: coordinates compared, not computed).
  double lo[3] = { INFINITY, INFINITY, INFINITY }, hi[3] = { -INFINITY, -INFINITY, -INFINITY };
  for (vtkIdType i = 0; i < this->NumberOfPoints; ++i)
  {
    for (int d = 0; d < 3; ++d)
    {
      lo[d] = std::min(lo[d], this->Points[3 * i + d]);
      hi[d] = std::max(hi[d], this->Points[3 * i + d]);
    }
  }
  this->GapFaceCache.clear();
  for (const int32_t f : this->BoundaryFaceCache)
  {
    const int32_t* v = &this->Tets[4 * (f / 4)];
    const int k = f % 4;
    bool onBox = false;
    for (int d = 0; d < 3 && !onBox; ++d)
    {
      for (const double plane : { lo[d], hi[d] })
      {
        bool all = true;
        for (int m = 1; m < 4; ++m)
        {
          all = all && this->Points[3 * v[(k + m) % 4] + d] == plane;
        }
        onBox = onBox || all;
      }
    }
    if (!onBox)
    {
      this->GapFaceCache.push_back(f);
    }
  }
  this->GapFaceCache.shrink_to_fit();
  return this->NeighborCache;
}

const std::vector<int32_t>& PreparedMesh::BoundaryFaces() const
{
  this->Neighbors();
  std::lock_guard<std::mutex> guard(this->Lock);
  return this->BoundaryFaceCache;
}

const std::vector<int32_t>& PreparedMesh::GapFaces() const
{
  this->Neighbors();
  std::lock_guard<std::mutex> guard(this->Lock);
  return this->GapFaceCache;
}

const std::vector<uint8_t>& PreparedMesh::InteriorFaces() const
{
  this->Neighbors();
  std::lock_guard<std::mutex> guard(this->Lock);
  return this->InteriorFaceCache;
}

vtkIdType PreparedMesh::DelaunayViolations() const
{
  {
    std::lock_guard<std::mutex> guard(this->Lock);
    if (this->ViolationCache >= 0)
    {
      return this->ViolationCache;
    }
  }
  const auto& nb = this->Neighbors();
  vtkIdType cospherical = 0, interior = 0;
  const vtkIdType violations = vtkDelaunayCheck::CountViolations(
    this->Points.data(), this->Tets.data(), this->NumberOfTets, nb.data(), cospherical, interior);
  std::lock_guard<std::mutex> guard(this->Lock);
  this->ViolationCache = violations + cospherical;
  return this->ViolationCache;
}

}
