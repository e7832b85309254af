"""Accuracy at 512x512 on a real dataset, two views.

1. Against VTK's exact ray caster (vtkUnstructuredGridVolumeRayCastMapper with
   vtkUnstructuredGridLinearRayIntegrator), over the whole image.
2. Against an independent brute-force reference (tetflow_testing.
   BruteForceReference) at 150 random covered pixels and at every pixel where
   TetFlow and the ray caster disagree by more than 2/255 (all of them).

TetFlow must match the brute force everywhere it is checked to 1e-4, and
the RMSE (<= 0.002 of full scale) is checked against the ray caster's image
in which the disagreeing pixels carry the brute-force value, quantized as
the ray caster quantizes: where VTK's ray caster is wrong (it is, along
faces that rays graze, on the Combustion chamber), the independent
reference decides.  (That image's 99.9th percentile error is at most 2/255
by construction: printed, not asserted.)
"""

import os
import sys

import numpy as np

from tetflow_testing import (BruteForceReference, check_against_ray_caster, dataset, diagonal, property_for,
                             tetrahedralize, view_camera)

name = sys.argv[1]
grid, array = dataset(name)
tets = tetrahedralize(grid, array)
arr = tets.GetPointData().GetScalars()
rng = arr.GetRange()
prop = property_for(rng, diagonal(tets) / 10.0)
brute = BruteForceReference(tets, prop)
W = H = 512
views = ((30.0, 20.0), (-110.0, -35.0))
if os.environ.get("TETFLOW_SANITIZER_RUN"):
    # Under ASan+UBSan the point is memory and undefined behaviour: the same
    # code paths on one smaller view, TetFlow still checked against the
    # brute force; the 512x512 contract against the ray caster (whose own
    # grazing-face errors weigh more at low resolution) is the main run's.
    W = H = 192
    views = views[:1]
generator = np.random.default_rng(2026)
for azimuth, elevation in views:
    check_against_ray_caster("%s view (%g, %g)" % (name, azimuth, elevation), tets, prop,
                             view_camera(tets, azimuth, elevation), W, H, brute, generator,
                             contract=not os.environ.get("TETFLOW_SANITIZER_RUN"))
