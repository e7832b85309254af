"""The tetflow command on good and bad input: bad input gives one line
'tetflow: error: ...' on stderr, exit status 2, no traceback, and no output
file; good input writes a PNG and a JSON report."""

import json
import os
import stat
import subprocess
import sys
import tempfile

from tetflow_testing import DATA, check



def tetflow(*args):
    # The build tree's package (what "tetflow" runs once installed).
    p = subprocess.run([sys.executable, "-m", "tetflow.cli"] + list(args), capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


with tempfile.TemporaryDirectory() as tmp:
    out = os.path.join(tmp, "out.png")
    report = os.path.join(tmp, "report.json")

    def bad(label, *args, says=None):
        """One error line, exit 2, not an internal error; says: words the
        message must hold (its cause); and the directory as it was: no new
        file (no output, no temporary file), none changed (the inputs)."""
        def listing():
            return {f: (os.stat(os.path.join(tmp, f)).st_size, os.stat(os.path.join(tmp, f)).st_mtime_ns)
                    for f in os.listdir(tmp)}
        before = listing()
        rc, so, se = tetflow(*args)
        lines = [l for l in se.splitlines() if l.strip()]
        ok = rc == 2 and len(lines) == 1 and lines[0].startswith("tetflow: error: ") and "Traceback" not in se
        check(ok, "%s -> exit 2 and one error line (got %d: %r)" % (label, rc, se.strip()[:200]))
        check("internal error" not in se, "%s -> not an internal error" % label)
        if says:
            # (Alternatives in a tuple: any one of them.)
            check(any(w in se for w in (says if isinstance(says, tuple) else (says,))),
                  "%s -> the message says '%s' (%r)" % (label, says, se.strip()[:200]))
        after = listing()
        check(not set(after) - set(before), "%s -> no output or temporary file (%s)"
              % (label, sorted(set(after) - set(before))))
        check(all(after.get(f) == v for f, v in before.items()), "%s -> no file changed" % label)

    def write(name, text, mode="w"):
        path = os.path.join(tmp, name)
        with open(path, mode) as f:
            f.write(text)
        return path

    bad("missing file", "render", os.path.join(tmp, "nope.vtu"), "-o", out)
    bad("empty file", "render", write("empty.off", ""), "-o", out)
    bad("garbage .off", "render", write("garbage.off", "hello world\nthis is not a mesh\n"), "-o", out)
    bad("truncated .off", "render", write("trunc.off", "4\n1\n0 0 0 1\n1 0 0 1\n"), "-o", out)
    bad("index out of range", "render", write("range.off", "4\n1\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 1\n0 1 2 9\n"), "-o", out)
    bad("garbage .vtu", "render", write("garbage.vtu", "<VTKFile nonsense"), "-o", out)
    bad("garbage .vtk", "render", write("garbage.vtk", "# vtk DataFile Version 3.0\nbad\nASCII\nDATASET NOPE\n"), "-o", out)
    bad("binary garbage .vtu", "render", write("bin.vtu", bytes(range(256)) * 64, "wb"), "-o", out)
    bad("unknown extension", "render", write("mesh.xyzw", "1 2 3"), "-o", out)
    # Files that crash VTK's readers or make them allocate without end are
    # read in a child process: an error, not a crash of the command.
    head = "# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 5 float\n" \
        "0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\n"
    bad("a legacy file whose CELLS size is wrong (VTK's reader aborts)", "render",
        write("cellsize.vtk", head + "CELLS 2 10\n4 0 1 2 3\n9 1 2 3 4\nCELL_TYPES 2\n10\n10\n"), "-o", out,
        # (glibc's allocator aborts on the heap the reader overruns; under
        # AddressSanitizer's the reader goes on and finds no cells.)
        says=("the reader failed", "holds no cells"))
    bad("a legacy 5.1 file whose offsets run past its connectivity", "render",
        write("offsets.vtk", "# vtk DataFile Version 5.1\nt\nASCII\nDATASET UNSTRUCTURED_GRID\n"
              "POINTS 5 float\n0 0 0 1 0 0 0 1 0 0 0 1 1 1 1\nCELLS 3 4\nOFFSETS vtktypeint64\n0 4 8\n"
              "CONNECTIVITY vtktypeint64\n0 1 2 3\nCELL_TYPES 2\n10\n10\nPOINT_DATA 5\nSCALARS s float 1\n"
              "LOOKUP_TABLE default\n0 1 2 3 4\n"), "-o", out,
        # (VTK's reader itself reads past the connectivity there: under
        # AddressSanitizer the child stops in it, before the check.)
        says=("corrupt cells", "the reader failed"))
    bad("a truncated legacy file (its scalars cut off)", "render",
        write("cut.vtk", head + "CELLS 2 10\n4 0 1 2 3\n4 1 2 3 4\nCELL_TYPES 2\n10\n10\nPOINT_DATA 5\n"
              "SCALARS s float 1\nLOOKUP_TABLE default\n0 1\n"), "-o", out, says="truncated or corrupt")
    bad("a .vtu declaring 10^10 points", "render",
        write("huge.vtu", '<VTKFile type="UnstructuredGrid" version="0.1"><UnstructuredGrid>'
              '<Piece NumberOfPoints="10000000000" NumberOfCells="1"><Points><DataArray type="Float32" '
              'NumberOfComponents="3" format="ascii">0 0 0</DataArray></Points></Piece></UnstructuredGrid>'
              '</VTKFile>'), "-o", out)
    fifo = os.path.join(tmp, "pipe.off")
    os.mkfifo(fifo)
    bad("a FIFO as the input", "render", fifo, "-o", out, says="not a regular file")
    os.unlink(fifo)
    bad("unknown array", "render", "demo", "-o", out, "--array", "NoSuchArray")
    bad("zero size", "render", "demo", "-o", out, "--size", "0x0")
    bad("negative size", "render", "demo", "-o", out, "--size", "-5x10")
    bad("malformed size", "render", "demo", "-o", out, "--size", "big")
    bad("absurd size", "render", "demo", "-o", out, "--size", "1000000x1000000")
    bad("zero renderers", "render", "demo", "-o", out, "--renderers", "0")
    bad("negative zoom", "render", "demo", "-o", out, "--zoom", "-1")
    bad("NaN azimuth", "render", "demo", "-o", out, "--azimuth", "nan")
    bad("bad opacity", "render", "demo", "-o", out, "--opacity", "a:b")
    bad("unknown colour map", "render", "demo", "-o", out, "--colormap", "NoSuchMap")
    bad("bad colour map file", "render", "demo", "-o", out, "--colormap", write("map.json", "{\"RGBPoints\": [1, 2]}"))
    bad("output in a missing directory", "render", "demo", "-o", os.path.join(tmp, "no", "dir.png"))
    bad("a colour map's ColorSpace not a name", "render", "demo", "-o", out, "--colormap",
        write("space.json", json.dumps({"ColorSpace": ["x"], "RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]})),
        says="ColorSpace must be a name")
    bad("a colour map nested 100000 deep", "render", "demo", "-o", out, "--colormap",
        write("deep.json", "[" * 100000 + "]" * 100000), says="not a ParaView colour-map JSON file")
    bad("the report over the colour map", "render", "demo", "-o", out, "--colormap",
        write("cmap.json", json.dumps({"RGBPoints": [0, 0, 0, 0, 1, 1, 1, 1]})), "--report",
        os.path.join(tmp, "cmap.json"), says="is also an input")
    write("one.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n")
    write("one.ele", "1 4 0\n0 0 1 2 3\n")
    bad("the image over the TetGen mesh's .ele", "render", os.path.join(tmp, "one.node"), "-o",
        os.path.join(tmp, "one.ele"), says="is also an input")
    bad("estimate with 10^400 tetrahedra", "estimate", "--boards", "4", "--tets", "1" + "0" * 400,
        says="--tets must be at most")
    bad("estimate with 1e-320 triangles a tetrahedron", "estimate", "--boards", "4", "--triangles-per-tet",
        "1e-320", "--json", says="--triangles-per-tet")
    bad("/dev/zero as the colour map (endless)", "render", "demo", "-o", out, "--colormap", "/dev/zero",
        says="not a regular file")
    bad("/dev/zero as the report to estimate from", "estimate", "--from-report", "/dev/zero", says="not a regular file")
    bad("a timeline of 300 boards", "render", os.path.join(DATA, "spx", "spx.off"), "-o", out, "--size", "32x32", "--renderers", "300", "--timeline",
        os.path.join(tmp, "t.png"), says="--timeline draws at most 256 boards")
    if hasattr(os, "geteuid") and os.geteuid() == 0:
        # A device as the output (a full one): VTK's writer deleted the
        # file it failed to write; the device is now written through a copy.
        full = os.path.join(tmp, "full")
        os.mknod(full, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
        bad("a full device as the output", "render", "demo", "-o", full, "--size", "32x32",
            says="No space left on device")
        check(os.path.exists(full) and stat.S_ISCHR(os.stat(full).st_mode), "... and the device is still there")
        bad("a full device as the report", "render", "demo", "-o", out, "--size", "32x32", "--report", full,
            says=full + ": cannot be written")
        os.unlink(full)
    bad("PLOT3D without --q", "render", os.path.join(DATA, "plot3d", "bluntfinxyz.bin"), "-o", out)
    bad("--q with a file that is not PLOT3D", "render", os.path.join(DATA, "spx", "spx.off"), "-o", out,
        "--q", os.path.join(DATA, "plot3d", "bluntfinq.bin"), says="--q")
    bad("no command")
    bad("a mesh without any array", "render", os.path.join(DATA, "vtkdata_small", "a_grid.vtk"), "-o", out)
    spx = os.path.join(DATA, "spx", "spx.off")
    # VTK's own messages reach the user (through the error observers, with
    # VTK's output window silenced), without the class and address prefix.
    with open(spx) as f:
        write("short.off", f.read(50000))
    bad("a truncated real mesh", "render", os.path.join(tmp, "short.off"), "-o", out,
        says="more than the remaining")
    bad("more boards than memory", "render", spx, "-o", out, "--size", "512x512", "--renderers", "4000",
        says="needs about")
    bad("not a VTK file (.vtk)", "render", write("png.vtk", b"\x89PNG\r\n\x1a\n" + bytes(100), "wb"), "-o", out,
        says="could not be read")
    bad("not an Exodus file", "render", write("png.ex2", b"\x89PNG\r\n\x1a\n" + bytes(100), "wb"), "-o", out,
        says="not an Exodus II file")
    bad("negative --unit-distance", "render", spx, "-o", out, "--unit-distance", "-1", says="--unit-distance")
    bad("zero --unit-distance", "render", spx, "-o", out, "--unit-distance", "0", says="--unit-distance")
    # Outputs checked before any work: none may be a directory, the input,
    # or another output.
    os.mkdir(os.path.join(tmp, "adir"))
    bad("--report a directory", "render", spx, "-o", out, "--report", os.path.join(tmp, "adir"),
        says="is a directory")
    bad("-o a directory", "render", spx, "-o", os.path.join(tmp, "adir"), says="is a directory")
    write("in.off", open(spx).read())
    bad("-o the input", "render", os.path.join(tmp, "in.off"), "-o", os.path.join(tmp, "in.off"),
        says="an input")
    bad("--report the same file as -o", "render", spx, "-o", out, "--report", out, says="an output named before it")
    bad("an output in a directory that cannot hold files", "render", spx, "-o", "/proc/tetflow.png",
        "--size", "32x32", says="/proc/tetflow.png")
    os.rmdir(os.path.join(tmp, "adir"))

    # An output that exists and is no regular file (a FIFO here; /dev/null,
    # a terminal) is written in place: a rename would have replaced it.
    import threading
    fifo, png_fifo = os.path.join(tmp, "report.fifo"), os.path.join(tmp, "image.fifo")
    os.mkfifo(fifo)
    os.mkfifo(png_fifo)
    received, image = [], []
    readers = [threading.Thread(target=lambda: received.append(open(fifo).read())),
               threading.Thread(target=lambda: image.append(open(png_fifo, "rb").read()))]
    for r in readers:
        r.start()
    rc, so, se = tetflow("render", spx, "-o", png_fifo, "--size", "32x32", "--report", fifo)
    for r in readers:
        r.join(60)
    check(rc == 0 and received and json.loads(received[0])["tetrahedra"] == 12936
          and image and image[0][:8] == b"\x89PNG\r\n\x1a\n"
          and stat.S_ISFIFO(os.stat(fifo).st_mode) and stat.S_ISFIFO(os.stat(png_fifo).st_mode),
          "FIFOs as the image and the report: written through, still FIFOs (%s)" % se.strip())
    os.unlink(fifo)
    os.unlink(png_fifo)

    # All or none: OutputFiles renames its outputs only when the whole block
    # succeeds, and removes every temporary file otherwise.
    from tetflow.io import OutputFiles, TetFlowError
    first, second = os.path.join(tmp, "first.txt"), os.path.join(tmp, "second.txt")
    try:
        with OutputFiles() as outputs:
            with open(outputs.temporary(first), "w") as f:
                f.write("written")
            outputs.temporary(second)
            raise TetFlowError("the second output failed")
    except TetFlowError:
        pass
    check(not os.path.exists(first) and not os.path.exists(second)
          and not [f for f in os.listdir(tmp) if f.startswith(".tetflow-")],
          "OutputFiles: a failure leaves neither output nor temporary file")
    with OutputFiles() as outputs:
        for path in (first, second):
            with open(outputs.temporary(path), "w") as f:
                f.write(path)
    check(open(first).read() == first and open(second).read() == second, "OutputFiles: both written on success")
    os.unlink(first)
    os.unlink(second)

    # A mesh with a NaN scalar: the tetrahedra touching it are dropped (transparent).
    nan_mesh = write("nan.off", "5\n2\n0 0 0 1\n1 0 0 1\n0 1 0 1\n0 0 1 nan\n1 1 1 1\n0 1 2 3\n1 2 4 0\n")
    rc, so, se = tetflow("render", nan_mesh, "-o", out, "--report", report, "--size", "64x64")
    check(rc == 0, "NaN scalars render (%s)" % se.strip())
    check(json.load(open(report))["nan_tetrahedra"] == 1, "the NaN tetrahedron is counted")
    os.unlink(out)

    rc, so, se = tetflow("render", os.path.join(DATA, "spx", "spx.off"), "-o", out, "--report", report,
                         "--size", "320x240", "--colormap", "Viridis (matplotlib)", "--opacity", "0.2:0,1:1")
    check(rc == 0 and os.path.getsize(out) > 1000, "SPX renders to PNG (%s)" % se.strip())
    with open(out, "rb") as f:
        check(f.read(8) == b"\x89PNG\r\n\x1a\n", "the output is a PNG")
    stats = json.load(open(report))
    check(stats["tetrahedra"] == 12936, "report: 12,936 tetrahedra")
    check(abs(sum(stats["class_percent"].values()) - 100.0) < 0.1, "report: class percentages add up")
    check(stats["fragments"] > 0 and stats["triangles_per_tet"] >= 3.0, "report: fragments and triangles per tet")

    # Every reader the command chooses by extension, on the shared small meshes.
    small = os.path.join(DATA, "vtkdata_small")
    for name, extra in (("disk_out_ref.ex2", ["--array", "Temp"]), ("box-noglom.ex2", []),
                        ("Tetrahedron.vtu", []), ("tetraMesh.vtk", []), ("post.vtk", []),
                        ("CylinderLinear.vtk", [])):
        rc, so, se = tetflow("render", os.path.join(small, name), "-o", out, "--report", report,
                             "--size", "96x96", *extra)
        ok = rc == 0 and os.path.exists(out)
        check(ok, "%s renders (%s)" % (name, se.strip()))
        if ok:
            check(json.load(open(report))["tetrahedra"] > 0, "%s: tetrahedra in the report" % name)
            os.unlink(out)

    # tetflow bench runs and reports what the README says it reports (no
    # timing is asserted: speed is measured by the benchmark, not tested).
    bench = os.path.join(tmp, "bench.json")
    spx = os.path.join(DATA, "spx", "spx.off")
    rc, so, se = tetflow("bench", spx, "--mappers", "tetflow,raycast", "--frames", "1", "--size", "64x64",
                         "--rounds", "2", "--json", bench)
    check(rc == 0, "bench runs TetFlow and the ray caster side by side (%s)" % se.strip()[-200:])
    if rc == 0:
        row = json.load(open(bench))["results"][0]
        ours, theirs = row["mappers"]["tetflow"], row["mappers"]["raycast"]
        check(row["tetrahedra"] == 12936 and ours["seconds_per_frame"] > 0 and theirs["time_vs_tetflow"] > 0,
              "bench: seconds a frame and the ray caster's time relative to TetFlow's")
        check(ours["fragments_per_tet"] > 0 and ours["renderer_bytes_per_tet"] > 0
              and ours["preprocessed_bytes_per_tet"] > 0,
              "bench: fragments a tet and bytes a tet (%.0f + %.0f)" % (ours["renderer_bytes_per_tet"],
                                                                       ours["preprocessed_bytes_per_tet"]))
        check(row["multisamples"] == 0 and row["window_seconds_per_frame"] > 0,
              "bench: the window's multisamples and its own time a frame")
        check(row["rounds"] == 2 and len(ours["rounds_seconds_per_frame"]) == 2
              and ours["seconds_per_frame"] == min(ours["rounds_seconds_per_frame"])
              and theirs["time_vs_tetflow"] == theirs["seconds_per_frame"] / ours["seconds_per_frame"],
              "bench --rounds: each mapper's best round, the ratios between best rounds")
        check(ours["frames_reusing_the_view"] == 0, "bench: no timed frame reused the frame before's view")
    # The timing modes' TetFlow reuses no view (only --recolor's asks to).
    from tetflow.bench import MapperWindow, load, make_mapper
    from tetflow.scene import default_property
    _, small = load(spx)
    window = MapperWindow("tetflow", small, default_property(small), (32, 32), 1)
    check(not make_mapper("tetflow", small).GetReuseUnchangedView() and not window.mapper.GetReuseUnchangedView()
          and make_mapper("tetflow", small, reuse=True).GetReuseUnchangedView(),
          "bench: TetFlow's mapper reuses no view unless asked (the timing modes' windows do not)")
    window.close()
    rc, so, se = tetflow("bench", spx, "--mappers", "tetflow,raycast", "--frames", "2", "--size", "64x64",
                         "--rounds", "2", "--interleave", "--json", bench)
    check(rc == 0, "bench --interleave runs (%s)" % se.strip()[-200:])
    if rc == 0:
        row = json.load(open(bench))["results"][0]
        ours, theirs = row["mappers"]["tetflow"], row["mappers"]["raycast"]
        check(row["interleaved"] and "frames interleaved" in so and ours["frames"] == 2 and theirs["frames"] == 2
              and len(theirs["rounds_seconds_per_frame"]) == 2 and ours["fragments_per_tet"] > 0
              and theirs["time_vs_tetflow"] == theirs["seconds_per_frame"] / ours["seconds_per_frame"],
              "bench --interleave: every mapper's frames of each round, the ratios between best rounds")
    rc, so, se = tetflow("bench", spx, "--recolor", "--mappers", "tetflow,projected", "--frames", "2", "--size",
                         "64x64", "--json", bench)
    check(rc == 0, "bench --recolor runs (%s)" % se.strip()[-200:])
    if rc == 0:
        row = json.load(open(bench))["results"][0]
        m = row["mappers"]
        check(row["recolor"] and "the opacity map edited" in so and sorted(m) == ["projected", "tetflow", "tetflow-full"]
              and m["tetflow"]["frames_reusing_the_view"] == 2 and m["tetflow-full"]["frames_reusing_the_view"] == 0
              and m["tetflow"]["fragments_per_tet"] == m["tetflow-full"]["fragments_per_tet"] > 0
              and m["projected"]["frames"] == 2,
              "bench --recolor: TetFlow's frames reuse the view, tetflow-full's do not, the same fragments")
    bad("bench --recolor with --rounds", "bench", spx, "--recolor", "--rounds", "2",
        says="--rounds: not used with --recolor")
    bad("bench --recolor and --sorts", "bench", spx, "--recolor", "--sorts", says="one at a time")
    rc, so, se = tetflow("bench", spx, "--multisamples", "-1")
    check(rc == 2 and se.startswith("tetflow: error:") and "multisamples" in se, "bench: bad --multisamples")
    rc, so, se = tetflow("bench", spx, "--rounds", "0")
    check(rc == 2 and se.startswith("tetflow: error:") and "rounds" in se, "bench: bad --rounds")
    bad("bench with no mapper", "bench", spx, "--mappers", ",", "--frames", "1", says="--mappers")
    # An option the mode would ignore, or two modes, is refused (before any work).
    bad("bench --sorts with --size", "bench", spx, "--sorts", "--size", "64x64", says="--size: not used with --sorts")
    bad("bench --sorts with a --size too large", "bench", spx, "--sorts", "--size", "1000000x1000000",
        says="--size: not used with --sorts")
    bad("bench --sorts with --mappers", "bench", spx, "--sorts", "--mappers", "tetflow", says="--mappers")
    bad("bench --scaling with --rounds", "bench", "--scaling", os.path.join(tmp, "s.png"), "--rounds", "2",
        says="--rounds: not used with --scaling")
    bad("bench --boards with --interleave", "bench", spx, "--boards", "1,4", "--interleave", says="--interleave")
    bad("bench --partition-cost without --boards", "bench", spx, "--partition-cost", "cells",
        says="--partition-cost: not used without --boards")
    bad("bench --sorts and --boards", "bench", spx, "--sorts", "--boards", "1,4", says="one at a time")
    rc, so, se = tetflow("bench", spx, "--mappers", "tetflow", "--frames", "1", "--size", "32x32",
                         "--json", os.path.join(tmp, "no", "b.json"))
    check(rc == 2 and "the directory does not exist" in se and "tetrahedra at" not in so,
          "bench: a --json that cannot be written is refused before the benchmark runs")
    bad("bench on a mesh with nothing to render", "bench",
        write("flat.off", "4\n1\n0 0 0 1\n1 0 0 1\n0 1 0 1\n1 1 0 1\n0 1 2 3\n"), "--mappers", "tetflow",
        "--frames", "1", says="nothing to render")
    # estimate --from-report: the report's own boards and size, its fields checked.
    bad("estimate: --from-report with --boards", "estimate", "--from-report", report, "--boards", "4",
        says="--from-report")
    for label, text, says in (("zero tetrahedra", {"board_tetrahedra": [0, 0], "size": [64, 64],
                                                   "triangles_per_tet": 3.5}, "board_tetrahedra"),
                              ("a size in words", {"board_tetrahedra": [5], "size": ["64", "64"],
                                                   "triangles_per_tet": 3.5}, "size"),
                              ("a negative size", {"board_tetrahedra": [5], "size": [-64, 64],
                                                   "triangles_per_tet": 3.5}, "size"),
                              ("not an object", [1, 2], "not a JSON object")):
        bad("estimate: a report with %s" % label, "estimate", "--from-report",
            write("r.json", json.dumps(text)), says=says)
    rc, so, se = tetflow("bench", spx, "--boards", "1,4", "--frames", "1", "--size", "64x64", "--json", bench)
    check(rc == 0, "bench --boards runs (%s)" % se.strip()[-200:])
    if rc == 0:
        rows = json.load(open(bench))["results"][0]["boards_sweep"]
        check([r["boards"] for r in rows] == [1, 4] and rows[0]["composite_seconds"] == 0
              and rows[1]["composite_seconds"] > 0,
              "bench --boards: one board composites nothing, four composite through the network")
