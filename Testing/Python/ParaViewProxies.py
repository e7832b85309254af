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
