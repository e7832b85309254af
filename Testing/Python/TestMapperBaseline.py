"""vtkCompositionNetworkVolumeMapper as a drop-in vtkVolume mapper, VTK-style
baseline test: SPX with an opaque sphere inside it (rays stop at the depth
buffer, the volume is blended over the sphere).  The image is checked
against VTK's ray caster in the same scene (it honours the depth buffer
too) and against the committed baseline."""


import numpy as np
import vtk

import tetflow
from tetflow_testing import (BruteForceReference, check, check_against_ray_caster, check_baseline, dataset, diagonal,
                             property_for, raycast_mapper, render_volume, tetflow_image, tetrahedralize, view_camera)

W = H = 400

grid, array = dataset("spx")
tets = tetrahedralize(grid, array)
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 8.0)
b = tets.GetBounds()
cam = view_camera(tets, 30, 20)


def sphere_actor():
    sphere = vtk.vtkSphereSource()
    sphere.SetCenter((b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2)
    sphere.SetRadius(0.15 * diagonal(tets))
    sphere.SetThetaResolution(48)
    sphere.SetPhiResolution(48)
    sm = vtk.vtkPolyDataMapper()
    sm.SetInputConnection(sphere.GetOutputPort())
    actor = vtk.vtkActor()
    actor.SetMapper(sm)
    actor.GetProperty().SetColor(0.9, 0.9, 0.9)
    return actor


def scene(mapper, camera):
    return render_volume(mapper, prop, camera, W, H, [sphere_actor()])


mapper = tetflow.vtkCompositionNetworkVolumeMapper()
mapper.SetInputData(grid)   # any cells, scalars chosen like VTK's mappers
mapper.SetScalarModeToUsePointFieldData()
mapper.SelectScalarArray(array)
ours = scene(mapper, cam)
check(mapper.GetNumberOfFragments() > 0, "the mapper rendered %d fragments" % mapper.GetNumberOfFragments())

rc = raycast_mapper(tets)
theirs = scene(rc, cam)

# Where the sphere is, the rays of both mappers stop at the same depth.  The
# ray caster casts through pixel corners (half a pixel off), so compare away
# from the sphere's silhouette; OpenGL rounds where it truncates.
sphere = theirs.min(axis=2) > 100
inner = sphere.copy()
for axis in (0, 1):
    for shift in (-3, -2, -1, 1, 2, 3):
        inner &= np.roll(sphere, shift, axis=axis)
diff = np.abs(ours.astype(int) - theirs.astype(int)).max(axis=2)[inner]
print("over the sphere: %d pixels, max %d levels, mean %.2f, p99 %.1f, p90 %.1f" % (inner.sum(), diff.max(), diff.mean(), np.percentile(diff, 99), np.percentile(diff, 90)))
check(inner.sum() > 1000, "the opaque sphere is visible (%d pixels)" % inner.sum())
# The residual is the half-pixel offset of the ray caster's rays over the
# volume's detail (it cannot be compensated here without moving the sphere);
# a depth-handling error would show as tens of levels over whole regions.
check(diff.mean() <= 1.0, "volume over the opaque sphere = ray caster: mean difference %.2f <= 1 level" % diff.mean())
check(diff.max() <= 12, "volume over the opaque sphere = ray caster: no pixel off by more than 12 levels (%d)" % diff.max())

# Without the sphere, the mapper draws exactly the image filter's image.
rgba, _ = tetflow_image(tets, prop, cam, W, H)
alone = render_volume(mapper, prop, cam, W, H)
d = np.abs(alone.astype(int) - np.rint(rgba[..., :3] * 255).astype(int)).max()
check(d <= 1, "the mapper draws the image filter's image (max difference %d/255)" % d)
# And that image, everywhere, against the ray caster with the brute force
# deciding where they disagree (the accuracy contract; the view shifted half
# a pixel, as the ray caster casts).
check_against_ray_caster("spx", tets, prop, cam, W, H, BruteForceReference(tets, prop), np.random.default_rng(15))

check_baseline(ours, "MapperSPXSphere.png")

# The mapper renders through the same partition and network with R boards.
for boards in (4, 9):
    m = tetflow.vtkCompositionNetworkVolumeMapper()
    m.SetInputData(grid)
    m.SetScalarModeToUsePointFieldData()
    m.SelectScalarArray(array)
    m.SetNumberOfRenderers(boards)
    many = scene(m, cam)
    d = int(np.abs(many.astype(int) - ours.astype(int)).max())
    check(d <= 1, "the mapper with %d boards draws the one-board image (max difference %d/255)" % (boards, d))
