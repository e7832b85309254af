"""Hostile input (issue 8), each with a clear error or a documented, correct
result: inverted, degenerate, duplicated and overlapping (non-manifold)
tetrahedra; NaN and infinite coordinates and scalars; connectivity that
points nowhere; disconnected pieces (checked against the independent brute
force); a mesh far from the origin (1e6 offset); a camera inside the mesh;
an image that would not fit in memory (refused before allocating); and
determinism: the same image bit for bit with 1 and 2 threads, with several
boards, and from run to run."""

import math
import os
import subprocess
import sys

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import (BruteForceReference, check, dataset, diagonal, pixel_rays, property_for, tetflow_image,
                             tetrahedra_from_lists, tetrahedralize, view_camera)

vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
W = H = 96


def grid_of(points, cells, scalars):
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    p.SetDataTypeToDouble()
    p.SetData(ns.numpy_to_vtk(np.asarray(points, dtype=float), deep=1))
    g.SetPoints(p)
    ca = vtk.vtkCellArray()
    conn = np.asarray(cells, dtype=np.int64).ravel()
    ca.SetData(ns.numpy_to_vtkIdTypeArray(np.arange(0, len(conn) + 1, 4, dtype=np.int64), deep=1),
               ns.numpy_to_vtkIdTypeArray(conn, deep=1))
    g.SetCells(vtk.VTK_TETRA, ca)
    s = ns.numpy_to_vtk(np.asarray(scalars, dtype=np.float32), deep=1)
    s.SetName("s")
    g.GetPointData().SetScalars(s)
    return g


def preprocess(grid):
    pre = tetflow.vtkTetrahedralMeshPreprocessor()
    pre.SetInputData(grid)
    errors = []
    pre.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    pre.Update()
    return pre, errors


def image(grid, cam=None, prop=None, size=(W, H), **kw):
    tets = tetrahedralize(grid, "s")
    prop = prop or property_for((0.0, 1.0), 0.5)
    cam = cam or view_camera(base, 30, 20)
    return tetflow_image(tets, prop, cam, size[0], size[1], **kw)


def brute_force_error(grid, prop, cam, img, pixels):
    """Largest |TetFlow - independent brute force| over the given (j, i) pixels."""
    brute = BruteForceReference(tetrahedralize(grid, "s"), prop)
    brute.set_view(cam, W, H)
    ray = pixel_rays(cam, W, H)
    return max(float(np.abs(brute.pixel(*ray(i, j), i=i, j=j) - img[j, i]).max()) for j, i in pixels)


# A small clean mesh: SPX's tetrahedra with a scalar scaled to [0, 1].
spx, _ = dataset("spx")
spx_tets = tetrahedralize(spx, "Scalar")
P = ns.vtk_to_numpy(spx_tets.GetPoints().GetData()).astype(float)
C = ns.vtk_to_numpy(spx_tets.GetCells().GetConnectivityArray()).reshape(-1, 4).astype(np.int64)
S = ns.vtk_to_numpy(spx_tets.GetPointData().GetScalars()).astype(float)
S = (S - S.min()) / (S.max() - S.min())
P = P / diagonal(spx_tets)  # unit-ish size
base = grid_of(P, C, S)
ref, _ = image(base)
check(ref[..., 3].max() > 0.2, "the clean mesh renders")

# Inverted tetrahedra: re-oriented, same image.
inv = C.copy()
inv[::3, [1, 2]] = inv[::3, [2, 1]]
pre, errors = preprocess(grid_of(P, inv, S))
img, _ = image(grid_of(P, inv, S))
a, b, c, e = (P[inv[:, m]] for m in range(4))
negative = int((np.einsum("ij,ij->i", b - a, np.cross(c - a, e - a)) < 0).sum())
check(pre.GetNumberOfReorientedTetrahedra() == negative and negative >= len(C[::3]) and
      float(np.abs(img - ref).max()) < 1e-6,
      "inverted: %d re-oriented (the %d of negative volume), image unchanged" % (
          pre.GetNumberOfReorientedTetrahedra(), negative))

