"""Correctness beyond the ordinary view:

- a camera inside the mesh: tetrahedra that cross the near plane are clipped
  per pixel, not dropped (checked against the brute-force reference);
- every 3D cell type (hexahedra, wedges, pyramids, voxels) is split into
  tetrahedra that conform: every interior triangle is shared by exactly two
  tetrahedra, and the volume is preserved;
- cell scalars and vector arrays (by magnitude) render, and agree with the
  brute-force reference.
"""

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import (BruteForceReference, check, dataset, diagonal, pixel_rays, property_for, tetflow_image,
                             tetrahedralize)

# --- Camera inside Blunt Fin ------------------------------------------------
grid, array = dataset("bluntfin")
tets = tetrahedralize(grid, array)
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 10.0)
b = tets.GetBounds()
centre = np.array([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2])
cam = vtk.vtkCamera()
extent = np.array([b[1] - b[0], b[3] - b[2], b[5] - b[4]])
axis = int(np.argmax(extent))  # look along the longest side, from the centre
cam.SetFocalPoint(*(centre + np.eye(3)[axis]))
cam.SetPosition(*centre)
cam.SetViewUp(*np.eye(3)[(axis + 1) % 3])
cam.SetViewAngle(60)
cam.SetClippingRange(0.1 * extent[axis], 2.0 * diagonal(tets))
W = H = 160
f = tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(tets)
f.SetCamera(cam)
f.SetVolumeProperty(prop)
f.SetSize(W, H)
f.ResetClippingRangeOff()
f.Update()
rgba = ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(H, W, 4)
clipped = f.GetClassCount(0)
check(clipped > 100, "camera inside the mesh: %d tetrahedra cross the near plane" % clipped)
check((rgba[..., 3] > 0.01).mean() > 0.5, "camera inside the mesh: most of the image is covered")
brute = BruteForceReference(tets, prop)
ray = pixel_rays(cam, W, H)
rng = np.random.default_rng(11)
worst = 0.0
for j, i in rng.integers(0, W, size=(60, 2)):
    worst = max(worst, float(np.abs(brute.pixel(*ray(i, j)) - rgba[j, i]).max()))
check(worst <= 1e-4, "camera inside the mesh: brute force agrees within 1e-4 (%.2e)" % worst)

# --- Conforming split of every cell type ------------------------------------
def split(kind):
    if kind == vtk.VTK_VOXEL:
        image = vtk.vtkImageData()
        image.SetDimensions(5, 4, 4)
        append = vtk.vtkAppendFilter()  # an unstructured grid of voxels
        append.AddInputData(image)
        append.Update()
        g = append.GetOutput()
        check(g.GetCellType(0) == vtk.VTK_VOXEL, "voxel grid built")
    else:
        src = vtk.vtkCellTypeSource()
        src.SetCellType(kind)
        src.SetBlocksDimensions(4, 3, 3)
        src.Update()
        g = src.GetOutput()
    pts = ns.vtk_to_numpy(g.GetPoints().GetData()).astype(float)
    s = vtk.vtkFloatArray()
    s.SetName("s")
    for p in pts:
        s.InsertNextValue(float(p[0] + 2 * p[1] * p[1] - p[2]))
    g.GetPointData().SetScalars(s)
    return g


for kind, name in ((vtk.VTK_HEXAHEDRON, "hexahedra"), (vtk.VTK_WEDGE, "wedges"),
                   (vtk.VTK_PYRAMID, "pyramids"), (vtk.VTK_VOXEL, "voxels")):
    g = split(kind)
    t = tetrahedralize(g, "s")
    conn = ns.vtk_to_numpy(t.GetCells().GetConnectivityArray()).reshape(-1, 4)
    pts = ns.vtk_to_numpy(t.GetPoints().GetData()).astype(float)
    faces = {}
    for tet in conn:
        for k in range(4):
            key = tuple(sorted(np.delete(tet, k)))
            faces[key] = faces.get(key, 0) + 1
    over = sum(1 for v in faces.values() if v > 2)
    # Boundary triangles lie on the box; every other triangle must be shared.
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    def on_box(key):
        p = pts[list(key)]
        return any(np.allclose(p[:, d], lo[d]) or np.allclose(p[:, d], hi[d]) for d in range(3))
    cracks = sum(1 for key, v in faces.items() if v == 1 and not on_box(key))
    e = pts[conn[:, 1:]] - pts[conn[:, :1]]
    volumes = np.einsum("ni,ni->n", e[:, 0], np.cross(e[:, 1], e[:, 2])) / 6.0
    box = np.prod(hi - lo)
    check(over == 0 and cracks == 0, "%s: %d tetrahedra, conforming (no crack, no face used thrice)" % (name, len(conn)))
    check((volumes > 0).all() and abs(volumes.sum() - box) < 1e-9 * box,
          "%s: all positively oriented, volume preserved (%.12g of %.12g)" % (name, volumes.sum(), box))

# --- Cell scalars and vectors -----------------------------------------------
g = split(vtk.VTK_HEXAHEDRON)
cells = vtk.vtkFloatArray()
cells.SetName("c")
for c in range(g.GetNumberOfCells()):
    cells.InsertNextValue(float(c % 7) / 6.0)
g.GetCellData().AddArray(cells)
vec = vtk.vtkFloatArray()
vec.SetName("v")
vec.SetNumberOfComponents(3)
for i in range(g.GetNumberOfPoints()):
    x, y, z = g.GetPoint(i)
    vec.InsertNextTuple3(x, y, 2 * z)
g.GetPointData().AddArray(vec)
cam = vtk.vtkCamera()
ren = vtk.vtkRenderer()
ren.SetActiveCamera(cam)
ren.ResetCamera(g.GetBounds())
cam.Azimuth(35)
cam.Elevation(25)
for assoc, name in ((1, "c"), (0, "v")):
    pre = tetflow.vtkTetrahedralMeshPreprocessor()
    pre.SetInputData(g)
    pre.SetInputArrayToProcess(0, 0, 0, assoc, name)
    pre.Update()
    t = pre.GetOutput()
    arr = t.GetCellData().GetScalars() if pre.GetCellScalars() else t.GetPointData().GetScalars()
    check(pre.GetCellScalars() == (assoc == 1), "array %s: %s scalars" % (name, "cell" if assoc else "point"))
    if name == "v":
        x, y, z = g.GetPoint(5)
        check(abs(arr.GetValue(5) - (x * x + y * y + 4 * z * z) ** 0.5) < 1e-5, "vectors render by magnitude")
    p = property_for(arr.GetRange(), diagonal(t) / 3.0)
    c2 = vtk.vtkCamera()
    c2.DeepCopy(cam)
    c2.SetClippingRange(0.1, cam.GetDistance() + 2 * diagonal(t))
    img, f = tetflow_image(t, p, c2, 96, 96, reset_clipping=False)
    check(img[..., 3].max() > 0.05, "the %s field renders" % name)
    brute = BruteForceReference(t, p)  # (cell scalars: constant over each cell)
    ray = pixel_rays(c2, 96, 96)
    worst = max(float(np.abs(brute.pixel(*ray(i, j)) - img[j, i]).max()) for j in range(4, 96, 9) for i in range(4, 96, 9))
    check(worst <= 1e-4, "%s field: brute force agrees within 1e-4 (%.2e)"
          % ("cell" if assoc == 1 else "vector magnitude", worst))
