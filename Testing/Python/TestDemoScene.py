"""The embedded default scene (issue 4): a jet-like body (fuselage, wing,
fin, stabiliser) in the half space y >= 0, bounded by the symmetry plane and
a half cylinder, meshed by TetGen.  Checked: a watertight boundary, about
70,000 positively oriented tetrahedra filling exactly the domain, a finite
flow-like field (free stream 1 ahead of the bow shock, compressed behind
it), the sort chosen with its reason, the scale option; and on the Delaunay
tetrahedralization of the scene's points (CGAL) the circumscribing-sphere
sort gives the exact topological sort's image within 1e-5, the brute force
deciding any pixel where they differ more."""

import math

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow import demo
from tetflow_testing import (BruteForceReference, check, diagonal, pixel_rays, property_for, tetflow_image,
                             tetrahedralize, view_camera)

# The boundary: closed (every edge in exactly two triangles), one piece.
surface = demo.boundary_surface()
T = ns.vtk_to_numpy(surface.GetPolys().GetConnectivityArray()).reshape(-1, 3)
edges = np.sort(np.concatenate([T[:, [0, 1]], T[:, [1, 2]], T[:, [2, 0]]]), axis=1)
_, uses = np.unique(edges, axis=0, return_counts=True)
check((uses == 2).all(), "boundary: every edge in exactly two triangles (%d edges)" % len(uses))
conn = vtk.vtkPolyDataConnectivityFilter()
conn.SetInputData(surface)
conn.SetExtractionModeToAllRegions()
conn.Update()
check(conn.GetNumberOfExtractedRegions() == 1, "boundary: one connected surface")
oriented = vtk.vtkPolyDataNormals()
oriented.SetInputData(surface)
oriented.ConsistencyOn()
oriented.AutoOrientNormalsOn()
oriented.SplittingOff()
oriented.Update()
SP = ns.vtk_to_numpy(oriented.GetOutput().GetPoints().GetData()).astype(float)
ST = ns.vtk_to_numpy(oriented.GetOutput().GetPolys().GetConnectivityArray()).reshape(-1, 3)
enclosed = abs(np.einsum("ni,ni->n", SP[ST[:, 0]], np.cross(SP[ST[:, 1]], SP[ST[:, 2]])).sum() / 6.0)

grid = demo.make_demo()
P = ns.vtk_to_numpy(grid.GetPoints().GetData()).astype(float)
C = ns.vtk_to_numpy(grid.GetCells().GetConnectivityArray()).reshape(-1, 4)
e = P[C[:, 1:]] - P[C[:, :1]]
v = np.einsum("ni,ni->n", e[:, 0], np.cross(e[:, 1], e[:, 2])) / 6.0
check(60000 <= len(v) <= 90000, "demo: about 70,000 tetrahedra (%d, %d points)" % (len(v), len(P)))
check((v > 0).all(), "demo: every tetrahedron positively oriented")
check(abs(v.sum() - enclosed) <= 1e-7 * enclosed, "demo: the tetrahedra fill the boundary exactly (%.4f = %.4f)"
      % (v.sum(), enclosed))
# The domain: half of a polygonal cylinder (m segments) less half the body.
m = len([p for p in SP if abs(p[0] - demo.X_IN) < 1e-12 and abs(math.hypot(p[1], p[2]) - demo.OUTER_RADIUS) < 1e-9]) - 1
cylinder = 0.5 * m * demo.OUTER_RADIUS**2 * math.sin(math.pi / m) * (demo.X_OUT - demo.X_IN)
xs, sections = demo.body_sections()
body = np.trapz(np.concatenate([[0], demo._cross_section_areas(xs, sections) / 2, [0]]),
                np.concatenate([[0], xs, [demo.LENGTH]]))
check(abs(v.sum() - (cylinder - body)) < 2e-3 * cylinder,
      "demo: volume %.3f = half cylinder %.3f less half body %.3f" % (v.sum(), cylinder, body))
check(body > 5 and P[:, 1].min() >= -1e-12, "demo: a body of volume %.2f in the half space y >= 0" % body)

# The field: finite, free stream ahead, compressed behind the bow shock.
rho = ns.vtk_to_numpy(grid.GetPointData().GetArray("Density")).astype(float)
check(np.isfinite(rho).all() and rho.min() > 0.3, "demo: density finite and positive (%.3f..%.3f)"
      % (rho.min(), rho.max()))
