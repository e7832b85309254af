#!/usr/bin/python3
"""Reads the multi-part OpenEXR file of `tetflow render ... --layers OUT.exr`
back, composites the board layers again in the stored front-to-back order
and compares the result with the stored composite.

    /usr/bin/python3 Examples/ReadLayers.py layers.exr [sheet.png]

With a second argument, writes the layers and the composite side by side
(over black) to a PNG.  Exit status 0 if the two agree: to 1e-5 in float;
in half floats (--layers-half) to (R + 1) 2^-11 for R boards, since each of
the R layers and the composite is rounded to 11 bits (half an ulp, 2^-12,
of values up to 1) and the compositing weights are below 1.
"""
import sys

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

import tetflow

reader = tetflow.vtkMultiPartEXRReader()
reader.SetFileName(sys.argv[1])
if not reader.ReadInformation():
    sys.exit(2)
parts = {}
half = any(reader.GetPartHalfFloat(i) for i in range(reader.GetNumberOfParts()))
for i in range(reader.GetNumberOfParts()):
    image = vtk.vtkImageData()
    reader.GetPart(i, image)
    w, h, _ = image.GetDimensions()
    parts[reader.GetPartName(i)] = ns.vtk_to_numpy(image.GetPointData().GetScalars()).reshape(h, w, 4)
    print("%-10s %dx%d  alpha max %.3f  %s" % (reader.GetPartName(i), w, h, parts[reader.GetPartName(i)][..., 3].max(),
                                            reader.GetPartComment(i)))
composite = parts.pop("composite")
comment = reader.GetPartComment(reader.GetNumberOfParts() - 1)
order = [int(x) for x in comment.split(":")[1].split(",")]
acc = np.zeros_like(composite, dtype=np.float64)
for board in order:
    acc += (1.0 - acc[..., 3:4]) * parts["board %d" % board]
difference = float(np.abs(acc - composite).max())
bound = (len(order) + 1) * 2.0 ** -11 if half else 1e-5
print("composited again in the order %s: max difference %.2e (bound %.1e, %s floats)"
      % (order, difference, bound, "half" if half else "32-bit"))
if len(sys.argv) > 2:
    tiles = [parts["board %d" % r] for r in range(len(order))] + [composite]
    sheet = np.concatenate(tiles, axis=1)
    rgb = np.clip(np.rint(sheet[..., :3] * 255), 0, 255).astype(np.uint8)
    out = vtk.vtkImageData()
    out.SetDimensions(rgb.shape[1], rgb.shape[0], 1)
    out.GetPointData().SetScalars(ns.numpy_to_vtk(rgb.reshape(-1, 3), deep=1))
    writer = vtk.vtkPNGWriter()
    writer.SetFileName(sys.argv[2])
    writer.SetInputData(out)
    writer.Write()
sys.exit(0 if difference <= bound else 1)
