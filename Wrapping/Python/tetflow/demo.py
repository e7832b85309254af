"""The embedded default scene, generated here from no data files.

Like the paper's dataset (the NASA Langley fighter): the half-space y >= 0 of
the flow around a jet-like body -- fuselage, delta wing, vertical fin and
horizontal stabiliser -- bounded by the symmetry half plane y = 0 and a half
cylinder around the flight axis, meshed with TetGen (about 70,000 tets at
scale 1; tets grow as scale^3), carrying a supersonic-flow-like density: the
slender-body potential flow around the body (compressible Bernoulli), a bow
shock ahead of the nose, a wing-tip vortex and a wake.

The closed boundary is built watertight by construction: every surface is a
structured strip whose shared edges use the same points (merged exactly), so
TetGen's piecewise linear complex needs no repair.
"""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

# Body (length 10 along +x, nose at the origin), outer half cylinder.
LENGTH = 10.0
FUSELAGE_RADIUS = 0.6
NOSE_END, BOAT_TAIL = 3.0, 7.0
X_IN, X_OUT, OUTER_RADIUS = -5.0, 18.0, 6.5
MACH, GAMMA = 1.6, 1.4
MIN_SCALE, MAX_SCALE = 0.25, 6.0
# The default view of `tetflow render demo`: from above the wing, ahead.
DEMO_VIEW = {"azimuth": -35.0, "elevation": 25.0, "zoom": 1.4, "unit_fraction": 1.0 / 45.0}


def _fuselage_radius(x):
    x = np.asarray(x, float)
    r = np.full_like(x, FUSELAGE_RADIUS)
    nose = x < NOSE_END
    r[nose] = FUSELAGE_RADIUS * np.sqrt(np.clip(1 - ((NOSE_END - x[nose]) / NOSE_END) ** 2, 0, 1))
    tail = x > BOAT_TAIL
    r[tail] = FUSELAGE_RADIUS * np.sqrt(np.clip(1 - ((x[tail] - BOAT_TAIL) / (LENGTH - BOAT_TAIL)) ** 2, 0, 1))
    return r


def _planform(x, start, peak, end, root, tip):
    """Semi-span of a swept surface: root at start, tip at peak, gone at end."""
    x = np.asarray(x, float)
    s = np.zeros_like(x)
    rise = (x >= start) & (x <= peak)
    s[rise] = root + (tip - root) * (x[rise] - start) / (peak - start)
    fall = (x > peak) & (x < end)
    s[fall] = tip * (end - x[fall]) / (end - peak)
    return s


def _section_radius(x, theta):
    """Distance from the flight axis to the body along the ray at polar angle
    theta (0 = up, pi/2 = along +y, pi = down) of the section at x.  The
    section is the union of the fuselage disc, the wing and stabiliser
    ellipses (centred on the axis) and the fin ellipse (upper half only):
    each is star-shaped about the axis, so is the union, and the surface is
    the radius as a function of (x, theta)."""
    x, theta = np.broadcast_arrays(np.asarray(x, float), np.asarray(theta, float))
    s, c = np.sin(theta), np.cos(theta)
    taper = np.clip((LENGTH - x) / 0.4, 0, 1)           # all parts close at the tail tip
    wing = np.maximum(_planform(x, 3.5, 7.4, 8.0, FUSELAGE_RADIUS, 4.2),
                      _planform(x, 8.2, 9.5, 9.8, FUSELAGE_RADIUS, 1.9)) * taper
    thick = 0.16 * np.clip(wing / 4.2, 0.4, 1.0)
    fin = _planform(x, 6.6, 9.0, 9.8, FUSELAGE_RADIUS, 2.6) * taper
    r = _fuselage_radius(x)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_wing = np.where(wing > 0, 1 / np.sqrt((s / np.maximum(wing, 1e-9)) ** 2 + (c / thick) ** 2), 0)
        r_fin = np.where((fin > 0) & (c > 0), 1 / np.sqrt((s / 0.09) ** 2 + (c / np.maximum(fin, 1e-9)) ** 2), 0)
    return np.maximum(r, np.maximum(r_wing, r_fin))


