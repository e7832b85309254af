"""vtkObjectSpacePartitioner on Blunt Fin: R = 1, 2, 3, 5, 16, 36, 64 regions
(kd-tree and slabs): the boxes tile the bounds, every cell is in exactly the
regions its bounding box overlaps (replicated, never cut), the load balance
and replication are reported, and bad parameters are errors."""

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import check, dataset, double_points, tetrahedralize

tets = tetrahedralize(*dataset("bluntfin"))
n = tets.GetNumberOfCells()
P = ns.vtk_to_numpy(tets.GetPoints().GetData()).astype(float)
C = ns.vtk_to_numpy(tets.GetCells().GetConnectivityArray()).reshape(-1, 4)
lo, hi = P[C].min(axis=1), P[C].max(axis=1)
b = np.array(tets.GetBounds())
volume = np.prod(b[1::2] - b[0::2])
for method, label in ((0, "kd-tree"), (1, "slabs")):
    for R in (1, 2, 3, 5, 16, 36, 64):
        p = tetflow.vtkObjectSpacePartitioner()
        p.SetInputData(tets)
        p.SetNumberOfRegions(R)
        p.SetMethod(method)
        p.Update()
        out = p.GetOutput()
        check(out.GetNumberOfBlocks() == R, "%s R=%d: %d blocks" % (label, R, out.GetNumberOfBlocks()))
        boxes = np.array([ns.vtk_to_numpy(out.GetBlock(r).GetFieldData().GetArray("RegionBox")) for r in range(R)])
        inside = (boxes[:, 0::2] >= b[0::2] - 1e-12).all() and (boxes[:, 1::2] <= b[1::2] + 1e-12).all()
        total = np.prod(boxes[:, 1::2] - boxes[:, 0::2], axis=1).sum()
        # Inside the bounds, no two overlapping and their volumes adding up
        # to the bounds': a tiling.
        meet = np.prod(np.clip(np.minimum(boxes[:, None, 1::2], boxes[None, :, 1::2]) -
                               np.maximum(boxes[:, None, 0::2], boxes[None, :, 0::2]), 0, None), axis=2)
        overlapping = float(meet.sum() - np.trace(meet))
        check(inside and abs(total - volume) <= 1e-9 * volume and overlapping <= 1e-9 * volume,
              "%s R=%d: the boxes tile the bounds (overlap %.1e of the volume)" % (label, R, overlapping / volume))
        seen = np.zeros(n, dtype=int)
        exact = True
        for r in range(R):
            ids = ns.vtk_to_numpy(out.GetBlock(r).GetCellData().GetArray("vtkOriginalCellIds"))
            q = boxes[r]
            overlap = ((lo[:, 0] < q[1]) & (hi[:, 0] > q[0]) & (lo[:, 1] < q[3]) & (hi[:, 1] > q[2]) &
                       (lo[:, 2] < q[5]) & (hi[:, 2] > q[4]))
            mine = np.zeros(n, dtype=bool)
            mine[ids] = True
            exact = exact and bool((mine | ~overlap).all() and (~mine | overlap).all())
            seen[ids] += 1
        check(exact, "%s R=%d: each region holds exactly the cells overlapping its box" % (label, R))
        check((seen >= 1).all(), "%s R=%d: every cell is in a region" % (label, R))
        check(abs(seen.sum() / n - p.GetReplicationFactor()) < 1e-12,
              "%s R=%d: replication factor %.3f reported" % (label, R, p.GetReplicationFactor()))
        check(1.0 <= p.GetLoadBalance() <= 1.05, "%s R=%d: load balance %.3f (max/mean cost) <= 1.05"
              % (label, R, p.GetLoadBalance()))

errors = []
vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)  # the expected error only
p = tetflow.vtkObjectSpacePartitioner()
p.AddObserver(vtk.vtkCommand.ErrorEvent, lambda o, e: errors.append(e))
p.SetInputData(tets)
p.SetNumberOfRegions(0)
p.Update()
check(errors and p.GetOutput().GetNumberOfBlocks() == 0, "zero regions is an error")

