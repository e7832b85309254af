"""The AVX2 kernels and the scalar code (TETFLOW_NO_SIMD=1, in a child
process) make the same frame: the same Shirley-Tuchman class counts and
triangles (the pixel boxes and classes, four tetrahedra at a time in AVX2),
the same tetrahedra drawn and the same fragments (the set-up and scan
conversion), and images equal up to the float integral's rounding (the
scalar code integrates in double), on SPX and Blunt Fin, from an oblique
view, a close one and one from inside the mesh (near-plane clipping, where
the vector pixel boxes hand over to the scalar ones).  The topological
sort's order, whose face sides are four faces at a time in AVX2, is the
same cell for cell, in perspective and parallel views."""

import json
import os
import subprocess
import sys
import zlib

import numpy as np
import tetflow
import vtk

from tetflow_testing import check, dataset, diagonal, fail, property_for, tetflow_image, tetrahedralize, view_camera

W = H = 256


def frames():
    out = {}
    for name in ("spx", "bluntfin"):
        tets = tetrahedralize(*dataset(name))
        prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 10.0)
        for label, (az, el, zoom) in {"oblique": (35, 25, 1.3), "close": (-70, 10, 4.0), "inside": (0, 0, 0)}.items():
            if label == "inside":
                # From the centre along the longest side, the near plane close.
                b = tets.GetBounds()
                centre = np.array([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2])
                extent = np.array([b[1] - b[0], b[3] - b[2], b[5] - b[4]])
                axis = int(np.argmax(extent))
                cam = vtk.vtkCamera()
                cam.SetFocalPoint(*(centre + np.eye(3)[axis]))
                cam.SetPosition(*centre)
                cam.SetViewUp(*np.eye(3)[(axis + 1) % 3])
                cam.SetViewAngle(60)
                cam.SetClippingRange(0.05 * extent[axis], 2.0 * diagonal(tets))
                rgba, f = tetflow_image(tets, prop, cam, W, H, reset_clipping=False)
            else:
                rgba, f = tetflow_image(tets, prop, view_camera(tets, az, el, zoom), W, H)
            out["%s %s" % (name, label)] = {
                "classes": [f.GetClassCount(k) for k in range(5)], "triangles": f.GetNumberOfTriangles(),
                "drawn": f.GetNumberOfRenderedTetrahedra(), "fragments": f.GetNumberOfFragments(),
                "image": rgba.tolist()}
        # The topological sort through VTK's interface: its whole order.
        for label, parallel in (("perspective", 0), ("parallel", 1)):
            sort = tetflow.vtkTopologicalVisibilitySort()
            sort.SetInput(tets)
            camera = view_camera(tets, 35, 25, 1.3)
            camera.SetParallelProjection(parallel)
            sort.SetCamera(camera)
            sort.SetMaxCellsReturned(tets.GetNumberOfCells())
            sort.InitTraversal()
            order = []
            while True:
                cells = sort.GetNextCells()
                if cells is None:
                    break
                order.extend(cells.GetValue(k) for k in range(cells.GetNumberOfTuples()))
            out["%s order %s" % (name, label)] = {"cells": len(order),
                                                    "crc": zlib.crc32(np.array(order, np.int64).tobytes())}
    return out


uses_avx2 = tetflow.vtkCompositionNetworkImageFilter.UsesAVX2Kernels()
if os.environ.get("TETFLOW_TEST_CHILD") == "scalar":
    # The child: the scalar configuration's frames, for the parent to compare.
    if uses_avx2:
        fail("the child runs the scalar code")  # (stdout is the JSON)
    json.dump(frames(), sys.stdout)
    sys.exit(0)
if not uses_avx2:
    # Both configurations would be the scalar code: nothing to compare.
    print("skipped: the AVX2 kernels do not run here (no AVX2 and FMA, or TETFLOW_NO_SIMD set)")
    sys.exit(77)

vector = frames()
child = subprocess.run([sys.executable, os.path.abspath(__file__)],
                       env=dict(os.environ, TETFLOW_NO_SIMD="1", TETFLOW_TEST_CHILD="scalar"),
                       capture_output=True, text=True)
check(child.returncode == 0, "the scalar configuration runs" + ("" if child.returncode == 0 else ": " + child.stderr[-500:]))
scalar = json.loads(child.stdout)
clipped = 0
for key, v in vector.items():
    s = scalar[key]
    if " order " in key:
        check(v == s and v["cells"] > 0, "%s: the topological sort's order the same in AVX2 and the scalar code "
              "(%d cells, crc %08x; scalar %d, %08x)" % (key, v["cells"], v["crc"], s["cells"], s["crc"]))
        continue
    clipped += v["classes"][0]
    same = all(v[k] == s[k] for k in ("classes", "triangles", "drawn", "fragments"))
    check(same, "%s: classes %s, %d triangles, %d drawn, %d fragments in AVX2; the scalar code: %s, %d, %d, %d" % (
        key, v["classes"], v["triangles"], v["drawn"], v["fragments"], s["classes"], s["triangles"], s["drawn"],
        s["fragments"]))
    diff = float(np.abs(np.array(v["image"]) - np.array(s["image"])).max())
    check(diff <= 2e-6, "%s: the images agree within 2e-6 (%.2e)" % (key, diff))
check(clipped > 0, "the inside views clip %d tetrahedra at the near plane" % clipped)