probe = demo.density_field(np.array([[-4.0, 3.0, 0.5], [1.0, 0.0, 0.9], [4.0, 1.2, -0.4]]))
check(abs(probe[0] - 1) < 0.02 and probe[1] > 1.4, "demo: free stream %.3f ahead, %.3f behind the shock at the nose"
      % (probe[0], probe[1]))

# The automatic sort: TetGen's constrained mesh is not Delaunay everywhere.
tets = tetrahedralize(grid, "Density")
prop = property_for((rho.min(), rho.max()), diagonal(tets) / 30.0, opacities=(0.8, 0.0, 0.4, 0.7, 1.0))
cam = view_camera(tets, -35, 25, 1.4)
image, f = tetflow_image(tets, prop, cam, 128, 128)
check(f.GetSortReason() != "" and f.GetSortName() in ("vtkTopologicalVisibilitySort", "vtkCircumsphereVisibilitySort"),
      "demo: sort %s chosen because: %s" % (f.GetSortName(), f.GetSortReason()))
counts = [f.GetClassCount(i) for i in range(1, 5)]
print("demo: Shirley-Tuchman classes 1-4: %s %%" % [round(100.0 * c / sum(counts), 1) for c in counts])
check(image[..., 3].max() > 0.5, "demo: the image is not empty")

# Scale: tets grow with it.
small = demo.make_demo(0.5)
check(10000 < small.GetNumberOfCells() < len(v) / 3, "demo scale 0.5: %d tetrahedra" % small.GetNumberOfCells())
for bad in (0.1, 7.0):
    try:
        demo.make_demo(bad)
        check(False, "demo scale %g refused" % bad)
    except ValueError as error:
        check(True, "demo scale %g refused: %s" % (bad, error))

# On the Delaunay tetrahedralization of the scene's points both sorts are
# exact.  The scene's structured boundary points are cospherical in many
# places, where two cells share a circumsphere and the power distance cannot
# order them (the automatic choice then takes the topological sort, rightly):
# jittered by 1e-6, they are in general position.
jittered = vtk.vtkUnstructuredGrid()
jittered.ShallowCopy(grid)
moved = vtk.vtkPoints()
moved.SetData(ns.numpy_to_vtk(P + np.random.default_rng(4).uniform(-1e-6, 1e-6, P.shape), deep=1))
jittered.SetPoints(moved)
delaunay = tetflow.vtkCGALDelaunayTetrahedralizer()
delaunay.SetInputData(jittered)
delaunay.Update()
dtets = tetrahedralize(delaunay.GetOutput(), "Density")
dprop = property_for((rho.min(), rho.max()), diagonal(dtets) / 30.0, opacities=(0.8, 0.0, 0.4, 0.7, 1.0))
for azimuth, elevation, parallel in ((-35, 25, False), (120, -40, True)):
    cam = view_camera(dtets, azimuth, elevation, 1.4, parallel)
    auto, fa = tetflow_image(dtets, dprop, cam, 160, 160, 0)
    sphere, _ = tetflow_image(dtets, dprop, cam, 160, 160, 1)
    topo, ft = tetflow_image(dtets, dprop, cam, 160, 160, 2)
    check(fa.GetSortName() == "vtkCircumsphereVisibilitySort",
          "Delaunay demo: automatic sort is the circumsphere sort (%s)" % fa.GetSortReason())
    # Where the two differ, the independent brute force decides: the
    # circumsphere sort, exact on a Delaunay mesh, must be right there.  (The
    # topological sort's face sides are in floating point: on nearly flat
    # slivers they can report a spurious cycle and break it; README, Known
    # limits.)
    differ = np.argwhere(np.abs(sphere - topo).max(axis=2) > 1e-5)
    print("  topological sort: %d cycle breaks; %d pixels differ by more than 1e-5 (max %.2e)"
          % (ft.GetNumberOfCycleBreaks(), len(differ), float(np.abs(sphere - topo).max())))
    brute = BruteForceReference(dtets, dprop)
    brute.set_view(cam, 160, 160)
    ray = pixel_rays(cam, 160, 160)
    worst = max([float(np.abs(brute.pixel(*ray(i, j), i=i, j=j) - sphere[j, i]).max()) for j, i in differ] + [0.0])
    check(worst <= 1e-4,
          "Delaunay demo (%d tets, view %d, %d): circumsphere = topological within 1e-5 but at %d pixels, "
          "where the circumsphere sort's image = the brute force within 1e-4 (%.2e)"
          % (dtets.GetNumberOfCells(), azimuth, elevation, len(differ), worst))
