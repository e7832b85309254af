"""vtkCompositionNetworkImageFilter, VTK-style baseline test on the embedded
demo scene: the image is checked against VTK's ray caster first (same
contract as the accuracy tests), then against the committed baseline."""

import os

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

from tetflow.demo import make_demo
from tetflow_testing import (check, diagonal, errors, property_for, quantize_like_vtk, ray_caster_camera,
                             raycast_reference, tetflow_image, tetrahedralize, view_camera)

BASELINE = os.path.join(os.environ.get("TETFLOW_BASELINE", ""), "ImageFilterDemo.png")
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
candidate = os.path.join(os.getcwd(), "ImageFilterDemo.png")
out = vtk.vtkImageData()
out.SetDimensions(W, H, 1)
out.GetPointData().SetScalars(ns.numpy_to_vtk(rgb.reshape(-1, 3), deep=1))
writer = vtk.vtkPNGWriter()
writer.SetFileName(candidate)
writer.SetInputData(out)
writer.Write()
if not os.path.exists(BASELINE):
    check(False, "baseline %s exists (candidate written to %s)" % (BASELINE, candidate))
reader = vtk.vtkPNGReader()
reader.SetFileName(BASELINE)
reader.Update()
base = ns.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).reshape(H, W, -1)[..., :3]
d = np.abs(base.astype(int) - rgb.astype(int)).max(axis=2)
check(float((d > 1).mean()) <= 0.001, "matches the baseline within 1/255 on 99.9%% of pixels (max %d)" % d.max())
