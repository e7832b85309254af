"""The ParaView plugin (issue 5): Examples/ParaViewRender.py runs under
pvbatch with the plugin TetFlow, serially and as `mpirun -np 2 pvbatch`
(each rank a board, the layers composited across ranks in view order), on
real data (SPX through the plugin's .off reader, Oxygen Post through
ParaView's own legacy reader), with ParaView's colour and opacity maps; its
image equals the VTK build's (vtkCompositionNetworkImageFilter with the
same transfer functions and camera) within 2e-6.  The other proxies
(TetGen, CGAL, partition, TetGen reader) run in pvbatch too
(ParaViewProxies.py), and the ParaView GUI renders TetFlowRender in its
view (ParaViewGUI.py)."""

import json
import os
import shutil
import subprocess
import sys
import tempfile

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow.io import read_dataset
from tetflow_testing import DATA, check

vtk.vtkLogger.SetStderrVerbosity(vtk.vtkLogger.VERBOSITY_OFF)
plugin = os.environ.get("TETFLOW_PARAVIEW_PLUGIN", "")
pvpython = os.environ.get("TETFLOW_PARAVIEW_PYTHON", "")
check(os.path.exists(plugin), "the plugin was built (%s)" % plugin)
check(os.path.isdir(os.path.join(pvpython, "paraview")), "ParaView's Python modules are unpacked (%s)" % pvpython)
example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Examples", "ParaViewRender.py")
env = dict(os.environ, PYTHONPATH=pvpython)
env.pop("PV_PLUGIN_PATH", None)


def vtk_image(path, view):
    data = read_dataset(path)
    data.GetPointData().SetActiveScalars(view["array"])
    ctf = vtk.vtkColorTransferFunction()
    for k in range(0, len(view["rgb"]), 4):
        ctf.AddRGBPoint(*view["rgb"][k:k + 4])
    otf = vtk.vtkPiecewiseFunction()
    for k in range(0, len(view["opacity"]), 2):
        otf.AddPoint(*view["opacity"][k:k + 2])
    f = tetflow.vtkCompositionNetworkImageFilter()
    f.SetInputData(data)
    f.SetInputArrayToProcess(0, 0, 0, vtk.vtkDataObject.FIELD_ASSOCIATION_POINTS, view["array"])
    f.SetColorTransferFunction(ctf)
    f.SetScalarOpacityFunction(otf)
    f.SetScalarOpacityUnitDistance(view["unit"])
    f.SetSize(*view["size"])
    f.SetCameraPosition(*view["position"])
    f.SetCameraFocalPoint(*view["focal"])
    f.SetCameraViewUp(*view["up"])
    f.Update()
    w, h = view["size"]
    return ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4)


cases = [("spx", os.path.join(DATA, "spx", "spx.off"), 1, 0),
         ("spx", os.path.join(DATA, "spx", "spx.off"), 2, 3),
         ("post", os.path.join(DATA, "vtkdata_small", "post.vtk"), 1, 0),
         ("post", os.path.join(DATA, "vtkdata_small", "post.vtk"), 2, 4)]
with tempfile.TemporaryDirectory() as tmp:
    # The meshing filters, the partition and the TetGen reader, in ParaView.
    proxies = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ParaViewProxies.py")
    p = subprocess.run(["pvbatch", "--force-offscreen-rendering", proxies, plugin, tmp], env=env,
                       capture_output=True, text=True, timeout=600)
    print(p.stdout.strip())
    check(p.returncode == 0, "the plugin's meshing, partition and reader proxies work in pvbatch (%s)"
          % p.stderr.strip()[-300:])
    # The ParaView GUI itself (paraview --script, under this test's X
    # display), with settings of its own (no welcome dialog to wait on).
    home = os.path.join(tmp, "home")
    os.makedirs(os.path.join(home, ".config", "ParaView"))
    with open(os.path.join(home, ".config", "ParaView", "ParaView5.11.0.ini"), "w") as f:
        f.write("[General]\nGeneralSettings.ShowWelcomeDialog=false\n")
    gui = os.path.join(os.path.dirname(os.path.abspath(__file__)), "ParaViewGUI.py")
    p = subprocess.run(["paraview", "--script=" + gui, "--exit"], capture_output=True, text=True, timeout=600,
                       env=dict(env, HOME=home, TETFLOW_GUI_OUT=tmp, TETFLOW_PARAVIEW_PLUGIN=plugin))
    print(p.stdout.strip())
    lines = p.stdout.splitlines()
    check(p.returncode == 0 and "done" in lines and not any(x.startswith("FAILED") for x in lines)
          and "Traceback" not in p.stdout + p.stderr,
          "the ParaView GUI loads the plugin and renders TetFlowRender in its view (%s)"
          % (p.stdout + p.stderr).strip()[-400:])
    if os.environ.get("TETFLOW_KEEP_GUI_SHOT"):
        shutil.copy(os.path.join(tmp, "gui.png"), os.environ["TETFLOW_KEEP_GUI_SHOT"])
    if os.path.exists(os.path.join(tmp, "gui.png")):
        r = vtk.vtkPNGReader()
        r.SetFileName(os.path.join(tmp, "gui.png"))
        r.Update()
        w, h, _ = r.GetOutput().GetDimensions()
        shot = ns.vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1)[..., :3]
        # (The default grey ramp, premultiplied: the ball's brighter half
        # reaches ~45 of 255.)
        middle = shot[h // 3:2 * h // 3, w // 3:2 * w // 3]
        lit = float((shot.max(axis=2) > 20).mean())
        check(middle.max() >= 30 and lit >= 0.01 and shot[:5, :5].max() <= 5,
              "the GUI's screenshot shows the ball over the black background (brightest %d in the middle third, "
              "%.1f %% of the pixels above 20, corner %d)" % (middle.max(), 100 * lit, shot[:5, :5].max()))
    # The installed wrapper (the set-up installs before it tests): the plugin
    # comes from PV_PLUGIN_PATH, no --plugin.
    out = os.path.join(tmp, "wrapper.png")
    p = subprocess.run(["tetflow-pvpython", example, os.path.join(DATA, "spx", "spx.off"), out, "--size", "64", "48"],
                       env=dict(os.environ), capture_output=True, text=True, timeout=600)
    check(p.returncode == 0 and os.path.exists(out), "tetflow-pvpython runs the example with the installed plugin (%s)"
          % (p.stdout + p.stderr).strip()[-300:])
    for label, path, ranks, topology in cases:
        out = os.path.join(tmp, "%s-%d.png" % (label, ranks))
        cmd = ["pvbatch", "--force-offscreen-rendering", example, path, out, "--plugin", plugin,
               "--save-raw", "--topology", str(topology), "--size", "240", "180"]
        if ranks > 1:
            cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "-np", str(ranks)] + cmd
        p = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=600)
        check(p.returncode == 0 and os.path.exists(out) and os.path.exists(out + ".npy"),
              "%s, %d rank(s): pvbatch ran the example (%s)" % (label, ranks, (p.stdout + p.stderr).strip()[-400:]))
        with open(out + ".json") as f:
            view = json.load(f)
        theirs = np.load(out + ".npy")
        ours = vtk_image(path, view)
        d = float(np.abs(theirs - ours).max())
        check(ours[..., 3].max() > 0.2, "%s: the VTK build's image is not empty" % label)
        # (Seen: 2.4e-7 with one rank, 2.8e-7 with two, whose boards composite
        # in another order of float additions.)
        check(d <= 2e-6, "%s, %d rank(s), topology %d: ParaView's image = the VTK build's within 2e-6 (%.2e)"
              % (label, ranks, topology, d))
