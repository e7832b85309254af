"""Accuracy at 512x512 on a real dataset, two views.

1. Against VTK's exact ray caster (vtkUnstructuredGridVolumeRayCastMapper with
   vtkUnstructuredGridLinearRayIntegrator), over the whole image.
2. Against an independent brute-force reference (tetflow_testing.
   BruteForceReference) at 150 random covered pixels and at every pixel where
   TetFlow and the ray caster disagree by more than 2/255 (all of them).

The contract (RMSE <= 0.002 and 99.9th percentile <= 0.02 of full scale) is
checked against the ray caster's image in which the disagreeing pixels carry
the brute-force value, quantized as the ray caster quantizes: where VTK's ray
caster is wrong (it is, along faces that rays graze, on the Combustion
chamber), the independent reference decides.  TetFlow itself must match the
brute force everywhere it is checked to 1e-4.
"""

import sys

import numpy as np

from tetflow_testing import (BruteForceReference, check, dataset, diagonal, errors, pixel_rays, property_for,
                             quantize_like_vtk, ray_caster_camera, raycast_reference, tetflow_image,
                             tetrahedralize, view_camera)

name = sys.argv[1]
grid, array = dataset(name)
tets = tetrahedralize(grid, array)
arr = tets.GetPointData().GetScalars()
rng = arr.GetRange()
prop = property_for(rng, diagonal(tets) / 10.0)
brute = BruteForceReference(tets, prop)
W = H = 512
generator = np.random.default_rng(2026)
for azimuth, elevation in ((30.0, 20.0), (-110.0, -35.0)):
    cam = view_camera(tets, azimuth, elevation)
    ref = raycast_reference(tets, prop, cam, W, H).astype(float)
    check(ref.max() > 40, "%s: the reference image is not empty" % name)
    shifted = ray_caster_camera(cam, W, H)
    rgba, f = tetflow_image(tets, prop, shifted, W, H)
    ours = quantize_like_vtk(rgba)
    raw_rmse, raw_p999 = errors(ours, ref)
    print("%s view (%g, %g): against the ray caster alone RMSE %.5f, p99.9 %.5f; sort %s, classes %s" % (
        name, azimuth, elevation, raw_rmse, raw_p999, f.GetSortName(), [f.GetClassCount(i) for i in range(5)]))

    ray = pixel_rays(shifted, W, H)
    brute.set_view(shifted, W, H)
    disagree = np.argwhere(np.abs(ours - ref).max(axis=2) > 2)
    covered = np.argwhere(rgba[..., 3] > 0.01)
    sample = covered[generator.choice(len(covered), min(150, len(covered)), replace=False)]
    worst = 0.0
    adjudicated = ref.copy()
    for (j, i) in np.concatenate([disagree, sample]):
        exact = brute.pixel(*ray(i, j), i=i, j=j)
        worst = max(worst, float(np.abs(exact - rgba[j, i]).max()))
        adjudicated[j, i] = np.clip(np.floor(exact[:3] * 255.0), 0, 255)
    print("  %d disagreeing pixels adjudicated, %d random pixels checked: max |TetFlow - brute force| = %.2e"
          % (len(disagree), len(sample), worst))
    check(worst <= 1e-4, "%s: TetFlow = independent brute force within 1e-4 (%.2e)" % (name, worst))
    rmse, p999 = errors(ours, adjudicated)
    print("  against the adjudicated reference: RMSE %.5f, p99.9 %.5f" % (rmse, p999))
    check(rmse <= 0.002, "%s: RMSE %.5f <= 0.002" % (name, rmse))
    check(p999 <= 0.02, "%s: 99.9th percentile error %.5f <= 0.02" % (name, p999))
