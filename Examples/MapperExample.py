#!/usr/bin/python3
"""vtkCompositionNetworkVolumeMapper in an ordinary VTK Python pipeline,
and VTK's own vtkProjectedTetrahedraMapper on the same scene for comparison.

    /usr/bin/python3 Examples/MapperExample.py ../shared/data/vtkdata_small/post.vtk out.png
    (writes out_tetflow.png and out_vtk.png)

It opens a render window: without an X display, run it under
    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" /usr/bin/python3 Examples/MapperExample.py ...
"""
import math
import sys

import vtk
import tetflow

path = sys.argv[1] if len(sys.argv) > 1 else "../shared/data/vtkdata_small/post.vtk"
out = sys.argv[2] if len(sys.argv) > 2 else "mapper_example.png"
reader = vtk.vtkDataSetReader()
reader.SetFileName(path)
reader.ReadAllScalarsOn()
reader.Update()
data = reader.GetOutput()
if data.GetPointData().GetScalars() is None and data.GetPointData().GetNumberOfArrays():
    data.GetPointData().SetActiveScalars(data.GetPointData().GetArrayName(0))
lo, hi = data.GetPointData().GetScalars().GetRange()
b = data.GetBounds()
diag = math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)

color = vtk.vtkColorTransferFunction()
color.AddRGBPoint(lo, 0.23, 0.30, 0.75)
color.AddRGBPoint(0.5 * (lo + hi), 0.87, 0.87, 0.87)
color.AddRGBPoint(hi, 0.71, 0.02, 0.15)
opacity = vtk.vtkPiecewiseFunction()
opacity.AddPoint(lo, 0.0)
opacity.AddPoint(hi, 1.0)
prop = vtk.vtkVolumeProperty()
prop.SetColor(color)
prop.SetScalarOpacity(opacity)
prop.SetScalarOpacityUnitDistance(diag / 10.0)

for name, mapper in (("tetflow", tetflow.vtkCompositionNetworkVolumeMapper()),
                     ("vtk", vtk.vtkProjectedTetrahedraMapper())):
    mapper.SetInputData(data)
    volume = vtk.vtkVolume()
    volume.SetMapper(mapper)
    volume.SetProperty(prop)
    ren = vtk.vtkRenderer()
    ren.AddVolume(volume)
    ren.ResetCamera()
    ren.GetActiveCamera().Azimuth(30)
    ren.GetActiveCamera().Elevation(20)
    ren.ResetCameraClippingRange()
    window = vtk.vtkRenderWindow()
    window.SetSize(512, 512)
    window.SetOffScreenRendering(1)
    window.AddRenderer(ren)
    window.Render()
    grab = vtk.vtkWindowToImageFilter()
    grab.SetInput(window)
    writer = vtk.vtkPNGWriter()
    target = out.replace(".png", "_%s.png" % name)
    writer.SetFileName(target)
    writer.SetInputConnection(grab.GetOutputPort())
    writer.Write()
    print(mapper.GetClassName(), "->", target)
