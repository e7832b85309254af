"""A view of the Combustion chamber (found by Examples/CheckAccuracy.py, seed
1214, case 6) whose face-adjacency relation is cyclic: the topological sort
must break the cycle inside it, so that every pixel still matches the
brute-force reference."""

import numpy as np

from tetflow_testing import (BruteForceReference, check, dataset, diagonal, pixel_rays, property_for,
                             quantize_like_vtk, ray_caster_camera, raycast_reference, tetflow_image,
                             tetrahedralize, view_camera)

rng = np.random.default_rng(1214)
for case in range(6):  # replay the draws of CheckAccuracy.py up to its case 6
    name = rng.choice("spx,bluntfin,comb,post,ironprot".split(","))
    nodes = int(rng.integers(3, 8))
    unit_div = float(rng.uniform(3, 30))
    opacities = list(rng.uniform(0, 1, nodes))
    colors = [tuple(c) for c in rng.uniform(0, 1, (nodes, 3))]
    az, el, zoom = float(rng.uniform(-180, 180)), float(rng.uniform(-80, 80)), float(rng.uniform(0.8, 2.0))
    parallel = bool(rng.random() < 0.3)
check(name == "comb", "the replayed case is the Combustion chamber")
tets = tetrahedralize(*dataset("comb"))
lo, hi = tets.GetPointData().GetScalars().GetRange()
prop = property_for((lo, hi), diagonal(tets) / unit_div, opacities=opacities, colors=colors)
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
