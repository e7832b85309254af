"""tetflow estimate: the paper's PixelFlow performance model (Section 5).

Equation (1): a layer of W x H pixels at 5 bytes a pixel (6.25 MiB at
1280x1024) crosses the composition network, of which a sequential send to
one shader board uses half, 5.96 GiB/s: 0.001 s.  All R layers: R times
that, 27 frames/s for 36 boards.  Equation (2): a renderer sustains 2
million triangles/s, halved for alpha compositing, so 1 million / T
tetrahedra/s, T triangles a tetrahedron.  Equation (3): R times that.

The paper's own arithmetic is not consistent: its class percentages (34 %
class 1 with 3 triangles, 64 % class 2 with 4, 1 % class 3 with 2, 0 % class
4 with 1) give 3.60 triangles a tetrahedron; its text says 3.64; its
equation (2) (277,777 = 10^6 / 3.6) uses 3.60, and its equation (3) (9.9
million = 36 * 10^6 / 3.64) uses 3.64.  The estimate uses 3.60 unless
--triangles-per-tet says otherwise, and reports both.
"""

import json
import math
import sys

from .io import TetFlowError, check_json_file

PIXELFLOW = {
    "bytes_per_pixel": 5.0,                  # 6.25 MiB for 1280x1024 (eq. 1)
    "link_bytes_per_s": 5.96 * 2 ** 30,      # half of the 2 x 5.96 GB/s network (one receiver)
    "triangles_per_s_per_board": 2.0e6,      # Eyles et al. (1997)
    "alpha_compositing_slowdown": 2.0,
    "class_percent": {1: 34.0, 2: 64.0, 3: 1.0, 4: 0.0},
    "triangles_of_class": {1: 3, 2: 4, 3: 2, 4: 1},
    "paper_triangles_per_tet": 3.64,
    "sort_cells_per_s_workstation": 109570.0,  # quicksort, PA-RISC 7200, 70,125 cells
    "sort_speedup_dual_pa8000": 3.0,
    "boards_per_chassis": 9,
}


# The estimate's bounds: boards, pixels a side (TetFlow's images), tetrahedra.
MAX_BOARDS, MAX_SIDE, MAX_TETS = 100000, 32767, 10 ** 15


def pixelflow_estimate(boards, width, height, tets=None, triangles_per_tet=None, p=PIXELFLOW):
    if boards < 1 or boards > MAX_BOARDS:
        raise TetFlowError("--boards must be between 1 and %d, not %d" % (MAX_BOARDS, boards))
    if not (1 <= width <= MAX_SIDE and 1 <= height <= MAX_SIDE):
        raise TetFlowError("the image must be 1 to %d pixels a side, not %dx%d" % (MAX_SIDE, width, height))
    if tets is not None and tets > MAX_TETS:
        raise TetFlowError("--tets must be at most %g, not %d" % (MAX_TETS, tets))
    from_classes = sum(p["class_percent"][c] * p["triangles_of_class"][c] for c in range(1, 5)) / 100.0
    t = triangles_per_tet if triangles_per_tet is not None else from_classes
    # (Outside these a rate overflows to inf, which JSON cannot hold.)
    if not (1e-6 <= t <= 1e6):
        raise TetFlowError("--triangles-per-tet must be between 1e-06 and 1e+06, not %s" % t)
    layer = width * height * p["bytes_per_pixel"] / p["link_bytes_per_s"]
    composite = boards * layer
    per_board = p["triangles_per_s_per_board"] / p["alpha_compositing_slowdown"] / t
    total = per_board * boards
    sort_rate = p["sort_cells_per_s_workstation"] * p["sort_speedup_dual_pa8000"]
    out = {
        "preset": "pixelflow",
        "boards": boards,
        "size": [width, height],
        "layer_bytes": width * height * p["bytes_per_pixel"],
        "layer_transfer_s": layer,
        "composite_s": composite,
        "composite_fps": 1.0 / composite,
        "triangles_per_tet": t,
        "triangles_per_tet_from_class_percentages": from_classes,
        "triangles_per_tet_paper_text": p["paper_triangles_per_tet"],
        "tets_per_s_per_board": per_board,
        "tets_per_s": total,
        "tets_per_s_per_chassis": per_board * p["boards_per_chassis"],
        "sort_cells_per_s_per_board": sort_rate,
        "sort_keeps_up": sort_rate >= per_board,
        "notes": [
            "the paper's class percentages give %.2f triangles a tetrahedron; its text says %.2f; its "
            "equation (2) uses 3.60 (277,777 tets/s) and its equation (3) 3.64 (9.9 million)"
            % (from_classes, p["paper_triangles_per_tet"]),
        ],
    }
    if tets is not None:
        if tets < 1:
            raise TetFlowError("--tets must be positive, not %d" % tets)
        geometry = total / tets
        out.update({"tets": tets, "geometry_fps": geometry, "fps": min(geometry, out["composite_fps"]),
                    "bottleneck": "geometry" if geometry < out["composite_fps"] else "compositing"})
    return out


