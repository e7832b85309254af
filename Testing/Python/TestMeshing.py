"""The meshing filters: a sphere surface meshed by TetGen fills the sphere's
volume (within 2 %) with positively oriented tetrahedra, with point data
interpolated and region attributes; random points tetrahedralized by CGAL
fill their convex hull and are Delaunay (no vertex inside another cell's
circumsphere, and TetFlow's automatic sort picks the circumsphere sort);
open surfaces, too few and coplanar points are errors."""

import math
import time

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import check, double_points

vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)


def volumes(grid):
    P = ns.vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
    C = ns.vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
    e = P[C[:, 1:]] - P[C[:, :1]]
    return np.einsum("ni,ni->n", e[:, 0], np.cross(e[:, 1], e[:, 2])) / 6.0, P, C


def fails(algorithm):
    errors = []
    algorithm.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    algorithm.Update()
    return bool(errors) and algorithm.GetOutput().GetNumberOfCells() == 0


# TetGen: a sphere of radius 1.
sphere = vtk.vtkSphereSource()
sphere.SetRadius(1.0)
sphere.SetThetaResolution(48)
sphere.SetPhiResolution(48)
elevation = vtk.vtkElevationFilter()
elevation.SetInputConnection(sphere.GetOutputPort())
elevation.SetLowPoint(0, 0, -1)
elevation.SetHighPoint(0, 0, 1)
elevation.Update()
surface = elevation.GetOutput()
tg = tetflow.vtkTetGenTetrahedralizer()
tg.SetInputData(surface)
tg.SetMaximumVolume(0.01)
tg.Update()
mesh = tg.GetOutput()
v, P, C = volumes(mesh)
SP = ns.vtk_to_numpy(surface.GetPoints().GetData()).astype(float)
ST = ns.vtk_to_numpy(surface.GetPolys().GetConnectivityArray()).reshape(-1, 3)
enclosed = abs(np.einsum("ni,ni->n", SP[ST[:, 0]], np.cross(SP[ST[:, 1]], SP[ST[:, 2]])).sum() / 6.0)
check(mesh.GetNumberOfCells() > 400 and (v > 0).all(), "TetGen: %d positively oriented tetrahedra" % len(v))
check(abs(v.sum() / (4 * math.pi / 3) - 1) < 0.02 and abs(v.sum() - enclosed) < 1e-7 * enclosed,
      "TetGen: volume %.6f = the surface's %.6f, within 2%% of the sphere's" % (v.sum(), enclosed))
elev = mesh.GetPointData().GetArray("Elevation")
# (Barycentric over the constrained tetrahedralization of the input's own
# points: a field linear in space, as the elevation is, exactly, to float.)
elev_error = np.abs(ns.vtk_to_numpy(elev) - (P[:, 2] + 1) / 2).max() if elev is not None else np.inf
check(elev_error < 1e-6, "TetGen: the input's point data interpolated onto the new points, a linear field exactly "
      "(%.1e)" % elev_error)
check(v.max() <= 0.01 + 1e-12, "TetGen: maximum volume respected (%.4f)" % v.max())
# Two nested spheres: a hole and a region.
inner = vtk.vtkSphereSource()
inner.SetRadius(0.4)
inner.SetThetaResolution(24)
inner.SetPhiResolution(24)
both = vtk.vtkAppendPolyData()
both.AddInputConnection(sphere.GetOutputPort())
both.AddInputConnection(inner.GetOutputPort())
both.Update()
tg2 = tetflow.vtkTetGenTetrahedralizer()
tg2.SetInputData(both.GetOutput())
tg2.AddHole(0, 0, 0)
tg2.AddRegion(0.7, 0, 0, 7.0)
tg2.Update()
v2, _, _ = volumes(tg2.GetOutput())
shell = 4 * math.pi / 3 * (1 - 0.4 ** 3)
region = tg2.GetOutput().GetCellData().GetArray("RegionAttribute")
check(abs(v2.sum() / shell - 1) < 0.02, "TetGen: the hole is left empty (volume %.4f of the shell's %.4f)" % (v2.sum(), shell))
check(region is not None and set(ns.vtk_to_numpy(region)) == {7.0}, "TetGen: region attributes")
# Bad input.
open_surface = vtk.vtkPolyData()
open_surface.SetPoints(surface.GetPoints())
polys = vtk.vtkCellArray()
ids = vtk.vtkIdList()
for c in range(1, surface.GetNumberOfCells()):  # all but the first triangle
    surface.GetCellPoints(c, ids)
    polys.InsertNextCell(ids)
