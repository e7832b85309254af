/**
 * @class   vtkTopologicalVisibilitySort
 * @brief   Exact visibility order over face adjacency (Williams' MPVO, with
 *          the MPVONC treatment of non-convex meshes), for meshes that are
 *          not Delaunay, such as the hexahedra-derived NASA grids.
 *
 * Every interior face shared by tetrahedra A and B gives one relation for the
 * view: if the eye lies on B's side of the face plane, B is in front of A.
 * The relations form a directed graph; a topological order of it is a
 * correct visibility order for every ray that stays inside the mesh, for
 * any mesh, Delaunay or not, convex or not.  Rays that leave the mesh and
 * enter it again (non-convex or disconnected meshes) add relations that
 * adjacency cannot give: TetFlow's renderer finds them for every pixel
 * (the boundary faces each pixel's ray crosses, in depth order: the cell
 * left before a gap precedes the cell entered after it, as in the exact
 * XMPVO of Cook et al., sampled at the pixels) and passes them with
 * SetRayConstraints().  With them the order is exact for every pixel.
 * Among the cells that are ready, the one nearest by the power distance of
 * its circumscribing sphere goes first, to within one of 2^16 depth buckets
 * (a bucketed priority queue: no sort of the keys a frame).
 *
 * Cycles (possible in non-Delaunay meshes for some views) are detected:
 * when no cell is ready but cells remain, a cycle is found by walking back
 * from the nearest waiting cell through the cells in front of it, and the
 * cycle's nearest cell is forced out (only a relation inside the cycle is
 * broken; a true cycle has no exact cell order).  NumberOfCycleBreaks
 * counts how often (the nearest waiting cell comes from a radix sort of
 * the keys, made once a frame where a cycle is met).
 * O(n) per frame, plus O(log n) a ray constraint.
 */

#ifndef vtkTopologicalVisibilitySort_h
#define vtkTopologicalVisibilitySort_h

#include "tetflowRenderingModule.h"
#include "vtkTetFlowVisibilitySort.h"

class TETFLOWRENDERING_EXPORT vtkTopologicalVisibilitySort : public vtkTetFlowVisibilitySort
{
public:
  static vtkTopologicalVisibilitySort* New();
  vtkTypeMacro(vtkTopologicalVisibilitySort, vtkTetFlowVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void ComputeOrder(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
    std::vector<int32_t>& frontToBack) override;
#ifndef __VTK_WRAP__
  size_t MemoryBytes() const override;
  bool UsesRayConstraints() const override { return true; }
#endif

protected:
  vtkTopologicalVisibilitySort() = default;
  ~vtkTopologicalVisibilitySort() override = default;

private:
  // Per cell, what Kahn's algorithm reads and writes when it emits the cell
  // or a neighbour releases it, together (one cache miss, not one an
  // array), in 32 bytes: no record straddles two cache lines (Kahn's loop
  // -10 % against 28 bytes).
  struct alignas(32) KahnCell
  {
    int32_t Neighbor[4];
    int32_t InDegree;
    int32_t Link;     // its depth bucket until ready, then the next ready cell of the bucket
    uint8_t Behind;   // bit k: neighbour k is behind; bit 4 + k: it is in front
    uint8_t Flags;    // Done, HasNext, HasPrev
  };
  enum : uint8_t
  {
    Done = 1,
    HasNext = 2,  // a ray constraint has this cell first
    HasPrev = 4   // or second
  };
  std::vector<KahnCell> KahnCells;
  std::vector<uint8_t> Source;  // per cell: 1 if no neighbour is in front (Kahn's first cells)
  std::vector<float> Keys;
  std::vector<int32_t> ByKey;
  std::vector<int32_t> Visit;
  std::vector<std::vector<uint64_t>> ReadyBits;  // Kahn's non-empty depth buckets: a bitmap, by level
  std::vector<int32_t> ReadyHead;                // per depth bucket, its last ready cell (-1: none)
  // The ray constraints by their first and by their second cell (few: no
  // per-cell offsets, a binary search for the cells flagged).
  std::vector<std::pair<int32_t, int32_t>> ExtraByFirst, ExtraBySecond;

  vtkTopologicalVisibilitySort(const vtkTopologicalVisibilitySort&) = delete;
  void operator=(const vtkTopologicalVisibilitySort&) = delete;
};

#endif
