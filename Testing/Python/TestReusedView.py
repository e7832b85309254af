"""A frame whose view is the last frame's reuses its projection, visibility
order and tile lists (ReuseUnchangedView, on by default), and gives the image
of a frame that does not, bit for bit: after edits of the colour map, the
opacity map and the unit distance, with each sort and with 5 renderer boards,
in the image filter and in the mapper (with an opaque actor moved, so that the
depth buffer the rays stop at changes under a still view).  Whatever changes
the view misses: the camera turned by 1e-9 degrees, a new image size, another
sort, the input's points moved (in place, and as a new dataset), and the
option off.  Under MPI (two ranks), an edited frame reuses the distribution
and every rank's view."""

import os
import subprocess
import sys

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import (check, dataset, diagonal, image_filter, property_for, tetrahedralize, view_camera,
                             window)

tets = tetrahedralize(*dataset("spx"))
lo, hi = tets.GetPointData().GetScalars().GetRange()
W, H = 160, 128


def make_property():
    return property_for((lo, hi), diagonal(tets) / 10.0)


def make_filter(data, prop, cam, reuse=True, sort=0, boards=1):
    f = image_filter(data, prop, cam, W, H, sort=sort, boards=boards)
    f.SetReuseUnchangedView(reuse)
    return f


def image(f):
    f.Update()
    w, h = f.GetSize()
    return ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4).copy()


def same_as_fresh(f, label, reused):
    """f's next frame against a filter that reuses nothing, in the same state."""
    got = image(f)
    cam = vtk.vtkCamera()
    cam.DeepCopy(f.GetCamera())
    fresh = make_filter(f.GetInput(), f.GetVolumeProperty(), cam, False, f.GetSortMethod(), f.GetNumberOfRenderers())
    fresh.SetSize(*f.GetSize())
    want = image(fresh)
    check(f.GetReusedView() == reused and not fresh.GetReusedView(),
          "%s: the view %s (%s)" % (label, "reused" if reused else "not reused", f.GetSortName()))
    if reused:
        check(f.GetSortTime() == 0.0 and f.GetBinningTime() == 0.0,
              "%s: no sort or binning time when reused" % label)
    check(got[..., 3].max() > 0.05 and np.array_equal(got, want),
          "%s: the image of a frame that reuses nothing, bit for bit (max alpha %.3f)" % (label, got[..., 3].max()))


def edits(prop):
    """Edits of the maps and the unit distance: each keeps the view."""
    yield "an opacity node added", lambda: prop.GetScalarOpacity().AddPoint(lo + 0.45 * (hi - lo), 0.8)
    yield "a colour node moved", lambda: prop.GetRGBTransferFunction().AddRGBPoint(lo + 0.3 * (hi - lo), 1, 0, 1)
    yield "the unit distance halved", lambda: prop.SetScalarOpacityUnitDistance(prop.GetScalarOpacityUnitDistance() / 2)


# Every sort, and boards: a still view reuses, whatever is edited.
for sort, boards in ((0, 1), (1, 1), (2, 1), (3, 1), (0, 5)):
    prop = make_property()
    f = make_filter(tets, prop, view_camera(tets, 35, 25), sort=sort, boards=boards)
    image(f)
    check(not f.GetReusedView(), "sort %d, %d board(s): the first frame makes its view" % (sort, boards))
    for label, edit in edits(prop):
        edit()
        same_as_fresh(f, "sort %d, %d board(s), %s" % (sort, boards, label), True)

