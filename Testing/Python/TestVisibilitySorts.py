"""The visibility sorts: vtkVisibilitySort subclasses usable by VTK's own
vtkProjectedTetrahedraMapper; on a Delaunay mesh the circumscribing-sphere
sort gives the image of the exact topological sort, and the automatic choice
takes it; on a hex-derived mesh the automatic choice is topological."""

import numpy as np
import vtk

import tetflow
from tetflow_testing import (check, dataset, diagonal, order_violations, property_for, render_volume, tetflow_image,
                             tetrahedralize, view_camera)

# A Delaunay mesh of random points.
rng = np.random.default_rng(7)
pts = vtk.vtkPoints()
for p in rng.random((800, 3)):
    pts.InsertNextPoint(*p)
poly = vtk.vtkPolyData()
poly.SetPoints(pts)
dl = vtk.vtkDelaunay3D()
dl.SetInputData(poly)
dl.Update()
grid = dl.GetOutput()
s = vtk.vtkFloatArray()
s.SetName("s")
for i in range(grid.GetNumberOfPoints()):
    x, y, z = grid.GetPoint(i)
    s.InsertNextValue(np.sin(6 * x) * np.cos(5 * y) + z)
grid.GetPointData().SetScalars(s)
tets = tetrahedralize(grid, "s")
prop = property_for(s.GetRange(), diagonal(tets) / 4.0)
for persp in (False, True):
    cam = view_camera(tets, 35, 25, parallel=not persp)
    auto, fa = tetflow_image(tets, prop, cam, 200, 200, 0)
    sphere, _ = tetflow_image(tets, prop, cam, 200, 200, 1)
    topo, ft = tetflow_image(tets, prop, cam, 200, 200, 2)
    check(fa.GetSortName() == "vtkCircumsphereVisibilitySort",
          "Delaunay mesh: automatic sort is the circumsphere sort (%s)" % fa.GetSortReason())
    d = np.abs(sphere - topo).max()
    check(d <= 1e-6, "Delaunay mesh (%s): circumsphere image = topological image within 1e-6 (%.2e)"
          % ("perspective" if persp else "parallel", d))
    check(ft.GetNumberOfCycleBreaks() == 0, "Delaunay mesh: no cycles")

# Hex-derived mesh: not Delaunay, automatic choice is the topological sort.
bf, array = dataset("bluntfin")
bft = tetrahedralize(bf, array)
_, f = tetflow_image(bft, property_for(bft.GetPointData().GetScalars().GetRange(), diagonal(bft) / 10), 
                     view_camera(bft, 30, 20), 64, 64, 0)
check(f.GetSortName() == "vtkTopologicalVisibilitySort", "Blunt Fin: topological sort chosen (%s)" % f.GetSortReason())

# The sorts plug into VTK's own projected tetrahedra mapper.
for cls in (tetflow.vtkCircumsphereVisibilitySort, tetflow.vtkTopologicalVisibilitySort,
            tetflow.vtkCentroidVisibilitySort):
    mapper = vtk.vtkProjectedTetrahedraMapper()
    mapper.SetInputData(tets)
    mapper.SetVisibilitySort(cls())
    camera = view_camera(tets, 35, 25)
    img = render_volume(mapper, prop, camera, 128, 128)
    check(img.max() > 20, "vtkProjectedTetrahedraMapper renders with %s" % cls.__name__)
    sort = cls()
    sort.SetInput(tets)
    sort.SetCamera(camera)
    sort.SetMaxCellsReturned(1000)
    sort.InitTraversal()
    order = []
    while True:
        cells = sort.GetNextCells()
        if cells is None:
            break
        order.extend(cells.GetValue(k) for k in range(cells.GetNumberOfTuples()))
    check(len(order) == tets.GetNumberOfCells() and len(set(order)) == len(order),
          "%s returns every cell once" % cls.__name__)
    if cls is not tetflow.vtkCentroidVisibilitySort:
        # The order itself, against every interior face's relation.
        wrong, faces = order_violations(tets, camera.GetPosition(), order)
        check(faces > 1000 and wrong == 0, "%s: the order has every one of %d interior faces' two cells the right "
              "way round (%d wrong)" % (cls.__name__, faces, wrong))

# The topological sort's order on the hex-derived mesh, through the same
# interface, from three views.
sort = tetflow.vtkTopologicalVisibilitySort()
sort.SetInput(bft)
sort.SetMaxCellsReturned(bft.GetNumberOfCells())
for az, el in ((30, 20), (-110, -35), (200, 60)):
    camera = view_camera(bft, az, el)
    sort.SetCamera(camera)
    sort.InitTraversal()
    cells = sort.GetNextCells()
    order = [cells.GetValue(k) for k in range(cells.GetNumberOfTuples())]
    wrong, faces = order_violations(bft, camera.GetPosition(), order)
    check(len(order) == bft.GetNumberOfCells() and len(set(order)) == len(order) and faces > bft.GetNumberOfCells()
          and wrong == 0 and sort.GetNumberOfCycleBreaks() == 0,
          "Blunt Fin, view (%d, %d): the topological order has all %d interior faces' cells the right way round "
          "(%d wrong, %d cycle breaks)" % (az, el, faces, wrong, sort.GetNumberOfCycleBreaks()))