# Degenerate (flat) tetrahedra: counted, dropped, same image.
flat = np.array([[C[k, 0], C[k, 1], C[k, 2], C[k, 0]] for k in range(0, 200, 7)])
pre, _ = preprocess(grid_of(P, np.vstack([C, flat]), S))
img, _ = image(grid_of(P, np.vstack([C, flat]), S))
check(pre.GetNumberOfDegenerateTetrahedra() == len(flat) and float(np.abs(img - ref).max()) < 1e-6,
      "degenerate: %d dropped, image unchanged" % pre.GetNumberOfDegenerateTetrahedra())

# Duplicated tetrahedra (also in another vertex order): counted, dropped.
dup = np.vstack([C, C[:500][:, [1, 0, 3, 2]], C[100:300]])
pre, _ = preprocess(grid_of(P, dup, S))
img, _ = image(grid_of(P, dup, S))
check(pre.GetNumberOfDuplicateTetrahedra() == 700 and float(np.abs(img - ref).max()) < 1e-6,
      "duplicated: %d second copies dropped, image unchanged" % pre.GetNumberOfDuplicateTetrahedra())

# Overlapping (non-manifold): a tetrahedron sharing a face with two others.
# Documented: every tetrahedron integrates its own part, so the overlap
# adds up -- the image of the overlapping pair equals the brute force.
tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0.3, 0.3, 1.0], [0.3, 0.3, -1.0], [0.2, 0.2, 0.5]])
cells = np.array([[0, 1, 2, 3], [0, 1, 2, 4], [0, 1, 2, 5]])
over = grid_of(tri, cells, [0.2, 0.5, 0.9, 0.4, 0.6, 0.8])
cam = view_camera(over, 20, 35)
prop = property_for((0.0, 1.0), 0.3)
img, f = image(over, cam, prop)
covered = np.argwhere(img[..., 3] > 0.02)
worst = brute_force_error(over, prop, cam, img, covered[::7])
check(np.isfinite(img).all() and worst < 1e-5, "overlapping: finite, each tetrahedron integrated (brute force %.1e)" % worst)

# NaN and infinite coordinates: those tetrahedra are dropped and counted,
# the bounds stay finite, the image is that of the rest.
bad = P.copy()
victims = np.unique(C[:40].ravel())
bad[victims[::3], 0] = np.nan
bad[victims[1::3], 1] = np.inf
bad[victims[2::3], 2] = -np.inf
uses = np.isin(C, victims).any(axis=1)
pre, _ = preprocess(grid_of(bad, C, S))
out = pre.GetOutput()
b = out.GetBounds()
check(pre.GetNumberOfNonFiniteTetrahedra() == int(uses.sum()) and all(math.isfinite(v) for v in b),
      "non-finite coordinates: %d tetrahedra dropped, bounds finite" % pre.GetNumberOfNonFiniteTetrahedra())
img, _ = image(grid_of(bad, C, S))
clean, _ = image(grid_of(P, C[~uses], S))
check(np.isfinite(img).all() and float(np.abs(img - clean).max()) < 1e-6,
      "non-finite coordinates: the image of the other tetrahedra")

# NaN and infinite scalars: transparent, counted; the range stays finite.
bs = S.copy()
bs[victims[::2]] = np.nan
bs[victims[1::2]] = np.inf
pre, _ = preprocess(grid_of(P, C, bs))
rng = pre.GetOutput().GetPointData().GetScalars().GetRange()
check(pre.GetNumberOfNaNTetrahedra() == int(uses.sum()) and all(math.isfinite(v) for v in rng),
      "NaN/inf scalars: %d tetrahedra transparent, range %s finite" % (pre.GetNumberOfNaNTetrahedra(), rng))
img, _ = image(grid_of(P, C, bs))
check(np.isfinite(img).all() and float(np.abs(img - clean).max()) < 1e-6, "NaN/inf scalars: image of the others")

# Connectivity that points nowhere: a clear error, no output.
for label, cells in (("index past the points", np.vstack([C[:10], [[0, 1, 2, len(P) + 5]]])),
                     ("negative index", np.vstack([C[:10], [[0, -3, 2, 1]]]))):
    pre, errors = preprocess(grid_of(P, cells, S))
    check(errors and pre.GetOutput().GetNumberOfCells() == 0, "%s: a clear error" % label)