# Points no cell uses count in the input's bounds: huge or infinite ones
# must not lose cells (the regions' grid spans the cells' boxes alone).
for far in (1e308, float("inf")):
    pts = vtk.vtkPoints()
    pts.SetDataTypeToDouble()
    for q in ((0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (2, 0, 0), (3, 0, 0), (2, 1, 0), (2, 0, 1), (far, 0, 0),
              (-far, 0, 0)):
        pts.InsertNextPoint(*q)
    two = vtk.vtkUnstructuredGrid()
    two.SetPoints(pts)
    two.Allocate(2)
    two.InsertNextCell(vtk.VTK_TETRA, 4, [0, 1, 2, 3])
    two.InsertNextCell(vtk.VTK_TETRA, 4, [4, 5, 6, 7])
    for R in (1, 2, 8):
        p = tetflow.vtkObjectSpacePartitioner()
        p.SetInputData(two)
        p.SetNumberOfRegions(R)
        p.Update()
        placed = sum(p.GetOutput().GetBlock(r).GetNumberOfCells() for r in range(R))
        check(placed >= 2, "unused points at +-%g, R=%d: both cells placed (%d)" % (far, R, placed))


# The slabs' cuts against their definitions, in numpy.  By area: slab r takes
# one board's share of the cost left (each cell's cost spread over its
# extent, the cells ending above the cut before), the cut where the cost
# below it, alone, meets the cost above it over the R - r - 1 boards left,
# found by the same bisection.  By cells: the largest slab's count (a cell
# counts in every slab it overlaps) is the least any R slabs reach: by a
# dynamic program over cuts at the cells' starts (moving a cut right to the
# next start never adds to either slab) on small meshes, and on large ones
# by the greedy slabs of one cell fewer, which cannot cover the axis.
def slab_cuts(lo_ax, hi_ax, cost, x0, x1, R, fractional):
    cuts, left_from = [], x0
    rest = np.ones(len(cost), dtype=bool)
    for r in range(R - 1):
        right = R - r - 1
        a, b = left_from, x1
        s, e, c = lo_ax[rest], hi_ax[rest], cost[rest]
        if not len(c):
            cut = left_from + (x1 - left_from) / (1 + right)
        else:
            width = e - s
            frm = np.maximum(s, left_from)
            # (The share inside first: a cost times a denormal width underflows.)
            w = np.where(width > 0, c * ((e - frm) / np.where(width > 0, width, 1)), c)
            for _ in range(50):
                m = 0.5 * (a + b)
                span = e - frm
                f = np.where(span > 0, np.clip((m - frm) / np.where(span > 0, span, 1), 0, 1), frm < m)
                if (f * w).sum() - ((1 - f) * w).sum() / right < 0:
                    a = m
                else:
                    b = m
            cut = 0.5 * (a + b)
            if not (left_from < cut < x1):
                cut = 0.5 * (left_from + x1)
        cuts.append(cut)
        rest &= hi_ax > cut
        left_from = cut
    return np.array(cuts)


def quarter_area(P, C):
    area = 0.0
    for f in ((1, 2, 3), (0, 2, 3), (0, 1, 3), (0, 1, 2)):
        a, b, c = P[C[:, f[0]]], P[C[:, f[1]]], P[C[:, f[2]]]
        area = area + 0.5 * np.linalg.norm(np.cross(b - a, c - a), axis=1)
    return 0.25 * area


def placed(lo_ax, hi_ax, bounds):
    """Cells in each slab between consecutive bounds, by the partition's
    rule: a cell of some width in every slab it overlaps with positive
    length, a flat one in the lowest slab holding its position."""
    flat = hi_ax <= lo_ax
    out = []
    for k, (a, b) in enumerate(zip(bounds[:-1], bounds[1:])):
        wide = ~flat & (lo_ax < b) & (hi_ax > a)
        low = flat & (lo_ax <= b) & ((lo_ax > a) | (k == 0))
        out.append(int(wide.sum() + low.sum()))
    return np.array(out)


def fewest_by_program(lo_ax, hi_ax, x0, x1, R):
    """The least largest slab count of R slabs, by a dynamic program over
    cuts at every cell's start, every flat cell's position and the double
    below it (a cut moved right up to the next of these adds to neither
    slab)."""
    flat = hi_ax <= lo_ax
    pts = np.concatenate([lo_ax, np.nextafter(lo_ax[flat], -np.inf)])
    cand = np.concatenate([[x0], np.unique(pts[(pts > x0) & (pts < x1)]), [x1]])
    m = len(cand)
    cost = np.full((m, m), np.inf)
    for i in range(m):
        for j in range(i + 1, m):
            cost[i, j] = placed(lo_ax, hi_ax, [cand[i], cand[j]])[0] if i == 0 else \
                placed(lo_ax, hi_ax, [x0, cand[i], cand[j]])[1]
    best = cost[0].copy()  # one slab from x0 to each candidate
    for _ in range(R - 1):
        best = np.array([min([max(best[i], cost[i, j]) for i in range(j)], default=np.inf) for j in range(m)])
    return best[m - 1]


def greedy_covers(lo_ax, hi_ax, x0, x1, R, T):
    """Whether R slabs of at most T cells, each reaching as far as T allows,
    cover the axis (the farthest reach is optimal where a slab's count grows
    with its end and shrinks with its start).  A slab (lo, x] holds, by the
    rule, the cells starting below x and the flat ones at or below x, less
    (after the first slab) the cells ending at or below lo and the flat ones
    at or below lo."""
    flat = hi_ax <= lo_ax
    fs, st, en = np.sort(lo_ax[flat]), np.sort(lo_ax[~flat]), np.sort(hi_ax[~flat])
    ends = np.unique(np.concatenate([st, np.nextafter(fs, -np.inf), [x1]]))
    below = np.searchsorted(fs, ends, "right") + np.searchsorted(st, ends, "left")
    lo, n = x0, len(lo_ax)
    for r in range(R):
        gone = 0 if r == 0 else int(np.searchsorted(en, lo, "right") + np.searchsorted(fs, lo, "right"))
        if n - gone <= T:
            return True
        if r == R - 1:
            return False
        fits = (ends > lo) & (below - gone <= T)
        if not fits.any():
            return False
        lo = ends[fits].max()
        if lo >= x1:
            return True
    return False


def slab_extents(lo_c, hi_c, gb, axis):
    """The cells' extents along the axis as the slabs see them: a cell flat
    across another axis on the bounds' face there meets no slab's interior,
    and the partition places it whole by its box's centre, a flat cell at
    that position."""
    lo_ax, hi_ax = lo_c[:, axis].copy(), hi_c[:, axis].copy()
    on_bounds = np.zeros(len(lo_ax), dtype=bool)
    for d in range(3):
        if d != axis:
            on_bounds |= (lo_c[:, d] == hi_c[:, d]) & ((lo_c[:, d] == gb[2 * d]) | (lo_c[:, d] == gb[2 * d + 1]))
    centre = np.where(lo_ax == hi_ax, lo_ax, 0.5 * lo_ax + 0.5 * hi_ax)
    lo_ax[on_bounds] = hi_ax[on_bounds] = centre[on_bounds]
    return lo_ax, hi_ax, int(on_bounds.sum())


def check_slab_cuts(label, grid, lo_c, hi_c, costs, Rs, program=False, on_bounds=0):
    gb = np.array([lo_c.min(axis=0), hi_c.max(axis=0)]).T.ravel()
    axis = int(np.argmax(gb[1::2] - gb[0::2]))
    lo_ax, hi_ax, flat_on_bounds = slab_extents(lo_c, hi_c, gb, axis)
    check(flat_on_bounds == on_bounds, "%s: %d cells flat on the bounds across another axis (want %d)"
          % (label, flat_on_bounds, on_bounds))
    for model, cost in enumerate(costs):
        for R in Rs:
            p = tetflow.vtkObjectSpacePartitioner()
            p.SetInputData(grid)
            p.SetNumberOfRegions(R)
            p.SetMethod(1)
            p.SetCostModel(model)
            p.Update()
            got = np.array([ns.vtk_to_numpy(p.GetOutput().GetBlock(r).GetFieldData().GetArray("RegionBox"))[2 * axis + 1]
                            for r in range(R - 1)])
            x0, x1 = gb[2 * axis], gb[2 * axis + 1]
            if model == 1:
                want = slab_cuts(lo_ax, hi_ax, cost, x0, x1, R, True)
                d = float(np.abs(got - want).max()) / (x1 - x0)
                # (The sums differ in their rounding only, and cells narrower
                # than 2^-40 of the axis weigh at their start.)
                check(d <= 1e-11, "%s, slabs, area cost, R=%d: the cuts of the definition (%.1e of the extent)"
                      % (label, R, d))
                continue
            # The regions' own cells, and the count by the rule.
            held = np.array([p.GetOutput().GetBlock(r).GetNumberOfCells() for r in range(R)])
            counts = placed(lo_ax, hi_ax, np.concatenate([[x0], got, [x1]]))
            T = int(held.max())
            least = (fewest_by_program(lo_ax, hi_ax, x0, x1, R) if program
                     else T if not greedy_covers(lo_ax, hi_ax, x0, x1, R, T - 1) else None)
            check(bool((np.diff(got) > 0).all()) and (held == counts).all() and least == T,
                  "%s, slabs, cells cost, R=%d: the regions hold the cells the rule places, the largest %d, the "
                  "least R slabs can (%s; max/mean %.3f)" % (label, R, T, "a dynamic program" if program else
                                                              "%d cannot cover the axis" % (T - 1), T / held.mean()))


check_slab_cuts("Blunt Fin", tets, lo, hi, (np.ones(n), quarter_area(P, C)), (2, 7, 36, 100))
# Flat cells (no width along the cut axis) weigh wholly on the side of their
# start; cells of no area cost nothing in the area model.
rng = np.random.default_rng(7)
pts = rng.random((400, 3)) * [10, 1, 1]
cells = rng.integers(0, 400, (300, 4))
flat = cells[:60]
pts_flat = pts.copy()
# Sixty tetrahedra flattened onto planes x = 0, 1, ..., 9 (their points
# copied there), the rest as drawn.
allpts = [tuple(q) for q in pts]
for k, c in enumerate(flat):
    for j in range(4):
        q = pts[c[j]].copy()
        q[0] = float(k % 10)
        allpts.append(tuple(q))
        flat[k, j] = len(allpts) - 1
cells[:60] = flat


def grid_of(points, cells):
    grid = vtk.vtkUnstructuredGrid()
    grid.SetPoints(double_points(points))
    for c in cells:
        grid.InsertNextCell(vtk.VTK_TETRA, 4, [int(i) for i in c])
    return grid


grid = grid_of(allpts, cells)
Pq = np.array(allpts)
check_slab_cuts("random tetrahedra, sixty flat", grid, Pq[cells].min(axis=1), Pq[cells].max(axis=1),
                (np.ones(len(cells)), quarter_area(Pq, cells)), (2, 5, 13))
# Thin cells: a few ulps wide along the axis, their density cost / width
# huge (prefix sums of the densities lost every digit there), small in the
# other axes (so that no cut lands on one, where rounding alone would put
# its cost on either side), near the origin and 1e6 away.
for offset in (0.0, 1e6):
    base = rng.random((2000, 1, 3)) * [10, 1, 1] + [offset, 0, 0]
    size = np.where(np.arange(2000)[:, None, None] < 200, [0, 1e-3, 1e-3], [0.05, 0.05, 0.05])
    corners = (base + rng.random((2000, 4, 3)) * size).reshape(-1, 3)
    for k in range(200):  # x one to three ulps apart
        corners[4 * k:4 * k + 4, 0] = corners[4 * k, 0] + np.spacing(corners[4 * k, 0]) * np.array([0, 1, 2, 3])
    tetras = np.arange(8000).reshape(2000, 4)
    lo_t, hi_t = corners[tetras].min(axis=1), corners[tetras].max(axis=1)
    widths = (hi_t - lo_t)[:200, 0]
    check(bool((widths > 0).all() and (widths < 1e-9 * 10).all()), "200 thin cells, %.1e to %.1e wide at %g"
          % (widths.min(), widths.max(), offset))
    check_slab_cuts("2000 random tetrahedra, 200 thin, at %g" % offset, grid_of(corners, tetras), lo_t, hi_t,
                    (np.ones(2000), quarter_area(corners, tetras)), (2, 7, 36))
# Cells a denormal or 1e-40 wide among ordinary ones: their density cost /
# width overflowed (NaN from then on: every slope after them 0) or swamped
# the compensation; they weigh at their start now, as their width allows.
# (Away from the cuts: a cut on cells of no width may put their cost on
# either side by rounding, and the cuts after it move with it.)
base = rng.random((300, 1, 3)) * [10, 1, 1] - [5, 0, 0]
corners = (base + rng.random((300, 4, 3)) * 0.3).reshape(-1, 3)
for k, width in enumerate((5e-324, 1e-40, 3.1e-39, 7.7e-38)):  # at x = 0, mid-axis
    corners[4 * k:4 * k + 4, 0] = [0.0, width, 0.0, 0.0]
tetras = np.arange(1200).reshape(300, 4)
lo_t, hi_t = corners[tetras].min(axis=1), corners[tetras].max(axis=1)
with np.errstate(over="ignore", invalid="ignore", divide="ignore"):
    check(bool(((hi_t - lo_t)[:4, 0] > 0).all()), "four cells %s wide" % list((hi_t - lo_t)[:4, 0]))
    check_slab_cuts("300 random tetrahedra, four a denormal to 1e-37 wide", grid_of(corners, tetras), lo_t, hi_t,
                    (np.ones(300), quarter_area(corners, tetras)), (3, 5))
# Forty small tetrahedra of random sizes along x, for the dynamic program.
centres = rng.random((40, 1, 3)) * [10, 1, 1]
corners = (centres + rng.normal(size=(40, 4, 3)) * rng.random((40, 1, 1)) * [1.5, 0.3, 0.3]).reshape(-1, 3)
small = np.arange(160).reshape(40, 4)
check_slab_cuts("forty random tetrahedra", grid_of(corners, small), corners[small].min(axis=1),
                corners[small].max(axis=1), (np.ones(40),), (2, 3, 5, 8), program=True)
# ... and ten flat ones, each at another's start (a start and a flat cell's
# position tie there), for the program too.
lows = corners[small].min(axis=1)
flat_corners = corners[small[:10]].copy()
flat_corners[:, :, 0] = lows[10:20, 0][:, None]
both = np.concatenate([corners, flat_corners.reshape(-1, 3)])
cells50 = np.arange(200).reshape(50, 4)
check_slab_cuts("forty random tetrahedra and ten flat", grid_of(both, cells50), both[cells50].min(axis=1),
                both[cells50].max(axis=1), (np.ones(50),), (2, 3, 5, 8), program=True)
# Cells flat across another axis on the bounds (points on the faces y = 0,
# y = 1 and z = 0), long along the cut axis: they meet no slab's interior,
# so each is placed whole by its box's centre, and counted there.
base = rng.random((200, 1, 3)) * [10, 0.8, 0.8]
corners = base + rng.random((200, 4, 3)) * [0.6, 0.2, 0.2]  # (y and z below 1)
corners[:30] = rng.random((30, 4, 3)) * [10, 1, 1]  # spans of ~5 along x
corners[:10, :, 1] = 0.0
corners[10:20, :, 1] = 1.0
corners[20:30, :, 2] = 0.0
corners = corners.reshape(-1, 3)
tetras = np.arange(800).reshape(200, 4)
check_slab_cuts("200 random tetrahedra, thirty flat on the bounds", grid_of(corners, tetras),
                corners[tetras].min(axis=1), corners[tetras].max(axis=1),
                (np.ones(200), quarter_area(corners, tetras)), (2, 5, 13), on_bounds=30)
check_slab_cuts("forty random tetrahedra, thirty flat on the bounds", grid_of(corners[:160], tetras[:40]),
                corners[tetras[:40]].min(axis=1), corners[tetras[:40]].max(axis=1), (np.ones(40),), (2, 3, 5),
                program=True, on_bounds=30)
# ... and one alone beside a small tetrahedron: by area, once the cuts pass
# its centre nothing is left, and the rest of the axis is split evenly (the
# cell "ended" at its box's end before, and the later cuts piled up just
# above the first).
pair = np.array([(0, 0, 0), (1, 0, 0), (0, 1, 0), (0, 0, 1), (0, 0, 0), (10, 0, 0), (0, 0, 1), (5, 0, 0.5)], float)
cells2 = np.arange(8).reshape(2, 4)
check_slab_cuts("a tetrahedron and one flat on the bounds", grid_of(pair, cells2), pair[cells2].min(axis=1),
                pair[cells2].max(axis=1), (np.ones(2), quarter_area(pair, cells2)), (2, 3, 4, 8), on_bounds=1)
