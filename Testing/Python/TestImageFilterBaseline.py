"""vtkCompositionNetworkImageFilter, VTK-style baseline test on the embedded
demo scene (the fighter-like body in its half cylinder): the image is
checked against VTK's ray caster first, with the independent brute force
deciding where they disagree (the accuracy contract), then against the
committed baseline."""

import numpy as np

from tetflow.demo import make_demo
from tetflow_testing import (BruteForceReference, check_against_ray_caster, check_baseline, diagonal, property_for,
                             tetrahedralize, view_camera)

W = H = 300
tets = tetrahedralize(make_demo(), "Density")
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 30.0,
                    opacities=(0.8, 0.0, 0.4, 0.7, 1.0))  # a tent about the free stream, as the demo's own look
cam = view_camera(tets, -35, 25, 1.5)
# The baseline is the image the contract checked (the view shifted half a
# pixel, as the ray caster casts).
image = check_against_ray_caster("demo", tets, prop, cam, W, H, BruteForceReference(tets, prop),
                                 np.random.default_rng(14))
rgb = np.clip(np.rint(image[..., :3] * 255), 0, 255).astype(np.uint8)
check_baseline(rgb, "ImageFilterDemo.png")