# Cells whose point count does not match their type (a tetrahedron with 2,
# 3 or 5 ids) would be read past their ends (a crash, or the next cell's
# ids taken): a clear error.  The same for a vtkPolyData whose triangles
# point nowhere (it has no 3D cell; its cells are not read for that).
five = [(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1)]
for label, cells in (("a tetrahedron of 3 ids before a good one", [[0, 1, 2], [1, 2, 3, 4]]),
                     ("a tetrahedron of 2 ids last", [[1, 2, 3, 4], [0, 1]]),
                     ("a tetrahedron of 5 ids", [[0, 1, 2, 3, 4]])):
    pre, errors = preprocess(tetrahedra_from_lists(five, cells))
    check(errors and pre.GetOutput().GetNumberOfCells() == 0, "%s: a clear error" % label)
# (Higher-order cells take any number of points: a Lagrange tetrahedron of
# order 2 has 10, and is split, not refused.)
lagrange = tetrahedra_from_lists([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0.5, 0, 0), (0.5, 0.5, 0),
                                  (0, 0.5, 0), (0, 0, 0.5), (0.5, 0, 0.5), (0, 0.5, 0.5)], [])
lagrange.InsertNextCell(vtk.VTK_LAGRANGE_TETRAHEDRON, 10, list(range(10)))
pre, errors = preprocess(lagrange)
check(not errors and pre.GetOutput().GetNumberOfCells() > 0,
      "a Lagrange tetrahedron of 10 points: split into %d tetrahedra" % pre.GetOutput().GetNumberOfCells())
poly = vtk.vtkPolyData()
pp = vtk.vtkPoints()
for x in five[:3]:
    pp.InsertNextPoint(*x)
poly.SetPoints(pp)
tris = vtk.vtkCellArray()
tris.InsertNextCell(3, [0, 1, 400000000])
poly.SetPolys(tris)
sp = ns.numpy_to_vtk(np.arange(3, dtype=np.float32), deep=1)
sp.SetName("s")
poly.GetPointData().SetScalars(sp)
pre, errors = preprocess(poly)
check(errors and pre.GetOutput().GetNumberOfCells() == 0, "a vtkPolyData whose triangle points nowhere: a clear error")

# The board partition checks its input itself (it is public): a point id
# out of range, a NaN or an infinite coordinate is an error, not a crash,
# a cell in no region, or regions stretched to infinity.
for label, points, cells in (("a point id out of range", five, [[0, 1, 2, 3], [1, 2, 3, 40000000]]),
                             ("a NaN coordinate", five[:4] + [(math.nan, 1, 1)], [[0, 1, 2, 3], [1, 2, 3, 4]]),
                             ("an infinite coordinate", five[:4] + [(math.inf, 1, 1)], [[0, 1, 2, 3], [1, 2, 3, 4]])):
    for regions in (1, 2):
        part = tetflow.vtkObjectSpacePartitioner()
        part.SetInputData(tetrahedra_from_lists(points, cells))
        part.SetNumberOfRegions(regions)
        errors = []
        part.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
        part.Update()
        check(errors and part.GetOutput().GetNumberOfBlocks() == 0,
              "partition into %d region(s), %s: a clear error" % (regions, label))

# A view that cannot be rendered is an error before any work, and the
# output holds no image (not an uninitialized one): NaN camera vectors, the
# eye at the focal point, a view angle or parallel scale out of range, a
# NaN clipping range (when the filter is told to keep it), a singular or
# NaN model matrix, a NaN opacity node, a unit distance that is not
# positive; the network's parameters too (a region size of 0 made the
# distributed filter's region list grow without end).
base_tets = tetrahedralize(base, "s")


