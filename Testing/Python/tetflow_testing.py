"""Shared helpers of TetFlow's tests: the datasets, VTK's exact ray caster as
reference, and image comparison."""

import math
import os
import sys

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow.io import read_dataset

DATA = os.environ.get("TETFLOW_DATA") or os.path.join(os.path.dirname(__file__), "..", "..", "..", "shared", "data")


def fail(message):
    sys.stderr.write("FAILED: %s\n" % message)
    sys.exit(1)


def check(condition, message):
    if not condition:
        fail(message)
    print("ok:", message)


def dataset(name):
    """(grid, array name) of one of the shared datasets, as tetrahedra-ready input."""
    if name == "spx":
        return read_dataset(os.path.join(DATA, "spx", "spx.off")), "Scalar"
    plot3d = {"bluntfin": ("bluntfin", "Density"), "comb": ("comb", "Density"), "post": ("post", "StagnationEnergy")}
    if name in plot3d:
        base, array = plot3d[name]
        grid = read_dataset(os.path.join(DATA, "plot3d", base + "xyz.bin"),
                            q=os.path.join(DATA, "plot3d", base + "q.bin"))
        return grid, array
    if name == "ironprot":
        r = vtk.vtkStructuredPointsReader()
        r.SetFileName(os.path.join(DATA, "vtkdata_small", "ironProt.vtk"))
        th = vtk.vtkThreshold()
        th.SetInputConnection(r.GetOutputPort())
        th.SetUpperThreshold(80.0)  # THRESHOLD_UPPER keeps values >= the upper threshold
        th.SetThresholdFunction(vtk.vtkThreshold.THRESHOLD_UPPER)
        th.AllScalarsOff()  # as VTK's projected tetrahedra regression test does
        th.Update()
        return th.GetOutput(), "scalars"
    raise ValueError(name)


def tetrahedralize(grid, array):
    pre = tetflow.vtkTetrahedralMeshPreprocessor()
    pre.SetInputData(grid)
    pre.SetInputArrayToProcess(0, 0, 0, 0, array)
    pre.Update()
    return pre.GetOutput()


def double_points(points):
    """vtkPoints in double of a list of (x, y, z)."""
    p = vtk.vtkPoints()
    p.SetDataTypeToDouble()
    for x in points:
        p.InsertNextPoint(*x)
    return p


def tetrahedra_from_lists(points, cells, scalar=True):
    """A vtkUnstructuredGrid of VTK_TETRA cells given as id lists of any
    length (malformed ones included, for the tests of bad input), with the
    point scalar "s" = the point's index if scalar."""
    g = vtk.vtkUnstructuredGrid()
    p = vtk.vtkPoints()
    for x in points:
        p.InsertNextPoint(*x)
    g.SetPoints(p)
    for ids in cells:
        g.InsertNextCell(vtk.VTK_TETRA, len(ids), ids)
    if scalar:
        s = ns.numpy_to_vtk(np.arange(len(points), dtype=np.float32), deep=1)
        s.SetName("s")
        g.GetPointData().SetScalars(s)
    return g


def property_for(scalar_range, unit_distance, opacities=(0.0, 0.3, 0.1, 0.6, 1.0), colors=None):
    """Colour and opacity with the same nodes, in RGB: there VTK's linear ray
    integrator is exact too (it drops every opacity node but the first)."""
    lo, hi = scalar_range
    colors = colors or [(0.1, 0.2, 0.9), (0.2, 0.8, 0.9), (0.3, 0.9, 0.2), (0.95, 0.8, 0.1), (0.9, 0.1, 0.1)]
    ctf = vtk.vtkColorTransferFunction()
    otf = vtk.vtkPiecewiseFunction()
    for x, c, o in zip(np.linspace(lo, hi, len(opacities)), colors, opacities):
        ctf.AddRGBPoint(x, *c)
        otf.AddPoint(x, o)
    prop = vtk.vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(unit_distance)
    return prop


def diagonal(grid):
    b = grid.GetBounds()
    return math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2)


def view_camera(grid, azimuth, elevation, zoom=1.3, parallel=False):
    ren = vtk.vtkRenderer()
    cam = ren.GetActiveCamera()
    cam.SetParallelProjection(parallel)
    ren.ResetCamera(grid.GetBounds())
    cam.Azimuth(azimuth)
    cam.Elevation(elevation)
    cam.OrthogonalizeViewUp()
    cam.Zoom(zoom)
    return cam


def window(width, height):
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetSize(width, height)
    win.SetMultiSamples(0)
    return win


