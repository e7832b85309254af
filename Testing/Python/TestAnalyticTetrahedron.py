"""One tetrahedron against independent integrals: a constant field (closed
form C (1 - exp(-tau L))), a linear field (fine numerical quadrature along
each pixel's ray, with the transfer functions evaluated by VTK), and views
that produce each Shirley-Tuchman class (1: 3 triangles, 2: 4, 3: 2, 4: 1)."""

import math

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import check, tetflow_image

P0 = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]])
P = P0


def tet_grid(scalars):
    pts = vtk.vtkPoints()
    for p in P:
        pts.InsertNextPoint(*p)
    ug = vtk.vtkUnstructuredGrid()
    ug.SetPoints(pts)
    ug.InsertNextCell(vtk.VTK_TETRA, 4, [0, 1, 2, 3])
    arr = ns.numpy_to_vtk(np.asarray(scalars, float), deep=1)
    arr.SetName("s")
    ug.GetPointData().SetScalars(arr)
    return ug


def prop():
    ctf = vtk.vtkColorTransferFunction()
    ctf.AddRGBPoint(0.0, 0.0, 0.2, 1.0)
    ctf.AddRGBPoint(0.5, 0.2, 1.0, 0.1)
    ctf.AddRGBPoint(1.0, 1.0, 0.1, 0.0)
    otf = vtk.vtkPiecewiseFunction()
    otf.AddPoint(0.0, 0.5)
    otf.AddPoint(0.3, 4.0)   # opacity nodes that colour does not have
    otf.AddPoint(1.0, 1.0)
    p = vtk.vtkVolumeProperty()
    p.SetColor(ctf)
    p.SetScalarOpacity(otf)
    p.SetScalarOpacityUnitDistance(0.5)
    return p, ctf, otf


def camera(direction, up):
    c = vtk.vtkCamera()
    c.ParallelProjectionOn()
    centre = P.mean(axis=0)
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    c.SetFocalPoint(*centre)
    c.SetPosition(*(centre - 5.0 * d))
    c.SetViewUp(*up)
    c.SetParallelScale(1.0)
    c.OrthogonalizeViewUp()
    return c


def render(ug, p, cam, n):
    return tetflow_image(ug, p, cam, n, n)


def pixel_ray(cam, i, j, n):
    """Ray of pixel (i, j) from the camera's parameters (not its matrices)."""
    f = np.array(cam.GetFocalPoint())
    d = np.array(cam.GetDirectionOfProjection())
    u = np.array(cam.GetViewUp())
    r = np.cross(d, u)
    s = cam.GetParallelScale()
    x = (2.0 * (i + 0.5) / n - 1.0) * s
    y = (2.0 * (j + 0.5) / n - 1.0) * s
    return f + x * r + y * u - 10.0 * d, d


def barycentric(points):
    T = np.column_stack([P[1] - P[0], P[2] - P[0], P[3] - P[0]])
    l = np.linalg.solve(T, (points - P[0]).T).T
    return np.column_stack([1.0 - l.sum(axis=1), l])


def chord(o, d):
    """[t_in, t_out] of the ray in the tetrahedron, by barycentric coordinates
    (each is affine in t: the chord is where all four are >= 0)."""
    w0 = barycentric(o[None, :])[0]
    w1 = barycentric((o + d)[None, :])[0] - w0
    lo, hi = -np.inf, np.inf
    for a, b in zip(w0, w1):
        if b > 0:
            lo = max(lo, -a / b)
        elif b < 0:
            hi = min(hi, -a / b)
        elif a < 0:
            return None
    return (lo, hi) if hi > lo else None


def quadrature(cam, i, j, n, scalars, ctf, otf, unit, steps=20000):
    """Emission-absorption integral (emission C tau) by the midpoint rule on
    the exact chord, transfer functions evaluated by VTK itself."""
    o, d = pixel_ray(cam, i, j, n)
    c = chord(o, d)
    if c is None:
        return np.zeros(4)
    dt = (c[1] - c[0]) / steps
    t = c[0] + (np.arange(steps) + 0.5) * dt
    s = barycentric(o + t[:, None] * d) @ np.asarray(scalars, float)
    tau = np.array([otf.GetValue(v) for v in s]) / unit
    col = np.array([ctf.GetColor(v) for v in s])
    T = np.exp(-np.concatenate([[0.0], np.cumsum(tau * dt)[:-1]]))
    weight = T * (1.0 - np.exp(-tau * dt))
    rgb = (col * weight[:, None]).sum(axis=0)
    return np.array([*rgb, 1.0 - T[-1] * math.exp(-tau[-1] * dt)])


p, ctf, otf = prop()
unit = p.GetScalarOpacityUnitDistance()
n = 48

# Constant field: closed form along the chord.
ug = tet_grid([0.5, 0.5, 0.5, 0.5])
cam = camera([-1.0, -0.7, -0.4], [0, 0, 1])
img, f = render(ug, p, cam, n)
c = np.array(ctf.GetColor(0.5))
tau = otf.GetValue(0.5) / unit
worst = 0.0
count = 0
for j in range(0, n, 3):
    for i in range(0, n, 3):
        o, d = pixel_ray(cam, i, j, n)
        span = chord(o, d)
        L = (span[1] - span[0]) * np.linalg.norm(d) if span else 0.0
        expected = np.array([*(c * (1 - math.exp(-tau * L))), 1 - math.exp(-tau * L)])
        worst = max(worst, float(np.abs(img[j, i] - expected).max()))
        count += L > 0
check(count > 20, "constant field: %d covered sample pixels" % count)
# (Seen: 1.7e-7, the float image's rounding and the float integral's.)
check(worst < 1e-6, "constant field: closed form within 1e-6 (max error %.2e)" % worst)

# Linear field, each projection class.
scalars = [0.0, 1.0, 0.25, 0.7]
ug = tet_grid(scalars)
views = {
    # class: (vertices, view direction, view up)
    1: (P0, [-1.0, -1.0, -1.0], [0, 0, 1]),   # vertex 0 projects inside face 123
    2: (P0, [-1.0, 1.0, 1.0], [0, 0, 1]),     # edges 01 and 23 cross
    3: (np.array([[0.0, 0, 0], [1, 0, 0], [0, 1, 0], [0.5, 0.5, 1]]), [0.0, 0.0, -1.0], [0, 1, 0]),  # apex onto edge 12
    4: (P0, [-1.0, 0.0, 0.0], [0, 0, 1]),     # edge 01 end-on: two vertices coincide
}
for cls, (verts, direction, up) in views.items():
    P = verts
    ug = tet_grid(scalars)
    cam = camera(direction, up)
    img, f = render(ug, p, cam, n)
    counts = [f.GetClassCount(k) for k in range(5)]
    check(counts[cls] == 1, "class %d view: classified as class %d (%s)" % (cls, cls, counts))
    worst = 0.0
    covered = 0
    for j in range(1, n, 4):
        for i in range(1, n, 4):
            q = quadrature(cam, i, j, n, scalars, ctf, otf, unit)
            worst = max(worst, float(np.abs(img[j, i] - q).max()))
            covered += q[3] > 0
    check(covered > 10, "class %d view: %d covered sample pixels" % (cls, covered))
    # (Seen: up to 7.8e-7; the quadrature's own error is below 1e-8.)
    check(worst < 3e-6, "class %d view: exact integral matches quadrature within 3e-6 (max %.2e)" % (cls, worst))
