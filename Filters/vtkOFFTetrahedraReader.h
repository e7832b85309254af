/**
 * @class   vtkOFFTetrahedraReader
 * @brief   Reads the classic ".off" tetrahedral meshes of the ZSweep/HAVS
 *          unstructured-volume datasets (SPX, Blunt Fin, ...).
 *
 * The format is ASCII, whitespace separated:
 *
 * @verbatim
 * <number of vertices>
 * <number of tetrahedra>
 * x y z [s [s1 ...]]      one line per vertex
 * a b c d                 one line per tetrahedron, 0-based vertex indices
 * @endverbatim
 *
 * Some variants put both counts on the first line; both layouts are read.
 * The number of values on the first vertex line fixes the layout of all the
 * others: three means no scalar, four one scalar, more than four further
 * scalars.  Blank lines are skipped, and '#' starts a comment that runs to
 * the end of its line.
 *
 * Output: a vtkUnstructuredGrid of VTK_TETRA cells in the file's vertex
 * order (not re-oriented: vtkTetrahedralMeshPreprocessor does that), double
 * precision points, and the float point arrays "Scalar", "Scalar1", ...;
 * "Scalar" is the active scalars.  NaN and infinite scalars are kept.
 *
 * Bad input never crashes the reader: a missing, empty, truncated or
 * non-numeric file, counts that are negative, zero or larger than the file
 * could hold, a non-finite coordinate, a vertex line with a different number
 * of values than the first, or a vertex index out of range is reported with
 * vtkErrorMacro (one line naming the file and the line number), RequestData
 * returns 0 and the output is empty.  The whole file is read in one go and
 * parsed in place, so millions of tetrahedra read in seconds.
 */

#ifndef vtkOFFTetrahedraReader_h
#define vtkOFFTetrahedraReader_h

#include "tetflowFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

class TETFLOWFILTERS_EXPORT vtkOFFTetrahedraReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkOFFTetrahedraReader* New();
  vtkTypeMacro(vtkOFFTetrahedraReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** The .off file to read. */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /** Counts of the last successful read (0 after a failure). */
  vtkGetMacro(NumberOfVertices, vtkIdType);
  vtkGetMacro(NumberOfTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfScalars, int);
  ///@}

protected:
  vtkOFFTetrahedraReader();
  ~vtkOFFTetrahedraReader() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  vtkIdType NumberOfVertices = 0;
  vtkIdType NumberOfTetrahedra = 0;
  int NumberOfScalars = 0;

private:
  vtkOFFTetrahedraReader(const vtkOFFTetrahedraReader&) = delete;
  void operator=(const vtkOFFTetrahedraReader&) = delete;

  int ReadFile(vtkUnstructuredGrid* output);
};

#endif
