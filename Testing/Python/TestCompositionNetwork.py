"""The composition network: every topology (sequential send, linear chain,
binary tree, binary swap, direct send) composites the boards' layers into
the same image as the ordered composite, for R = 2, 3, 5, 8, 16 (powers of
two and not), and its timing model behaves as the paper's arithmetic says:
a sequential send of R layers of 1280x1024 at 5 bytes a pixel over
5.96 GiB/s takes R * 0.001 s."""

import json

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow
from tetflow_testing import check, dataset, diagonal, property_for, tetrahedralize, view_camera

tets = tetrahedralize(*dataset("spx"))
prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / 10.0)
W, H = 320, 256
cam = view_camera(tets, 40, 30)
reference = {}
for R in (2, 3, 5, 8, 16):
    f = tetflow.vtkCompositionNetworkImageFilter()
    f.SetInputData(tets)
    f.SetCamera(cam)
    f.SetVolumeProperty(prop)
    f.SetSize(W, H)
    f.SetNumberOfRenderers(R)
    # The ordered composite, from the layers themselves.
    f.Update()
    layers = []
    for r in range(R):
        image = vtk.vtkImageData()
        f.GetLayer(r, image)
        layers.append(ns.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(H, W, 4).astype(float))
    acc = np.zeros((H, W, 4))
    for i in range(R):
        acc += (1 - acc[..., 3:4]) * layers[f.GetBoardOrder(i)]
    net = f.GetNetwork()
    for topology in range(5):
        net.SetTopology(topology)
        f.Update()
        img = ns.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(H, W, 4)
        d = float(np.abs(img - acc).max())
        name = net.GetTopologyName(topology)
        check(d <= 1e-6, "R=%d %s: the ordered composite (max difference %.1e)" % (R, name, d))
        timeline = json.loads(net.GetTimelineJSON())
        check(len(timeline["boards"]) == R and abs(timeline["frame_s"] - net.GetFrameTime()) <= 1e-8 * net.GetFrameTime()
              and net.GetFrameTime() > 0,
              "R=%d %s: a timeline for every board, frame %.3g s, %d messages" % (R, name, net.GetFrameTime(),
                                                                               net.GetNumberOfMessages()))

# The paper's arithmetic: the shader board receives R - 1 whole layers of
# 1280x1024 at 5 bytes a pixel over 5.96 GiB/s, 0.001 s each (eq. 1).
R = 3
f = tetflow.vtkCompositionNetworkImageFilter()
f.SetInputData(tets)
f.SetCamera(cam)
f.SetVolumeProperty(prop)
f.SetSize(1280, 1024)
f.SetNumberOfRenderers(R)
net = f.GetNetwork()
check(net.GetRegionSize() == (64, 128) and abs(net.GetLinkBandwidth() - 5.96 * 2 ** 30) < 1,
      "defaults: PixelFlow's 64x128 regions, 5.96 GiB/s, %g bytes a pixel" % net.GetBytesPerPixel())
net.SetTopology(net.SEQUENTIAL_SEND)
f.Update()
timeline = json.loads(net.GetTimelineJSON())
received = sum(e["end"] - e["start"] for e in timeline["boards"][0] if e["kind"] == "receive")
layer = 1280 * 1024 * 5 / (5.96 * 2 ** 30)
check(abs(layer - 0.001024) < 1e-6 and abs(received - (R - 1) * layer) < 1e-9,
      "sequential send: the shader receives %d layers in %.6f s (%.6f s each)" % (R - 1, received, layer))

# PixelFlow's render rate as the timeline's start: 10^6 triangles/s a board.
f.SetNetworkTiming(f.TIMING_PIXELFLOW)
f.SetSize(320, 256)
f.Update()
timeline = json.loads(net.GetTimelineJSON())
renders = [next(e for e in board if e["kind"] == "render") for board in timeline["boards"]]
triangles = sum(round(r["end"] * 1e6) for r in renders)
check(abs(triangles - f.GetNumberOfTriangles()) <= R and all(r["start"] == 0 for r in renders),
      "PixelFlow timing: the boards render %d triangles at 10^6 a second (%d counted)" % (triangles, f.GetNumberOfTriangles()))

# A network the model cannot time (a NaN or infinite bandwidth, a negative
# latency) is refused: an error, and no timeline left from the frame before
# (which would pass for this frame's).
for setting, value in (("SetLinkBandwidth", float("nan")), ("SetLinkBandwidth", float("inf")),
                       ("SetCompositeRate", float("nan")), ("SetLinkLatency", -1.0),
                       ("SetBytesPerPixel", float("nan"))):
    f2 = tetflow.vtkCompositionNetworkImageFilter()
    f2.SetInputData(tets)
    f2.SetCamera(cam)
    f2.SetVolumeProperty(prop)
    f2.SetSize(64, 64)
    f2.SetNumberOfRenderers(2)
    f2.Update()
    net2 = f2.GetNetwork()
    before = net2.GetNumberOfMessages()
    getattr(net2, setting)(value)
    f2.Modified()
    errors = []
    f2.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
    net2.AddObserver("ErrorEvent", lambda obj, event: errors.append(event))
    f2.Update()
    timeline = json.loads(net2.GetTimelineJSON())
    check(before > 0 and errors and net2.GetNumberOfMessages() == 0 and net2.GetFrameTime() == 0
          and timeline["boards"] == [] and timeline["messages"] == 0,
          "%s(%s): an error, no timeline of the frame before" % (setting, value))
