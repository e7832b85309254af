/**
 * @class   vtkCGALDelaunayTetrahedralizer
 * @brief   Points (any vtkPointSet) to their Delaunay tetrahedralization,
 *          through CGAL's Delaunay_triangulation_3 with exact predicates.
 *
 * Input: a vtkPointSet (its points; cells are ignored).  Output: a
 * vtkUnstructuredGrid of positively oriented VTK_TETRA cells filling the
 * convex hull of the points, the input's points and point data passed
 * through (the output's point i is the input's point i).  Duplicate points
 * are merged by CGAL: their tetrahedra use the first of them.
 *
 * Fewer than 4 points, non-finite coordinates, or points that are all
 * coplanar (no tetrahedron) are errors with a clear message.
 */

#ifndef vtkCGALDelaunayTetrahedralizer_h
#define vtkCGALDelaunayTetrahedralizer_h

#include "tetflowFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

class TETFLOWFILTERS_EXPORT vtkCGALDelaunayTetrahedralizer : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkCGALDelaunayTetrahedralizer* New();
  vtkTypeMacro(vtkCGALDelaunayTetrahedralizer, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

protected:
  vtkCGALDelaunayTetrahedralizer() = default;
  ~vtkCGALDelaunayTetrahedralizer() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

private:
  vtkCGALDelaunayTetrahedralizer(const vtkCGALDelaunayTetrahedralizer&) = delete;
  void operator=(const vtkCGALDelaunayTetrahedralizer&) = delete;
};

#endif
