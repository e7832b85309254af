/**
 * @class   vtkTetGenTetrahedralizer
 * @brief   A closed surface (or several, with holes and regions) to a
 *          quality tetrahedral mesh, through TetGen's library (libtet).
 *
 * Input: a vtkPolyData of closed, non-self-intersecting triangulated
 * surfaces (polygons are triangulated first).  Output: a vtkUnstructuredGrid
 * of positively oriented VTK_TETRA cells.  Options as TetGen users know
 * them: MaximumVolume ('a'), RadiusEdgeRatio ('q'), PreserveSurface ('Y':
 * no Steiner points on the boundary), MaximumSteinerPoints ('S', by
 * default what memory holds), holes and regions (points inside
 * them; a region carries an attribute, output as the cell array
 * "RegionAttribute", and may set its own maximum volume).  Point data of the
 * input (numeric arrays) is carried to the new points: extended linearly
 * over the constrained tetrahedralization of the input points and sampled
 * (a field linear in space is reproduced exactly).
 *
 * An open or non-manifold surface (an edge not shared by exactly two
 * triangles), too few points, or a surface TetGen rejects (self-
 * intersections) is an error with a clear message and an empty output.
 */

#ifndef vtkTetGenTetrahedralizer_h
#define vtkTetGenTetrahedralizer_h

#include "tetflowFiltersModule.h"
#include "vtkUnstructuredGridAlgorithm.h"

#include <vector>

class vtkPolyData;

class TETFLOWFILTERS_EXPORT vtkTetGenTetrahedralizer : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkTetGenTetrahedralizer* New();
  vtkTypeMacro(vtkTetGenTetrahedralizer, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /** Maximum tetrahedron volume; 0 for none (default).  Negative or not
   *  finite: an error. */
  vtkSetMacro(MaximumVolume, double);
  vtkGetMacro(MaximumVolume, double);
  ///@}

  ///@{
  /** Maximum radius-edge ratio (quality), above 1 (TetGen's refinement
   *  does not end at 1 or less); 0 for no quality refinement.  Default 2.0
   *  (TetGen's own default for 'q').  Anything else: an error. */
  vtkSetMacro(RadiusEdgeRatio, double);
  vtkGetMacro(RadiusEdgeRatio, double);
  ///@}

  ///@{
  /** Keep the input surface as it is (no Steiner points on it).  Default off. */
  vtkSetMacro(PreserveSurface, bool);
  vtkGetMacro(PreserveSurface, bool);
  vtkBooleanMacro(PreserveSurface, bool);
  ///@}

  ///@{
  /** The most points TetGen may add (its 'S'); 0 (default): as many as the
   *  memory available holds (at about 7 tetrahedra a point and 300 bytes a
   *  tetrahedron).  A mesh that reaches the limit before its bounds are met
   *  is an error and an empty output, not a coarser mesh.  This bounds the
   *  memory where the bound on the cells cannot (PreserveSurface) and where
   *  the quality refinement adds more than that bound counts.  Negative: an
   *  error. */
  vtkSetMacro(MaximumSteinerPoints, vtkIdType);
  vtkGetMacro(MaximumSteinerPoints, vtkIdType);
  ///@}

  /** A hole: a point inside a closed surface whose inside is not meshed. */
  void AddHole(double x, double y, double z);
  /** A region: a point inside it, its attribute, and its maximum volume (<= 0: none). */
  void AddRegion(double x, double y, double z, double attribute, double maximumVolume = 0.0);
  void RemoveAllHolesAndRegions();

protected:
  vtkTetGenTetrahedralizer() = default;
  ~vtkTetGenTetrahedralizer() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  double MaximumVolume = 0.0;
  double RadiusEdgeRatio = 2.0;
  bool PreserveSurface = false;
  vtkIdType MaximumSteinerPoints = 0;
  std::vector<double> Holes;    // 3 each
  std::vector<double> Regions;  // 5 each: x, y, z, attribute, max volume

private:
  void InterpolatePointData(vtkPolyData* surface, class tetgenio& in, vtkUnstructuredGrid* output);

  vtkTetGenTetrahedralizer(const vtkTetGenTetrahedralizer&) = delete;
  void operator=(const vtkTetGenTetrahedralizer&) = delete;
};

#endif
