"""The tetflow command: render, bench.

Errors are one line on stderr, 'tetflow: error: ...', with exit status 2.
"""

import argparse
import json
import math
import os
import stat
import sys
import time

from .io import OutputFiles, TetFlowError, _ErrorCatcher, available_memory, check_outputs, quiet_stderr, read_dataset, run

MAX_SIDE = 16384
TOPOLOGIES = ["sequential-send", "linear-chain", "binary-tree", "binary-swap", "direct-send"]


class _Parser(argparse.ArgumentParser):
    def error(self, message):
        raise TetFlowError(message)


class Progress:
    """A progress bar on stderr when it is a terminal; silent otherwise."""

    def __init__(self, enabled):
        self.enabled = enabled
        self.label = ""

    def watch(self, algorithm, label):
        if not self.enabled:
            return
        from vtkmodules.vtkCommonCore import vtkCommand

        done = [False]

        def show(obj, event):
            p = obj.GetProgress()
            if done[0]:
                return
            bar = "#" * int(p * 30)
            sys.stderr.write("\r%-12s [%-30s] %3d%%" % (label, bar, int(p * 100)))
            if p >= 1.0:
                sys.stderr.write("\n")
                done[0] = True
            sys.stderr.flush()
        algorithm.AddObserver(vtkCommand.ProgressEvent, show)


def parse_size(text):
    try:
        w, h = text.lower().split("x")
        w, h = int(w), int(h)
    except ValueError:
        raise TetFlowError("--size takes WxH with positive integers, not '%s'" % text)
    if w <= 0 or h <= 0:
        raise TetFlowError("--size must be positive, not %s" % text)
    if w > MAX_SIDE or h > MAX_SIDE:
        raise TetFlowError("--size %s is too large (at most %dx%d)" % (text, MAX_SIDE, MAX_SIDE))
    # About 48 bytes a pixel while rendering: refuse what would not fit.
    need = w * h * 48
    avail = available_memory()
    if avail and need > 0.8 * avail:
        raise TetFlowError("--size %s needs about %.1f GB, more than this machine has free" % (text, need / 1e9))
    return w, h


def finite(name):
    def conv(text):
        try:
            v = float(text)
        except ValueError:
            raise argparse.ArgumentTypeError("%s takes a number, not '%s'" % (name, text))
        if not math.isfinite(v):
            raise argparse.ArgumentTypeError("%s must be finite" % name)
        return v
    return conv


# Camera and opacity unless the command line says otherwise.
GENERIC_VIEW = {"azimuth": 30.0, "elevation": 20.0, "zoom": 1.0, "opacity": None}


def load_input(args, progress):
    if args.input == "demo":
        if args.q is not None:
            raise TetFlowError("--q names a PLOT3D solution file; the demo scene takes none")
        from .demo import MAX_SCALE, MIN_SCALE, make_demo
        if not MIN_SCALE <= args.demo_scale <= MAX_SCALE:
            raise TetFlowError("--demo-scale must be between %g and %g, not %g" % (MIN_SCALE, MAX_SCALE, args.demo_scale))
        return make_demo(args.demo_scale, watch=lambda mesher: progress.watch(mesher, "meshing"))
    return read_dataset(args.input, q=args.q, progress=progress, isolated=True)


def select_array(data, name):
    """(association, name) of the array to render; by name, or the first one."""
    from vtkmodules.vtkCommonDataModel import vtkDataObject
    pd, cd = data.GetPointData(), data.GetCellData()
    if name:
        if pd.GetArray(name):
            return vtkDataObject.FIELD_ASSOCIATION_POINTS, name
        if cd.GetArray(name):
            return vtkDataObject.FIELD_ASSOCIATION_CELLS, name
        names = [pd.GetArrayName(i) for i in range(pd.GetNumberOfArrays())] + \
                [cd.GetArrayName(i) for i in range(cd.GetNumberOfArrays())]
        raise TetFlowError("no point or cell array named '%s' (arrays: %s)"
                           % (name, ", ".join(n for n in names if n) or "none"))
    for attrs, assoc in ((pd, vtkDataObject.FIELD_ASSOCIATION_POINTS), (cd, vtkDataObject.FIELD_ASSOCIATION_CELLS)):
        if attrs.GetScalars() and attrs.GetScalars().GetName():
            return assoc, attrs.GetScalars().GetName()
        for i in range(attrs.GetNumberOfArrays()):
            if attrs.GetArray(i) is not None and attrs.GetArrayName(i):
                return assoc, attrs.GetArrayName(i)
    raise TetFlowError("the input has no point or cell array to render")