open_surface.SetPolys(polys)
bad = tetflow.vtkTetGenTetrahedralizer()
bad.SetInputData(open_surface)
check(fails(bad), "TetGen: an open surface is an error")
tiny = vtk.vtkPolyData()
tiny.SetPoints(vtk.vtkPoints())
bad.SetInputData(tiny)
check(fails(bad), "TetGen: an empty surface is an error")
cross = vtk.vtkAppendPolyData()
a, b = vtk.vtkCubeSource(), vtk.vtkCubeSource()
b.SetCenter(0.5, 0.5, 0.5)
cross.AddInputConnection(a.GetOutputPort())
cross.AddInputConnection(b.GetOutputPort())
tri = vtk.vtkTriangleFilter()
tri.SetInputConnection(cross.GetOutputPort())
tri.Update()
bad.SetInputData(tri.GetOutput())
check(fails(bad), "TetGen: intersecting surfaces are an error")
# Two overlapping spheres: TetGen 1.5 frees its memory and throws, and the
# unwinding crashed the process; TetGen's own check finds them first.
spheres = vtk.vtkAppendPolyData()
for centre in (0.0, 0.3):
    ball = vtk.vtkSphereSource()
    ball.SetThetaResolution(8)
    ball.SetPhiResolution(8)
    ball.SetCenter(centre, 0.0, 0.0)
    spheres.AddInputConnection(ball.GetOutputPort())
spheres.Update()
bad.SetInputData(spheres.GetOutput())
check(fails(bad), "TetGen: overlapping spheres are an error, not a crash")
# Parameters TetGen cannot take: a radius-edge bound of 1 or less (its
# refinement does not end), NaN (which printed as 'qnan', two more
# switches), a negative or NaN volume bound.
for setter, value in (("SetRadiusEdgeRatio", 0.5), ("SetRadiusEdgeRatio", 1.0), ("SetRadiusEdgeRatio", math.nan),
                      ("SetRadiusEdgeRatio", -2.0), ("SetMaximumVolume", math.nan),
                      ("SetMaximumVolume", -1.0), ("SetMaximumVolume", math.inf)):
    param = tetflow.vtkTetGenTetrahedralizer()
    param.SetInputData(surface)
    getattr(param, setter)(value)
    check(fails(param), "TetGen: %s(%g) is an error" % (setter, value))
# A volume bound that would need more cells than memory holds: refused
# before TetGen runs (out of memory, TetGen frees its memory, throws and
# frees it again: a crash).
huge = tetflow.vtkTetGenTetrahedralizer()
huge.SetInputData(surface)
huge.SetMaximumVolume(1e-12)
start = time.perf_counter()
check(fails(huge) and time.perf_counter() - start < 5.0, "TetGen: a bound of 1e-12 on a sphere is refused at once")
# ... while the same check lets a small sphere far from the origin through
# (the volume about the origin cancelled there: 361720 for a volume of 4).
far = vtk.vtkSphereSource()
far.SetCenter(1e7, 7e6, 1.3e7)
far.SetThetaResolution(16)
far.SetPhiResolution(16)
far.SetOutputPointsPrecision(vtk.vtkAlgorithm.DOUBLE_PRECISION)
far.Update()
distant = tetflow.vtkTetGenTetrahedralizer()
distant.SetInputData(far.GetOutput())
distant.SetMaximumVolume(1e-3)
distant.Update()
check(distant.GetOutput().GetNumberOfCells() > 1000,
      "TetGen: a unit sphere at 1e7 with a bound of 1e-3 is meshed (%d cells)" % distant.GetOutput().GetNumberOfCells())
# The bound counts the regions TetGen meshes: shells nested, holes emptying
# their regions, per-region bounds, shells given in either orientation.
def balls(*radii):
    parts = vtk.vtkAppendPolyData()
    for radius in radii:
        ball = vtk.vtkSphereSource()
        ball.SetRadius(radius)
        ball.SetThetaResolution(24)
        ball.SetPhiResolution(24)
        parts.AddInputConnection(ball.GetOutputPort())
    parts.Update()
    return parts.GetOutput()


