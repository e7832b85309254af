#!/usr/bin/python3
"""Accuracy on views and transfer functions that the tests do not contain.

Random views (azimuth, elevation, zoom, parallel or perspective) and random
transfer functions (3-7 shared colour/opacity nodes in RGB, random unit
distance) on the shared datasets, each checked as the accuracy test does:
against VTK's ray caster, with the brute-force reference deciding where they
disagree.  The seed defaults to the clock, so each run is new; it is
printed so that a failure can be replayed.  Pixels whose ray runs through
a part of the mesh that overlaps itself (folded cells: no order of whole
cells is right there) are counted and reported, not compared.

    xvfb-run -a -s "-screen 0 1280x1024x24 -noreset" /usr/bin/python3 Examples/CheckAccuracy.py [--seed N] [--cases N]
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
from tetflow_testing import (BruteForceReference, dataset, diagonal, draw_accuracy_case, errors,  # noqa: E402
                             pixel_rays, property_for, quantize_like_vtk, ray_caster_camera, raycast_reference, tetflow_image,
                             tetrahedralize, view_camera)

parser = argparse.ArgumentParser()
parser.add_argument("--seed", type=int, default=int(time.time()))
parser.add_argument("--cases", type=int, default=5)
parser.add_argument("--datasets", default="spx,bluntfin,comb,post,ironprot")
args = parser.parse_args()
rng = np.random.default_rng(args.seed)
print("seed", args.seed)
W = H = 512
failures = 0
meshes = {}
for case in range(args.cases):
    c = draw_accuracy_case(rng, args.datasets)
    name, nodes, az, el, zoom, parallel = c["name"], c["nodes"], c["az"], c["el"], c["zoom"], c["parallel"]
    if name not in meshes:
        meshes[name] = tetrahedralize(*dataset(name))
    tets = meshes[name]
    lo, hi = tets.GetPointData().GetScalars().GetRange()
    prop = property_for((lo, hi), diagonal(tets) / c["unit_div"], opacities=c["opacities"], colors=c["colors"])
    cam = view_camera(tets, az, el, zoom, parallel)
    ref = raycast_reference(tets, prop, cam, W, H).astype(float)
    shifted = ray_caster_camera(cam, W, H)
    rgba, _ = tetflow_image(tets, prop, shifted, W, H)
    ours = quantize_like_vtk(rgba)
    raw = errors(ours, ref)
    brute = BruteForceReference(tets, prop)
    brute.set_view(shifted, W, H)
    ray = pixel_rays(shifted, W, H)
    adjudicated = ref.copy()
    worst = 0.0
    folded = 0
    for (j, i) in np.argwhere(np.abs(ours - ref).max(axis=2) > 2):
        exact = brute.pixel(*ray(i, j), i=i, j=j)
        adjudicated[j, i] = np.clip(np.floor(exact[:3] * 255.0), 0, 255)
        error = float(np.abs(exact - rgba[j, i]).max())
        if error > 1e-4 and brute.overlap(*ray(i, j), i=i, j=j) > 1e-6:
            # The mesh overlaps itself along this ray (folded cells): the
            # order of whole cells is undefined there, the brute force's
            # (by entry) one convention; counted, not held against TetFlow
            # (left out of the adjudicated image's errors too).
            folded += 1
            adjudicated[j, i] = ours[j, i]
            continue
        worst = max(worst, error)
    rmse, p999 = errors(ours, adjudicated)
    # (p99.9 against the adjudicated image is at most 2/255 by construction,
    # every pixel further off being the brute force's, within 1e-4 of
    # TetFlow's, or a folded one left out: reported, not a criterion.)
    ok = rmse <= 0.002 and worst <= 1e-4
    failures += not ok
    print("%-8s az %7.1f el %6.1f zoom %.2f %s nodes %d: vs ray caster RMSE %.5f p99.9 %.5f; "
          "adjudicated RMSE %.5f p99.9 %.5f; max |TetFlow - brute| %.1e%s  %s" % (
              name, az, el, zoom, "parallel   " if parallel else "perspective", nodes, raw[0], raw[1], rmse, p999,
              worst, " (%d pixels where the mesh overlaps itself)" % folded if folded else "",
              "ok" if ok else "FAILED"))
sys.exit(1 if failures else 0)