# What changes the view is never reused.
prop = make_property()
cam = view_camera(tets, 35, 25)
f = make_filter(tets, prop, cam)
image(f)
cam.Azimuth(1e-9)
same_as_fresh(f, "the camera turned by 1e-9 degrees", False)
f.Modified()  # (nothing changed: the pipeline would not run the filter)
same_as_fresh(f, "the same view again", True)
f.SetSize(W + 1, H)
same_as_fresh(f, "the image one pixel wider", False)
f.SetSortMethod(3)
same_as_fresh(f, "the centroid sort", False)
f.SetSortMethod(0)
same_as_fresh(f, "the automatic sort again", False)
moved = vtk.vtkUnstructuredGrid()
moved.DeepCopy(tets)
f.SetInputData(moved)
same_as_fresh(f, "a copy of the input (the same points)", False)
p = moved.GetPoints()
x = list(p.GetPoint(0))
x[0] += 0.01 * diagonal(tets)
p.SetPoint(0, *x)
p.Modified()
same_as_fresh(f, "a point of the input moved in place", False)
f.SetReuseUnchangedView(False)
same_as_fresh(f, "ReuseUnchangedView off", False)

# The mapper in a window: the opacity edited, then an opaque actor moved
# in front of the volume (the depth buffer changes, the view does not).
b = tets.GetBounds()
centre = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
d = diagonal(tets)


def mapper_scene(reuse):
    prop = make_property()
    mapper = tetflow.vtkCompositionNetworkVolumeMapper()
    mapper.SetInputData(tets)
    mapper.SetReuseUnchangedView(reuse)
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    sphere = vtk.vtkSphereSource()
    sphere.SetRadius(0.15 * d)
    sphere.SetCenter(*centre)
    sm = vtk.vtkPolyDataMapper()
    sm.SetInputConnection(sphere.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(sm)
    ren = vtk.vtkRenderer()
    ren.AddActor(actor)
    ren.AddVolume(vol)
    ren.SetActiveCamera(view_camera(tets, 35, 25))
    ren.ResetCameraClippingRange(b)
    win = window(W, H)
    win.AddRenderer(ren)
    return win, mapper, prop, actor


def shown(win):
    """The window's image as rendered (vtkWindowToImageFilter would render it
    again, through a projection that differs from the window's in the last
    bits, and that frame would not reuse the one before)."""
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ShouldRerenderOff()
    w2i.ReadFrontBufferOn()
    w2i.Update()
    w, h = win.GetSize()
    return ns.vtk_to_numpy(w2i.GetOutput().GetPointData().GetScalars()).reshape(h, w, 3).copy()


scenes = [mapper_scene(True), mapper_scene(False)]
steps = [("the first render", lambda s: None, False),
         ("the opacity edited", lambda s: s[2].GetScalarOpacity().AddPoint(lo + 0.45 * (hi - lo), 0.8), True),
         ("the opaque sphere moved", lambda s: s[3].SetPosition(0.1 * d, 0, 0), True)]
for label, step, reused in steps:
    images = []
    for s in scenes:
        step(s)
        s[0].Render()
        images.append(shown(s[0]))
    check(scenes[0][1].GetReusedView() == reused and not scenes[1][1].GetReusedView(),
          "mapper, %s: the view %s" % (label, "reused" if reused else "made"))
    check(images[0].max() > 20 and np.array_equal(images[0], images[1]),
          "mapper, %s: the window's image is the one without reuse, bit for bit" % label)
for s in scenes:
    s[0].Finalize()

# Distributed (vtkPCompositionNetworkImageFilter under mpirun, each rank a
# board): the distribution and every rank's view reused (MPIReusedView.py),
# also where a rank's region is empty.
script = os.path.join(os.path.dirname(os.path.abspath(__file__)), "MPIReusedView.py")
for ranks, mode in ((2, []), (4, ["empty"])):
    p = subprocess.run(["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks), sys.executable, script]
                       + mode, capture_output=True, text=True, timeout=600)
    print(p.stdout.strip())
    check(p.returncode == 0 and p.stdout.count("ok: MPI") == 2,
          "MPI, %d ranks%s: an edited frame reuses the distribution and the ranks' views (%s)"
          % (ranks, ", one region empty" if mode else "", (p.stdout + p.stderr).strip()[-400:]))
sys.exit(0)
