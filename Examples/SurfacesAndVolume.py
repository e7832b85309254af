#!/usr/bin/python3
"""The opaque body surfaces together with the volume, like Figure 9 of the
paper: the demo scene's half jet drawn as an ordinary VTK actor, the flow
around it volume-rendered by vtkCompositionNetworkVolumeMapper, which
composites with the depth buffer the surfaces left.

    /usr/bin/python3 Examples/SurfacesAndVolume.py [out.png] [--renderers N] [--scale S]
                                                   [--only surfaces|volume]

It opens a render window: without an X display, run it under
    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" /usr/bin/python3 Examples/SurfacesAndVolume.py ...
"""
import argparse
import math

import vtk
import tetflow
from tetflow.demo import DEMO_VIEW, body_surface, demo_opacity, make_demo
from tetflow.scene import make_property

parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
parser.add_argument("output", nargs="?", default="surfaces_and_volume.png")
parser.add_argument("--renderers", type=int, default=4, help="renderer boards (default 4)")
parser.add_argument("--scale", type=float, default=1.0, help="demo scale (default 1: about 70,000 tets)")
parser.add_argument("--size", type=int, default=640, help="window width and height")
parser.add_argument("--only", choices=["surfaces", "volume"], help="draw one of the two alone")
args = parser.parse_args()

grid = make_demo(args.scale)
density = grid.GetPointData().GetScalars()
b = grid.GetBounds()
diag = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)
prop = make_property(density.GetRange(), None, demo_opacity(density.GetRange()), diag * DEMO_VIEW["unit_fraction"])

mapper = tetflow.vtkCompositionNetworkVolumeMapper()
mapper.SetInputData(grid)
mapper.SetNumberOfRenderers(args.renderers)
volume = vtk.vtkVolume()
volume.SetMapper(mapper)
volume.SetProperty(prop)

# The body, and its mirror image: the flow was computed on one half only.
body = vtk.vtkPolyDataNormals()
body.SetInputData(body_surface(2.0 * args.scale))
body.SplittingOff()
surface = vtk.vtkPolyDataMapper()
surface.SetInputConnection(body.GetOutputPort())
actor = vtk.vtkActor()
actor.SetMapper(surface)
actor.GetProperty().SetColor(0.78, 0.78, 0.80)
actor.GetProperty().SetSpecular(0.3)
mirror = vtk.vtkActor()
mirror.SetMapper(surface)
mirror.SetProperty(actor.GetProperty())
mirror.SetScale(1, -1, 1)

ren = vtk.vtkRenderer()
ren.SetBackground(0.05, 0.05, 0.08)
if args.only != "volume":
    ren.AddActor(actor)
    ren.AddActor(mirror)
if args.only != "surfaces":
    ren.AddVolume(volume)
ren.ResetCamera(b)
cam = ren.GetActiveCamera()
cam.Azimuth(DEMO_VIEW["azimuth"])
cam.Elevation(DEMO_VIEW["elevation"])
cam.OrthogonalizeViewUp()
cam.Zoom(DEMO_VIEW["zoom"])
ren.ResetCameraClippingRange()
window = vtk.vtkRenderWindow()
window.SetSize(args.size, args.size)
window.SetOffScreenRendering(1)
window.AddRenderer(ren)
window.Render()

grab = vtk.vtkWindowToImageFilter()
grab.SetInput(window)
grab.Update()
writer = vtk.vtkPNGWriter()
writer.SetFileName(args.output)
writer.SetInputConnection(grab.GetOutputPort())
writer.Write()
print("wrote %s: %d tetrahedra on %d boards, %d fragments" % (
    args.output, grid.GetNumberOfCells(), args.renderers, mapper.GetNumberOfFragments()))
