"""Accuracy against VTK's exact ray caster (vtkUnstructuredGridVolumeRayCastMapper
with vtkUnstructuredGridLinearRayIntegrator) at 512x512 on a real dataset:
RMSE <= 0.002 and 99.9th percentile <= 0.02 of full scale, for two views."""

import sys

from tetflow_testing import (check, dataset, diagonal, errors, property_for, quantize_like_vtk,
                             ray_caster_camera, raycast_reference, tetflow_image, tetrahedralize, view_camera)

name = sys.argv[1]
grid, array = dataset(name)
tets = tetrahedralize(grid, array)
rng = tets.GetPointData().GetScalars().GetRange()
prop = property_for(rng, diagonal(tets) / 10.0)
W = H = 512
for azimuth, elevation in ((30.0, 20.0), (-110.0, -35.0)):
    cam = view_camera(tets, azimuth, elevation)
    ref = raycast_reference(tets, prop, cam, W, H)
    check(ref.max() > 40, "%s: the reference image is not empty" % name)
    rgba, f = tetflow_image(tets, prop, ray_caster_camera(cam, W, H), W, H)
    rmse, p999 = errors(quantize_like_vtk(rgba), ref)
    print("%s view (%g, %g): RMSE %.5f, p99.9 %.5f, sort %s, classes %s, fragments %d" % (
        name, azimuth, elevation, rmse, p999, f.GetSortName(), [f.GetClassCount(i) for i in range(5)],
        f.GetNumberOfFragments()))
    check(rmse <= 0.002, "%s: RMSE %.5f <= 0.002" % (name, rmse))
    check(p999 <= 0.02, "%s: 99.9th percentile error %.5f <= 0.02" % (name, p999))