def from_report(path, triangles_per_tet=None, p=PIXELFLOW):
    """PixelFlow's frame for a measured render: each board renders the
    tetrahedra TetFlow's board rendered, at the preset's rate, with the
    report's own triangles per tetrahedron (its class histogram); the
    frame takes the slowest board or the compositing, whichever is longer
    (they overlap, the paper's Section 4)."""
    try:
        check_json_file(path)
        with open(path) as f:
            report = json.load(f)
        if not isinstance(report, dict):
            raise ValueError("not a JSON object")
        tets = report["board_tetrahedra"]
        size = report["size"]
        t = triangles_per_tet if triangles_per_tet is not None else report["triangles_per_tet"]
        # (Exact types: a report is written by tetflow render, and "64"
        # or 1.5 pixels would be a different file.)
        if not (isinstance(tets, list) and tets and all(type(x) is int and x >= 0 for x in tets) and sum(tets) > 0):
            raise ValueError("board_tetrahedra must be a non-empty list of counts, not all zero")
        if not (isinstance(size, list) and len(size) == 2 and all(type(x) is int and x > 0 for x in size)):
            raise ValueError("size must be two positive integers")
        if len(tets) > MAX_BOARDS or max(tets) > MAX_TETS or max(size) > MAX_SIDE:
            raise ValueError("at most %d boards of %g tetrahedra and %d pixels a side" % (MAX_BOARDS, MAX_TETS, MAX_SIDE))
        if isinstance(t, bool) or not isinstance(t, (int, float)) or not math.isfinite(t) or t <= 0:
            raise ValueError("triangles_per_tet must be a positive number")
        width, height = size
    except (OSError, ValueError, KeyError, TypeError, RecursionError) as e:
        raise TetFlowError("%s: not a tetflow render report (%s)" % (path, e))
    est = pixelflow_estimate(len(tets), width, height, None, t, p)
    slowest = max(tets) / est["tets_per_s_per_board"]
    est.update({"from_report": path, "board_tetrahedra": tets, "geometry_s": slowest,
                "fps": 1.0 / max(slowest, est["composite_s"]),
                "bottleneck": "geometry" if slowest > est["composite_s"] else "compositing",
                "load_balance": max(tets) / (sum(tets) / len(tets))})
    return est


def cmd_estimate(args):
    if args.preset != "pixelflow":
        raise TetFlowError("unknown preset '%s' (available: pixelflow)" % args.preset)
    if args.from_report:
        # (The report holds the boards, their tetrahedra and the image size.)
        given = [name for name, v in (("--boards", args.boards), ("--size", args.size), ("--tets", args.tets))
                 if v is not None]
        if given:
            raise TetFlowError("--from-report takes the boards, tetrahedra and size from the report: "
                               "drop %s" % ", ".join(given))
        est = from_report(args.from_report, args.triangles_per_tet)
    elif args.boards is None:
        raise TetFlowError("estimate needs --boards N (or --from-report FILE)")
    else:
        w, h = args.size or (1280, 1024)
        est = pixelflow_estimate(args.boards, w, h, args.tets, args.triangles_per_tet)
    if args.json:
        json.dump(est, sys.stdout, indent=2, sort_keys=True)
        sys.stdout.write("\n")
    else:
        print("PixelFlow, %d boards, %dx%d:" % (est["boards"], est["size"][0], est["size"][1]))
        print("  layer transfer  %.6f s (%.2f MiB)" % (est["layer_transfer_s"], est["layer_bytes"] / 2 ** 20))
        print("  compositing     %.4f s a frame, %.1f frames/s" % (est["composite_s"], est["composite_fps"]))
        print("  rendering       %.0f tets/s a board, %.3g tets/s in all (%.2f triangles a tet)" % (
            est["tets_per_s_per_board"], est["tets_per_s"], est["triangles_per_tet"]))
        if "board_tetrahedra" in est:
            print("  measured boards: %d tets on the busiest (load balance %.2f): %.1f frames/s (%s bound)"
                  % (max(est["board_tetrahedra"]), est["load_balance"], est["fps"], est["bottleneck"]))
        elif "fps" in est:
            print("  %d tets: %.1f frames/s (%s bound)" % (est["tets"], est["fps"], est["bottleneck"]))
        for n in est["notes"]:
            print("  note:", n)
    return 0
