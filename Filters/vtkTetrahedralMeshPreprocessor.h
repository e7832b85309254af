/**
 * @class   vtkTetrahedralMeshPreprocessor
 * @brief   Step I of the projected-tetrahedra pipeline: any dataset in,
 *          clean positively oriented tetrahedra with one scalar out.
 *
 * Wittenbrink (1998), Figure 1 step I and Section 4: the dataset is divided
 * into tetrahedra, then classified.  This filter does the geometric part:
 *
 * - Non-tetrahedral 3D cells (hexahedra, wedges, pyramids, voxels) are split
 *   into tetrahedra with conforming diagonals, so that neighbouring cells
 *   agree on every shared face (no cracks).  Structured grids use the
 *   alternating five-tetrahedra split, unstructured cells VTK's ordered
 *   triangulator, which orders each face's diagonal by global point id.
 * - Negatively oriented tetrahedra are re-oriented (two vertices swapped).
 * - Degenerate tetrahedra (|6V| <= DegenerateTolerance * longest edge^3) are
 *   counted and dropped; so are tetrahedra with a NaN or infinite scalar at
 *   any vertex (they render fully transparent), tetrahedra with a NaN or
 *   infinite coordinate, and second copies of a tetrahedron (the same four
 *   points).  The output keeps only the points its tetrahedra use (so
 *   bounds and ranges are those of what is rendered).  Cells that reference points the input does not have
 *   are an error.  Tetrahedra that overlap (three or more sharing a face)
 *   are kept as given: each integrates its own part of the ray.
 * - The scalar is chosen with SetInputArrayToProcess(0, ...) (point or cell
 *   data; the active point scalars when unset).  Vector arrays are reduced to
 *   their magnitude.  The result is stored as the active scalars "Scalars"
 *   (float) of the output's point or cell data.
 *
 * Input: any vtkDataSet with 3D cells.  2D, 1D and 0D cells are ignored.
 * Output: vtkUnstructuredGrid with only VTK_TETRA cells, the points they use
 * (all the input's where none is left out, in the input's order), and the
 * cell array "vtkOriginalCellIds" (each tetrahedron's input cell; int, or
 * vtkIdType for inputs of more than 2^31 cells).  The counts are available through
 * the Get methods after Update().
 *
 * A dataset without 3D cells, without points, or without a usable scalar
 * is an error (vtkErrorMacro, empty output, RequestData fails).
 */

#ifndef vtkTetrahedralMeshPreprocessor_h
#define vtkTetrahedralMeshPreprocessor_h

#include "tetflowFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

class TETFLOWFILTERS_EXPORT vtkTetrahedralMeshPreprocessor : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetrahedralMeshPreprocessor* New();
  vtkTypeMacro(vtkTetrahedralMeshPreprocessor, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Relative volume below which a tetrahedron counts as degenerate:
   * |6V| <= tol * (longest edge)^3.  Default 1e-10.
   */
  vtkSetClampMacro(DegenerateTolerance, double, 0.0, 1.0);
  vtkGetMacro(DegenerateTolerance, double);
  ///@}

  ///@{
  /** Statistics of the last execution. */
  vtkGetMacro(NumberOfInputCells, vtkIdType);
  vtkGetMacro(NumberOfTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfReorientedTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfDegenerateTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfNaNTetrahedra, vtkIdType);  // NaN or infinite scalar
  vtkGetMacro(NumberOfNonFiniteTetrahedra, vtkIdType);  // NaN or infinite coordinate
  vtkGetMacro(NumberOfDuplicateTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfIgnoredCells, vtkIdType);
  vtkGetMacro(CellScalars, bool);
  ///@}

  /** Name of the array that was used in the last execution. */
  const char* GetScalarArrayName() { return this->ScalarArrayName.c_str(); }

protected:
  vtkTetrahedralMeshPreprocessor();
  ~vtkTetrahedralMeshPreprocessor() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double DegenerateTolerance;
  vtkIdType NumberOfInputCells = 0;
  vtkIdType NumberOfTetrahedra = 0;
  vtkIdType NumberOfReorientedTetrahedra = 0;
  vtkIdType NumberOfDegenerateTetrahedra = 0;
  vtkIdType NumberOfNaNTetrahedra = 0;
  vtkIdType NumberOfNonFiniteTetrahedra = 0;
  vtkIdType NumberOfDuplicateTetrahedra = 0;
  vtkIdType NumberOfIgnoredCells = 0;
  bool CellScalars = false;
  std::string ScalarArrayName;

private:
  vtkTetrahedralMeshPreprocessor(const vtkTetrahedralMeshPreprocessor&) = delete;
  void operator=(const vtkTetrahedralMeshPreprocessor&) = delete;
};

#endif