def grab(win):
    w2i = vtk.vtkWindowToImageFilter()
    w2i.SetInput(win)
    w2i.SetInputBufferTypeToRGB()
    w2i.ReadFrontBufferOff()
    w2i.Update()
    w, h = win.GetSize()
    return ns.vtk_to_numpy(w2i.GetOutput().GetPointData().GetScalars()).reshape(h, w, 3).copy()


def render_volume(mapper, prop, camera, width, height, actors=(), background=(0, 0, 0), render_pass=None):
    """One volume (and optional opaque actors) in an offscreen window over a
    background, through a render pass if given: uint8 H x W x 3."""
    vol = vtk.vtkVolume()
    vol.SetMapper(mapper)
    vol.SetProperty(prop)
    ren = vtk.vtkRenderer()
    for actor in actors:
        ren.AddActor(actor)
    ren.AddVolume(vol)
    ren.SetBackground(*background)
    if render_pass is not None:
        ren.SetPass(render_pass)
    ren.SetActiveCamera(camera)
    win = window(width, height)
    win.AddRenderer(ren)
    ren.ResetCameraClippingRange()
    win.Render()
    image = grab(win)
    win.Finalize()
    return image


def raycast_mapper(tets):
    """vtkUnstructuredGridVolumeRayCastMapper with the exact linear integrator."""
    mapper = vtk.vtkUnstructuredGridVolumeRayCastMapper()
    mapper.SetInputData(tets)
    mapper.SetRayIntegrator(vtk.vtkUnstructuredGridLinearRayIntegrator())
    mapper.AutoAdjustSampleDistancesOff()
    mapper.SetImageSampleDistance(1.0)
    return mapper


def raycast_reference(tets, prop, camera, width, height):
    """VTK's exact ray caster over black: uint8 H x W x 3."""
    return render_volume(raycast_mapper(tets), prop, camera, width, height)


def ray_caster_camera(camera, width, height):
    """The camera whose pixel centres are the rays of VTK's ray caster: it
    casts pixel X's ray through NDC 2X/W - 1, the pixel's lower corner
    (vtkUnstructuredGridBunykRayCastFunction::TransformPoints), half a pixel
    off the centre that OpenGL and TetFlow use."""
    c = vtk.vtkCamera()
    c.DeepCopy(camera)
    c.SetWindowCenter(-1.0 / width, -1.0 / height)
    return c


def image_filter(tets, prop, camera, width, height, sort=0, reset_clipping=True, boards=1, partition=0,
                 topology=0):
    """TetFlow's image filter, set up (not updated)."""
    f = tetflow.vtkCompositionNetworkImageFilter()
    f.SetResetClippingRange(reset_clipping)
    f.SetNumberOfRenderers(boards)
    f.SetPartitionMethod(partition)
    f.GetNetwork().SetTopology(topology)
    f.SetInputData(tets)
    f.SetCamera(camera)
    f.SetVolumeProperty(prop)
    f.SetSize(width, height)
    f.SetSortMethod(sort)
    return f


def tetflow_image(tets, prop, camera, width, height, sort=0, reset_clipping=True, boards=1, partition=0,
                  topology=0):
    """TetFlow's image filter: premultiplied RGBA (H x W x 4) and the filter."""
    f = image_filter(tets, prop, camera, width, height, sort, reset_clipping, boards, partition, topology)
    f.Update()
    rgba = ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(height, width, 4).copy()
    return rgba, f


def quantize_like_vtk(rgba):
    """The ray caster truncates (int(c * 255)); do the same to compare."""
    return np.clip(np.floor(rgba[..., :3] * 255.0), 0, 255)


def errors(a, b):
    """RMSE and 99.9th percentile of |a - b|, full scale 255."""
    d = (np.asarray(a, float) - np.asarray(b, float)) / 255.0
    return math.sqrt(float((d ** 2).mean())), float(np.percentile(np.abs(d), 99.9))


def draw_accuracy_case(rng, datasets="spx,bluntfin,comb,post,ironprot"):
    """One random case of Examples/CheckAccuracy.py (a view and a transfer
    function), drawn from rng in its order, so that tests can replay a case
    it found."""
    name = str(rng.choice(datasets.split(",")))
    nodes = int(rng.integers(3, 8))
    unit_div = float(rng.uniform(3, 30))
    opacities = list(rng.uniform(0, 1, nodes))
    colors = [tuple(c) for c in rng.uniform(0, 1, (nodes, 3))]
    az, el, zoom = float(rng.uniform(-180, 180)), float(rng.uniform(-80, 80)), float(rng.uniform(0.8, 2.0))
    parallel = bool(rng.random() < 0.3)
    return dict(name=name, nodes=nodes, unit_div=unit_div, opacities=opacities, colors=colors, az=az, el=el,
                zoom=zoom, parallel=parallel)


