/**
 * @class   vtkCircumsphereVisibilitySort
 * @brief   The paper's sort (Section 4, after Cignoni et al.): tetrahedra in
 *          order of the power distance of the eye to their circumscribing
 *          spheres.
 *
 * For a sphere (c, r) and the eye e the power distance is |e - c|^2 - r^2
 * (the squared tangential distance when e is outside).  For a Delaunay
 * tetrahedralization the ascending order is a correct front-to-back
 * visibility order from any view point (Edelsbrunner's acyclicity theorem
 * for regular triangulations); for other meshes it is not (the paper's
 * Figure 5: the five tetrahedra of a split cube share one sphere).  Under
 * parallel projection the eye recedes to infinity along -d and the order
 * becomes that of d . c.  O(n) per frame with a radix sort of the keys in
 * float, the cells whose float keys tie ordered by the rest of their
 * double keys; the spheres are computed once per mesh.
 */

#ifndef vtkCircumsphereVisibilitySort_h
#define vtkCircumsphereVisibilitySort_h

#include "tetflowRenderingModule.h"
#include "vtkTetFlowVisibilitySort.h"

class TETFLOWRENDERING_EXPORT vtkCircumsphereVisibilitySort : public vtkTetFlowVisibilitySort
{
public:
  static vtkCircumsphereVisibilitySort* New();
  vtkTypeMacro(vtkCircumsphereVisibilitySort, vtkTetFlowVisibilitySort);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  void ComputeOrder(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
    std::vector<int32_t>& frontToBack) override;
#ifndef __VTK_WRAP__
  size_t MemoryBytes() const override;
#endif

  /** The sort keys alone (ascending = front to back), in float.  With
   *  residuals, the keys less an offset chosen from a sample (the median,
   *  which gives the keys around it the finest steps), and each key's
   *  rounding residual (the double key less the float one), which orders
   *  keys that tie in float; with range, the keys' range for the radix
   *  sort. */
  static void ComputeKeys(const tetflow::PreparedMesh& mesh, const tetflow::ViewPoint& view,
    std::vector<float>& keys, std::vector<float>* residuals = nullptr, tetflow::KeyBitsRange* range = nullptr);

protected:
  vtkCircumsphereVisibilitySort() = default;
  ~vtkCircumsphereVisibilitySort() override = default;

private:
  // Per cell its key and the key's rounding residual.
  std::vector<float> Keys, Residuals;
  vtkCircumsphereVisibilitySort(const vtkCircumsphereVisibilitySort&) = delete;
  void operator=(const vtkCircumsphereVisibilitySort&) = delete;
};

#endif
