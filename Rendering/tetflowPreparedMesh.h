// The view-independent part of step I, cached in flat arrays: vertex
// coordinates, connectivity of positively oriented tetrahedra, one scalar
// per point or per cell, and, built on first use, the circumscribing
// spheres, centroids and face adjacency that the visibility sorts need.

#ifndef tetflowPreparedMesh_h
#define tetflowPreparedMesh_h

#include "vtkType.h"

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
   *  the neighbour it is; for the tet of lower index of the two, bits 2-3
   *  and 4-5, the side of the face's plane, as this tet's vertex order
   *  orients it (FaceNormal), that this tet's and the neighbour's opposite
   *  vertex lie on (FaceSidePositive, FaceSideNegative, or 0 on the plane):
   *  view-independent, so the topological sort does not recompute them each
   *  frame.  255 without a neighbour. */
  const std::vector<uint8_t>& InteriorFaces() const;
  static constexpr int FaceSidePositive = 1, FaceSideNegative = 2;
  /** The normal of face k (opposite vertex k) of tet v (4 vertex ids),
   *  from its vertices k+1, k+2, k+3 (mod 4), not normalized; a, the first
   *  of them. */
  static void FaceNormal(const double* points, const int32_t* v, int k, double nrm[3], const double*& a)
  {
    a = &points[3 * v[(k + 1) % 4]];
    const double* b = &points[3 * v[(k + 2) % 4]];
    const double* c = &points[3 * v[(k + 3) % 4]];
    const double ab[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
    const double ac[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
    nrm[0] = ab[1] * ac[2] - ab[2] * ac[1];
    nrm[1] = ab[2] * ac[0] - ab[0] * ac[2];
    nrm[2] = ab[0] * ac[1] - ab[1] * ac[0];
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
