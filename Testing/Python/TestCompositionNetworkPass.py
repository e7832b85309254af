"""vtkCompositionNetworkPass: a scene of opaque spheres inside the SPX volume
(the paper's Figure 9: surfaces and a volume), rendered with the pass for
1, 3 and 5 boards (surfaces dealt to the boards and depth-composited, the
volume through the boards), equals the ordinary render of the same scene
with vtkCompositionNetworkVolumeMapper within 1/255."""

import numpy as np
import vtk

import tetflow
from tetflow_testing import check, dataset, diagonal, property_for, render_volume, tetrahedralize, view_camera

grid, array = dataset("spx")
tets = tetrahedralize(grid, array)
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 8.0)
b = tets.GetBounds()
W = H = 300
cam = view_camera(tets, 30, 20)


def spheres():
    centre = np.array([(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2])
    d = diagonal(tets)
    actors = []
    for k, offset in enumerate(([0, 0, 0], [0.2, 0, 0], [0, 0.2, 0.1])):
        sphere = vtk.vtkSphereSource()
        sphere.SetCenter(*(centre + d * np.array(offset)))
        sphere.SetRadius(0.08 * d)
        sphere.SetThetaResolution(32)
        sphere.SetPhiResolution(32)
        sm = vtk.vtkPolyDataMapper()
        sm.SetInputConnection(sphere.GetOutputPort())
        actor = vtk.vtkActor()
        actor.SetMapper(sm)
        actor.GetProperty().SetColor([(1, 0.8, 0.2), (0.2, 1, 0.4), (0.9, 0.3, 0.9)][k])
        actors.append(actor)
    return actors


def scene(boards):
    mapper = tetflow.vtkCompositionNetworkVolumeMapper()
    mapper.SetInputData(tets)
    network = None
    if boards:
        network = tetflow.vtkCompositionNetworkPass()
        network.SetNumberOfBoards(boards)
    return render_volume(mapper, prop, cam, W, H, spheres(), (0.1, 0.1, 0.2), network)


ordinary = scene(0)
check((np.abs(ordinary.astype(int) - [26, 26, 51]).max(axis=2) > 30).mean() > 0.2, "the scene is not empty")
for boards in (1, 3, 5):
    d = np.abs(scene(boards).astype(int) - ordinary.astype(int)).max(axis=2)
    check(d.max() <= 1, "%d boards: the pass draws the ordinary image (max difference %d/255)" % (boards, d.max()))
