/**
 * @class   vtkObjectSpacePartitioner
 * @brief   Step I of the paper's Figure 6: object space cut into R regions,
 *          one per renderer board, each a box.
 *
 * Wittenbrink (1998), Section 4 and Figure 8: the dataset is distributed
 * across the renderers by an object-space partition; cells that cross a
 * boundary are shared by (replicated into) every region they touch, and no
 * new cells are made: each board later clips its rays to its region's box.
 *
 * Methods: a kd-tree (default) that splits the longest side of a region
 * where the cost per board of the two sides is equal, each side counting
 * the cells that straddle the cut (R need not be a power of two: a region
 * for r boards splits into floor(r/2) and ceil(r/2) boards), or axis slabs
 * along the longest side of the bounds (with COST_AREA each slab one
 * board's share of the cost left, by the same balance; with COST_CELLS the
 * cuts that make the largest slab's count of cells, a cell counting in
 * every slab it overlaps, the least any R slabs can).  The cost
 * of a cell is 1 (COST_CELLS) or its mean projected area (COST_AREA: a
 * quarter of its surface area, by Cauchy's formula, the expected number of
 * pixels it covers over all view directions); with COST_AREA a replicated
 * cell costs each region the fraction of its bounding box inside that
 * region, since a board renders only the clipped part.  Cells are placed by
 * their bounding boxes: a cell is in every region its box overlaps with
 * positive volume, and a flat one that overlaps none (on a region's face
 * or the bounds) in the region of lowest index that holds its box's
 * centre.
 *
 * Input: any vtkDataSet (normally the tetrahedra of
 * vtkTetrahedralMeshPreprocessor).  Output: a vtkMultiBlockDataSet of R
 * vtkUnstructuredGrid blocks that share the input's points and point data;
 * block r holds every cell whose bounding box overlaps region r's box (with
 * the input's cell data, and "vtkOriginalCellIds": the cell's id in the
 * partitioner's input, as vtkExtractCells gives it), and carries field arrays
 * "RegionId", "RegionBox" (xmin, xmax, ymin, ymax, zmin, zmax) and
 * "RegionCost".  The output's field data has "LoadBalance" (max/mean region
 * cost) and "ReplicationFactor" (cells in all regions / input cells).
 */

#ifndef vtkObjectSpacePartitioner_h
#define vtkObjectSpacePartitioner_h

#include "tetflowFiltersModule.h"
#include "vtkMultiBlockDataSetAlgorithm.h"

#include <vector>

class TETFLOWFILTERS_EXPORT vtkObjectSpacePartitioner : public vtkMultiBlockDataSetAlgorithm
{
public:
  static vtkObjectSpacePartitioner* New();
  vtkTypeMacro(vtkObjectSpacePartitioner, vtkMultiBlockDataSetAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  enum Methods
  {
    KD_TREE = 0,
    SLABS = 1
  };
  enum CostModels
  {
    COST_CELLS = 0,
    COST_AREA = 1
  };

  ///@{
  /** Number of regions (renderer boards), 1..4096.  Default 1. */
  vtkSetMacro(NumberOfRegions, int);
  vtkGetMacro(NumberOfRegions, int);
  ///@}

  ///@{
  /** KD_TREE (default) or SLABS. */
  vtkSetClampMacro(Method, int, KD_TREE, SLABS);
  vtkGetMacro(Method, int);
  ///@}

  ///@{
  /** COST_CELLS or COST_AREA (default). */
  vtkSetClampMacro(CostModel, int, COST_CELLS, COST_AREA);
  vtkGetMacro(CostModel, int);
  ///@}

  ///@{
  /** Results of the last execution. */
  vtkGetMacro(LoadBalance, double);
  vtkGetMacro(ReplicationFactor, double);
  /** Box of region r (xmin, xmax, ymin, ymax, zmin, zmax); false if r is out of range. */
  bool GetRegionBox(int r, double box[6]);
  ///@}

protected:
  vtkObjectSpacePartitioner() = default;
  ~vtkObjectSpacePartitioner() override = default;

  int FillInputPortInformation(int port, vtkInformation* info) override;
  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector*) override;

  int NumberOfRegions = 1;
  int Method = KD_TREE;
  int CostModel = COST_AREA;
  double LoadBalance = 0.0;
  double ReplicationFactor = 0.0;
  std::vector<double> Boxes;  // 6 per region

private:
  vtkObjectSpacePartitioner(const vtkObjectSpacePartitioner&) = delete;
  void operator=(const vtkObjectSpacePartitioner&) = delete;
};

#endif