def bad_view(label, change):
    f = tetflow.vtkCompositionNetworkImageFilter()
    f.SetInputData(base_tets)
    cam = view_camera(base, 30, 20)
    prop = property_for((0.0, 1.0), 0.5)
    f.SetCamera(cam)
    f.SetVolumeProperty(prop)
    f.SetSize(32, 32)
    f.Update()
    check(f.GetOutput().GetPointData().GetScalars() is not None, "%s: the view before renders" % label)
    change(f, cam, prop)
    f.Modified()
    errors = []
    f.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    f.Update()
    check(errors and f.GetOutput().GetPointData().GetScalars() is None, "%s: an error and no image" % label)


def singular():
    m = vtk.vtkMatrix4x4()
    m.SetElement(2, 2, 0.0)
    return m


def nan_matrix():
    m = vtk.vtkMatrix4x4()
    m.SetElement(0, 3, math.nan)
    return m


bad_view("a NaN camera position", lambda f, c, p: c.SetPosition(math.nan, 0, 0))
bad_view("a NaN view up", lambda f, c, p: c.SetViewUp(0, math.nan, 1))
bad_view("the eye at the focal point", lambda f, c, p: c.SetPosition(c.GetFocalPoint()))
bad_view("a NaN view angle", lambda f, c, p: c.SetViewAngle(math.nan))
bad_view("a zero parallel scale", lambda f, c, p: (c.ParallelProjectionOn(), c.SetParallelScale(0.0)))
bad_view("a NaN clipping range kept", lambda f, c, p: (f.SetResetClippingRange(False), c.SetClippingRange(math.nan, 5)))
bad_view("a singular model matrix", lambda f, c, p: f.SetModelMatrix(singular()))
bad_view("a NaN model matrix", lambda f, c, p: f.SetModelMatrix(nan_matrix()))
bad_view("a NaN opacity node", lambda f, c, p: p.GetScalarOpacity().AddPoint(0.5, math.nan))
for unit in (0.0, -1.0, math.nan):
    bad_view("a unit distance of %g" % unit, lambda f, c, p: p.SetScalarOpacityUnitDistance(unit))
bad_view("a network region size of 0", lambda f, c, p: f.GetNetwork().SetRegionSize(0, 16))

# A board's layer is that of the frame rendered: after SetSize, before the
# next frame, GetLayer copied the new size's pixels out of the old layer
# (a crash or garbage).
f = tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(base_tets)
f.SetCamera(view_camera(base, 30, 20))
f.SetVolumeProperty(property_for((0.0, 1.0), 0.5))
f.SetSize(16, 16)
f.SetNumberOfRenderers(2)
f.Update()
f.SetSize(4096, 4096)
layer = vtk.vtkImageData()
check(f.GetLayer(1, layer) and layer.GetDimensions() == (16, 16, 1), "GetLayer after SetSize: the frame's own 16 x 16")

# The sorts prepare their input themselves (no preprocessor in front): a
# cell whose point id is out of range is an error, not a crash.
few = tetrahedra_from_lists(five[:4], [[0, 1, 2, 3], [0, 1, 2, 1000000]])
for sort in (tetflow.vtkCircumsphereVisibilitySort, tetflow.vtkTopologicalVisibilitySort,
             tetflow.vtkCentroidVisibilitySort):
    order = sort()
    order.SetInput(few)
    order.SetCamera(view_camera(few, 30, 20))
    errors = []
    order.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
    order.InitTraversal()
    check(errors and order.GetNextCells() is None, "%s, a point id out of range: an error" % sort.__name__)

# Disconnected pieces: two copies apart; against the brute force.
two = grid_of(np.vstack([P, P + [1.5, 0.0, 0.2]]), np.vstack([C, C + len(P)]), np.concatenate([S, S]))
cam = view_camera(two, 25, 15)
prop = property_for((0.0, 1.0), 0.5)
img, f = image(two, cam, prop)
covered = np.argwhere(img[..., 3] > 0.02)
worst = brute_force_error(two, prop, cam, img, covered[np.random.default_rng(8).choice(len(covered), 40, replace=False)])
check(worst < 1e-4, "disconnected pieces: = brute force (%.1e, sort %s)" % (worst, f.GetSortName()))