def _section_angles(n):
    """n+1 polar angles from 0 to pi, dense where the thin parts are: equal
    arc length along the envelope of all sections."""
    theta = np.linspace(0, np.pi, 8001)
    xs = np.linspace(0, LENGTH, 401)
    r = _section_radius(xs[:, None], theta[None, :]).max(axis=0)
    y, z = r * np.sin(theta), r * np.cos(theta)
    # Arc length plus a share of angle keeps the fuselage sampled too.
    t = np.concatenate([[0], np.cumsum(np.hypot(np.diff(y), np.diff(z)) + 0.35 * np.diff(theta))])
    return np.interp(np.linspace(0, t[-1], n + 1), t, theta)


def _graded(n, power):
    return np.linspace(0.0, 1.0, n) ** power


class _Surface:
    """Triangles over a point set merged exactly by coordinates."""

    def __init__(self):
        self.index, self.points, self.tris = {}, [], []

    def point(self, p):
        key = tuple(float(v) for v in p)
        i = self.index.get(key)
        if i is None:
            i = self.index[key] = len(self.points)
            self.points.append(key)
        return i

    def strip(self, a, b):
        """Triangles between two polylines (lists of points) of equal or
        different lengths, zipped by their normalised parameter."""
        ia, ib = [self.point(p) for p in a], [self.point(p) for p in b]
        ta, tb = np.linspace(0, 1, len(ia)), np.linspace(0, 1, len(ib))
        i = j = 0
        while i < len(ia) - 1 or j < len(ib) - 1:
            if j == len(ib) - 1 or (i < len(ia) - 1 and ta[i + 1] <= tb[j + 1]):
                tri = (ia[i], ia[i + 1], ib[j])
                i += 1
            else:
                tri = (ia[i], ib[j + 1], ib[j])
                j += 1
            if len(set(tri)) == 3:
                self.tris.append(tri)

    def polydata(self):
        poly = vtkPolyData()
        pts = vtkPoints()
        pts.SetDataTypeToDouble()
        pts.SetData(numpy_support.numpy_to_vtk(np.array(self.points, dtype=np.float64), deep=1))
        poly.SetPoints(pts)
        cells = vtkCellArray()
        conn = np.asarray(self.tris, dtype=np.int64).ravel()
        offsets = np.arange(0, len(conn) + 1, 3, dtype=np.int64)
        cells.SetData(numpy_support.numpy_to_vtkIdTypeArray(offsets, deep=1),
                      numpy_support.numpy_to_vtkIdTypeArray(conn, deep=1))
        poly.SetPolys(cells)
        return poly


def _body_stations(scale):
    n = max(12, int(round(36 * scale)))
    u = np.linspace(0, 1, n + 1)[1:-1]
    return LENGTH * (0.5 - 0.5 * np.cos(np.pi * u))     # dense at nose and tail


def body_sections(scale=1.0):
    """(x stations, sections): sections[i] is the (n+1, 3) array of the body
    section at x[i], from the top (y = 0) round to the bottom (y = 0)."""
    xs = _body_stations(scale)
    theta = _section_angles(max(16, int(round(32 * scale))))
    r = _section_radius(xs[:, None], theta[None, :])
    sections = np.stack([np.broadcast_to(xs[:, None], r.shape), r * np.sin(theta), r * np.cos(theta)], axis=-1)
    sections[:, 0, 1] = sections[:, -1, 1] = 0.0                   # exactly on the symmetry plane
    return xs, sections


def body_surface(scale=1.0):
    """The half body alone, open along the symmetry plane (for drawing)."""
    surf = _Surface()
    _add_body(surf, *body_sections(scale))
    return surf.polydata()


def _add_body(surf, xs, sections):
    nose, tip = (0.0, 0.0, 0.0), (LENGTH, 0.0, 0.0)
    surf.strip([nose], sections[0])
    for a, b in zip(sections[:-1], sections[1:]):
        surf.strip(a, b)
    surf.strip(sections[-1], [tip])