def prepare(args, progress):
    """Reads, preprocesses and sets up the image filter for args."""
    data, pre, tets, scene = load_scene(args, progress)
    f, prop, cam = make_filter(args, tets, scene)
    return data, pre, tets, f, prop, cam


def preprocess(data, array, what, progress=None):
    """Step I on data's array (by name, or the first one): (the
    preprocessor, its tetrahedra, the array's association); an error if
    nothing is left to render."""
    import tetflow
    assoc, name = select_array(data, array)
    pre = tetflow.vtkTetrahedralMeshPreprocessor()
    pre.SetInputData(data)
    pre.SetInputArrayToProcess(0, 0, 0, assoc, name)
    if progress:
        progress.watch(pre, "preparing")
    run(pre, "%s: preprocessing" % what)
    tets = pre.GetOutput()
    if tets.GetNumberOfCells() == 0:
        raise TetFlowError("%s: nothing to render: %d cells, %d degenerate, %d with NaN or infinite scalars, "
                           "%d with non-finite coordinates"
                           % (what, pre.GetNumberOfInputCells(), pre.GetNumberOfDegenerateTetrahedra(),
                              pre.GetNumberOfNaNTetrahedra(), pre.GetNumberOfNonFiniteTetrahedra()))
    return pre, tets, assoc


def load_scene(args, progress):
    """The input's tetrahedra (step I) and what the filter is set up from:
    the array's association, the scalar range and the bounds."""
    data = load_input(args, progress)
    pre, tets, assoc = preprocess(data, args.array, args.input, progress)
    arr = tets.GetCellData().GetScalars() if pre.GetCellScalars() else tets.GetPointData().GetScalars()
    scene = {"association": 1 if pre.GetCellScalars() else int(assoc), "range": list(arr.GetRange()),
             "bounds": list(tets.GetBounds())}
    return data, pre, tets, scene


def make_filter(args, tets, scene, cls=None):
    """The image filter for args on tets, its property and camera (all made
    from `scene` alone, so that every MPI rank builds the same ones)."""
    import tetflow
    from .scene import UNIT_FRACTION, diagonal, make_camera, make_property
    rng, b = scene["range"], scene["bounds"]
    # The demo has its own look (a tent opacity about the free stream);
    # anything given on the command line wins.
    view = dict(GENERIC_VIEW, unit_fraction=UNIT_FRACTION)
    if args.input == "demo":
        from .demo import DEMO_VIEW, demo_opacity
        view = dict(DEMO_VIEW, opacity=demo_opacity(rng))
    for key in ("azimuth", "elevation", "zoom", "opacity"):
        if getattr(args, key) is not None:
            view[key] = getattr(args, key)
    unit = args.unit_distance if args.unit_distance is not None else diagonal(b) * view["unit_fraction"]
    prop = make_property(rng, args.colormap, view["opacity"], unit)
    w, h = args.size
    cam = make_camera(b, w, h, view["azimuth"], view["elevation"], view["zoom"], args.parallel)
    f = (cls or tetflow.vtkCompositionNetworkImageFilter)()
    f.SetInputData(tets)
    f.SetInputArrayToProcess(0, 0, 0, scene["association"], "Scalars")
    f.SetCamera(cam)
    f.SetVolumeProperty(prop)
    f.SetSize(w, h)
    f.SetSortMethod({"auto": 0, "circumsphere": 1, "topological": 2, "centroid": 3}[args.sort])
    f.SetNumberOfRenderers(getattr(args, "renderers", 1))
    f.SetPartitionMethod(0 if getattr(args, "partition", "kdtree") == "kdtree" else 1)
    f.SetPartitionCost(0 if getattr(args, "partition_cost", "area") == "cells" else 1)
    f.GetNetwork().SetTopology(TOPOLOGIES.index(getattr(args, "topology", "sequential-send")))
    f.SetNetworkTiming(1 if getattr(args, "timing", "measured") == "pixelflow" else 0)
    return f, prop, cam