def replay_accuracy_case(seed, index):
    """Case `index` (from 0) of Examples/CheckAccuracy.py --seed `seed`: (the case's
    draws, its tetrahedra, its volume property)."""
    rng = np.random.default_rng(seed)
    for _ in range(index + 1):
        case = draw_accuracy_case(rng)
    tets = tetrahedralize(*dataset(case["name"]))
    lo, hi = tets.GetPointData().GetScalars().GetRange()
    prop = property_for((lo, hi), diagonal(tets) / case["unit_div"], opacities=case["opacities"],
                        colors=case["colors"])
    return case, tets, prop


class BruteForceReference:
    """An independent exact reference for single pixels: the ray against
    every tetrahedron (barycentric coordinates are affine along the ray, so
    each chord is where all four are >= 0), the chords sorted by depth, and
    the emission-absorption integral by the midpoint rule (512 steps a chord,
    exact transmittance), with the transfer functions sampled from VTK's
    node lists.  No code is shared with TetFlow's renderer."""

    def __init__(self, tets, prop):
        self.P = ns.vtk_to_numpy(tets.GetPoints().GetData()).astype(float)
        self.C = ns.vtk_to_numpy(tets.GetCells().GetConnectivityArray()).reshape(-1, 4).astype(np.int64)
        # Each tetrahedron's four vertex scalars: the point scalars, or its
        # cell scalar four times (constant over the cell).
        point_scalars = tets.GetPointData().GetScalars()
        if point_scalars is not None:
            self.SV = ns.vtk_to_numpy(point_scalars).astype(float)[self.C]
        else:
            self.SV = np.repeat(ns.vtk_to_numpy(tets.GetCellData().GetScalars()).astype(float)[:, None], 4, axis=1)
        V0 = self.P[self.C[:, 0]]
        T = np.stack([self.P[self.C[:, k]] - V0 for k in (1, 2, 3)], axis=2)
        self.V0 = V0
        self.Ti = np.linalg.inv(T)
        ctf, otf = prop.GetRGBTransferFunction(), prop.GetScalarOpacity()
        node = [0.0] * 6
        cn = []
        for i in range(ctf.GetSize()):
            ctf.GetNodeValue(i, node)
            cn.append(list(node[:4]))
        self.cx = np.array([n[0] for n in cn])
        self.crgb = np.array([n[1:4] for n in cn])
        on = []
        node4 = [0.0] * 4
        for i in range(otf.GetSize()):
            otf.GetNodeValue(i, node4)
            on.append(list(node4[:2]))
        self.ox = np.array([n[0] for n in on])
        self.oy = np.array([n[1] for n in on])
        self.unit = prop.GetScalarOpacityUnitDistance()

    def set_view(self, camera, width, height):
        """Screen boxes of the tetrahedra (pixel units, one pixel of margin),
        so that pixel() only intersects the ray with those that can hit it."""
        m = vtk.vtkMatrix4x4()
        m.DeepCopy(camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1))
        M = np.array([[m.GetElement(r, c) for c in range(4)] for r in range(4)])
        h = np.column_stack([self.P, np.ones(len(self.P))]) @ M.T
        x = ((h[:, 0] / h[:, 3] + 1) * width - 1) / 2
        y = ((h[:, 1] / h[:, 3] + 1) * height - 1) / 2
        X, Y = x[self.C], y[self.C]
        self.box = (X.min(1) - 1, X.max(1) + 1, Y.min(1) - 1, Y.max(1) + 1)

    def pixel(self, origin, direction, i=None, j=None, steps=512):
        """Premultiplied RGBA of the ray origin + t direction, t in [0, 1]
        (of pixel (i, j) of the view set with set_view, if given)."""
        if i is not None:
            x0, x1, y0, y1 = self.box
            cand = np.where((x0 <= i) & (i <= x1) & (y0 <= j) & (j <= y1))[0]
        else:
            cand = np.arange(len(self.C))
        return self._pixel(origin, direction, cand, steps)

    def overlap(self, origin, direction, i, j):
        """How much of the ray (in its t) lies in more than one tetrahedron:
        where a mesh overlaps itself (folded cells), no order of whole cells
        is right along the ray and this reference's order (by entry) is one
        convention among others."""
        x0, x1, y0, y1 = self.box
        cand = np.where((x0 <= i) & (i <= x1) & (y0 <= j) & (j <= y1))[0]
        lo, hi, hit, _, _ = self._chords(origin, direction, cand)
        if len(hit) < 2:
            return 0.0
        a, b = lo[hit], hi[hit]
        order = np.argsort(a)
        a, b = a[order], b[order]
        reach = np.maximum.accumulate(b)
        return float(np.clip(reach[:-1] - a[1:], 0, None).max())

    def _chords(self, origin, direction, cand):
        l0 = np.einsum("nij,nj->ni", self.Ti[cand], origin - self.V0[cand])
        l1 = np.einsum("nij,j->ni", self.Ti[cand], direction)
        w0 = np.column_stack([1 - l0.sum(1), l0])
        w1 = np.column_stack([-l1.sum(1), l1])
        lo = np.zeros(len(cand))
        hi = np.ones(len(cand))
        with np.errstate(divide="ignore", invalid="ignore"):
            for k in range(4):
                t = -w0[:, k] / w1[:, k]
                lo = np.where(w1[:, k] > 0, np.maximum(lo, t), lo)
                hi = np.where(w1[:, k] < 0, np.minimum(hi, t), hi)
                lo = np.where((w1[:, k] == 0) & (w0[:, k] < 0), np.inf, lo)
        return lo, hi, np.where(hi > lo)[0], w0, w1

    def _pixel(self, origin, direction, cand, steps):
        lo, hi, hit, w0, w1 = self._chords(origin, direction, cand)
        if len(hit) == 0:
            return np.zeros(4)
        hit = hit[np.argsort(lo[hit])]
        u = (np.arange(steps) + 0.5) / steps
        t = lo[hit, None] + u[None, :] * (hi[hit] - lo[hit])[:, None]       # chords x steps
        w = w0[hit, None, :] + t[..., None] * w1[hit, None, :]
        s = np.einsum("csk,ck->cs", w, self.SV[cand[hit]])
        dt = ((hi[hit] - lo[hit]) * np.linalg.norm(direction) / steps)[:, None]
        tau = np.interp(s, self.ox, self.oy) / self.unit
        rgb = np.stack([np.interp(s, self.cx, self.crgb[:, c]) for c in range(3)], axis=-1)
        depth = (tau * dt).ravel()
        trans = np.exp(-np.concatenate([[0.0], np.cumsum(depth)[:-1]]))
        alpha = 1.0 - np.exp(-depth)
        out = (rgb.reshape(-1, 3) * (trans * alpha)[:, None]).sum(axis=0)
        return np.array([*out, 1.0 - trans[-1] * math.exp(-depth[-1])])


