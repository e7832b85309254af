"""A view of SPX (found by Examples/CheckAccuracy.py, seed 1216, its sixth case)
where a ray enters a tetrahedron through a face nearly edge-on to it: in
float the face's crossing was 0.2 % off along the segment (2e-4 of the
pixel's opacity).  The set-up must send that tetrahedron to the double
scan, so that every pixel where TetFlow and VTK's ray caster disagree still
matches the brute-force reference, in both configurations (AVX2 and
TETFLOW_NO_SIMD=1: the child process)."""

import os
import subprocess
import sys

import numpy as np
import tetflow

from tetflow_testing import (BruteForceReference, check, pixel_rays, quantize_like_vtk, ray_caster_camera,
                             raycast_reference, replay_accuracy_case, tetflow_image, view_camera)

case, tets, prop = replay_accuracy_case(1216, 5)
check(case["name"] == "spx", "the replayed case is SPX")
az, el, zoom, parallel = case["az"], case["el"], case["zoom"], case["parallel"]
W = H = 512
view = view_camera(tets, az, el, zoom, parallel)
cam = ray_caster_camera(view, W, H)
rgba, f = tetflow_image(tets, prop, cam, W, H)
brute = BruteForceReference(tets, prop)
brute.set_view(cam, W, H)
ray = pixel_rays(cam, W, H)
# The pixel of the edge-on face, and every pixel where TetFlow and the ray
# caster disagree, against the brute force.
ref = raycast_reference(tets, prop, view, W, H).astype(float)
suspects = [tuple(p) for p in np.argwhere(np.abs(quantize_like_vtk(rgba) - ref).max(axis=2) > 2)]
check((354, 252) in suspects, "the edge-on pixel (252, 354) is among the %d suspects" % len(suspects))
worst = max(float(np.abs(brute.pixel(*ray(i, j), i=i, j=j) - rgba[j, i]).max()) for j, i in suspects)
check(worst <= 1e-4, "%d suspect pixels: all match the brute force within 1e-4 (%.2e)" % (len(suspects), worst))
if os.environ.get("TETFLOW_TEST_CHILD") != "scalar":
    if not tetflow.vtkCompositionNetworkImageFilter.UsesAVX2Kernels():
        # The checks above ran the scalar code, and passed; the AVX2
        # configuration cannot run here.
        print("note: the AVX2 kernels do not run here: the scalar configuration alone was checked")
        sys.exit(0)
    # The scalar configuration must find the same fragments.
    env = dict(os.environ, TETFLOW_NO_SIMD="1", TETFLOW_TEST_CHILD="scalar")
    out = subprocess.run([sys.executable, os.path.abspath(__file__)], env=env, capture_output=True, text=True)
    sys.stdout.write(out.stdout)
    check(out.returncode == 0, "the scalar configuration passes too" + ("" if out.returncode == 0 else ": " + out.stderr[-500:]))
else:
    check(not tetflow.vtkCompositionNetworkImageFilter.UsesAVX2Kernels(), "the child runs the scalar code")
