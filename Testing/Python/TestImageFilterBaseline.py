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

# Without a property or functions the filter renders a grey ramp with an
# opacity rising from 0 to 1 over the scalars' range; FitCamera fits a copy
# of the camera as vtkRenderer::ResetCamera does, keeping its direction.
# Each against its explicit equivalent (VTK's own ResetCamera).
import vtk  # noqa: E402
import tetflow  # noqa: E402
from vtkmodules.util import numpy_support as ns  # noqa: E402
from tetflow_testing import check, tetflow_image  # noqa: E402

lo, hi = tets.GetPointData().GetScalars().GetRange()
grey = vtk.vtkVolumeProperty()
ramp = vtk.vtkColorTransferFunction()
ramp.AddRGBPoint(lo, 0, 0, 0)
ramp.AddRGBPoint(hi, 1, 1, 1)
rise = vtk.vtkPiecewiseFunction()
rise.AddPoint(lo, 0)
rise.AddPoint(hi, 1)
grey.SetColor(ramp)
grey.SetScalarOpacity(rise)
grey.SetScalarOpacityUnitDistance(diagonal(tets) / 30.0)
grey.SetInterpolationTypeToLinear()
far = vtk.vtkCamera()
far.DeepCopy(cam)
far.Dolly(0.3)  # the same direction, three times as far, the focal point moved off the centre
far.SetFocalPoint([x + 1.0 for x in far.GetFocalPoint()])
far.SetPosition([x + 1.0 for x in far.GetPosition()])
far.SetViewAngle(30.0)  # (VTK's ResetCamera sets 30; FitCamera keeps the camera's angle)
fitted = vtk.vtkCamera()
fitted.DeepCopy(far)
ren = vtk.vtkRenderer()
ren.SetActiveCamera(fitted)
ren.ResetCamera(tets.GetBounds())
expected, _ = tetflow_image(tets, grey, fitted, 96, 96)
f = tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(tets)
f.SetCamera(far)
f.SetScalarOpacityUnitDistance(diagonal(tets) / 30.0)
f.SetFitCamera(True)
f.SetSize(96, 96)
f.Update()
got = ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(96, 96, 4)
check(expected[..., 3].max() > 0.2 and float(np.abs(got - expected).max()) < 1e-5,
      "no maps: the grey ramp; FitCamera: VTK's ResetCamera (max difference %.1e)" % float(np.abs(got - expected).max()))
check(far.GetPosition() != fitted.GetPosition(), "FitCamera fits a copy: the camera given is unchanged")
