#!/usr/bin/python3
"""Partition invariance on views the tests do not contain: random views
(perspective or parallel, sometimes exactly along an axis), random board
counts 2..64, kd-tree or slabs, random topology, on the shared datasets;
each image must equal the one-board image within 1/255.  The seed defaults
to the clock and is printed.

    /usr/bin/python3 Examples/CheckInvariance.py [--seed N] [--cases N]
"""
import argparse
import os
import sys
import time

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "Testing", "Python"))
import tetflow  # noqa: E402
from tetflow_testing import (dataset, diagonal, property_for, tetflow_image, tetrahedralize,  # noqa: E402
                             view_camera)

parser = argparse.ArgumentParser()
parser.add_argument("--seed", type=int, default=int(time.time()))
parser.add_argument("--cases", type=int, default=8)
parser.add_argument("--datasets", default="spx,bluntfin,comb,post,ironprot")
args = parser.parse_args()
rng = np.random.default_rng(args.seed)
print("seed", args.seed)
meshes, failures, W, H = {}, 0, 256, 256
for case in range(args.cases):
    name = rng.choice(args.datasets.split(","))
    if name not in meshes:
        meshes[name] = tetrahedralize(*dataset(name))
    tets = meshes[name]
    prop = property_for(tets.GetPointData().GetScalars().GetRange(), diagonal(tets) / float(rng.uniform(3, 30)))
    parallel = bool(rng.random() < 0.4)
    az, el = (float(rng.choice([0, 90, 180, -90])), 0.0) if rng.random() < 0.3 else \
        (float(rng.uniform(-180, 180)), float(rng.uniform(-80, 80)))
    cam = view_camera(tets, az, el, float(rng.uniform(0.8, 2.0)), parallel)
    boards, method, topology = int(rng.integers(2, 65)), int(rng.integers(0, 2)), int(rng.integers(0, 5))
    images = [tetflow_image(tets, prop, cam, W, H, boards=R, partition=method, topology=topology)[0]
              for R in (1, boards)]
    d = float(np.abs(images[0] - images[1]).max())
    ok = d <= 1.0 / 255
    failures += not ok
    print("%-8s az %7.1f el %6.1f %s R=%2d %-7s %-15s max difference %.1e  %s" % (
        name, az, el, "parallel   " if parallel else "perspective", boards, ("kd-tree", "slabs")[method],
        tetflow.vtkCompositionNetworkSimulator.GetTopologyName(topology), d, "ok" if ok else "FAILED"))
sys.exit(1 if failures else 0)
