"""Run by TestParaViewPlugin.py under pvbatch: the plugin's other proxies --
the meshing filters, the partition and the TetGen reader -- through
paraview.simple.  Prints one line per check; exits non-zero on a failure."""
import os
import sys

from paraview import servermanager
from paraview.simple import LoadPlugin, Sphere, Triangulate
import paraview.simple as pvs

LoadPlugin(sys.argv[1], remote=False, ns=vars(pvs))
tmp = sys.argv[2]


def check(ok, message):
    print(("ok: " if ok else "FAILED: ") + message)
    if not ok:
        sys.exit(1)


sphere = Sphere(ThetaResolution=24, PhiResolution=24)
tets = pvs.TetFlowTetGen(Input=Triangulate(Input=sphere), MaximumVolume=0.001)
mesh = servermanager.Fetch(tets)
check(mesh.GetNumberOfCells() > 200, "TetFlowTetGen meshed the sphere (%d tetrahedra)" % mesh.GetNumberOfCells())
tets.MaximumSteinerPoints = 10
check(servermanager.Fetch(tets).GetNumberOfCells() == 0,
      "TetFlowTetGen: with MaximumSteinerPoints 10 the bound cannot be met: no tetrahedra (an error)")
tets.MaximumSteinerPoints = 0
delaunay = pvs.TetFlowCGALDelaunay(Input=sphere)
dmesh = servermanager.Fetch(delaunay)
check(dmesh.GetNumberOfCells() > 100, "TetFlowCGALDelaunay (%d tetrahedra)" % dmesh.GetNumberOfCells())
partition = pvs.TetFlowPartition(Input=delaunay, NumberOfRenderers=3)
blocks = servermanager.Fetch(partition)
check(blocks.GetNumberOfBlocks() == 3, "TetFlowPartition: 3 regions")
with open(os.path.join(tmp, "m.node"), "w") as f:
    f.write("4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n")
with open(os.path.join(tmp, "m.ele"), "w") as f:
    f.write("1 4 0\n0 0 1 2 3\n")
reader = pvs.TetFlowTetGenReader(FileName=os.path.join(tmp, "m.node"))
one = servermanager.Fetch(reader)
check(one.GetNumberOfCells() == 1 and one.GetNumberOfPoints() == 4, "TetFlowTetGenReader read the tetrahedron")
# TetFlowRender as the menu applies it, with no map and no camera set: the
# default grey ramp and the camera fitted to the data give an image (it was
# an error: no maps), the same as the VTK filter's defaults with FitCamera.
elevation = pvs.Elevation(Input=delaunay, LowPoint=[-0.5, 0, 0], HighPoint=[0.5, 0, 0])
render = pvs.TetFlowRender(Input=elevation)
render.Scalars = ["POINTS", "Elevation"]
render.Size = [48, 48]
render.UpdatePipeline()
image = servermanager.Fetch(render)
rgba = image.GetPointData().GetArray("RGBA") if image else None
# Fitted, the ball (radius 0.5) fills 58 % of the bounding sphere's view
# (radius 0.87): its centre is covered, the image's corners empty; the
# default camera, at (0, 0, 1), would see it fill the whole image.
centre = rgba.GetComponent(24 * 48 + 24, 3) if rgba else 0.0
corners = [rgba.GetComponent(j * 48 + i, 3) for j in (0, 47) for i in (0, 47)] if rgba else [1.0]
check(rgba is not None and centre > 0.05 and max(corners) == 0.0,
      "TetFlowRender with its defaults: the data fitted in the image (centre alpha %.3f, corners %s)"
      % (centre, corners))
# The unit distance edited with the view still: the frame (which reuses the
# last one's order and tiles, ReuseUnchangedView being on by default; the
# plugin's classes are not wrapped here, so TestReusedView checks that part)
# is the image of a render with ReuseUnchangedView 0.
from vtkmodules.util import numpy_support as ns
before = ns.vtk_to_numpy(rgba).copy()
render.ScalarOpacityUnitDistance = 0.5
render.UpdatePipeline()
edited = ns.vtk_to_numpy(servermanager.Fetch(render).GetPointData().GetArray("RGBA"))
fresh = pvs.TetFlowRender(Input=elevation, ReuseUnchangedView=0, ScalarOpacityUnitDistance=0.5)
fresh.Scalars = ["POINTS", "Elevation"]
fresh.Size = [48, 48]
fresh.UpdatePipeline()
unreused = ns.vtk_to_numpy(servermanager.Fetch(fresh).GetPointData().GetArray("RGBA"))
check(edited[:, 3].max() > before[:, 3].max() and (edited == unreused).all(),
      "TetFlowRender after an edit of the unit distance (max alpha %.3f -> %.3f): the image of ReuseUnchangedView 0, "
      "bit for bit" % (before[:, 3].max(), edited[:, 3].max()))