def check_against_ray_caster(name, tets, prop, cam, width, height, brute, generator, samples=150, contract=True):
    """The accuracy contract for one view (see TestAccuracyVsRayCaster.py):
    TetFlow against VTK's ray caster, every pixel where they disagree by
    more than 2/255 and `samples` random covered pixels decided by the
    independent brute force; TetFlow must equal the brute force within 1e-4
    there, and RMSE <= 0.002 against the adjudicated reference.  (Its 99.9th
    percentile is printed, not asserted: every pixel more than 2/255 from
    the ray caster carries the brute force's value, so it is at most 2/255
    by construction.)  Returns TetFlow's float RGBA image (the view shifted
    half a pixel as the ray caster casts)."""
    ref = raycast_reference(tets, prop, cam, width, height).astype(float)
    check(ref.max() > 40, "%s: the reference image is not empty" % name)
    shifted = ray_caster_camera(cam, width, height)
    rgba, f = tetflow_image(tets, prop, shifted, width, height)
    ours = quantize_like_vtk(rgba)
    raw_rmse, raw_p999 = errors(ours, ref)
    print("%s: against the ray caster alone RMSE %.5f, p99.9 %.5f; sort %s, classes %s" % (
        name, raw_rmse, raw_p999, f.GetSortName(), [f.GetClassCount(i) for i in range(5)]))
    ray = pixel_rays(shifted, width, height)
    brute.set_view(shifted, width, height)
    disagree = np.argwhere(np.abs(ours - ref).max(axis=2) > 2)
    covered = np.argwhere(rgba[..., 3] > 0.01)
    sample = covered[generator.choice(len(covered), min(samples, len(covered)), replace=False)]
    worst = 0.0
    adjudicated = ref.copy()
    for (j, i) in np.concatenate([disagree, sample]):
        exact = brute.pixel(*ray(i, j), i=i, j=j)
        worst = max(worst, float(np.abs(exact - rgba[j, i]).max()))
        adjudicated[j, i] = np.clip(np.floor(exact[:3] * 255.0), 0, 255)
    print("  %d disagreeing pixels adjudicated, %d random pixels checked: max |TetFlow - brute force| = %.2e"
          % (len(disagree), len(sample), worst))
    check(worst <= 1e-4, "%s: TetFlow = independent brute force within 1e-4 (%.2e)" % (name, worst))
    rmse, p999 = errors(ours, adjudicated)
    print("  against the adjudicated reference: RMSE %.5f, p99.9 %.5f" % (rmse, p999))
    if contract:
        check(rmse <= 0.002, "%s: RMSE %.5f <= 0.002" % (name, rmse))
    return rgba


