/**
 * @class   vtkTetFlowVisibilitySort
 * @brief   Common base of TetFlow's visibility sorts (step II of the paper's
 *          Figures 1 and 6).
 *
 * A vtkVisibilitySort, so that VTK's own vtkProjectedTetrahedraMapper can
 * use any TetFlow sort through SetVisibilitySort().  The input's tetrahedral
 * cells are sorted for the camera (and the model transform) given by the
 * usual vtkVisibilitySort API; cells that are not tetrahedra are not
 * returned.  Subclasses implement ComputeOrder() on flat arrays; TetFlow's
 * renderer calls that directly.
 */

#ifndef vtkTetFlowVisibilitySort_h
#define vtkTetFlowVisibilitySort_h

#include "tetflowRenderingModule.h"
#include "vtkVisibilitySort.h"

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <utility>
#include <vector>

class vtkIdTypeArray;

namespace tetflow
{
struct KeyBitsRange;
struct PreparedMesh;
struct RadixSortScratch;

/** Where the viewer is, in the mesh's coordinates. */
struct ViewPoint
{
  bool Parallel = false;
  double Eye[3] = { 0, 0, 0 };        // perspective: the eye position
  double Direction[3] = { 0, 0, -1 }; // parallel: the view direction
};
}

class TETFLOWRENDERING_EXPORT vtkTetFlowVisibilitySort : public vtkVisibilitySort
{
public:
  vtkTypeMacro(vtkTetFlowVisibilitySort, vtkVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void InitTraversal() override;
  vtkIdTypeArray* GetNextCells() override;

  /** Number of cells that a cyclic visibility relation forced out of order
   *  in the last sort (only the topological sort can report any). */
  vtkGetMacro(NumberOfCycleBreaks, vtkIdType);

  /**
   * Front-to-back order of mesh.Tets for the view point (indices into the
   * mesh's tetrahedra).  Thread-compatible: no state but the statistics.
   */
  virtual void ComputeOrder(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
    std::vector<int32_t>& frontToBack) = 0;

#ifndef __VTK_WRAP__
  /**
   * Extra relations (first before second, front to back) for the next
   * ComputeOrder(): the order of cells that one pixel's ray meets across
   * empty space, where face adjacency says nothing (non-convex or
   * disconnected meshes).  Sorts that cannot use them ignore them.  Not
   * owned; null for none.
   */
  void SetRayConstraints(const std::vector<std::pair<int32_t, int32_t>>* constraints)
  {
    this->RayConstraints = constraints;
  }
  /** Whether ComputeOrder() honours SetRayConstraints(). */
  virtual bool UsesRayConstraints() const { return false; }
  /**
   * Work of the caller's for the next ComputeOrder(): a sort with a serial
   * phase runs it on a thread of its own during that phase, so that the
   * other core is not idle.  The work may follow the order as it grows
   * (WaitForOrder()).
   */
  void SetConcurrentWork(std::function<void()> work) { this->ConcurrentWork = std::move(work); }
  /**
   * After ComputeOrder(): whether the work set is still to do (the sort had
   * no serial phase for it); then the caller does it, in parallel.  Clears it.
   */
  bool ConcurrentWorkPending()
  {
    const bool pending = static_cast<bool>(this->ConcurrentWork);
    this->ConcurrentWork = nullptr;
    return pending;
  }
  /**
   * For the concurrent work: the order as it grows.  While the work runs,
   * the order vector given to ComputeOrder() already holds a slot for every
   * cell, and its first WaitForOrder(have) entries are final; the call
   * returns once that is more than `have` (which must be less than the
   * number of cells).  A consumer can so bin the order into tiles while the
   * serial phase is still producing it.
   */
  vtkIdType WaitForOrder(vtkIdType have) const;
  /** The same without waiting: how many entries are final now. */
  vtkIdType PeekOrder() const { return this->Published.load(std::memory_order_acquire); }
  /** Bytes held by the sort's buffers (kept between frames). */
  virtual size_t MemoryBytes() const;
#endif

  /** The view point of a camera, in the coordinates of a model whose
   *  model-to-world matrix is given (nullptr for identity). */
  static tetflow::ViewPoint MakeViewPoint(vtkCamera* camera, vtkMatrix4x4* modelToWorld);

protected:
  vtkTetFlowVisibilitySort();
  ~vtkTetFlowVisibilitySort() override;

  vtkIdType NumberOfCycleBreaks = 0;
  const std::vector<std::pair<int32_t, int32_t>>* RayConstraints = nullptr;
  std::function<void()> ConcurrentWork;
  /** Entries of the order final so far (see WaitForOrder()); a sort with
   *  a serial phase stores it now and then, and all cells at its end. */
  std::atomic<vtkIdType> Published{ 0 };
  /** The radix sort's buffers, kept between frames. */
  std::unique_ptr<tetflow::RadixSortScratch> RadixScratch;

private:
  std::unique_ptr<tetflow::PreparedMesh> Mesh;
  vtkMTimeType MeshTime = 0;
  vtkDataSet* MeshInput = nullptr;
  std::vector<int32_t> Order;
  vtkIdType Position = 0;
  vtkIdTypeArray* Cells;

  vtkTetFlowVisibilitySort(const vtkTetFlowVisibilitySort&) = delete;
  void operator=(const vtkTetFlowVisibilitySort&) = delete;
};

#endif
