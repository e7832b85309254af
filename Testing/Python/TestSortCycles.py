"""A view of the Combustion chamber (found by Examples/CheckAccuracy.py, seed
1214, its sixth case) whose face-adjacency relation is cyclic: the topological sort
must break the cycle inside it, so that every pixel still matches the
brute-force reference."""

import numpy as np

from tetflow_testing import (BruteForceReference, check, pixel_rays, quantize_like_vtk, ray_caster_camera,
                             raycast_reference, replay_accuracy_case, tetflow_image, view_camera)

case, tets, prop = replay_accuracy_case(1214, 5)
check(case["name"] == "comb", "the replayed case is the Combustion chamber")
az, el, zoom, parallel = case["az"], case["el"], case["zoom"], case["parallel"]
W = H = 512
cam = ray_caster_camera(view_camera(tets, az, el, zoom, parallel), W, H)
rgba, f = tetflow_image(tets, prop, cam, W, H, sort=2)
check(f.GetNumberOfCycleBreaks() > 0, "the view has visibility cycles (%d broken)" % f.GetNumberOfCycleBreaks())
# Where cells are out of order, TetFlow differs from VTK's ray caster; check
# every such pixel against the brute force.
ref = raycast_reference(tets, prop, view_camera(tets, az, el, zoom, parallel), W, H).astype(float)
suspects = np.argwhere(np.abs(quantize_like_vtk(rgba) - ref).max(axis=2) > 2)
brute = BruteForceReference(tets, prop)
brute.set_view(cam, W, H)
ray = pixel_rays(cam, W, H)
worst = max(float(np.abs(brute.pixel(*ray(i, j), i=i, j=j) - rgba[j, i]).max()) for j, i in suspects)
check(worst <= 1e-4, "%d suspect pixels: all match the brute force within 1e-4 (%.2e)" % (len(suspects), worst))
