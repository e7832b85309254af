/**
 * @class   vtkCentroidVisibilitySort
 * @brief   Baseline sort: tetrahedra by the distance of their centroid from
 *          the eye (or along the view direction under parallel projection).
 *
 * What VTK's vtkCellCenterDepthSort does, with a radix sort.  Not a correct
 * visibility order in general: it is here to measure what the exact sorts
 * buy.
 */

#ifndef vtkCentroidVisibilitySort_h
#define vtkCentroidVisibilitySort_h

#include "tetflowRenderingModule.h"
#include "vtkTetFlowVisibilitySort.h"

class TETFLOWRENDERING_EXPORT vtkCentroidVisibilitySort : public vtkTetFlowVisibilitySort
{
public:
  static vtkCentroidVisibilitySort* New();
  vtkTypeMacro(vtkCentroidVisibilitySort, vtkTetFlowVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void ComputeOrder(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
    std::vector<int32_t>& frontToBack) override;
#ifndef __VTK_WRAP__
  size_t MemoryBytes() const override;
#endif

protected:
  vtkCentroidVisibilitySort() = default;
  ~vtkCentroidVisibilitySort() override = default;

private:
  std::vector<float> Keys;
  vtkCentroidVisibilitySort(const vtkCentroidVisibilitySort&) = delete;
  void operator=(const vtkCentroidVisibilitySort&) = delete;
};

#endif
