"""tetflow bench: TetFlow against VTK's unstructured-grid mappers, in one
process, on the same meshes, transfer function, views and window size.

Each mapper renders a warm-up frame (building its view-independent caches,
not timed), then --frames frames, each from a new view (the camera turns
by 360/frames degrees), timed around vtkRenderWindow::Render; with
--interleave, the mappers take turns frame by frame.  Reported:
seconds per frame, the ratio of each VTK mapper's time to TetFlow's,
tetrahedra per second, and TetFlow's fragments per tetrahedron and memory
per tetrahedron beyond the input (the renderer's tables and buffers + step
I's tetrahedral copy).
"""

import os
import shutil
import subprocess
import sys
import time

from .io import TetFlowError, read_dataset, run, write_atomically

NAMED = {
    "spx": ("spx/spx.off", None, "Scalar"),
    "bluntfin": ("plot3d/bluntfinxyz.bin", "plot3d/bluntfinq.bin", "Density"),
    "post": ("plot3d/postxyz.bin", "plot3d/postq.bin", "StagnationEnergy"),
    "comb": ("plot3d/combxyz.bin", "plot3d/combq.bin", "Density"),
}
DEFAULT = ["spx", "bluntfin", "post"]
MAPPERS = ("tetflow", "raycast", "projected", "zsweep")


def data_dir():
    candidates = [os.environ.get("TETFLOW_DATA"), os.path.join(os.getcwd(), "..", "shared", "data"),
                  os.path.join(os.getcwd(), "shared", "data")]
    for c in candidates:
        if c and os.path.isdir(c):
            return c
    raise TetFlowError("the shared datasets were not found: set TETFLOW_DATA to the data directory")


def load(name):
    """(label, tetrahedra) of a named dataset, 'demo', or a file."""
    from .cli import preprocess
    if name == "demo" or name.startswith("demo@"):
        from .demo import MAX_SCALE, MIN_SCALE, make_demo
        try:
            scale = float(name[5:]) if "@" in name else 1.0
        except ValueError:
            scale = -1.0
        if not MIN_SCALE <= scale <= MAX_SCALE:
            raise TetFlowError("'%s': the demo scale after @ must be between %g and %g" % (name, MIN_SCALE, MAX_SCALE))
        data, array = make_demo(scale), "Density"
    elif name in NAMED:
        path, q, array = NAMED[name]
        root = data_dir()
        data = read_dataset(os.path.join(root, path), q=os.path.join(root, q) if q else None)
    else:
        data = read_dataset(name)
        array = None
    _, tets, _ = preprocess(data, array, name)
    return os.path.basename(name), tets


def make_mapper(kind, tets, reuse=False):
    """A mapper of kind on tets; TetFlow's reuses an unchanged view's order
    only if reuse (the timing modes turn it off: each frame is a full one,
    whatever the views)."""
    import vtk
    import tetflow
    if kind == "tetflow":
        m = tetflow.vtkCompositionNetworkVolumeMapper()
        m.SetReuseUnchangedView(reuse)
    elif kind == "raycast":
        m = vtk.vtkUnstructuredGridVolumeRayCastMapper()
        m.SetRayIntegrator(vtk.vtkUnstructuredGridLinearRayIntegrator())
        m.AutoAdjustSampleDistancesOff()
        m.SetImageSampleDistance(1.0)
    elif kind == "projected":
        m = vtk.vtkProjectedTetrahedraMapper()
    elif kind == "zsweep":
        m = vtk.vtkUnstructuredGridVolumeZSweepMapper()
        m.AutoAdjustSampleDistancesOff()
        m.SetImageSampleDistance(1.0)
    else:
        raise TetFlowError("unknown mapper '%s' (choose from %s)" % (kind, ", ".join(MAPPERS)))
    m.SetInputData(tets)
    return m


def window_seconds(size, multisamples, frames):
    """Seconds a frame of the render window alone (no prop), as the mappers
    are timed in it: what every mapper's frame also holds."""
    import vtk
    ren = vtk.vtkRenderer()
    win = vtk.vtkRenderWindow()
    win.SetOffScreenRendering(1)
    win.SetMultiSamples(multisamples)
    win.SetSize(*size)
    win.AddRenderer(ren)
    win.Render()
    t0 = time.perf_counter()
    for _ in range(frames):
        win.Render()
    seconds = (time.perf_counter() - t0) / frames
    win.Finalize()
    return seconds


