"""Partitioning is invisible: R = 2, 5, 16, 36 and 64 renderer boards (kd-tree
and slabs) give the R = 1 image to within 1/255 per channel (in fact 1e-5),
on real data,
from an oblique perspective view and from axis-aligned parallel views
(whose rays run exactly along the split planes of the other axes)."""

import os
import sys

import numpy as np
import vtk

from tetflow_testing import check, dataset, diagonal, property_for, tetflow_image, tetrahedralize, view_camera

name = sys.argv[1] if len(sys.argv) > 1 else "spx"
tets = tetrahedralize(*dataset(name))
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 10.0)
W = H = 256


def render(cam, boards, method=0):
    return tetflow_image(tets, prop, cam, W, H, boards=boards, partition=method)


views = {"oblique perspective": view_camera(tets, 35, 25)}
for axis, (az, el) in enumerate(((90, 0), (0, 89.9), (0, 0))):
    cam = vtk.vtkCamera()
    cam.ParallelProjectionOn()
    b = tets.GetBounds()
    c = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
    pos = list(c)
    pos[axis] += 2 * diagonal(tets)
    cam.SetFocalPoint(*c)
    cam.SetPosition(*pos)
    cam.SetViewUp(*((0, 0, 1) if axis != 2 else (0, 1, 0)))
    cam.SetParallelScale(0.6 * diagonal(tets))
    views["parallel along %s" % "xyz"[axis]] = cam
boards = (2, 5, 16, 36, 64)
if os.environ.get("TETFLOW_SANITIZER_RUN"):
    # Under ASan+UBSan: the same code paths, fewer repetitions.
    views = dict(list(views.items())[:2])
    boards = (2, 16)
for label, cam in views.items():
    base, _ = render(cam, 1)
    check(base[..., 3].max() > 0.1, "%s %s: the R = 1 image is not empty" % (name, label))
    for method in (0, 1):
        for R in boards:
            img, f = render(cam, R, method)
            d = float(np.abs(img - base).max())
            # The contract is 1/255; the exact clipping gives rounding only.
            check(d <= 1e-5, "%s %s, %s R=%d: max difference %.2e <= 1e-5 (balance %.2f, replication %.2f)"
                  % (name, label, ("kd-tree", "slabs")[method], R, d, f.GetLoadBalance(), f.GetReplicationFactor()))
