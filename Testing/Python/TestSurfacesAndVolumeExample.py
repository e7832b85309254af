"""Examples/SurfacesAndVolume.py (the paper's Figure 9: opaque body surfaces
with the volume) runs, and composites right: rendered three times (body
alone, volume alone, both), the picture with both equals the volume alone
wherever the body is not (so the mapper's depth-buffer composite leaves
those pixels alone), and shows the body where it is."""

import os
import subprocess
import sys
import tempfile

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

from tetflow_testing import check

N = 320
here = os.path.dirname(os.path.abspath(__file__))
example = os.path.join(here, "..", "..", "Examples", "SurfacesAndVolume.py")
images = {}
with tempfile.TemporaryDirectory() as tmp:
    for only in ("surfaces", "volume", None):
        out = os.path.join(tmp, "%s.png" % only)
        p = subprocess.run([sys.executable, example, out, "--size", str(N), "--renderers", "3"]
                           + (["--only", only] if only else []), capture_output=True, text=True)
        check(p.returncode == 0 and os.path.exists(out),
              "the example runs with --only %s (%s%s)" % (only, p.stdout.strip(), p.stderr[-300:]))
        reader = vtk.vtkPNGReader()
        reader.SetFileName(out)
        reader.Update()
        images[only] = ns.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).reshape(N, N, -1)[..., :3]
background = images["surfaces"][0, 0].astype(int)
body = np.abs(images["surfaces"].astype(int) - background).max(axis=2) > 0
near = body.copy()  # and a pixel round it (anti-aliased edges)
for dy, dx in ((0, 1), (0, -1), (1, 0), (-1, 0), (1, 1), (-1, -1), (1, -1), (-1, 1)):
    near |= np.roll(np.roll(body, dy, axis=0), dx, axis=1)
both, alone = images[None].astype(int), images["volume"].astype(int)
check(body.mean() > 0.01, "the body covers %.1f %% of the picture" % (100 * body.mean()))
outside = np.abs(both - alone).max(axis=2)[~near]
check(outside.max() <= 1, "away from the body the picture is the volume alone (max difference %d/255)" % outside.max())
inside = np.abs(both - alone).max(axis=2)[body]
check(np.median(inside) > 20, "the body shows through the volume (median difference %d/255)" % np.median(inside))
