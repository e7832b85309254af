/**
 * @class   vtkLayerVisibilityOrder
 * @brief   The paper's "rearrangeable linear compositing" (Section 4): the
 *          front-to-back order of the renderer boards' layers for a view.
 *
 * Each board renders the part of the volume inside its region, an
 * axis-aligned box; the boxes of a kd-tree or of slabs tile object space.
 * The order follows the splits: the boxes are divided by an axis plane
 * with every box on one side (found among their faces), the side the eye
 * is on comes first (under parallel projection: the side the view direction
 * enters from), and each side is ordered the same way.  This is correct for
 * every view: where the eye lies exactly in a split plane (or the view
 * direction is parallel to it) no ray passes through both sides, and either
 * order gives the same image.  (Ordering every pair of boxes by some
 * separating plane instead can be cyclic.)
 *
 * CompositeFrontToBack() composites premultiplied RGBA layers in that
 * order with the "under" operator: C += (1 - A) C_layer, A += (1 - A) A_layer.
 */

#ifndef vtkLayerVisibilityOrder_h
#define vtkLayerVisibilityOrder_h

#include "tetflowSimulatorModule.h"
#include "vtkObject.h"

#include <vector>

class vtkDoubleArray;

class TETFLOWSIMULATOR_EXPORT vtkLayerVisibilityOrder : public vtkObject
{
public:
  static vtkLayerVisibilityOrder* New();
  vtkTypeMacro(vtkLayerVisibilityOrder, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** The regions: 6 values (xmin, xmax, ymin, ymax, zmin, zmax) each, as
   *  6 * numberOfRegions values (C++; the wrappers cannot know the length
   *  of the pointer) or in an array of 6 * n values. */
#ifndef __VTK_WRAP__
  void SetRegionBoxes(int numberOfRegions, const double* boxes);
#endif
  void SetRegionBoxes(vtkDoubleArray* boxes);
  int GetNumberOfRegions() { return static_cast<int>(this->Boxes.size() / 6); }

  /**
   * Computes the front-to-back order for an eye point (perspective) or a
   * view direction (parallel).  Returns false if the boxes are not a
   * kd-tree or slab arrangement.  GetOrder(i) is the region composited i-th.
   */
  bool ComputeOrder(bool parallel, const double eye[3], const double direction[3]);
  int GetOrder(int i) { return (i >= 0 && i < static_cast<int>(this->Order.size())) ? this->Order[i] : -1; }
  const std::vector<int>& GetOrderVector() const { return this->Order; }

  /** Composites layers (each width * height * 4 premultiplied floats) in the
   *  order of the last ComputeOrder() into out, front to back. */
  void CompositeFrontToBack(const std::vector<const float*>& layers, size_t pixels, float* out) const;

protected:
  vtkLayerVisibilityOrder() = default;
  ~vtkLayerVisibilityOrder() override = default;

  std::vector<double> Boxes;
  std::vector<int> Order;

private:
  vtkLayerVisibilityOrder(const vtkLayerVisibilityOrder&) = delete;
  void operator=(const vtkLayerVisibilityOrder&) = delete;
};

#endif
