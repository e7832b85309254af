"""TetFlow inside ParaView: the plugin's render filter from pvpython or pvbatch.

    tetflow-pvpython Examples/ParaViewRender.py ../shared/data/spx/spx.off out.png
    mpirun -np 2 tetflow-pvbatch Examples/ParaViewRender.py ../shared/data/vtkdata_small/post.vtk out.png
    pvbatch Examples/ParaViewRender.py IN OUT.png --plugin .../TetFlow.so   (PYTHONPATH: ParaView's modules)

Reads the file (.off with the plugin's reader, anything else with ParaView's
own readers), colours it with ParaView's colour and opacity maps of its first
point array, renders it with TetFlowRender (in parallel each rank is one
board; the image is on rank 0) and writes the PNG.  --topology picks the
composition network; --save-raw also writes the float RGBA as .npy and the
view as .json (the tests compare those with the VTK build's image).
"""
import argparse
import json
import os

import numpy as np
from paraview import servermanager
from paraview.simple import GetColorTransferFunction, GetOpacityTransferFunction, LoadPlugin, OpenDataFile
from vtkmodules.util import numpy_support

parser = argparse.ArgumentParser()
parser.add_argument("input")
parser.add_argument("output")
parser.add_argument("--plugin", default=os.environ.get("TETFLOW_PARAVIEW_PLUGIN"),
                    help="TetFlow.so (default: $TETFLOW_PARAVIEW_PLUGIN, or already loaded from PV_PLUGIN_PATH)")
parser.add_argument("--topology", type=int, default=0, choices=range(5),
                    help="0 sequential send, 1 linear chain, 2 binary tree, 3 binary swap, 4 direct send")
parser.add_argument("--size", type=int, nargs=2, default=[400, 300])
parser.add_argument("--save-raw", action="store_true")
args = parser.parse_args()

import paraview.simple as pvs
if not hasattr(pvs, "TetFlowRender"):
    if not args.plugin:
        raise SystemExit("ParaViewRender.py: the TetFlow plugin is not loaded: pass --plugin or use tetflow-pvpython")
    LoadPlugin(args.plugin, remote=False, ns=vars(pvs))

if args.input.endswith(".off"):
    reader = pvs.TetFlowOFFReader(FileName=args.input)
else:
    reader = OpenDataFile(args.input)
reader.UpdatePipeline()
info = reader.GetDataInformation()
name = reader.PointData.keys()[0]
lo, hi = reader.PointData[name].GetRange()
b = info.GetBounds()
center = [(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2]
extent = max(b[1] - b[0], b[3] - b[2], b[5] - b[4])
view = {"array": name, "size": list(args.size), "up": [0.0, 0.0, 1.0], "focal": center,
        "position": [center[0] + 1.6 * extent, center[1] + 1.1 * extent, center[2] + 0.9 * extent],
        "rgb": [lo, 0.1, 0.2, 0.9, (lo + hi) / 2, 0.3, 0.9, 0.2, hi, 0.9, 0.1, 0.1],
        "opacity": [lo, 0.0, (lo + hi) / 2, 0.3, hi, 1.0], "unit": extent / 10.0}

lut = GetColorTransferFunction(name)
lut.ColorSpace = "RGB"
lut.Discretize = 0
lut.RGBPoints = view["rgb"]
pwf = GetOpacityTransferFunction(name)
pwf.Points = [v for k in range(0, len(view["opacity"]), 2) for v in (view["opacity"][k], view["opacity"][k + 1], 0.5, 0.0)]

render = pvs.TetFlowRender(Input=reader)
render.Scalars = ["POINTS", name]
render.ColorTransferFunction = lut
render.ScalarOpacityFunction = pwf
render.ScalarOpacityUnitDistance = view["unit"]
render.Size = view["size"]
render.CameraPosition = view["position"]
render.CameraFocalPoint = view["focal"]
render.CameraViewUp = view["up"]
render.FitCamera = 0  # (the view above, exactly: the tests compare it with VTK's)
render.Topology = args.topology
render.UpdatePipeline()

image = servermanager.Fetch(render, 0)  # rank 0's output: the composite
rgba = numpy_support.vtk_to_numpy(image.GetPointData().GetArray("RGBA")).reshape(args.size[1], args.size[0], 4)
# Over a black background, 8 bits, as the tetflow command writes it.
rgb = np.clip(np.rint(rgba[..., :3] * 255), 0, 255).astype(np.uint8)
from vtkmodules.vtkIOImage import vtkPNGWriter
from vtkmodules.vtkCommonDataModel import vtkImageData
out = vtkImageData()
out.SetDimensions(args.size[0], args.size[1], 1)
out.GetPointData().SetScalars(numpy_support.numpy_to_vtk(rgb.reshape(-1, 3), deep=1))
tmp = args.output + ".part"
writer = vtkPNGWriter()
writer.SetFileName(tmp)
writer.SetInputData(out)
writer.Write()
os.replace(tmp, args.output)
if args.save_raw:
    np.save(args.output + ".npy", rgba)
    with open(args.output + ".json", "w") as f:
        json.dump(view, f)
print("wrote %s (%s, %d x %d)" % (args.output, name, args.size[0], args.size[1]))
