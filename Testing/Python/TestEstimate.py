"""tetflow estimate reproduces the paper's equations (1)-(3): 0.001 s a layer
at 1280x1024, 27 frames/s for 36 boards, 277,777 tets/s a board, about 10
million tets/s for 36 boards, 2.5 million for one 9-board chassis, the
sort-rate argument, and reports the paper's 3.60/3.64 inconsistency."""

import json
import subprocess
import sys

from tetflow_testing import check


def estimate(*args):
    p = subprocess.run([sys.executable, "-m", "tetflow.cli", "estimate"] + list(args), capture_output=True,
                       text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


rc, out, err = estimate("--preset", "pixelflow", "--boards", "36", "--size", "1280x1024", "--json")
check(rc == 0, "estimate runs (%s)" % err.strip())
e = json.loads(out)
for key in ("layer_transfer_s", "composite_fps", "tets_per_s_per_board", "tets_per_s"):
    check(key in e, "JSON has %s" % key)
check(round(e["layer_transfer_s"], 3) == 0.001, "eq. (1): %.6f s a layer, 0.001 s" % e["layer_transfer_s"])
check(int(e["composite_fps"]) == 27, "36 layers: %.2f frames/s, 27" % e["composite_fps"])
check(int(e["tets_per_s_per_board"]) == 277777, "eq. (2): %.1f tets/s a board" % e["tets_per_s_per_board"])
check(abs(e["tets_per_s"] / 1e7 - 1.0) < 0.01, "eq. (3): %.4g tets/s for 36 boards, about 10 million" % e["tets_per_s"])
check(abs(e["tets_per_s_per_chassis"] - 2.5e6) < 0.01e6, "one chassis: %.4g tets/s, 2.5 million" % e["tets_per_s_per_chassis"])
check(abs(e["triangles_per_tet_from_class_percentages"] - 3.60) < 1e-9 and e["triangles_per_tet_paper_text"] == 3.64,
      "class percentages give 3.60 triangles a tet, the text says 3.64")
check(any("3.64" in n and "3.60" in n for n in e["notes"]), "the inconsistency is in the output")
check(e["sort_cells_per_s_per_board"] == 328710.0 and e["sort_keeps_up"], "sort-rate argument: 328,710 cells/s > 277,777")

rc, out, err = estimate("--boards", "36", "--size", "1280x1024", "--triangles-per-tet", "3.64", "--json")
e = json.loads(out)
check(abs(e["tets_per_s"] - 9.89e6) < 0.01e6, "with the text's 3.64: %.4g tets/s, the paper's 9.9 million" % e["tets_per_s"])

rc, out, err = estimate("--boards", "36", "--size", "1280x1024", "--tets", "300000", "--json")
e = json.loads(out)
check(e["geometry_fps"] > 30 and e["bottleneck"] == "compositing",
      "300,000 tets: %.1f frames/s of geometry (the paper's 30), compositing-bound at %.1f" % (e["geometry_fps"], e["fps"]))

for args in (["--boards", "0"], ["--boards", "36", "--size", "0x0"], ["--preset", "nope", "--boards", "4"],
             ["--boards", "4", "--tets", "-3"], ["--boards", "4", "--triangles-per-tet", "0"]):
    rc, out, err = estimate(*args)
    check(rc == 2 and err.startswith("tetflow: error: ") and len(err.strip().splitlines()) == 1,
          "estimate %s: one-line error, exit 2" % " ".join(args))

# From a measured render: PixelFlow's frame for that dataset, view and partition.
import os
import tempfile
from tetflow_testing import DATA

with tempfile.TemporaryDirectory() as tmp:
    report = os.path.join(tmp, "r.json")
    p = subprocess.run([sys.executable, "-m", "tetflow.cli", "render", os.path.join(DATA, "spx", "spx.off"), "-o",
                        os.path.join(tmp, "r.png"), "--renderers", "4", "--size", "320x240", "--report", report],
                       capture_output=True, text=True, timeout=300)
    check(p.returncode == 0, "render with a report (%s)" % p.stderr.strip())
    r = json.load(open(report))
    rc, out, err = estimate("--from-report", report, "--json")
    check(rc == 0, "estimate --from-report runs (%s)" % err.strip())
    e = json.loads(out)
    check(e["boards"] == 4 and e["size"] == [320, 240] and e["board_tetrahedra"] == r["board_tetrahedra"],
          "the report's boards, size and per-board tetrahedra are used")
    slowest = max(r["board_tetrahedra"]) / (1e6 / r["triangles_per_tet"])
    check(abs(e["geometry_s"] - slowest) < 1e-12 and abs(e["fps"] - 1 / max(slowest, e["composite_s"])) < 1e-9,
          "frame = the slower of the busiest board (%.4f s) and compositing (%.5f s): %.1f frames/s"
          % (slowest, e["composite_s"], e["fps"]))
    rc, out, err = estimate("--from-report", os.path.join(tmp, "r.png"))
    check(rc == 2 and "not a tetflow render report" in err, "a file that is not a report: an error")