class MapperWindow:
    """One mapper in its own off-screen render window, warmed up (its
    view-independent caches built, not timed), its frames timed one by one
    around vtkRenderWindow::Render.  The window has no multisampling unless
    asked (ParaView's default too): a volume mapper draws one image, to
    which multisampling adds nothing but the cost of resolving it, the same
    for every mapper (with Mesa's software rasterizer ~7 ms a frame at
    512x512)."""

    def __init__(self, kind, tets, prop, size, frames, multisamples=0, reuse=False):
        import vtk
        self.kind, self.tets, self.frames, self.prop = kind, tets, frames, prop
        self.mapper = make_mapper(kind, tets, reuse)
        vol = vtk.vtkVolume()
        vol.SetMapper(self.mapper)
        vol.SetProperty(prop)
        self.ren = vtk.vtkRenderer()
        self.ren.AddVolume(vol)
        self.win = vtk.vtkRenderWindow()
        self.win.SetOffScreenRendering(1)
        self.win.SetMultiSamples(multisamples)
        self.win.SetSize(*size)
        self.win.AddRenderer(self.ren)
        self.ren.ResetCamera()
        self.cam = self.ren.GetActiveCamera()
        self.cam.Azimuth(30)
        self.cam.Elevation(20)
        self.cam.OrthogonalizeViewUp()
        self.cam.Zoom(1.3)
        self.ren.ResetCameraClippingRange()
        self.win.Render()  # warm-up: caches, not timed
        self.times, self.fragments, self.edits, self.reused = [], 0, 0, 0

    def frame(self):
        """The next view (the camera turned by 360/frames degrees), timed."""
        self.cam.Azimuth(360.0 / self.frames)
        self.ren.ResetCameraClippingRange()
        t0 = time.perf_counter()
        self.win.Render()
        self.times.append(time.perf_counter() - t0)
        self.count_tetflow_frame()

    def count_tetflow_frame(self):
        if self.kind == "tetflow":
            self.fragments += self.mapper.GetNumberOfFragments()
            self.reused += bool(self.mapper.GetReusedView())

    def recolor_frame(self):
        """The same view after an edit of the opacity map (its values scaled
        by 0.8, then back), timed."""
        otf = self.prop.GetScalarOpacity()
        factor = 0.8 if self.edits % 2 == 0 else 1.25
        self.edits += 1
        for i in range(otf.GetSize()):
            node = [0.0] * 4
            otf.GetNodeValue(i, node)
            node[1] *= factor
            otf.SetNodeValue(i, node)
        t0 = time.perf_counter()
        self.win.Render()
        self.times.append(time.perf_counter() - t0)
        self.count_tetflow_frame()

    def result(self):
        """The frames timed since the last result, summed up (and forgotten)."""
        times = sorted(self.times)
        result = {"seconds_per_frame": sum(times) / len(times), "median_seconds": times[len(times) // 2],
                  "frames": len(times)}
        if self.kind == "tetflow":
            n = max(1, self.tets.GetNumberOfCells())
            result["fragments_per_tet"] = self.fragments / len(times) / n
            # Beyond the input: the renderer's tables and buffers, and step I's copy.
            result["renderer_bytes_per_tet"] = self.mapper.GetRendererMemory() / n
            result["preprocessed_bytes_per_tet"] = self.mapper.GetPreprocessedMeshMemory() / n
            # (Its last view's projection, order and tiles reused: only in
            # --recolor, the timing modes' views always being made anew.)
            result["frames_reusing_the_view"] = self.reused
        self.reused = 0
        self.times, self.fragments = [], 0
        return result

    def close(self):
        self.win.Finalize()


def time_mapper(kind, tets, prop, size, frames, multisamples=0):
    """Seconds a frame of one mapper in an off-screen render window (its
    frames one after the other)."""
    w = MapperWindow(kind, tets, prop, size, frames, multisamples)
    for _ in range(frames):
        w.frame()
    w.close()
    return w.result()


def time_interleaved(kinds, tets, prop, size, frames, rounds, multisamples=0):
    """Every mapper's rounds with their frames interleaved: each view
    rendered by each mapper in turn (the first one changing from view to
    view), so that the machine's drift in speed falls on all of them alike
    even within a round.  Per mapper, its rounds' results."""
    windows = [MapperWindow(kind, tets, prop, size, frames, multisamples) for kind in kinds]
    out = {kind: [] for kind in kinds}
    for _ in range(rounds):
        for f in range(frames):
            for k in range(len(windows)):
                windows[(f + k) % len(windows)].frame()
        for w in windows:
            out[w.kind].append(w.result())
    for w in windows:
        w.close()
    return out


def boards_sweep(label, tets, prop, size, frames, boards_list, cost=1):
    """Frame time, replication, balance and PixelFlow's frame rate against
    the number of renderer boards (the image filter, no window)."""
    import tetflow
    from .estimate import pixelflow_estimate
    from .scene import make_camera
    rows = []
    n = tets.GetNumberOfCells()
    print("%s: %d tetrahedra at %dx%d, boards sweep, partition balanced by %s"
          % (label, n, size[0], size[1], ("cells", "projected area")[cost]))
    print("  %6s %10s %12s %12s %12s %14s %14s" % ("boards", "s/frame", "tets drawn/n", "balance", "max/mean",
                                                 "PixelFlow f/s", "composite ms"))
    for R in boards_list:
        f = tetflow.vtkCompositionNetworkImageFilter()
        f.SetInputData(tets)
        f.SetVolumeProperty(prop)
        f.SetSize(*size)
        f.SetNumberOfRenderers(R)
        f.SetPartitionCost(cost)
        f.SetReuseUnchangedView(False)
        cam = make_camera(tets.GetBounds(), size[0], size[1], 30, 20, 1.3)
        f.SetCamera(cam)
        f.Update()  # warm-up: partition and caches
        times, composite = [], []
        for _ in range(frames):
            cam.Azimuth(360.0 / frames)
            t0 = time.perf_counter()
            f.Update()
            times.append(time.perf_counter() - t0)
            composite.append(f.GetCompositeTime())
        drawn = [f.GetBoardTetrahedra(r) for r in range(R)]
        tri = f.GetNumberOfTriangles() / max(1, sum(f.GetClassCount(c) for c in range(1, 5)))
        est = pixelflow_estimate(R, size[0], size[1], None, tri)
        slowest = max(drawn) / est["tets_per_s_per_board"]
        row = {"boards": R, "seconds_per_frame": sum(times) / len(times),
               "replication": sum(drawn) / max(1, f.GetNumberOfTetrahedra()),
               "load_balance_cost": f.GetLoadBalance(),
               "load_balance_tets": max(drawn) / (sum(drawn) / R) if sum(drawn) else 1.0,
               "pixelflow_fps": 1.0 / max(slowest, est["composite_s"]),
               "composite_seconds": sum(composite) / len(composite)}
        rows.append(row)
        print("  %6d %10.4f %12.3f %12.3f %12.3f %14.1f %14.1f" % (R, row["seconds_per_frame"], row["replication"],
              row["load_balance_cost"], row["load_balance_tets"], row["pixelflow_fps"],
              1000 * row["composite_seconds"]))
        sys.stdout.flush()
    return {"dataset": label, "tetrahedra": n, "size": list(size), "boards_sweep": rows}


def scaling(path, frames, kinds, multisamples=0):
    """The scaling chart (PNG): seconds per frame against tetrahedra (the
    demo at several scales, 512x512), against pixels (the demo, 256..1024
    square) and against boards (the demo, 1..36 boards, 512x512), TetFlow
    with the VTK mappers on the same axes where they apply."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from .scene import default_property
    results = {"tets": {}, "pixels": {}, "boards": []}
    meshes = [load("demo@%g" % s) for s in (0.5, 1.0, 1.5, 2.0)]

    for kind in kinds:
        rows = []
        for label, tets in meshes:
            r = time_mapper(kind, tets, default_property(tets), (512, 512), frames, multisamples)
            rows.append((tets.GetNumberOfCells(), r["seconds_per_frame"]))
            print("  scaling: %-9s %8d tets  %.3f s/frame" % (kind, rows[-1][0], rows[-1][1]))
            sys.stdout.flush()
        results["tets"][kind] = rows
    label, demo = meshes[1]
    for kind in kinds:
        rows = []
        for side in (256, 512, 768, 1024):
            r = time_mapper(kind, demo, default_property(demo), (side, side), frames, multisamples)
            rows.append((side * side, r["seconds_per_frame"]))
            print("  scaling: %-9s %8d pixels %.3f s/frame" % (kind, side * side, rows[-1][1]))
            sys.stdout.flush()
        results["pixels"][kind] = rows
    sweep = boards_sweep(label, demo, default_property(demo), (512, 512), frames, [1, 2, 4, 8, 16, 36])
    results["boards"] = [(r["boards"], r["seconds_per_frame"]) for r in sweep["boards_sweep"]]

    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for kind in kinds:
        for ax, key in ((axes[0], "tets"), (axes[1], "pixels")):
            xs, ys = zip(*results[key][kind])
            ax.plot(xs, ys, marker="o", label=kind)
    xs, ys = zip(*results["boards"])
    axes[2].plot(xs, ys, marker="o", label="tetflow (image filter)")
    for ax, title, xlabel in ((axes[0], "512x512, the demo at scales 0.5-2", "tetrahedra"),
                              (axes[1], "the demo (%d tets)" % demo.GetNumberOfCells(), "pixels"),
                              (axes[2], "the demo, 512x512", "renderer boards")):
        ax.set_title(title, fontsize="medium")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("seconds per frame")
        ax.set_yscale("log")
        if xlabel != "renderer boards":
            ax.set_xscale("log")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize="small")
    from .cli import save_figure
    write_atomically(path, lambda tmp: save_figure(fig, tmp))
    print("wrote %s" % path)
    return results


def sorts_bench(label, tets, frames):
    """The circumscribing-sphere sort against the exact topological sort on
    the Delaunay tetrahedralization (CGAL) of the mesh's points, where both
    are exact: sort time per frame (the view-independent set-up, built on
    the first frame, is not counted), and the largest difference between
    their images (at 256x256)."""
    import numpy as np
    import tetflow
    from vtkmodules.util import numpy_support
    from .scene import default_property, make_camera
    delaunay = tetflow.vtkCGALDelaunayTetrahedralizer()
    delaunay.SetInputData(tets)
    run(delaunay, "Delaunay tetrahedralization")
    mesh = delaunay.GetOutput()
    b = mesh.GetBounds()
    prop = default_property(mesh)
    row = {"dataset": label, "delaunay_tetrahedra": mesh.GetNumberOfCells(), "sorts": {}}
    images = {}
    for method, name in ((1, "circumsphere"), (2, "topological")):
        f = tetflow.vtkCompositionNetworkImageFilter()
        f.SetInputData(mesh)
        f.SetVolumeProperty(prop)
        f.SetSortMethod(method)
        f.SetSize(256, 256)
        f.SetReuseUnchangedView(False)
        times = []
        for k in range(frames + 1):
            f.SetCamera(make_camera(b, 256, 256, 30.0 + 360.0 * k / frames, 20.0))
            f.Update()
            if k:
                times.append(f.GetSortTime())
        images[name] = numpy_support.vtk_to_numpy(f.GetOutput().GetPointData().GetScalars()).copy()
        row["sorts"][name] = {"seconds_per_frame": sum(times) / len(times), "sort": f.GetSortName(),
                              "cycle_breaks": f.GetNumberOfCycleBreaks()}
    top, sph = row["sorts"]["topological"], row["sorts"]["circumsphere"]
    row["topological_vs_circumsphere"] = top["seconds_per_frame"] / max(1e-12, sph["seconds_per_frame"])
    row["max_image_difference"] = float(np.abs(images["circumsphere"] - images["topological"]).max())
    print("%s: Delaunay tetrahedralization of its points, %d tetrahedra" % (label, row["delaunay_tetrahedra"]))
    for name, r in row["sorts"].items():
        print("  %-13s %10.2f ms/frame  %.1f M tets/s" % (name, 1e3 * r["seconds_per_frame"],
                                                       mesh.GetNumberOfCells() / r["seconds_per_frame"] / 1e6))
    print("  the circumsphere sort is %.1fx faster; images differ by at most %.2e (of 1)"
          % (row["topological_vs_circumsphere"], row["max_image_difference"]))
    sys.stdout.flush()
    return row


def recolor_bench(label, tets, size, frames, kinds, multisamples=0):
    """Frames that edit the opacity map under a still camera (what a user
    editing the maps waits for): each mapper in its own window with its own
    property, their frames taking turns, TetFlow as it renders by default
    (the view's order and tiles reused) and with ReuseUnchangedView off."""
    from .scene import default_property
    n = tets.GetNumberOfCells()
    entries = [(kind, kind) for kind in kinds]
    if "tetflow" in kinds:
        entries.insert(kinds.index("tetflow") + 1, ("tetflow-full", "tetflow"))
    windows = [(name, MapperWindow(kind, tets, default_property(tets), size, frames, multisamples,
                                   reuse=(name == "tetflow"))) for name, kind in entries]
    for f in range(frames):
        for k in range(len(windows)):
            windows[(f + k) % len(windows)][1].recolor_frame()
    row = {"dataset": label, "tetrahedra": n, "size": list(size), "multisamples": multisamples,
           "window_seconds_per_frame": window_seconds(size, multisamples, 10), "rounds": 1, "interleaved": True,
           "recolor": True, "mappers": {}}
    for name, w in windows:
        r = w.result()
        r["tets_per_second"] = n / r["seconds_per_frame"]
        row["mappers"][name] = r
        w.close()
    base = row["mappers"].get("tetflow")
    if base:
        for r in row["mappers"].values():
            r["time_vs_tetflow"] = r["seconds_per_frame"] / base["seconds_per_frame"]
    print_row(row)
    return row


def check_modes(args):
    """One mode at a time, and no option the mode would ignore (before
    anything else is checked or parsed)."""
    modes = [name for name, on in (("--sorts", args.sorts), ("--boards", args.boards), ("--scaling", args.scaling),
                                   ("--recolor", args.recolor)) if on]
    if len(modes) > 1:
        raise TetFlowError("%s: one at a time" % " and ".join(modes))
    mode = modes[0] if modes else None
    readers = {"--size": (None, "--boards", "--recolor"), "--mappers": (None, "--scaling", "--recolor"),
               "--rounds": (None,), "--interleave": (None,), "--multisamples": (None, "--scaling", "--recolor"),
               "--partition-cost": ("--boards",)}
    given = {"--size": args.size, "--mappers": args.mappers, "--rounds": args.rounds,
             "--interleave": args.interleave or None, "--multisamples": args.multisamples,
             "--partition-cost": args.partition_cost}
    unused = [name for name, value in given.items() if value is not None and mode not in readers[name]]
    if unused:
        raise TetFlowError("%s: not used %s" % (", ".join(unused), "with " + mode if mode else "without --boards"))


def cmd_bench(args):
    if not os.environ.get("DISPLAY") and not os.environ.get("TETFLOW_BENCH_NO_XVFB"):
        # Debian's VTK renders through X only: run ourselves inside Xvfb.
        if not shutil.which("xvfb-run"):
            raise TetFlowError("bench needs an X display (or xvfb-run) for VTK's mappers")
        env = dict(os.environ, TETFLOW_BENCH_NO_XVFB="1")
        cmd = ["xvfb-run", "-a", "-s", "-screen 0 1280x1024x24 -noreset", sys.executable, "-m", "tetflow.cli"]
        return subprocess.call(cmd + sys.argv[1:], env=env)
    import vtk
    from .io import check_outputs
    from .scene import default_property
    args.size = args.size or (512, 512)
    args.mappers = args.mappers if args.mappers is not None else "tetflow,raycast,projected,zsweep"
    args.rounds = args.rounds if args.rounds is not None else 1
    args.multisamples = args.multisamples if args.multisamples is not None else 0
    args.partition_cost = args.partition_cost or "area"
    if args.frames < 1 or args.frames > 1000:
        raise TetFlowError("--frames must be between 1 and 1000, not %d" % args.frames)
    if args.rounds < 1 or args.rounds > 100:
        raise TetFlowError("--rounds must be between 1 and 100, not %d" % args.rounds)
    if args.multisamples < 0 or args.multisamples > 64:
        raise TetFlowError("--multisamples must be between 0 and 64, not %d" % args.multisamples)
    kinds = [k.strip() for k in args.mappers.split(",") if k.strip()]
    for k in kinds:
        if k not in MAPPERS:
            raise TetFlowError("unknown mapper '%s' (choose from %s)" % (k, ", ".join(MAPPERS)))
    if not kinds and not args.sorts and not args.boards:
        raise TetFlowError("--mappers needs at least one of %s" % ", ".join(MAPPERS))
    # (The outputs checked before the benchmark runs, not after.)
    check_outputs([x for x in (args.json, args.scaling) if x],
                  [x for x in args.inputs if os.path.exists(x)])

    def write_results(results):
        if args.json:
            from .cli import write_json
            write_atomically(args.json, lambda tmp: write_json(tmp, results))

    results = []
    if args.scaling:
        write_results({"scaling": scaling(args.scaling, args.frames, kinds, args.multisamples)})
        return 0
    if args.recolor:
        for name in (args.inputs or DEFAULT):
            label, tets = load(name)
            results.append(recolor_bench(label, tets, args.size, args.frames, kinds, args.multisamples))
        write_results({"results": results})
        return 0
    if args.sorts:
        for name in (args.inputs or ["demo", "demo@2"]):
            label, tets = load(name)
            results.append(sorts_bench(label, tets, args.frames))
        write_results({"results": results})
        return 0
    if args.boards:
        try:
            boards_list = [int(b) for b in args.boards.split(",") if b.strip()]
        except ValueError:
            boards_list = []
        if not boards_list or any(b < 1 or b > 4096 for b in boards_list):
            raise TetFlowError("--boards takes a list like 1,2,4,16,64 (each 1..4096), not '%s'" % args.boards)
        for name in (args.inputs or ["post"]):
            label, tets = load(name)
            results.append(boards_sweep(label, tets, default_property(tets), args.size, args.frames, boards_list,
                                        0 if args.partition_cost == "cells" else 1))
        write_results({"results": results})
        return 0
    for name in (args.inputs or DEFAULT):
        label, tets = load(name)
        prop = default_property(tets)
        n = tets.GetNumberOfCells()
        row = {"dataset": label, "tetrahedra": n, "size": list(args.size), "multisamples": args.multisamples,
               "window_seconds_per_frame": window_seconds(args.size, args.multisamples, 10), "rounds": args.rounds,
               "mappers": {}}
        # Rounds alternate the mappers (or, interleaved, their frames), so
        # that a slow spell of the machine does not fall on one of them
        # only; each mapper's best round (its mean over the views) is the
        # one reported, the rounds' mean beside.
        row["interleaved"] = bool(args.interleave)
        if args.interleave:
            rounds = time_interleaved(kinds, tets, prop, args.size, args.frames, args.rounds, args.multisamples)
        else:
            rounds = {kind: [] for kind in kinds}
            for _ in range(args.rounds):
                for kind in kinds:
                    rounds[kind].append(time_mapper(kind, tets, prop, args.size, args.frames, args.multisamples))
        for kind in kinds:
            r = min(rounds[kind], key=lambda x: x["seconds_per_frame"])
            r["rounds_seconds_per_frame"] = [x["seconds_per_frame"] for x in rounds[kind]]
            r["mean_of_rounds"] = sum(r["rounds_seconds_per_frame"]) / len(rounds[kind])
            r["tets_per_second"] = n / r["seconds_per_frame"]
            row["mappers"][kind] = r
        base = row["mappers"].get("tetflow")
        if base:
            for kind, r in row["mappers"].items():
                r["time_vs_tetflow"] = r["seconds_per_frame"] / base["seconds_per_frame"]
        results.append(row)
        print_row(row)
    write_results({"results": results})
    return 0


def print_row(row):
    print("%s: %d tetrahedra at %dx%d (window alone %.1f ms a frame, %d multisamples%s)" % (
        row["dataset"], row["tetrahedra"], row["size"][0], row["size"][1], 1e3 * row["window_seconds_per_frame"],
        row["multisamples"], (", best of %d rounds" % row["rounds"] if row["rounds"] > 1 else "") +
        (", frames interleaved" if row.get("interleaved") else "") +
        (", the opacity map edited every frame, the camera still (tetflow-full: ReuseUnchangedView off)"
         if row.get("recolor") else "")))
    print("  %-12s %12s %14s %16s %10s %16s" % ("mapper", "s/frame", "x TetFlow time", "tets/s", "frags/tet",
                                               "bytes/tet"))
    for kind, r in row["mappers"].items():
        print("  %-12s %12.4f %14.2f %16.0f %10s %16s" % (
            kind, r["seconds_per_frame"], r.get("time_vs_tetflow", float("nan")), r["tets_per_second"],
            "%.1f" % r["fragments_per_tet"] if "fragments_per_tet" in r else "-",
            "%.0f + %.0f" % (r["renderer_bytes_per_tet"], r["preprocessed_bytes_per_tet"])
            if "renderer_bytes_per_tet" in r else "-"))
    sys.stdout.flush()
