/**
 * @class   vtkTetGenMeshReader
 * @brief   Reads a TetGen tetrahedral mesh: the BASE.node / BASE.ele pair.
 *
 * SetFileName() takes the .node file, the .ele file or the base name; the
 * reader reads BASE.node and BASE.ele.
 *
 * BASE.node: a header `<#points> <dimension = 3> <#attributes> <#boundary
 * markers = 0|1>`, then one line `<index> x y z [attributes] [marker]` per
 * point.  BASE.ele: a header `<#tetrahedra> <nodes per tetrahedron = 4|10>
 * <#region attributes>`, then one line `<index> n1 n2 n3 n4 [n5 ... n10]
 * [region attributes]` per tetrahedron.  As in TetGen, the first point
 * index of the .node file is the base (0 or 1) of the node indices of the
 * .ele file, and trailing header fields may be left out (dimension 3, no
 * attributes, no markers, 4 nodes per tetrahedron).  Indices must be
 * consecutive.  '#' starts a comment anywhere on a line; blank lines are
 * skipped.
 *
 * Output: a vtkUnstructuredGrid of VTK_TETRA cells on the first four nodes
 * of each element (the corners of a 10-node tetrahedron), in the file's
 * vertex order (not re-oriented), with double precision points (all the
 * points of the .node file, mid-edge nodes included), the double point
 * arrays "Attribute0", "Attribute1", ... ("Attribute0" is the active
 * scalars), the int point array "BoundaryMarker" when the .node file has
 * markers, and the double cell arrays "RegionAttribute", "RegionAttribute1",
 * ... for the region attributes.
 *
 * Bad input never crashes the reader: a missing, empty, truncated or
 * non-numeric file, counts that are negative, zero or larger than the file
 * could hold, a dimension other than 3, a non-finite coordinate, a line with
 * the wrong number of values, non-consecutive indices or a node index out of
 * range is reported with vtkErrorMacro (one line naming the file and the
 * line number), RequestData returns 0 and the output is empty.
 */

#ifndef vtkTetGenMeshReader_h
#define vtkTetGenMeshReader_h

#include "tetflowFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

#include <string>

class TETFLOWFILTERS_EXPORT vtkTetGenMeshReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetGenMeshReader* New();
  vtkTypeMacro(vtkTetGenMeshReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** BASE.node, BASE.ele or BASE. */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /** Counts of the last successful read (0 after a failure). */
  vtkGetMacro(NumberOfVertices, vtkIdType);
  vtkGetMacro(NumberOfTetrahedra, vtkIdType);
  vtkGetMacro(NumberOfAttributes, int);
  vtkGetMacro(NumberOfRegionAttributes, int);
  vtkGetMacro(NodesPerTetrahedron, int);
  vtkGetMacro(IndexBase, int);
  ///@}

protected:
  vtkTetGenMeshReader();
  ~vtkTetGenMeshReader() override;

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  char* FileName = nullptr;
  vtkIdType NumberOfVertices = 0;
  vtkIdType NumberOfTetrahedra = 0;
  int NumberOfAttributes = 0;
  int NumberOfRegionAttributes = 0;
  int NodesPerTetrahedron = 0;
  int IndexBase = 0;

private:
  vtkTetGenMeshReader(const vtkTetGenMeshReader&) = delete;
  void operator=(const vtkTetGenMeshReader&) = delete;

  void ResetCounts();
  int ReadNodes(const std::string& name, vtkUnstructuredGrid* output);
  int ReadElements(const std::string& name, vtkUnstructuredGrid* output);
};

#endif
