"""vtkLayerVisibilityOrder against brute force: for kd-tree and slab regions
of a real mesh and many eye points (perspective, inside and outside the
bounds, on split planes) and view directions (parallel, along the axes
too), every sampled ray meets the regions in the computed order."""

import numpy as np
import vtk
from vtkmodules.util import numpy_support

import tetflow
from tetflow_testing import check, dataset, tetrahedralize

tets = tetrahedralize(*dataset("bluntfin"))
b = np.array(tets.GetBounds())
lo, hi = b[0::2], b[1::2]
rng = np.random.default_rng(5)


def entries(boxes, o, d):
    """Regions the ray o + t d (t > 0) passes through, by entry parameter."""
    hits = []
    for r, q in enumerate(boxes):
        t0, t1 = 0.0, np.inf
        for k in range(3):
            if d[k] == 0:
                if not (q[2 * k] < o[k] < q[2 * k + 1]):
                    t0 = np.inf
                continue
            a, c = (q[2 * k] - o[k]) / d[k], (q[2 * k + 1] - o[k]) / d[k]
            t0, t1 = max(t0, min(a, c)), min(t1, max(a, c))
        if t1 > t0 + 1e-12:
            hits.append((t0, r))
    return [r for _, r in sorted(hits)]


for method, label in ((0, "kd-tree"), (1, "slabs")):
    for R in (2, 3, 7, 16, 36):
        p = tetflow.vtkObjectSpacePartitioner()
        p.SetInputData(tets)
        p.SetNumberOfRegions(R)
        p.SetMethod(method)
        p.Update()
        boxes = []
        for r in range(R):
            box = [0.0] * 6
            p.GetRegionBox(r, box)
            boxes.append(box)
        flat = [v for box in boxes for v in box]
        order = tetflow.vtkLayerVisibilityOrder()
        order.SetRegionBoxes(numpy_support.numpy_to_vtk(np.array(flat, dtype=np.float64), deep=1))
        check(order.GetNumberOfRegions() == R, "the %d boxes set from an array" % R)
        bad = 0
        cases = 0
        for case in range(40):
            parallel = case % 4 == 3
            if parallel:
                d = rng.normal(size=3)
                if case % 8 == 7:
                    d = np.eye(3)[case % 3] * (1 if case % 2 else -1)  # along an axis
                eye = np.zeros(3)
            else:
                eye = lo - 0.5 * (hi - lo) + rng.random(3) * 2 * (hi - lo)
                if case % 5 == 0:
                    eye[0] = boxes[0][1]  # exactly on a split plane
                d = None
            ok = order.ComputeOrder(parallel, list(eye), list(d if parallel else [0, 0, 1]))
            position = {order.GetOrder(i): i for i in range(R)}
            for _ in range(60):
                target = lo + rng.random(3) * (hi - lo)
                if parallel:
                    o, ray = target - 2 * np.linalg.norm(hi - lo) * d / np.linalg.norm(d), d
                else:
                    o, ray = eye, target - eye
                seq = entries(boxes, o, ray)
                cases += 1
                if not ok or any(position[a] > position[c] for a, c in zip(seq, seq[1:])):
                    bad += 1
        check(bad == 0, "%s R=%d: %d sampled rays meet the regions in the computed order" % (label, R, cases))

# Boxes come in sixes: an array of another length is refused (an error,
# the boxes before it kept), never read past its end.
order = tetflow.vtkLayerVisibilityOrder()
order.SetRegionBoxes(numpy_support.numpy_to_vtk(np.arange(12, dtype=np.float64), deep=1))
errors = []
order.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
order.SetRegionBoxes(numpy_support.numpy_to_vtk(np.arange(7, dtype=np.float64), deep=1))
check(errors and order.GetNumberOfRegions() == 2, "seven values: an error, the two boxes before kept")
