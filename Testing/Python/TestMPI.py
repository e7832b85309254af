"""Distributed rendering (issue 6): `mpirun -np N tetflow render --mpi`
with 1, 2, 3 and 4 ranks (each rank one board, the five network schedules
with real messages) gives the in-process `--renderers N` image within
1/255; the report has every rank's measured phases next to the simulator's
prediction; a failing rank (bad input on rank 0, or any rank failing)
makes every rank exit with a clear error within seconds, and leaves no
output."""

import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import vtk
from vtkmodules.util import numpy_support as ns

from tetflow_testing import DATA, check

MPIRUN = ["mpirun", "--allow-run-as-root", "--oversubscribe"]
TETFLOW = [sys.executable, "-m", "tetflow.cli"]
spx = os.path.join(DATA, "spx", "spx.off")


def png(path):
    r = vtk.vtkPNGReader()
    r.SetFileName(path)
    r.Update()
    w, h, _ = r.GetOutput().GetDimensions()
    return ns.vtk_to_numpy(r.GetOutput().GetPointData().GetScalars()).reshape(h, w, -1).astype(int)


with tempfile.TemporaryDirectory() as tmp:
    for ranks, topology in ((1, "sequential-send"), (2, "linear-chain"), (3, "binary-swap"), (4, "direct-send"),
                            (4, "binary-tree"), (3, "sequential-send")):
        out, report = os.path.join(tmp, "mpi.png"), os.path.join(tmp, "mpi.json")
        args = ["render", spx, "--size", "240x200", "--azimuth", "40", "--elevation", "25"]
        p = subprocess.run(MPIRUN + ["-np", str(ranks)] + TETFLOW + args + ["-o", out, "--mpi", "--report", report,
                                                                            "--topology", topology],
                           capture_output=True, text=True, timeout=300)
        check(p.returncode == 0 and os.path.exists(out), "%d rank(s), %s: the run succeeds (%s)"
              % (ranks, topology, p.stderr.strip()[-300:]))
        ref = os.path.join(tmp, "ref.png")
        q = subprocess.run(TETFLOW + args + ["-o", ref, "--renderers", str(ranks)], capture_output=True, text=True)
        check(q.returncode == 0, "in-process --renderers %d" % ranks)
        d = int(np.abs(png(out) - png(ref)).max())
        check(d <= 1, "%d rank(s), %s: the image = the in-process image within 1/255 (max %d)" % (ranks, topology, d))
        with open(report) as f:
            mpi = json.load(f)["mpi"]
        check(mpi["ranks"] == ranks and len(mpi["per_rank"]) == ranks, "report: every rank's row")
        if ranks > 1:
            rows = mpi["per_rank"]
            check(all(r["render_s"] > 0 and r["composite_s"] > 0 and r["tetrahedra"] > 0 for r in rows),
                  "report: measured render and network times on every rank")
            check(sum(r["bytes_sent"] for r in rows) > 0 and mpi["simulated"]["network_s"] > 0,
                  "report: measured network %.2f ms against the simulator's %.2f ms (bandwidth %.2g B/s, latency %.2g s)"
                  % (1e3 * mpi["measured_network_s"], 1e3 * mpi["simulated"]["network_s"],
                     mpi["simulated"]["link_bandwidth_bytes_per_s"], mpi["simulated"]["link_latency_s"]))
        os.unlink(out)

    # Faults: a missing input on rank 0; a rank failing on its own.
    for label, extra, env in (("missing input", ["render", os.path.join(tmp, "nothing.off")], {}),
                              ("rank 1 fails", ["render", spx], {"TETFLOW_FAIL_RANK": "1"}),
                              ("rank 2 fails", ["render", spx], {"TETFLOW_FAIL_RANK": "2"})):
        out = os.path.join(tmp, "fault.png")
        start = time.time()
        p = subprocess.run(MPIRUN + ["-np", "3"] + TETFLOW + extra + ["-o", out, "--mpi"], capture_output=True,
                           text=True, timeout=120, env=dict(os.environ, **env))
        took = time.time() - start
        check(p.returncode != 0 and "tetflow: error:" in p.stderr and "Traceback" not in p.stderr,
              "%s: every rank exits with a clear error (%s)" % (label, p.stderr.strip().splitlines()[0]))
        check(took < 30, "%s: within seconds (%.1f s)" % (label, took))
        check(not os.path.exists(out) and not any(n.startswith("fault.png") for n in os.listdir(tmp)),
              "%s: no output file" % label)