def statistics(f, pre, seconds):
    classes = [f.GetClassCount(i) for i in range(5)]
    drawn = max(1, sum(classes[1:]))
    n = max(1, f.GetNumberOfRenderedTetrahedra())
    return {
        "tetrahedra": f.GetNumberOfTetrahedra(),
        "rendered_tetrahedra": f.GetNumberOfRenderedTetrahedra(),
        "input_cells": pre.GetNumberOfInputCells(),
        "degenerate_tetrahedra": pre.GetNumberOfDegenerateTetrahedra(),
        "reoriented_tetrahedra": pre.GetNumberOfReorientedTetrahedra(),
        "nan_tetrahedra": pre.GetNumberOfNaNTetrahedra(),
        "non_finite_tetrahedra": pre.GetNumberOfNonFiniteTetrahedra(),
        "duplicate_tetrahedra": pre.GetNumberOfDuplicateTetrahedra(),
        "class_counts": {"near_clipped": classes[0], "1": classes[1], "2": classes[2], "3": classes[3], "4": classes[4]},
        "class_percent": {str(c): round(100.0 * classes[c] / drawn, 2) for c in range(1, 5)},
        "triangles": f.GetNumberOfTriangles(),
        "triangles_per_tet": f.GetNumberOfTriangles() / drawn,
        "fragments": f.GetNumberOfFragments(),
        "fragments_per_tet": f.GetNumberOfFragments() / n,
        "sort": f.GetSortName(),
        "sort_reason": f.GetSortReason(),
        "cycle_breaks": f.GetNumberOfCycleBreaks(),
        "seconds": {"frame": f.GetFrameTime(), "sort": f.GetSortTime(), "project": f.GetProjectionTime(),
                    "bin": f.GetBinningTime(), "raster": f.GetRasterTime(), "total_command": seconds},
        "tets_per_second": f.GetNumberOfRenderedTetrahedra() / max(1e-9, f.GetFrameTime()),
        "renderers": f.GetNumberOfRenderers(),
        "load_balance": f.GetLoadBalance(),
        "replication_factor": f.GetReplicationFactor(),
        "board_order": [f.GetBoardOrder(i) for i in range(f.GetNumberOfRenderers())],
        "board_fragments": [f.GetBoardFragments(r) for r in range(f.GetNumberOfRenderers())],
        "board_tetrahedra": [f.GetBoardTetrahedra(r) for r in range(f.GetNumberOfRenderers())],
        "size": [f.GetSize()[0], f.GetSize()[1]],
        "board_seconds": [f.GetBoardTime(r) for r in range(f.GetNumberOfRenderers())],
        "network": json.loads(f.GetNetwork().GetTimelineJSON()) if f.GetNumberOfRenderers() > 1 else None,
    }


def write_png(path, rgb, shown=None):
    """rgb (h x w x 3 bytes, row 0 at the top) to the PNG file path; errors
    name the file as `shown` (the output a temporary file stands for)."""
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkImageData
    from vtkmodules.vtkIOImage import vtkPNGWriter
    shown = shown or path
    h, w, _ = rgb.shape
    img = vtkImageData()
    img.SetDimensions(w, h, 1)
    arr = numpy_support.numpy_to_vtk(rgb.reshape(-1, 3), deep=1)
    img.GetPointData().SetScalars(arr)
    writer = vtkPNGWriter()
    writer.SetFileName(path)
    writer.SetInputData(img)
    catcher = _ErrorCatcher(writer)
    with quiet_stderr():  # (libpng prints its own complaints)
        writer.Write()  # Update() would not encode the PNG
    catcher.check(shown)
    # (A device or FIFO written in place has no size to check.)
    if not os.path.exists(path) or (stat.S_ISREG(os.stat(path).st_mode) and os.path.getsize(path) == 0):
        raise TetFlowError("%s: could not be written" % shown)


