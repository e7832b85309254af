"""vtkObjectSpacePartitioner on Blunt Fin: R = 1, 2, 3, 5, 16, 36, 64 regions
(kd-tree and slabs): the boxes tile the bounds, every cell is in exactly the
regions its bounding box overlaps (replicated, never cut), the load balance
and replication are reported, and bad parameters are errors."""

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import check, dataset, tetrahedralize

tets = tetrahedralize(*dataset("bluntfin"))
n = tets.GetNumberOfCells()
P = ns.vtk_to_numpy(tets.GetPoints().GetData()).astype(float)
C = ns.vtk_to_numpy(tets.GetCells().GetConnectivityArray()).reshape(-1, 4)
lo, hi = P[C].min(axis=1), P[C].max(axis=1)
b = np.array(tets.GetBounds())
volume = np.prod(b[1::2] - b[0::2])
for method, label in ((0, "kd-tree"), (1, "slabs")):
    for R in (1, 2, 3, 5, 16, 36, 64):
        p = tetflow.vtkObjectSpacePartitioner()
        p.SetInputData(tets)
        p.SetNumberOfRegions(R)
        p.SetMethod(method)
        p.Update()
        out = p.GetOutput()
        check(out.GetNumberOfBlocks() == R, "%s R=%d: %d blocks" % (label, R, out.GetNumberOfBlocks()))
        boxes = np.array([ns.vtk_to_numpy(out.GetBlock(r).GetFieldData().GetArray("RegionBox")) for r in range(R)])
        inside = (boxes[:, 0::2] >= b[0::2] - 1e-12).all() and (boxes[:, 1::2] <= b[1::2] + 1e-12).all()
        total = np.prod(boxes[:, 1::2] - boxes[:, 0::2], axis=1).sum()
        # Inside the bounds, no two overlapping and their volumes adding up
        # to the bounds': a tiling.
        meet = np.prod(np.clip(np.minimum(boxes[:, None, 1::2], boxes[None, :, 1::2]) -
                               np.maximum(boxes[:, None, 0::2], boxes[None, :, 0::2]), 0, None), axis=2)
        overlapping = float(meet.sum() - np.trace(meet))
        check(inside and abs(total - volume) <= 1e-9 * volume and overlapping <= 1e-9 * volume,
              "%s R=%d: the boxes tile the bounds (overlap %.1e of the volume)" % (label, R, overlapping / volume))
        seen = np.zeros(n, dtype=int)
        exact = True
        for r in range(R):
            ids = ns.vtk_to_numpy(out.GetBlock(r).GetCellData().GetArray("vtkOriginalCellIds"))
            q = boxes[r]
            overlap = ((lo[:, 0] < q[1]) & (hi[:, 0] > q[0]) & (lo[:, 1] < q[3]) & (hi[:, 1] > q[2]) &
                       (lo[:, 2] < q[5]) & (hi[:, 2] > q[4]))
            mine = np.zeros(n, dtype=bool)
            mine[ids] = True
            exact = exact and bool((mine | ~overlap).all() and (~mine | overlap).all())
            seen[ids] += 1
        check(exact, "%s R=%d: each region holds exactly the cells overlapping its box" % (label, R))
        check((seen >= 1).all(), "%s R=%d: every cell is in a region" % (label, R))
        check(abs(seen.sum() / n - p.GetReplicationFactor()) < 1e-12,
              "%s R=%d: replication factor %.3f reported" % (label, R, p.GetReplicationFactor()))
        check(1.0 <= p.GetLoadBalance() <= 1.05, "%s R=%d: load balance %.3f (max/mean cost) <= 1.05"
              % (label, R, p.GetLoadBalance()))

errors = []
vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # the expected error only
p = tetflow.vtkObjectSpacePartitioner()
p.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
p.SetInputData(tets)
p.SetNumberOfRegions(0)
p.Update()
check(errors and p.GetOutput().GetNumberOfBlocks() == 0, "zero regions is an error")

# Points no cell uses count in the input's bounds: huge or infinite ones
# must not lose cells (the regions' grid spans the cells' boxes alone).
for far in (1e308, float("inf")):
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    for q in ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (3, 0, 0), (2, 1, 0), (2, 0, 1), (far, 0, 0),
              (-far, 0, 0)):
        pts.InsertNextPoint(*q)
    two = vtk.vtkUnstructuredGrid()
    two.SetPoints(pts)
    two.Allocate(2)
    two.InsertNextCell(vtk.VTK_TETRA, 4, [0, 1, 2, 3])
    two.InsertNextCell(vtk.VTK_TETRA, 4, [4, 5, 6, 7])
    for R in (1, 2, 8):
        p = tetflow.vtkObjectSpacePartitioner()
        p.SetInputData(two)
        p.SetNumberOfRegions(R)
        p.Update()
        placed = sum(p.GetOutput().GetBlock(r).GetNumberOfCells() for r in range(R))
        check(placed >= 2, "unused points at +-%g, R=%d: both cells placed (%d)" % (far, R, placed))
