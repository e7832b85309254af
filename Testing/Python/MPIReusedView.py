"""Run by TestReusedView.py under mpirun: the distributed image filter
(each rank one board) renders SPX, then again after an edit of the opacity
map.  The second frame reuses the first's distribution and, on every rank,
its view's order and tiles; its image on rank 0 is that of a filter that
reuses nothing.  With the argument `empty` (on 4 ranks) the mesh is two
tetrahedra apart, which the kd-tree by cells leaves one region without:
that rank, too, reports the frame every board's (the reuse of the ranks
with cells).  Rank 0 prints one line per check."""
import sys

import numpy as np
import vtk
from mpi4py import MPI
from vtkmodules.util import numpy_support as ns
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.vtkParallelMPI import vtkMPIController

import tetflow
from tetflow_testing import dataset, diagonal, property_for, tetrahedra_from_lists, tetrahedralize, view_camera

comm = MPI.COMM_WORLD
rank = comm.Get_rank()
controller = vtkMPIController()
controller.Initialize()
vtkMultiProcessController.SetGlobalController(controller)
empty_region = sys.argv[1:] == ["empty"]
if empty_region:
    tets = tetrahedra_from_lists([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (5, 0, 0), (6, 0, 0), (5, 1, 0), (5, 0, 1)],
                                 [(0, 1, 2, 3), (4, 5, 6, 7)])
else:
    tets = tetrahedralize(*dataset("spx"))  # the same on every rank: its camera and maps too
lo, hi = tets.GetPointData().GetScalars().GetRange()
prop = property_for((lo, hi), diagonal(tets) / 10.0)
cam = view_camera(tets, 35, 25)
# Rank 0 holds the mesh, the other ranks empty pieces.
piece = tets if rank == 0 else vtk.vtkUnstructuredGrid()
filters = []
for reuse in (True, False):
    f = tetflow.vtkPCompositionNetworkImageFilter()
    f.SetController(controller)
    f.SetInputData(piece)
    f.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, tets.GetPointData().GetScalars().GetName())
    f.SetVolumeProperty(prop)
    f.SetCamera(cam)
    f.SetSize(96, 80)
    f.SetReuseUnchangedView(reuse)
    f.SetPartitionCost(0 if empty_region else 1)
    filters.append(f)
failed = False
for step in ("first", "edited"):
    if step == "edited":
        prop.GetScalarOpacity().AddPoint(lo + 0.45 * (hi - lo), 0.8)
    for f in filters:
        f.Update()
    reused = comm.gather(filters[0].GetReusedView(), root=0)
    if rank == 0:
        a, b = (ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()) for f in filters)
        want = [step == "edited"] * len(reused)
        counts = [filters[0].GetRankTetrahedra(r) for r in range(len(reused))]
        ok = reused == want and not filters[1].GetReusedView() and np.array_equal(a, b) and a[:, 3].max() > 0.05
        ok = ok and (0 in counts) == empty_region
        print("%s: MPI, %s frame, the ranks' tetrahedra %s: the ranks reused their views %s (want %s), the image "
              "of a filter that reuses nothing, bit for bit" % ("ok" if ok else "FAILED", step, counts, reused, want),
              flush=True)
        failed = failed or not ok
failed = comm.bcast(failed, root=0)
controller.Finalize(1)
sys.exit(1 if failed else 0)