def write_layers(path, f, half=False, shown=None):
    """One multi-part OpenEXR file: a part per board layer, then the composite;
    the composite's comments give the boards' compositing order."""
    import tetflow
    from vtkmodules.vtkCommonDataModel import vtkImageData
    shown = shown or path
    writer = tetflow.vtkMultiPartEXRWriter()
    writer.SetFileName(path)
    writer.SetHalfFloat(half)
    images = []
    boards = f.GetNumberOfRenderers()
    for r in range(boards):
        image = vtkImageData()
        if not f.GetLayer(r, image):
            raise TetFlowError("%s: board %d has no layer" % (shown, r))
        images.append(image)
        writer.AddPart("board %d" % r, image)
    order = ",".join(str(f.GetBoardOrder(i)) for i in range(boards))
    writer.AddPart("composite", f.GetOutput(), "front-to-back board order: " + order)
    catcher = _ErrorCatcher(writer)
    ok = writer.Write()
    catcher.check(shown)
    if not ok:
        raise TetFlowError("%s: could not be written" % shown)


# A timeline chart's rows (a board each, 0.3 inch: matplotlib refuses
# images over 2^16 pixels a side, and thousands of rows take minutes).
MAX_TIMELINE_BOARDS = 256


def write_timeline(path, f):
    """The boards' timeline (render, send, receive, composite) as a chart."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    timeline = json.loads(f.GetNetwork().GetTimelineJSON())
    colours = {"render": "#4c72b0", "send": "#dd8452", "receive": "#55a868", "composite": "#c44e52"}
    boards = timeline["boards"]
    fig, ax = plt.subplots(figsize=(9, 1.2 + 0.3 * len(boards)))
    lanes = {"render": 0.0, "send": 0.25, "receive": 0.5, "composite": 0.75}
    for b, events in enumerate(boards):
        for e in events:
            ax.broken_barh([(e["start"] * 1e3, (e["end"] - e["start"]) * 1e3)], (b + lanes[e["kind"]], 0.22),
                           color=colours[e["kind"]])
    ax.set_yticks([b + 0.5 for b in range(len(boards))])
    ax.set_yticklabels(["board %d" % b for b in range(len(boards))])
    ax.set_xlabel("ms")
    ax.set_title("%s, %d boards: frame %.2f ms, %d messages" % (timeline["topology"], len(boards),
                                                              timeline["frame_s"] * 1e3, timeline["messages"]))
    ax.legend(handles=[matplotlib.patches.Patch(color=c, label=k) for k, c in colours.items()],
              loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize="small")
    save_figure(fig, path)


def save_figure(fig, path):
    """A matplotlib figure to the PNG file path."""
    import matplotlib.pyplot as plt
    try:
        fig.tight_layout()
        fig.savefig(path, format="png", dpi=90)
    finally:
        plt.close(fig)


def write_json(path, data):
    with open(path, "w") as f:
        json.dump(data, f, indent=2, sort_keys=True)
        f.write("\n")


def check_render_arguments(args):
    """The render command's outputs and unit distance, checked before any work."""
    outputs = [args.output] + [x for x in (args.report, args.layers, args.timeline) if x]
    inputs = [args.input if args.input != "demo" else None, args.q, args.colormap]
    if args.input and os.path.splitext(args.input)[1].lower() in (".node", ".ele"):
        # (A TetGen mesh is read from both files.)
        inputs.append(os.path.splitext(args.input)[0] + (".ele" if args.input.lower().endswith(".node") else ".node"))
    check_outputs(outputs, inputs)
    if args.unit_distance is not None and not args.unit_distance > 0:
        raise TetFlowError("--unit-distance must be positive, not %g" % args.unit_distance)
    if args.timeline and args.renderers > MAX_TIMELINE_BOARDS:
        raise TetFlowError("--timeline draws at most %d boards, not %d (the report's timeline holds them all)"
                           % (MAX_TIMELINE_BOARDS, args.renderers))


def cmd_render(args):
    import numpy as np
    from vtkmodules.util import numpy_support
    from .scene import composite_over
    if args.renderers < 1 or args.renderers > 4096:
        raise TetFlowError("--renderers must be between 1 and 4096, not %d" % args.renderers)
    if args.mpi:
        return cmd_render_mpi(args)
    check_render_arguments(args)
    start = time.time()
    progress = Progress(sys.stderr.isatty())
    data, pre, tets, f, prop, cam = prepare(args, progress)
    progress.watch(f, "rendering")
    run(f, "rendering")
    w, h = args.size
    rgba = numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4)
    rgb = composite_over(rgba, args.background)
    with OutputFiles() as outputs:
        if args.layers:
            write_layers(outputs.temporary(args.layers), f, args.layers_half, args.layers)
        write_png(outputs.temporary(args.output), np.ascontiguousarray(rgb), args.output)
        if args.report:
            write_json(outputs.temporary(args.report), statistics(f, pre, time.time() - start))
        if args.timeline:
            write_timeline(outputs.temporary(args.timeline), f)
    return 0


