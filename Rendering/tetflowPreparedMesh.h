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
  /** For each face (4 per tet) with a neighbour, which face of the
   *  neighbour it is (0..3); 255 without one. */
  const std::vector<uint8_t>& NeighborFaces() const;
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
  mutable std::vector<uint8_t> NeighborFaceCache;
  mutable std::vector<int32_t> BoundaryFaceCache;
  mutable std::vector<int32_t> GapFaceCache;
  mutable vtkIdType ViolationCache = -1;
};

}

#endif
