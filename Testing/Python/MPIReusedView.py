"""Run by TestReusedView.py under `mpirun -np 2`: the distributed image
filter (each rank one board) renders SPX, then again after an edit of the
opacity map.  The second frame reuses the first's distribution and, on
every rank, its view's order and tiles; its image on rank 0 is that of a
filter that reuses nothing.  Rank 0 prints one line per check."""
import sys

import numpy as np
import vtk
from mpi4py import MPI
from vtkmodules.util import numpy_support as ns
from vtkmodules.vtkParallelCore import vtkMultiProcessController
from vtkmodules.vtkParallelMPI import vtkMPIController

import tetflow
from tetflow_testing import dataset, diagonal, image_filter, property_for, tetrahedralize, view_camera

comm = MPI.COMM_WORLD
rank = comm.Get_rank()
controller = vtkMPIController()
controller.Initialize()
vtkMultiProcessController.SetGlobalController(controller)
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
        ok = reused == want and not filters[1].GetReusedView() and np.array_equal(a, b) and a[:, 3].max() > 0.05
        print("%s: MPI, %s frame: the ranks reused their views %s (want %s), the image of a filter that reuses "
              "nothing, bit for bit" % ("ok" if ok else "FAILED", step, reused, want), flush=True)
        failed = failed or not ok
failed = comm.bcast(failed, root=0)
controller.Finalize(1)
sys.exit(1 if failed else 0)