def cmd_render_mpi(args):
    """`mpirun -np N tetflow render ... --mpi`: every rank one board of the
    composition network (vtkPCompositionNetworkImageFilter).  Rank 0 reads
    and partitions; the other ranks receive only their region's cells; rank
    0 writes the outputs.  A failure anywhere is every rank's error."""
    import numpy as np
    import tetflow
    from vtkmodules.util import numpy_support
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    from .scene import composite_over
    try:
        from mpi4py import MPI
        from vtkmodules.vtkParallelCore import vtkMultiProcessController
        from vtkmodules.vtkParallelMPI import vtkMPIController
    except ImportError as error:
        raise TetFlowError("--mpi needs MPI (python3-mpi4py and VTK's MPI support): %s" % error)
    global _MPI_COMM
    comm = _MPI_COMM = MPI.COMM_WORLD
    rank, ranks = comm.Get_rank(), comm.Get_size()
    if args.renderers not in (1, ranks):
        raise TetFlowError("--mpi: the boards are the %d ranks; --renderers %d does not match"
                           % (ranks, args.renderers))
    if args.layers:
        raise TetFlowError("--mpi: --layers is written by the in-process simulation only (use --renderers)")
    controller = vtkMPIController()
    controller.Initialize()
    # A test hook: TETFLOW_FAIL_RANK=r makes rank r fail here, as a rank
    # that cannot go on would (the tests check that every rank then exits).
    if os.environ.get("TETFLOW_FAIL_RANK", "") == str(rank):
        raise TetFlowError("rank %d: failing on request (TETFLOW_FAIL_RANK)" % rank)
    vtkMultiProcessController.SetGlobalController(controller)
    start = time.time()
    failure, scene, tets, pre = None, None, vtkUnstructuredGrid(), None
    if rank == 0:
        try:
            check_render_arguments(args)
            _, pre, tets, scene = load_scene(args, Progress(sys.stderr.isatty()))
        except TetFlowError as error:
            failure = str(error)
    failure, scene = comm.bcast((failure, scene), root=0)
    if failure:
        raise TetFlowError(failure if rank == 0 else "rank 0 failed: %s" % failure)
    f, _, _ = make_filter(args, tets, scene, tetflow.vtkPCompositionNetworkImageFilter)
    f.SetNumberOfRenderers(1)
    f.SetController(controller)
    ok = run_quietly(f)
    if not comm.allreduce(ok, op=MPI.LAND):
        raise TetFlowError("distributed rendering failed (see rank 0's message)" if rank else
                           "distributed rendering failed")
    if rank == 0:
        w, h = args.size
        rgba = numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).reshape(h, w, 4)
        with OutputFiles() as outputs:
            write_png(outputs.temporary(args.output), np.ascontiguousarray(composite_over(rgba, args.background)),
                      args.output)
            if args.report:
                report = statistics(f, pre, time.time() - start)
                report["mpi"] = mpi_report(f, ranks)
                write_json(outputs.temporary(args.report), report)
            if args.timeline:
                write_timeline(outputs.temporary(args.timeline), f)
    comm.Barrier()
    return 0


def run_quietly(algorithm):
    """Update; False (not an exception) on an error, so that every rank can agree."""
    try:
        run(algorithm, "rendering")
        return True
    except TetFlowError as error:
        sys.stderr.write("tetflow: rank error: %s\n" % error)
        return False


