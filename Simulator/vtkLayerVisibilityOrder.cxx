#include "vtkLayerVisibilityOrder.h"

#include "vtkDoubleArray.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"

#include <algorithm>

vtkStandardNewMacro(vtkLayerVisibilityOrder);

void vtkLayerVisibilityOrder::SetRegionBoxes(int n, const double* boxes)
{
  this->Boxes.assign(boxes, boxes + 6 * static_cast<size_t>(std::max(0, boxes ? n : 0)));
  this->Order.clear();
  this->Modified();
}

void vtkLayerVisibilityOrder::SetRegionBoxes(vtkDoubleArray* boxes)
{
  const vtkIdType values = boxes ? boxes->GetNumberOfValues() : 0;
  if (values % 6 != 0)
  {
    vtkErrorMacro("SetRegionBoxes: " << values << " values are not boxes of 6 (xmin, xmax, ymin, ymax, zmin, zmax).");
    return;
  }
  this->SetRegionBoxes(static_cast<int>(values / 6), values ? boxes->GetPointer(0) : nullptr);
}

namespace
{
// Orders the boxes `set` front to back by the plane that splits them into two
// groups (every box on one side), found among the boxes' faces, recursively:
// the kd-tree (or slab) structure the boxes came from.  The group on the
// eye's side goes first; with the eye in the plane (or the view direction
// parallel to it) no ray meets both groups and either order is right.
bool OrderBySplits(const std::vector<double>& boxes, std::vector<int> set, bool parallel,
  const double eye[3], const double direction[3], std::vector<int>& out)
{
  if (set.size() == 1)
  {
    out.push_back(set[0]);
    return true;
  }
  for (int d = 0; d < 3; ++d)
  {
    for (int candidate : set)
    {
      const double x = boxes[6 * candidate + 2 * d + 1];
      std::vector<int> below, above;
      bool splits = true;
      for (int r : set)
      {
        const double* q = &boxes[6 * r];
        if (q[2 * d + 1] <= x)
        {
          below.push_back(r);
        }
        else if (q[2 * d] >= x)
        {
          above.push_back(r);
        }
        else
        {
          splits = false;
          break;
        }
      }
      if (!splits || below.empty() || above.empty())
      {
        continue;
      }
      const bool belowFirst = parallel ? direction[d] >= 0.0 : eye[d] <= x;
      return OrderBySplits(boxes, belowFirst ? below : above, parallel, eye, direction, out) &&
        OrderBySplits(boxes, belowFirst ? above : below, parallel, eye, direction, out);
    }
  }
  return false;  // not a kd-tree arrangement
}
}

bool vtkLayerVisibilityOrder::ComputeOrder(bool parallel, const double eye[3], const double direction[3])
{
  const int n = this->GetNumberOfRegions();
  this->Order.clear();
  std::vector<int> all(n);
  for (int r = 0; r < n; ++r)
  {
    all[r] = r;
  }
  if (n == 0 || OrderBySplits(this->Boxes, all, parallel, eye, direction, this->Order))
  {
    return true;
  }
  this->Order.clear();
  vtkErrorMacro("The region boxes are not a kd-tree or slab arrangement: no visibility order.");
  return false;
}

void vtkLayerVisibilityOrder::CompositeFrontToBack(
  const std::vector<const float*>& layers, size_t pixels, float* out) const
{
  vtkSMPTools::For(0, static_cast<vtkIdType>(pixels), [&](vtkIdType begin, vtkIdType end) {
    for (vtkIdType p = begin; p < end; ++p)
    {
      double acc[4] = { 0, 0, 0, 0 };
      for (int r : this->Order)
      {
        const float* l = layers[r] + 4 * p;
        const double remaining = 1.0 - acc[3];
        for (int c = 0; c < 4; ++c)
        {
          acc[c] += remaining * l[c];
        }
      }
      for (int c = 0; c < 4; ++c)
      {
        out[4 * p + c] = static_cast<float>(acc[c]);
      }
    }
  });
}

void vtkLayerVisibilityOrder::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "NumberOfRegions: " << this->GetNumberOfRegions() << "\n";
  os << indent << "Order:";
  for (int r : this->Order)
  {
    os << " " << r;
  }
  os << "\n";
}
