/**
 * @class   vtkDelaunayCheck
 * @brief   Is a tetrahedral mesh Delaunay?  Exact predicates (CGAL).
 *
 * For every interior face, the vertex of one tetrahedron opposite the face
 * is tested against the circumscribing sphere of the other with CGAL's
 * exact side_of_bounded_sphere: strictly inside is a violation of the
 * empty-sphere property; on the sphere (cospherical points, such as the
 * five tetrahedra of a split cube, the paper's Figure 5) makes the
 * circumscribing-sphere order ambiguous.  The circumscribing-sphere sort is
 * exact when both counts are zero; TetFlow's renderer chooses its sort by
 * this check.
 */

#ifndef vtkDelaunayCheck_h
#define vtkDelaunayCheck_h

#include "tetflowFiltersModule.h"
#include "vtkObject.h"

#include <cstdint>

class vtkDataSet;

class TETFLOWFILTERS_EXPORT vtkDelaunayCheck : public vtkObject
{
public:
  static vtkDelaunayCheck* New();
  vtkTypeMacro(vtkDelaunayCheck, vtkObject);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /** Checks the tetrahedra of a dataset (other cells are ignored); false
   *  (with an error) if it has none or they are malformed.  Results in the
   *  Get methods; IsDelaunay() is false until a Check succeeds. */
  bool Check(vtkDataSet* mesh);

  vtkGetMacro(NumberOfInteriorFaces, vtkIdType);
  vtkGetMacro(NumberOfViolations, vtkIdType);
  vtkGetMacro(NumberOfCosphericalFaces, vtkIdType);
  bool IsDelaunay() { return this->Checked && this->NumberOfViolations == 0 && this->NumberOfCosphericalFaces == 0; }

  /**
   * The check on flat arrays: points (3 doubles each), tetrahedra (4 ids
   * each) and their neighbours across the face opposite each vertex (-1
   * on the boundary).  Returns the violations; cospherical counts faces on
   * the sphere, interior the faces tested.
   */
  static vtkIdType CountViolations(const double* points, const int32_t* tets, vtkIdType numberOfTets,
    const int32_t* neighbors, vtkIdType& cospherical, vtkIdType& interior);

protected:
  vtkDelaunayCheck() = default;
  ~vtkDelaunayCheck() override = default;

  vtkIdType NumberOfInteriorFaces = 0;
  vtkIdType NumberOfViolations = 0;
  vtkIdType NumberOfCosphericalFaces = 0;
  bool Checked = false;  // the last Check succeeded

private:
  vtkDelaunayCheck(const vtkDelaunayCheck&) = delete;
  void operator=(const vtkDelaunayCheck&) = delete;
};

#endif