def boundary_surface(scale=1.0):
    """The closed boundary of the flow domain: half body, symmetry plane
    (with the body's footprint cut out), half cylinder and its two caps."""
    xs, sections = body_sections(scale)
    surf = _Surface()
    _add_body(surf, xs, sections)

    k = max(4, int(round(6 * scale)))                       # points from the body to the outer radius
    m = max(8, int(round(14 * scale)))                      # segments round the half cylinder
    n_in, n_out = max(3, int(round(5 * scale))), max(4, int(round(8 * scale)))
    x_in = (X_IN * (1 - np.linspace(0, 1, n_in + 1)) ** 1.3)[:-1]     # X_IN .. just before the nose
    x_out = LENGTH + (X_OUT - LENGTH) * _graded(n_out + 1, 1.4)[1:]
    columns = [(x, 0.0, 0.0, 1.0) for x in x_in]
    columns.append((0.0, 0.0, 0.0, 1.5))
    columns += [(x, s[0, 2], s[-1, 2], 1.5) for x, s in zip(xs, sections)]
    columns.append((LENGTH, 0.0, 0.0, 1.5))
    columns += [(x, 0.0, 0.0, 1.0 + 0.5 * np.exp(-(x - LENGTH) / 2.0)) for x in x_out]

    # Symmetry plane: for each column the line from the body (or the axis)
    # up to the cylinder, and from the body down to it.
    tops, bottoms = [], []
    for x, z_top, z_bot, power in columns:
        g = _graded(k, power)[:-1]
        tops.append([(x, 0.0, z_top + (OUTER_RADIUS - z_top) * t) for t in g] + [(x, 0.0, OUTER_RADIUS)])
        bottoms.append([(x, 0.0, z_bot + (-OUTER_RADIUS - z_bot) * t) for t in g] + [(x, 0.0, -OUTER_RADIUS)])
    for i in range(len(columns) - 1):
        for lines in (tops, bottoms):
            for j in range(k - 1):
                surf.strip(lines[i][j:j + 2], lines[i + 1][j:j + 2])

    # Half cylinder, theta from the top (z = R) round to the bottom.
    def arc(x, radius, segments):
        a = np.linspace(0, np.pi, segments + 1)
        pts = [(x, radius * np.sin(t), radius * np.cos(t)) for t in a]
        pts[0], pts[-1] = (x, 0.0, radius), (x, 0.0, -radius)
        return pts
    for i in range(len(columns) - 1):
        surf.strip(arc(columns[i][0], OUTER_RADIUS, m), arc(columns[i + 1][0], OUTER_RADIUS, m))

    # Caps: rings through the column points, fewer segments near the axis.
    for x, col in ((columns[0][0], 0), (columns[-1][0], -1)):
        radii = [pt[2] for pt in tops[col]]
        rings = [[(x, 0.0, 0.0)]] + [arc(x, r, max(2, int(round(m * r / OUTER_RADIUS)))) for r in radii[1:]]
        for a, b in zip(rings[:-1], rings[1:]):
            surf.strip(a, b)
    return surf.polydata()


def _cross_section_areas(xs, sections):
    """Area of the full (both halves) body section at each station."""
    y, z = sections[..., 1], sections[..., 2]
    half = 0.5 * np.abs(np.sum(y * np.roll(z, -1, axis=1) - np.roll(y, -1, axis=1) * z, axis=1))
    return 2.0 * half