def order_violations(tets, eye, back_to_front):
    """Interior faces whose two tetrahedra a visibility order (cell ids,
    back to front, as vtkVisibilitySort returns them by default) has the
    wrong way round for a perspective eye: the tetrahedron on the eye's side
    of the shared face must come later.  Found independently of TetFlow, in
    numpy (faces matched by their sorted vertex ids); faces whose plane the
    eye is within 1e-9 of its size from are left out.  Returns (violations,
    faces checked)."""
    X = ns.vtk_to_numpy(tets.GetPoints().GetData()).astype(float)
    C = ns.vtk_to_numpy(tets.GetCells().GetConnectivityArray()).reshape(-1, 4).astype(np.int64)
    n = len(C)
    local = np.array([[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]])
    faces = np.sort(C[:, local], axis=2).reshape(-1, 3)            # 4 per tet, face k opposite vertex k
    _, inverse, counts = np.unique(faces, axis=0, return_inverse=True, return_counts=True)
    inverse = inverse.ravel()
    shared = np.where(counts[inverse] == 2)[0]
    by_face = shared[np.argsort(inverse[shared], kind="stable")]
    first, second = by_face[0::2], by_face[1::2]                    # (tet * 4 + k) of each side
    a, b = first // 4, second // 4
    f0, f1, f2 = (X[faces[first][:, m]] for m in range(3))
    normal = np.cross(f1 - f0, f2 - f0)
    opposite_a = X[C[a, first % 4]]
    side_eye = np.einsum("ij,ij->i", normal, np.asarray(eye, float) - f0)
    side_a = np.einsum("ij,ij->i", normal, opposite_a - f0)
    scale = np.linalg.norm(normal, axis=1) * np.linalg.norm(np.asarray(eye, float) - f0, axis=1)
    decided = np.abs(side_eye) > 1e-9 * scale
    eye_on_a = (side_eye > 0) == (side_a > 0)
    position = np.empty(n, np.int64)
    position[np.asarray(back_to_front, np.int64)] = np.arange(n)
    a_later = position[a] > position[b]
    wrong = decided & (eye_on_a != a_later)
    return int(wrong.sum()), int(decided.sum())


def pixel_rays(camera, width, height):
    """origin(i, j), direction(i, j) of pixel-centre rays, near to far plane."""
    m = vtk.vtkMatrix4x4()
    m.DeepCopy(camera.GetCompositeProjectionTransformMatrix(width / height, -1, 1))
    inv = vtk.vtkMatrix4x4()
    vtk.vtkMatrix4x4.Invert(m, inv)

    def unproject(x, y, z):
        h = inv.MultiplyPoint((x, y, z, 1.0))
        return np.array(h[:3]) / h[3]

    def ray(i, j):
        x, y = (2 * i + 1) / width - 1, (2 * j + 1) / height - 1
        o = unproject(x, y, -1)
        return o, unproject(x, y, 1) - o
    return ray


def check_baseline(rgb, name):
    """VTK-style baseline check of a uint8 H x W x 3 image against
    $TETFLOW_BASELINE/name (the candidate is written to the working
    directory either way): within 1/255 on 99.9 % of the pixels and 2/255 on
    all."""
    h, w, _ = rgb.shape
    candidate = os.path.join(os.getcwd(), name)
    image = vtk.vtkImageData()
    image.SetDimensions(w, h, 1)
    image.GetPointData().SetScalars(ns.numpy_to_vtk(np.ascontiguousarray(rgb).reshape(-1, 3), deep=1))
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(candidate)
    writer.SetInputData(image)
    writer.Write()
    baseline = os.path.join(os.environ.get("TETFLOW_BASELINE", ""), name)
    if not os.path.exists(baseline):
        fail("baseline %s exists (candidate written to %s)" % (baseline, candidate))
    reader = vtk.vtkPNGReader()
    reader.SetFileName(baseline)
    reader.Update()
    base = ns.vtk_to_numpy(reader.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[..., :3]
    d = np.abs(base.astype(int) - rgb.astype(int)).max(axis=2)
    check(float((d > 1).mean()) <= 0.001 and d.max() <= 2,
          "%s: within 1/255 on 99.9%% of pixels, 2/255 on all (max %d)" % (name, d.max()))
