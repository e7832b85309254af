// The view-independent part of step I, cached in flat arrays: vertex
// coordinates, connectivity of positively oriented tetrahedra, one scalar
// per point or per cell, and, built on first use, the circumscribing
// spheres, centroids and face adjacency that the visibility sorts need.

#ifndef tetflowPreparedMesh_h
#define tetflowPreparedMesh_h

#include "vtkType.h"

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

class vtkDataSet;
class vtkDataArray;

namespace tetflow
{
/** Bytes held by vectors (their capacity). */
template <typename... V>
size_t VectorBytes(const V&... v)
{
  return (size_t(0) + ... + (v.capacity() * sizeof(typename V::value_type)));
}

struct PreparedMesh
{
  PreparedMesh() = default;
  PreparedMesh(const PreparedMesh&) = delete;
  PreparedMesh& operator=(const PreparedMesh&) = delete;

  vtkIdType NumberOfPoints = 0;
  vtkIdType NumberOfTets = 0;
  std::vector<double> Points;       // 3 per point
  std::vector<int32_t> Tets;        // 4 per tetrahedron
  std::vector<int32_t> CellIds;     // tetrahedron -> cell id of the dataset it came from (< 2^29)
  std::vector<float> Scalars;       // per point, or per tetrahedron when CellScalars
  bool CellScalars = false;
  double Bounds[6] = { 0, 0, 0, 0, 0, 0 };
  double ScalarRange[2] = { 0, 1 };
  /** Unique to each Build (never 0 after one; 0 for a mesh filled in by
   *  hand): what a renderer compares to know the mesh is the one it saw. */
  uint64_t Serial = 0;

  /** Copies the tetrahedra of a dataset (other cells are skipped) and,
   *  if scalars is given, its values (point or cell, by tuple count).
   *  Returns false with a message when the input cannot be used. */
  bool Build(vtkDataSet* input, vtkDataArray* scalars, std::string& error);

  // Lazily built helpers (thread-safe).
  const std::vector<double>& Circumspheres() const;  // cx, cy, cz, r^2 per tet
  const std::vector<double>& Centroids() const;      // x, y, z per tet
  /** The gradient of the linear scalar in each tet (3 per tet; zero for
   *  cell scalars and flat tets). */
  const std::vector<float>& ScalarGradients() const;
  /** Bytes held by the arrays and caches. */
  size_t MemoryBytes() const;
  /** Neighbour across the face opposite vertex k (4 per tet), -1 on the
   *  boundary or where more than two tetrahedra share a face. */
  const std::vector<int32_t>& Neighbors() const;
  /** For each face (4 per tet) with a neighbour: bits 0-1, which face of
   *  the neighbour it is; bits 2-3, the side of the face's plane, as
   *  FaceNormal orients it, that this tet's opposite vertex lies on
   *  (FaceSidePositive, FaceSideNegative, or 0 on the plane); bits 0-5 all
   *  set without a neighbour.  Bits 6-7 of face k, on every face: the rank
   *  of vertex k among the tet's four by id (FaceNormal's order, for the
   *  sort's vector kernel).  View-independent, so the topological sort
   *  does not recompute them each frame. */
  const std::vector<uint8_t>& InteriorFaces() const;
  static constexpr int FaceSidePositive = 1, FaceSideNegative = 2;
  static constexpr uint8_t NoNeighbor = 0x3F;  // bits 0-5 of a face without one
  /** The normal of face k (opposite vertex k) of a tet, not normalized,
   *  from its points p (in its vertex order) and their ids v, with the
   *  face's vertices taken in increasing id order whatever the tet's order:
   *  both tets of a face compute the same plane to the last bit, each for
   *  itself (so no rounding can put the eye on different sides of it for
   *  the two).  Returns which of p is the face's first vertex. */
  static int FaceNormal(const double (&p)[4][3], const int32_t* v, int k, double nrm[3])
  {
    const int i = (k + 1) & 3, j = (k + 2) & 3, l = (k + 3) & 3;
    int lo = v[j] < v[i] ? j : i, hi = v[j] < v[i] ? i : j;
    lo = v[l] < v[lo] ? l : lo;
    hi = v[l] > v[hi] ? l : hi;
    const int mid = i ^ j ^ l ^ lo ^ hi;
    const double* a = p[lo];
    const double ab[3] = { p[mid][0] - a[0], p[mid][1] - a[1], p[mid][2] - a[2] };
    const double ac[3] = { p[hi][0] - a[0], p[hi][1] - a[1], p[hi][2] - a[2] };
    nrm[0] = ab[1] * ac[2] - ab[2] * ac[1];
    nrm[1] = ab[2] * ac[0] - ab[0] * ac[2];
    nrm[2] = ab[0] * ac[1] - ab[1] * ac[0];
    return lo;
  }
  /** The points of tet t, in its vertex order. */
  void TetPoints(vtkIdType t, double (&p)[4][3]) const
  {
    for (int m = 0; m < 4; ++m)
    {
      const double* x = &this->Points[3 * static_cast<size_t>(this->Tets[4 * t + m])];
      p[m][0] = x[0];
      p[m][1] = x[1];
      p[m][2] = x[2];
    }
  }
  /** The faces without a neighbour, each as 4 * tet + the opposite vertex,
   *  in increasing order. */
  const std::vector<int32_t>& BoundaryFaces() const;
  /** The boundary faces where a ray can leave the mesh and enter it again
   *  (the gaps of a non-convex mesh): all but those in a plane of the
   *  bounding box, which are on the convex hull.  Same form, in order. */
  const std::vector<int32_t>& GapFaces() const;
  /** Interior faces whose opposite vertex lies inside or on the other tet's
   *  circumsphere, by exact predicates (vtkDelaunayCheck): zero when the
   *  circumscribing-sphere order is exact. */
  vtkIdType DelaunayViolations() const;

private:
  // Renumbers tetrahedra and points in a spatial order (newPoint: old point
  // id -> new); CellIds keep the dataset's cell of each tetrahedron.
  void SpatialOrder(std::vector<int32_t>& newPoint);

  mutable std::mutex Lock;
  mutable std::vector<double> SphereCache;
  mutable std::vector<double> CentroidCache;
  mutable std::vector<float> GradientCache;
  mutable std::vector<int32_t> NeighborCache;
  mutable std::vector<uint8_t> InteriorFaceCache;
  mutable std::vector<int32_t> BoundaryFaceCache;
  mutable std::vector<int32_t> GapFaceCache;
  mutable vtkIdType ViolationCache = -1;
};

}

#endif