def density_field(points, scale=1.0):
    """A supersonic-flow-like density at points (n, 3), free stream = 1.

    Slender-body theory gives the potential flow: sources on the axis of
    strength U dA/dx (A the section area); the compressible Bernoulli
    relation turns speed into density.  On top: a bow shock ahead of the nose
    (the normal-shock density ratio at the axis, weakening outwards), the
    pressure difference across the wing, the wing-tip vortex and the wake."""
    p = np.asarray(points, float)
    x, y, z = p[:, 0], p[:, 1], p[:, 2]
    xs, sections = body_sections(1.0)
    area = _cross_section_areas(xs, sections)
    xk = np.concatenate([[0.0], xs, [LENGTH]])
    ak = np.concatenate([[0.0], area, [0.0]])
    xm, strength = 0.5 * (xk[1:] + xk[:-1]), np.diff(ak) / (4 * np.pi)   # U dA/dx dx / 4 pi, U = 1
    vel = np.zeros_like(p)
    vel[:, 0] = 1.0
    for lo in range(0, len(p), 65536):
        d = p[lo:lo + 65536, None, :] - np.stack([xm, 0 * xm, 0 * xm], axis=-1)[None]
        r2 = np.sum(d * d, axis=-1) + 0.09                                # a core: no singular axis
        vel[lo:lo + 65536] += np.einsum("k,nkc->nc", strength, d / r2[..., None] ** 1.5)
    q2 = np.sum(vel * vel, axis=1)
    base = np.clip(1 + 0.5 * (GAMMA - 1) * MACH**2 * (1 - q2), 0.05, None)
    rho = base ** (1 / (GAMMA - 1))

    r = np.hypot(y, z)
    beta = 1.15 * np.arcsin(1 / MACH)
    front = -0.5 + (np.sqrt(0.6**2 + r**2) - 0.6) / np.tan(beta)
    ratio = (GAMMA + 1) * MACH**2 / ((GAMMA - 1) * MACH**2 + 2)
    behind_shock = np.clip(x - front, 0, None)
    # The jump, weakening outwards, relaxing behind the front (an N-wave).
    rho *= 1 + (ratio - 1) * np.exp(-r / 4.0) * 0.5 * (1 + np.tanh((x - front) / 0.25)) * np.exp(-behind_shock / 2.0)

    span = np.maximum(_planform(x, 3.5, 7.4, 8.0, FUSELAGE_RADIUS, 4.2), _planform(x, 8.2, 9.5, 9.8, 0.6, 1.9))
    over_wing = 0.5 * (1 + np.tanh((span + 0.3 - y) / 0.25)) * (span > 0)
    rho -= 0.18 * np.tanh(z / 0.35) * np.exp(-z**2 / 1.5) * over_wing

    behind = np.clip(x - 7.4, 0, None)
    core = (y - (4.2 - 0.1 * behind)) ** 2 + (z - 0.06 * behind) ** 2
    rho -= 0.35 * np.exp(-core / (0.25 + 0.03 * behind)) * 0.5 * (1 + np.tanh((x - 7.2) / 0.2))
    aft = np.clip(x - LENGTH, 0, None)
    rho -= 0.3 * np.exp(-(y**2 + (z - 0.3) ** 2) / (0.4 + 0.08 * aft)) * 0.5 * (1 + np.tanh((x - LENGTH + 0.3) / 0.3))
    return rho


def demo_opacity(scalar_range):
    """The demo's opacity: a tent around the free stream (density 1), so the
    shock layer, the compression under the wing and the expansions show and
    the undisturbed flow is clear."""
    lo, hi = scalar_range
    return "%g:0.8,0.97:0,1.03:0,1.4:0.5,%g:1" % (min(lo, 0.96), max(hi, 1.41))


def make_demo(scale=1.0, watch=None):
    """The default scene: a vtkUnstructuredGrid of tetrahedra with the point
    array "Density".  About 73,000 tets at scale 1, growing about as
    scale^2.4 (scale 3: about 0.94 million).  watch(mesher), if given, is called with the
    TetGen filter before it runs (for progress)."""
    import tetflow
    if not MIN_SCALE <= scale <= MAX_SCALE:
        raise ValueError("the demo scale must be between %g and %g" % (MIN_SCALE, MAX_SCALE))
    mesher = tetflow.vtkTetGenTetrahedralizer()
    mesher.SetInputData(boundary_surface(scale))
    mesher.SetRadiusEdgeRatio(6.0)
    mesher.SetMaximumVolume(0.2 / scale**3)
    if watch is not None:
        watch(mesher)
    mesher.Update()
    grid = mesher.GetOutput()
    if grid.GetNumberOfCells() == 0:
        from .io import TetFlowError
        raise TetFlowError("TetGen could not mesh the demo scene at scale %g" % scale)
    pts = numpy_support.vtk_to_numpy(grid.GetPoints().GetData())
    density = numpy_support.numpy_to_vtk(density_field(pts).astype(np.float32), deep=1)
    density.SetName("Density")
    out = grid.NewInstance()
    out.ShallowCopy(grid)
    out.GetPointData().Initialize()
    out.GetPointData().SetScalars(density)
    return out