def mpi_report(f, ranks):
    """Measured per-rank phases next to the simulator's prediction."""
    phases = ("distribute_s", "render_s", "composite_s", "total_s")
    per_rank = []
    for r in range(ranks):
        row = {p: f.GetRankTime(r, k) for k, p in enumerate(phases)}
        row.update(rank=r, bytes_sent=f.GetRankBytesSent(r), messages=f.GetRankMessages(r),
                   tetrahedra=f.GetRankTetrahedra(r))
        per_rank.append(row)
    measured = max(r["composite_s"] for r in per_rank)
    predicted = f.GetPredictedNetworkTime()
    return {"ranks": ranks, "topology": TOPOLOGIES[f.GetNetwork().GetTopology()], "per_rank": per_rank,
            "measured_network_s": measured,
            "simulated": {"network_s": predicted, "link_latency_s": f.GetMeasuredLinkLatency(),
                          "link_bandwidth_bytes_per_s": f.GetMeasuredLinkBandwidth(),
                          "composite_pixels_per_s": f.GetMeasuredCompositeRate(),
                          "timeline": json.loads(f.GetPredictedTimelineJSON() or "{}")},
            "measured_over_simulated": measured / predicted if predicted > 0 else None}


def parse_background(text):
    try:
        vals = [float(v) for v in text.split(",")]
    except ValueError:
        vals = []
    if len(vals) != 3 or not all(0 <= v <= 1 for v in vals):
        raise argparse.ArgumentTypeError("--background takes R,G,B in [0, 1], not '%s'" % text)
    return vals


def add_view_options(p):
    p.add_argument("input", help="a data file, or 'demo' for the embedded scene")
    p.add_argument("--q", help="PLOT3D solution file (with a PLOT3D grid file as input)")
    p.add_argument("--array", help="point or cell array to render (vectors: magnitude)")
    p.add_argument("--size", type=str, default="512x512", help="image size WxH (default 512x512)")
    p.add_argument("--azimuth", type=finite("--azimuth"), default=None, help="degrees (default 30)")
    p.add_argument("--elevation", type=finite("--elevation"), default=None, help="degrees (default 20)")
    p.add_argument("--zoom", type=finite("--zoom"), default=None, help="(default 1)")
    p.add_argument("--parallel", action="store_true", help="parallel projection")
    p.add_argument("--colormap", help="ParaView preset name or colour-map JSON file")
    p.add_argument("--opacity", help="opacity scale, or value:opacity points 'v:o,v:o,...' (an attenuation per "
                                     "unit distance, as VTK's unstructured-grid integrators take it: above 1 is "
                                     "denser, not clamped)")
    p.add_argument("--unit-distance", type=finite("--unit-distance"), default=None,
                   help="ScalarOpacityUnitDistance (default: a tenth of the diagonal)")
    p.add_argument("--sort", choices=["auto", "circumsphere", "topological", "centroid"], default="auto")
    p.add_argument("--demo-scale", type=finite("--demo-scale"), default=1.0,
                   help="resolution factor of the demo scene (tets grow about as its 2.4th power)")


