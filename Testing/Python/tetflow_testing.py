"""Shared helpers of TetFlow's tests: the datasets, VTK's exact ray caster as
reference, and image comparison."""

import math
import os
import sys

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow.io import read_dataset

DATA = os.environ.get("TETFLOW_DATA") or os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data")


def fail(message):
    sys.stderr.write("FAILED: %s\n" % message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print("ok:", message)


def dataset(name):
    """(grid, array name) of one of the shared datasets, as tetrahedra-ready input."""
    if name == "spx":
        return read_dataset(os.path.join(DATA, "spx", "spx.off")), "Scalar"
    plot3d = {"bluntfin": ("bluntfin", "Density"), "comb": ("comb", "Density"), "post": ("post", "StagnationEnergy")}
    if name in plot3d:
        base, array = plot3d[name]
        grid = read_dataset(os.path.join(DATA, "plot3d", base + "xyz.bin"),
                            q=os.path.join(DATA, "plot3d", base + "q.bin"))
        return grid, array
    if name == "ironprot":
        r = vtk.vtkStructuredPointsReader()
        r.SetFileName(os.path.join(DATA, "vtkdata_small", "ironProt.vtk"))
        th = vtk.vtkThreshold()
        th.SetInputConnection(r.GetOutputPort())
        th.SetLowerThreshold(80.0)
        th.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_UPPER)
        th.Update()
        return th.GetOutput(), "scalars"
    raise ValueError(name)


def tetrahedralize(grid, array):
    pre = tetflow.vtkTetrahedralMeshPreprocessor()
    pre.SetInputData(grid)
    pre.SetInputArrayToProcess(0, 0, 0, 0, array)
    pre.Update()
    return pre.GetOutput()


def property_for(scalar_range, unit_distance, opacities=(0.0, 0.3, 0.1, 0.6, 1.0), colors=None):
    """Colour and opacity with the same nodes, in RGB: there VTK's linear ray
    integrator is exact too (it drops every opacity node but the first)."""
    lo, hi = scalar_range
    colors = colors or [(0.1, 0.2, 0.9), (0.2, 0.8, 0.9), (0.3, 0.9, 0.2), (0.95, 0.8, 0.1), (0.9, 0.1, 0.1)]
    ctf = vtk.vtkColorTransferFunction()
    otf = vtk.vtkPiecewiseFunction()
    for x, c, o in zip(np.linspace(lo, hi, len(opacities)), colors, opacities):
        ctf.AddRGBPoint(x, *c)
        otf.AddPoint(x, o)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(unit_distance)
    return prop


def diagonal(grid):
    b = grid.GetBounds()
    return math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)


def view_camera(grid, azimuth, elevation, zoom=1.3, parallel=False):
    ren = vtk.vtkRenderer()
    cam = ren.GetActiveCamera()
    cam.SetParallelProjection(parallel)
    ren.ResetCamera(grid.GetBounds())
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    cam.Zoom(zoom)
    return cam


def window(width, height):
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(width, height)
    win.SetMultiSamples(0)
    return win


def grab(win):
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    w, h = win.GetSize()
    return ns.vtk_to_numpy(w2i.GetOutput().GetPointData().GetScalars()).reshape(h, w, 3).copy()


def render_volume(mapper, prop, camera, width, height, actors=()):
    """One volume (and optional opaque actors) in an offscreen window over
    black: uint8 H x W x 3."""
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtk.vtkRenderer()
    for actor in actors:
        ren.AddActor(actor)
    ren.AddVolume(vol)
    ren.SetBackground(0, 0, 0)
    ren.SetActiveCamera(camera)
    win = window(width, height)
    win.AddRenderer(ren)
    ren.ResetCameraClippingRange()
    win.Render()
    image = grab(win)
    win.Finalize()
    return image


def raycast_mapper(tets):
    """vtkUnstructuredGridVolumeRayCastMapper with the exact linear integrator."""
    mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
    mapper.SetInputData(tets)
    mapper.SetRayIntegrator(vtk.vtkUnstructuredGridLinearRayIntegrator())
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    return mapper


def raycast_reference(tets, prop, camera, width, height):
    """VTK's exact ray caster over black: uint8 H x W x 3."""
    return render_volume(raycast_mapper(tets), prop, camera, width, height)


def ray_caster_camera(camera, width, height):
    """The camera whose pixel centres are the rays of VTK's ray caster: it
    casts pixel X's ray through NDC 2X/W - 1, the pixel's lower corner
    (vtkUnstructuredGridBunykRayCastFunction::TransformPoints), half a pixel
    off the centre that OpenGL and TetFlow use."""
    c = vtk.vtkCamera()
    c.DeepCopy(camera)
    c.SetWindowCenter(-1.0 / width, -1.0 / height)
    return c


def tetflow_image(tets, prop, camera, width, height, sort=0):
    f = tetflow.vtkCompositionNetworkImageFilter()
    f.SetInputData(tets)
    f.SetCamera(camera)
    f.SetVolumeProperty(prop)
    f.SetSize(width, height)
    f.SetSortMethod(sort)
    f.Update()
    rgba = ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(height, width, 4).copy()
    return rgba, f


def quantize_like_vtk(rgba):
    """The ray caster truncates (int(c * 255)); do the same to compare."""
    return np.clip(np.floor(rgba[..., :3] * 255.0), 0, 255)


def errors(a, b):
    """RMSE and 99.9th percentile of |a - b|, full scale 255."""
    d = (np.asarray(a, float) - np.asarray(b, float)) / 255.0
    return math.sqrt(float((d ** 2).mean())), float(np.percentile(np.abs(d), 99.9))