# Far from the origin: the mesh and the camera moved by 1e6.
far = grid_of(P + 1e6, C, S)
cam = view_camera(base, 30, 20)
moved = vtk.vtkCamera()
moved.DeepCopy(cam)
moved.SetPosition(*(np.array(cam.GetPosition()) + 1e6))
moved.SetFocalPoint(*(np.array(cam.GetFocalPoint()) + 1e6))
img, _ = image(far, moved)
d = float(np.abs(img - ref).max())
check(d <= 1e-5, "1e6 offset: the same image within 1e-5 (%.1e)" % d)

# A camera inside the mesh.
inside = vtk.vtkCamera()
c = np.array(base.GetCenter())
inside.SetPosition(*c)
inside.SetFocalPoint(*(c + [1.0, 0.3, 0.2]))
inside.SetViewUp(0, 0, 1)
inside.SetClippingRange(0.02, 5.0)
img, f = image(base, inside, reset_clipping=False)
check(np.isfinite(img).all() and img[..., 3].max() > 0.05 and f.GetClassCount(0) > 0,
      "camera inside: an image, %d tetrahedra clipped by the near plane" % f.GetClassCount(0))

# Too large to fit: refused before allocating.
f = tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(tetrahedralize(base, "s"))
f.SetVolumeProperty(property_for((0.0, 1.0), 0.5))
f.SetCamera(view_camera(base, 30, 20))
f.SetSize(16384, 16384)
f.SetNumberOfRenderers(4096)
errors = []
f.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
f.Update()
check(errors, "16384 x 16384 on 4096 boards: refused before allocating")

# Memory that runs out anyway (the check above reads the memory free, not an
# address-space or cgroup limit): an error, not std::terminate.  In a child
# limited to 3 GB of address space (not under ASan, whose shadow memory
# needs far more).
if "asan" not in os.environ.get("LD_PRELOAD", ""):
    child = """
import resource, sys, vtk, tetflow
resource.setrlimit(resource.RLIMIT_AS, (3 << 30, 3 << 30))
sys.path.insert(0, %r)
from tetflow_testing import property_for, view_camera
s = vtk.vtkSphereSource(); s.Update()
d = tetflow.vtkCGALDelaunayTetrahedralizer(); d.SetInputData(s.GetOutput())
e = vtk.vtkElevationFilter(); e.SetInputConnection(d.GetOutputPort()); e.Update()
f = tetflow.vtkCompositionNetworkImageFilter(); f.SetInputData(e.GetOutput())
f.SetVolumeProperty(property_for((0.0, 1.0), 0.5)); f.SetCamera(view_camera(e.GetOutput(), 30, 20))
f.SetSize(16384, 16384)
class Errors(list):
    CallDataType = "string0"

    def __call__(self, obj, event, message):
        self.append(message)


errors = Errors()
f.AddObserver("ErrorEvent", errors)
f.Update()
print("errors", len(errors), "out of memory" in " ".join(errors).lower())
""" % os.path.dirname(os.path.abspath(__file__))
    r = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=300)
    check(r.returncode == 0 and "errors 1 True" in r.stdout,
          "16384 x 16384 in 3 GB of address space: an error (exit %d, %r)" % (r.returncode, r.stdout.strip()))

# Determinism: 1 and 2 threads, boards, run to run: bit for bit.
post, array = dataset("post")
ptets = tetrahedralize(post, array)
pprop = property_for(ptets.GetPointData().GetScalars().GetRange(), diagonal(ptets) / 10)
pcam = view_camera(ptets, 35, 25)
images = {}
for threads in (1, 2):
    vtk.vtkSMPTools.Initialize(threads)
    for boards in (1, 4):
        images[(threads, boards)] = [tetflow_image(ptets, pprop, pcam, 160, 160, boards=boards)[0] for _ in range(2)]
vtk.vtkSMPTools.Initialize(0)
for boards in (1, 4):
    a = images[(1, boards)][0]
    same = all(np.array_equal(a, x) for t in (1, 2) for x in images[(t, boards)])
    check(same, "Oxygen Post, %d board(s): the same bits with 1 and 2 threads and from run to run" % boards)