def build_parser():
    parser = _Parser(prog="tetflow", description="Projected-tetrahedra volume rendering on composition networks.")
    sub = parser.add_subparsers(dest="command")
    r = sub.add_parser("render", help="render a dataset to PNG")
    add_view_options(r)
    r.add_argument("-o", "--output", required=True, help="output PNG")
    r.add_argument("--renderers", type=int, default=1)
    r.add_argument("--partition", choices=["kdtree", "slabs"], default="kdtree")
    r.add_argument("--timing", choices=["measured", "pixelflow"], default="measured",
                   help="boards join the network after their measured rendering, or after PixelFlow's")
    r.add_argument("--topology", choices=TOPOLOGIES, default="sequential-send",
                   help="composition network the board layers go through")
    r.add_argument("--partition-cost", choices=["cells", "area"], default="area",
                   help="balance the boards by tetrahedra or by projected area (default)")
    r.add_argument("--layers", help="multi-part OpenEXR of the board layers")
    r.add_argument("--layers-half", action="store_true", help="half-float channels in the --layers file")
    r.add_argument("--report", help="JSON statistics")
    r.add_argument("--timeline", help="PNG chart of the boards' timeline on the composition network")
    r.add_argument("--mpi", action="store_true",
                   help="under mpirun: every rank is one board of the network (real messages)")
    r.add_argument("--background", type=parse_background, default=[0.0, 0.0, 0.0])
    b = sub.add_parser("bench", help="time TetFlow against VTK's mappers in one process")
    b.add_argument("inputs", nargs="*",
                   help="spx, bluntfin, post, comb, demo, demo@SCALE or files (default: spx bluntfin post)")
    b.add_argument("--size", help="image size WxH (default 512x512; with the mappers or --boards)")
    b.add_argument("--frames", type=int, default=3)
    b.add_argument("--mappers", help="default tetflow,raycast,projected,zsweep (not with --sorts or --boards)")
    b.add_argument("--rounds", type=int,
                   help="time every mapper this many times, alternating, and report each one's best round "
                        "(default 1; the mappers' timing alone)")
    b.add_argument("--interleave", action="store_true",
                   help="the mappers take turns frame by frame (each view rendered by each in turn)")
    b.add_argument("--multisamples", type=int,
                   help="the render window's multisamples (default 0; VTK's windows default to 8; with the "
                        "mappers or --scaling)")
    b.add_argument("--json", help="write the results as JSON")
    b.add_argument("--boards", help="instead, sweep the number of renderer boards, e.g. 1,2,4,8,16,36,64")
    b.add_argument("--partition-cost", choices=["cells", "area"], help="with --boards (default area)")
    b.add_argument("--scaling", metavar="OUT.png",
                   help="instead, the scaling chart: time against tets, pixels and boards, with --mappers")
    b.add_argument("--sorts", action="store_true",
                   help="instead, the circumsphere sort against the topological sort on the Delaunay "
                        "tetrahedralization of each input's points (default inputs: demo demo@2)")
    b.add_argument("--recolor", action="store_true",
                   help="instead, frames that edit the opacity map with the camera still, the mappers taking "
                        "turns; TetFlow also with ReuseUnchangedView off (tetflow-full)")
    e = sub.add_parser("estimate", help="the paper's PixelFlow performance estimate")
    e.add_argument("--preset", default="pixelflow")
    e.add_argument("--boards", type=int)
    e.add_argument("--from-report", help="a JSON report of tetflow render: PixelFlow for that dataset and view")
    e.add_argument("--size", default=None, help="image size WxH (default 1280x1024)")
    e.add_argument("--tets", type=int)
    e.add_argument("--triangles-per-tet", type=finite("--triangles-per-tet"))
    e.add_argument("--json", action="store_true", help="print JSON")
    for p in sub.choices.values():
        p.error = parser.error
    return parser


# The MPI communicator of a --mpi run (set once MPI is up): an error on
# one rank aborts them all (MPI_Abort), so that none waits forever.
_MPI_COMM = None


def fail(message):
    sys.stderr.write("tetflow: error: %s\n" % message.replace("\n", " "))
    sys.stderr.flush()
    if _MPI_COMM is not None and _MPI_COMM.Get_size() > 1:
        _MPI_COMM.Abort(2)
    return 2


def main(argv=None):
    from vtkmodules.vtkCommonCore import vtkLogger, vtkOutputWindow, vtkStringOutputWindow
    # Errors reach the user as one line through our observers (run()), not
    # VTK's output window or log.  (Not GlobalWarningDisplayOff(): in VTK
    # 9.1 it stops the error events too, and with them every message.)
    vtkOutputWindow.SetInstance(vtkStringOutputWindow())
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    try:
        parser = build_parser()
        args = parser.parse_args(argv)
        if args.command is None:
            raise TetFlowError("a command is required: render, bench or estimate (see tetflow --help)")
        if args.command == "bench":
            from .bench import check_modes
            check_modes(args)
        if args.size is not None:
            args.size = parse_size(args.size)
        if args.command == "render":
            return cmd_render(args)
        if args.command == "estimate":
            from .estimate import cmd_estimate
            return cmd_estimate(args)
        if args.command == "bench":
            from .bench import cmd_bench
            return cmd_bench(args)
        raise TetFlowError("unknown command %s" % args.command)
    except TetFlowError as e:
        return fail(str(e))
    except KeyboardInterrupt:
        return fail("interrupted")
    except MemoryError:
        return fail("out of memory")
    except OSError as e:  # an output that cannot be written (disk full, no permission)
        return fail("%s: %s" % (e.filename, e.strerror) if e.filename and e.strerror else str(e))
    except Exception as e:  # never a traceback
        return fail("internal error: %s: %s" % (type(e).__name__, e))


if __name__ == "__main__":
    sys.exit(main())
