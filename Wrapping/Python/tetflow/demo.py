"""The embedded default scene: generated here, no data files.

A curvilinear grid filling a half annulus (a duct around a body), split into
tetrahedra with conforming diagonals, carrying a flow-like density: a
potential flow around a cylinder with a bow shock (a steep tanh front) and a
vortex in the wake.  scale multiplies the resolution (cells grow as scale^3).
"""

import numpy as np
from vtkmodules.util import numpy_support
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkStructuredGrid


def make_demo(scale=1.0):
    nr, nt, nz = (max(3, int(round(n * scale))) for n in (16, 48, 14))
    r = np.linspace(1.0, 4.0, nr)
    t = np.linspace(0.0, np.pi, nt)
    z = np.linspace(-1.5, 1.5, nz)
    # Points clustered towards the body, as CFD grids are.
    r = 1.0 + 3.0 * ((r - 1.0) / 3.0) ** 1.6
    Z, T, R = np.meshgrid(z, t, r, indexing="ij")
    X = R * np.cos(T)
    Y = R * np.sin(T)
    # Potential flow past a cylinder of radius 1 (speed), a bow shock ahead
    # of it, and a vortex in the wake.
    speed = np.sqrt((1 - 1 / R**2) ** 2 * np.cos(T) ** 2 + (1 + 1 / R**2) ** 2 * np.sin(T) ** 2)
    shock = 0.5 * (1 + np.tanh(8.0 * (1.8 - np.hypot(X + 0.6, 0.8 * Y))))
    vortex = np.exp(-((X - 2.2) ** 2 + (Y - 1.2) ** 2) / 0.3 - Z**2 / 2.0)
    density = 1.0 + 0.6 * shock - 0.35 * speed + 0.8 * vortex + 0.1 * np.cos(3 * Z)
    pts = np.stack([X, Y, Z], axis=-1).reshape(-1, 3)
    grid = vtkStructuredGrid()
    grid.SetDimensions(nr, nt, nz)
    points = vtkPoints()
    points.SetData(numpy_support.numpy_to_vtk(np.ascontiguousarray(pts), deep=1))
    grid.SetPoints(points)
    arr = numpy_support.numpy_to_vtk(np.ascontiguousarray(density.ravel()).astype(np.float32), deep=1)
    arr.SetName("Density")
    grid.GetPointData().SetScalars(arr)
    return grid
