"""vtkCompositionNetworkImageFilter, VTK-style baseline test on the embedded
demo scene: the image is checked against VTK's ray caster first (same
contract as the accuracy tests), then against the committed baseline."""

import numpy as np

from tetflow.demo import make_demo
from tetflow_testing import (check, check_baseline, diagonal, errors, property_for, quantize_like_vtk, ray_caster_camera,
                             raycast_reference, tetflow_image, tetrahedralize, view_camera)

W = H = 300
tets = tetrahedralize(make_demo(), "Density")
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 8.0)
cam = view_camera(tets, 25, 35, 1.2)
ref = raycast_reference(tets, prop, cam, W, H)
rgba, f = tetflow_image(tets, prop, ray_caster_camera(cam, W, H), W, H)
rmse, p999 = errors(quantize_like_vtk(rgba), ref)
check(rmse <= 0.002 and p999 <= 0.02, "demo: against the ray caster RMSE %.5f, p99.9 %.5f" % (rmse, p999))

image, _ = tetflow_image(tets, prop, cam, W, H)
rgb = np.clip(np.rint(image[..., :3] * 255), 0, 255).astype(np.uint8)
check_baseline(rgb, "ImageFilterDemo.png")