def tetgen(surface, bound, holes=(), regions=()):
    t = tetflow.vtkTetGenTetrahedralizer()
    t.SetInputData(surface)
    t.SetMaximumVolume(bound)
    for h in holes:
        t.AddHole(*h)
    for r in regions:
        t.AddRegion(*r)
    return t


def shell_volume(radius):
    ball = balls(radius)
    SP = ns.vtk_to_numpy(ball.GetPoints().GetData()).astype(float)
    ST = ns.vtk_to_numpy(ball.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    return abs(np.einsum("ni,ni->n", SP[ST[:, 0]], np.cross(SP[ST[:, 1]], SP[ST[:, 2]])).sum() / 6.0)


def errors_of(algorithm):
    """The error messages of the algorithm's update."""
    said = []

    @vtk.calldata_type(vtk.VTK_STRING)
    def on_error(obj, event, message):
        said.append(message)

    algorithm.AddObserver(vtk.vtkCommand.ErrorEvent, on_error)
    algorithm.Update()
    return said


# The closure check's counts: the surface less a triangle has 3 boundary
# edges; with a triangle twice, its 3 edges are each in 3 triangles.
doubled = vtk.vtkPolyData()
doubled.SetPoints(surface.GetPoints())
polys = vtk.vtkCellArray()
for c in [0] + list(range(surface.GetNumberOfCells())):
    surface.GetCellPoints(c, ids)
    polys.InsertNextCell(ids)
doubled.SetPolys(polys)
for label, mesh, want in (("less a triangle", open_surface, "3 boundary edges and 0 edges"),
                          ("with a triangle twice", doubled, "0 boundary edges and 3 edges")):
    bad = tetflow.vtkTetGenTetrahedralizer()
    bad.SetInputData(mesh)
    said = errors_of(bad)
    check(any("not closed: " + want + " in more than two triangles" in m for m in said),
          "TetGen: the surface %s is not closed (%s)" % (label, said))


def refusal(algorithm):
    """The volume TetGen's bound check says the regions meshed enclose, or
    None if the algorithm did not refuse its bound."""
    for message in errors_of(algorithm):
        if "the regions meshed enclose " in message:
            return float(message.split("the regions meshed enclose ")[1].split(")")[0])
    return None


nested = balls(30.0, 1.0)
# A hole between the shells leaves the inner ball alone: 4.2 / 1e-4 cells.
t = tetgen(nested, 1e-4, holes=[(15, 0, 0)])
t.Update()
v3, _, _ = volumes(t.GetOutput())
check(t.GetOutput().GetNumberOfCells() > 40000 and abs(v3.sum() / (4 * math.pi / 3) - 1) < 0.05,
      "TetGen: nested balls of radii 30 and 1, a hole between them, a bound of 1e-4: the inner ball meshed "
      "(%d cells, volume %.3f)" % (t.GetOutput().GetNumberOfCells(), v3.sum()))
outer_volume, inner_volume = shell_volume(30.0), shell_volume(1.0)
for label, holes, meshed in (("a hole in the inner ball", [(0, 0, 0)], outer_volume - inner_volume),
                             ("no hole", [], outer_volume)):
    t = tetgen(nested, 1e-4, holes=holes)
    start = time.perf_counter()
    said = refusal(t)
    # (The message gives six digits.)
    check(said is not None and abs(said / meshed - 1) < 1e-5 and time.perf_counter() - start < 5.0,
          "TetGen: the same balls with %s are refused at once, the regions meshed enclosing %s (%.6g)"
          % (label, said, meshed))
# A cube inside the unit cube, sharing one of its corners: the inner shell
# is not counted twice (its corner's winding number in the outer is 1/8).
cube_pts = [(x, y, z) for x in (0, 1) for y in (0, 1) for z in (0, 1)]
cube_pts += [(x, y, z) for x in (0.02, 0.98) for y in (0.02, 0.98) for z in (0.02, 0.98)][1:]
quads = [(0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3)]
cubes = vtk.vtkPolyData()
cubes.SetPoints(double_points(cube_pts))
faces = vtk.vtkCellArray()
for shift in (lambda k: 7 + k if k else 0, lambda k: k):  # the inner cube's triangles first
    for q in quads:
        a, b, c, d = [shift(k) for k in q]
        faces.InsertNextCell(3, (a, b, c))
        faces.InsertNextCell(3, (a, c, d))
cubes.SetPolys(faces)
said = refusal(tetgen(cubes, 1e-12))
check(said is not None and abs(said - 1.0) < 1e-5,
      "TetGen: a cube in the unit cube sharing its corner, a bound of 1e-12: refused, the regions meshed "
      "enclosing %s (1)" % said)
t = tetgen(cubes, 1e-3)
t.Update()
v4, _, _ = volumes(t.GetOutput())
check(abs(v4.sum() - 1.0) < 1e-9, "TetGen: ... meshed with a bound of 1e-3 (volume %.6f)" % v4.sum())
t = tetgen(balls(1.0), 0.0, regions=[(0, 0, 0, 3.0, 1e-12)])
check(fails(t), "TetGen: a region's own bound of 1e-12, without a global one, is refused")
t = tetgen(balls(1.0), 0.0, regions=[(0, 0, 0, 3.0, 1e-2)])
t.Update()
check(t.GetOutput().GetNumberOfCells() > 400, "TetGen: a region's own bound of 1e-2 is meshed (%d cells)"
      % t.GetOutput().GetNumberOfCells())
# Two seeds in one region: the first one's bound holds (TetGen floods the
# region from it; the second changes nothing).
t = tetgen(balls(1.0), 0.0, regions=[(0, 0, 0, 1.0, 1e-2), (0.5, 0, 0, 2.0, 1e-12)])
t.Update()
attributes = ns.vtk_to_numpy(t.GetOutput().GetCellData().GetArray("RegionAttribute"))
check(t.GetOutput().GetNumberOfCells() > 400 and set(attributes) == {1.0},
      "TetGen: two seeds in one region, bounds 1e-2 then 1e-12: meshed by the first (%d cells, attributes %s)"
      % (t.GetOutput().GetNumberOfCells(), sorted(set(attributes))))
check(fails(tetgen(balls(1.0), 0.0, regions=[(0.5, 0, 0, 2.0, 1e-12), (0, 0, 0, 1.0, 1e-2)])),
      "TetGen: ... and, the other way round, refused")
# A hole or seed on the surface: TetGen may take either side; an error.
def closed_box(x, y, z):
    """A box's surface, triangles on shared points."""
    box = vtk.vtkCubeSource()
    box.SetXLength(x)
    box.SetYLength(y)
    box.SetZLength(z)
    merged = vtk.vtkCleanPolyData()
    merged.SetInputConnection(box.GetOutputPort())
    tri3 = vtk.vtkTriangleFilter()
    tri3.SetInputConnection(merged.GetOutputPort())
    tri3.Update()
    return tri3.GetOutput()


for label, kw in (("a hole", {"holes": [(0.1, 0.2, 0.5)]}), ("a region seed", {"regions": [(0.5, 0.1, 0.2, 1, 0.1)]}),
                  ("a hole on an edge", {"holes": [(0.5, 0.5, 0.1)]}), ("a hole at a corner", {"holes": [(0.5, 0.5, 0.5)]})):
    said = errors_of(tetgen(closed_box(1, 1, 1), 0.0, **kw))
    check(any("lies on the surface" in m for m in said), "TetGen: %s on the surface is an error (%s)"
          % (label, said[0].strip().split("): ")[-1] if said else None))
t = tetgen(closed_box(1, 1, 1), 0.0, holes=[(0.1, 0.2, 0.49)])
check(fails(t), "TetGen: ... a hole just inside empties the box (no cells)")
# With PreserveSurface a thin box keeps its few cells whatever the bound
# (no boundary face is split): not refused by the volume over the bound.
t = tetgen(closed_box(10, 10, 0.05), 1e-12)
t.SetPreserveSurface(True)
t.Update()
check(0 < t.GetOutput().GetNumberOfCells() < 100,
      "TetGen: a 10 x 10 x 0.05 box with PreserveSurface and a bound of 1e-12 is meshed (%d cells)"
      % t.GetOutput().GetNumberOfCells())
# The points TetGen may add are limited (by default by the memory
# available): a mesh that reaches the limit is an error and an empty
# output, with PreserveSurface (whose interior a bound still refines: 1e-6
# makes 5.5 M cells of this ball) and without; below it, a mesh.
for preserve, bound in ((True, 1e-5), (False, 1e-4)):
    t = tetgen(balls(1.0), bound)
    t.SetPreserveSurface(preserve)
    t.SetMaximumSteinerPoints(300)
    said = errors_of(t)
    check(any("reached its limit of 300 added points (MaximumSteinerPoints)" in m for m in said) and
          t.GetOutput().GetNumberOfCells() == 0,
          "TetGen: %s, a bound of %g and at most 300 added points: an error, no cells (%s)"
          % ("PreserveSurface" if preserve else "the surface refined", bound,
             said[0].strip().split("): ")[-1] if said else None))
t = tetgen(balls(1.0), 1e-2)
t.SetMaximumSteinerPoints(100000)
t.Update()
check(100 < t.GetOutput().GetNumberOfPoints() - balls(1.0).GetNumberOfPoints() < 100000,
      "TetGen: ... a bound of 1e-2 meshes within 100000 added points (%d)"
      % (t.GetOutput().GetNumberOfPoints() - balls(1.0).GetNumberOfPoints()))
t.SetMaximumSteinerPoints(-1)
check(fails(t), "TetGen: a negative MaximumSteinerPoints is an error")
# Half the triangles of a ball reversed: oriented by the walk over its edges.
half = vtk.vtkPolyData()
half.DeepCopy(balls(1.0))
cells = vtk.vtkCellArray()
for c in range(half.GetNumberOfCells()):
    half.GetCellPoints(c, ids)
    tri3 = [ids.GetId(k) for k in range(3)]
    cells.InsertNextCell(3, tri3[::-1] if c % 2 else tri3)
half.SetPolys(cells)
start = time.perf_counter()
check(fails(tetgen(half, 1e-12)) and time.perf_counter() - start < 5.0,
      "TetGen: a ball with every other triangle reversed and a bound of 1e-12 is refused at once")
t = tetgen(half, 1e-2)
t.Update()
check(t.GetOutput().GetNumberOfCells() > 400, "TetGen: ... and meshed with a bound of 1e-2 (%d cells)"
      % t.GetOutput().GetNumberOfCells())
for label, kw in (("a hole", {"holes": [(math.nan, 0, 0)]}), ("a region", {"regions": [(0, math.inf, 0, 1, 0.1)]}),
                  ("a region's attribute", {"regions": [(0, 0, 0, math.nan, 0.1)]})):
    check(fails(tetgen(balls(1.0), 0.0, **kw)), "TetGen: %s not finite is an error" % label)

# CGAL: random points.
rng = np.random.default_rng(3)
X = rng.random((3000, 3))
pts = vtk.vtkPoints()
pts.SetData(ns.numpy_to_vtk(X, deep=1))
cloud = vtk.vtkPolyData()
cloud.SetPoints(pts)
s = ns.numpy_to_vtk(X[:, 0] * X[:, 1], deep=1)
s.SetName("s")
cloud.GetPointData().SetScalars(s)
dl = tetflow.vtkCGALDelaunayTetrahedralizer()
dl.SetInputData(cloud)
dl.Update()
d = dl.GetOutput()
v3, P3, C3 = volumes(d)
from scipy.spatial import ConvexHull, cKDTree  # noqa: E402
hull = ConvexHull(X).volume
check((v3 > 0).all() and abs(v3.sum() - hull) < 1e-9 * hull,
      "CGAL: %d positive tetrahedra fill the convex hull (%.9f of %.9f)" % (len(v3), v3.sum(), hull))
# Empty circumspheres: no point strictly inside any cell's circumsphere (a
# grid of point buckets keeps this exact check fast).
A = P3[C3[:, 1:]] - P3[C3[:, :1]]
rhs = 0.5 * (A ** 2).sum(axis=2)
centres = P3[C3[:, 0]] + np.linalg.solve(A, rhs[..., None])[..., 0]
r2 = ((P3[C3[:, 0]] - centres) ** 2).sum(axis=1)
violations = 0
tree = cKDTree(P3)
for c, (centre, rr) in enumerate(zip(centres, r2)):
    inside = tree.query_ball_point(centre, math.sqrt(rr) * (1 - 1e-9))
    violations += len(set(inside) - set(C3[c]))
check(violations == 0, "CGAL: empty circumspheres (%d violations)" % violations)
check(d.GetPointData().GetArray("s") is not None, "CGAL: point data passed through")
_, f = None, tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(d)
cam = vtk.vtkCamera()
cam.SetPosition(3, 2, 4)
f.SetCamera(cam)
prop = vtk.vtkVolumeProperty()
f.SetVolumeProperty(prop)
f.SetSize(32, 32)
f.Update()
check(f.GetSortName() == "vtkCircumsphereVisibilitySort", "CGAL mesh: the automatic sort is the circumsphere sort")
few = vtk.vtkPolyData()
fp = vtk.vtkPoints()
for p in ((0, 0, 0), (1, 0, 0), (0, 1, 0)):
    fp.InsertNextPoint(*p)
few.SetPoints(fp)
bad = tetflow.vtkCGALDelaunayTetrahedralizer()
bad.SetInputData(few)
check(fails(bad), "CGAL: three points are an error")
flat = vtk.vtkPolyData()
fp = vtk.vtkPoints()
for p in rng.random((50, 2)):
    fp.InsertNextPoint(p[0], p[1], 0.0)
flat.SetPoints(fp)
bad.SetInputData(flat)
check(fails(bad), "CGAL: coplanar points are an error")

# Duplicate points: every tetrahedron uses the first copy (the documented
# rule), not whichever CGAL's spatial sort met first.
dup = vtk.vtkPolyData()
dp = vtk.vtkPoints()
dp.SetData(ns.numpy_to_vtk(np.vstack([X[:200], X[:100]]), deep=1))
dup.SetPoints(dp)
dupd = tetflow.vtkCGALDelaunayTetrahedralizer()
dupd.SetInputData(dup)
dupd.Update()
used = ns.vtk_to_numpy(dupd.GetOutput().GetCells().GetConnectivityArray())
check(dupd.GetOutput().GetNumberOfCells() > 0 and used.max() < 200 and len(np.unique(used)) == 200,
      "CGAL: duplicate points, every tetrahedron uses the first copy")

# The exact Delaunay check: zero on CGAL's mesh, many on the hex-derived NASA grids.
from tetflow_testing import dataset, tetrahedra_from_lists, tetrahedralize  # noqa: E402
checker = tetflow.vtkDelaunayCheck()
check(checker.Check(d) and checker.GetNumberOfViolations() == 0 and checker.GetNumberOfCosphericalFaces() == 0
      and checker.IsDelaunay(), "Delaunay check: CGAL's mesh has no violation (%d interior faces)" % checker.GetNumberOfInteriorFaces())
for name in ("bluntfin", "comb"):
    checker.Check(tetrahedralize(*dataset(name)))
    check(checker.GetNumberOfViolations() + checker.GetNumberOfCosphericalFaces() > 1000 and not checker.IsDelaunay(),
          "Delaunay check: %s has %d violations and %d cospherical faces" % (
              name, checker.GetNumberOfViolations(), checker.GetNumberOfCosphericalFaces()))
# Its input checked: a point id out of range, a tetrahedron of two ids, a
# NaN point (the predicates would read past the points, stale ids, or
# compare NaN): an error, not a crash or an answer.
five = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
for label, points, cells in (("a point id out of range", five, [[0, 1, 2, 3], [1, 2, 3, 50000000]]),
                             ("a tetrahedron of two ids", five, [[0, 1, 2, 3], [1, 2]]),
                             ("a NaN point", five[:4] + [(math.nan, 0, 0)], [[0, 1, 2, 3], [1, 2, 3, 4]])):
    checker = tetflow.vtkDelaunayCheck()
    errors = []
    checker.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    check(not checker.Check(tetrahedra_from_lists(points, cells)) and errors and not checker.IsDelaunay(),
          "Delaunay check, %s: an error" % label)
