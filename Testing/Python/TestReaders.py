#!/usr/bin/env python3
"""Tests of tetflow.vtkOFFTetrahedraReader and tetflow.vtkTetGenMeshReader.

Reads the SPX dataset, round-trips small .off and TetGen .node/.ele files
written here, and checks that bad input (missing, empty, truncated, garbage,
absurd counts, out-of-range indices, non-finite coordinates, wrong dimension,
random corruption) fails cleanly: an ErrorEvent, an empty output, no crash.

Run with /usr/bin/python3; exit status 0 on success.  The data directory is
$TETFLOW_DATA, else ../../../shared/data relative to this script.
"""

import math
import os
import random
import signal
import struct
import sys
import tempfile
import time

import tetflow
from vtkmodules.vtkCommonCore import vtkCommand, vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import VTK_TETRA
from vtkmodules.util.vtkConstants import VTK_STRING

if not __debug__:
    # The checks below are assert statements: under -O (or PYTHONOPTIMIZE)
    # they would vanish and the test pass having checked nothing.
    sys.exit("TestReaders.py: run without -O / PYTHONOPTIMIZE (its checks are assert statements)")

DATA = os.environ.get("TETFLOW_DATA") or os.path.join(
    os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data")

# Keep VTK's own messages (e.g. the executive's "returned failure") off the console:
# the readers' errors are caught by observers.
_output_window = vtkStringOutputWindow()
vtkOutputWindow.SetInstance(_output_window)
vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)


def f32(x):
    """x rounded to single precision, as stored in a float array."""
    return struct.unpack("f", struct.pack("f", x))[0]


def write(path, text, mode="w"):
    with open(path, mode, **({} if "b" in mode else {"newline": ""})) as f:
        f.write(text)
    return path


class Read:
    """Runs reader_class on file_name; records errors, warnings and the output."""

    def __init__(self, reader_class, file_name):
        self.errors = []
        self.warnings = []
        self.reader = reader_class()

        def on_error(obj, event, message):
            self.errors.append(message)

        def on_warning(obj, event, message):
            self.warnings.append(message)

        on_error.CallDataType = on_warning.CallDataType = VTK_STRING
        self.reader.AddObserver(vtkCommand.ErrorEvent, on_error)
        self.reader.AddObserver(vtkCommand.WarningEvent, on_warning)
        if file_name is not None:
            self.reader.SetFileName(file_name)
        self.reader.Update()
        self.output = self.reader.GetOutput()

    def cells(self):
        o = self.output
        result = []
        for c in range(o.GetNumberOfCells()):
            assert o.GetCellType(c) == VTK_TETRA, o.GetCellType(c)
            ids = o.GetCell(c).GetPointIds()
            result.append(tuple(ids.GetId(k) for k in range(ids.GetNumberOfIds())))
        return result

    def points(self):
        return [self.output.GetPoint(i) for i in range(self.output.GetNumberOfPoints())]

    def point_array(self, name):
        a = self.output.GetPointData().GetArray(name)
        assert a is not None, "no point array %r" % name
        return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]

    def cell_array(self, name):
        a = self.output.GetCellData().GetArray(name)
        assert a is not None, "no cell array %r" % name
        return [a.GetValue(i) for i in range(a.GetNumberOfTuples())]


def expect_ok(reader_class, file_name):
    r = Read(reader_class, file_name)
    assert not r.errors, "%s: unexpected error %s" % (file_name, r.errors)
    return r


def expect_error(reader_class, file_name, *fragments):
    """The read fails with an error containing every fragment, and an empty output."""
    r = Read(reader_class, file_name)
    label = "%s(%s)" % (reader_class.__name__, file_name)
    assert r.errors, "%s: no error reported" % label
    message = r.errors[0]
    for fragment in fragments:
        assert fragment in message, "%s: %r not in error %r" % (label, fragment, message)
    assert r.output.GetNumberOfCells() == 0, "%s: output has cells after an error" % label
    assert r.output.GetNumberOfPoints() == 0, "%s: output has points after an error" % label
    assert r.reader.GetNumberOfTetrahedra() == 0
    return message


# --------------------------------------------------------------------- SPX
def test_spx():
    path = os.path.join(DATA, "spx", "spx.off")
    assert os.path.isfile(path), "SPX dataset not found at %s (set TETFLOW_DATA)" % path
    start = time.perf_counter()
    r = expect_ok(tetflow.vtkOFFTetrahedraReader, path)
    elapsed = time.perf_counter() - start
    o = r.output
    assert o.GetNumberOfPoints() == 2896, o.GetNumberOfPoints()
    assert o.GetNumberOfCells() == 12936, o.GetNumberOfCells()
    types = o.GetCellTypesArray()
    assert all(types.GetValue(i) == VTK_TETRA for i in range(types.GetNumberOfValues()))
    scalars = o.GetPointData().GetScalars()
    assert scalars is not None and scalars.GetName() == "Scalar"
    assert scalars.GetDataTypeAsString() == "float", scalars.GetDataTypeAsString()
    lo, hi = scalars.GetRange()
    assert 0.2 - 1e-6 <= lo <= hi <= 1.0 + 1e-6, (lo, hi)
    # File order is kept: the first tetrahedron and vertex of spx.off.
    assert r.cells()[0] == (2849, 2848, 2891, 2882), r.cells()[0]
    assert o.GetPoint(0) == (6.08829, 1.79584, -7.23956), o.GetPoint(0)
    assert r.reader.GetNumberOfScalars() == 1
    # (Its time is printed, not asserted: speed is the benchmarks' to report.)
    print("spx.off: %d points, %d tets, scalar range [%g, %g], %.1f ms"
          % (o.GetNumberOfPoints(), o.GetNumberOfCells(), lo, hi, 1000 * elapsed))


# --------------------------------------------------------------------- OFF round trips
POINTS = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0),
          (1.0 / 3.0, -2.5e-7, 12345.678901234567), (-1e30, 7.0, 0.1)]
TETS = [(0, 1, 2, 3), (1, 2, 3, 4), (5, 4, 3, 2), (0, 5, 1, 4)]
SCALARS = [0.2, 0.25, 1.0, 0.1, -3.75, 1e-3]


def off_text(header_lines, scalar_columns, newline="\n", decorate=False):
    """An .off file of POINTS/TETS with scalar_columns values per vertex after x y z."""
    lines = []
    if decorate:
        lines += ["# a comment", "", "   "]
    if header_lines == 2:
        lines += [str(len(POINTS)), str(len(TETS))]
    else:
        lines += ["%d %d" % (len(POINTS), len(TETS))]
    for i, p in enumerate(POINTS):
        values = [repr(c) for c in p]
        values += [repr(SCALARS[i] + 10 * k) for k in range(scalar_columns)]
        lines.append(" ".join(values) + ("  # vertex %d" % i if decorate else ""))
        if decorate and i == 2:
            lines += ["", "#"]
    if decorate:
        lines.append("\t")
    lines += ["%d %d %d %d" % t for t in TETS]
    return newline.join(lines) + newline


def test_off_round_trips(tmp):
    OFF = tetflow.vtkOFFTetrahedraReader
    cases = [(2, 1, "\n", False), (1, 1, "\n", False), (2, 0, "\n", False),
             (1, 3, "\r\n", True), (2, 1, "\r\n", True)]
    for n, (header_lines, columns, newline, decorate) in enumerate(cases):
        path = write(os.path.join(tmp, "round%d.off" % n),
                     off_text(header_lines, columns, newline, decorate))
        r = expect_ok(OFF, path)
        assert r.points() == POINTS, (path, r.points())
        assert r.cells() == TETS, (path, r.cells())
        pd = r.output.GetPointData()
        assert pd.GetNumberOfArrays() == columns, (path, pd.GetNumberOfArrays())
        assert r.reader.GetNumberOfScalars() == columns
        if columns == 0:
            assert pd.GetScalars() is None
        else:
            assert pd.GetScalars().GetName() == "Scalar"
        for k in range(columns):
            name = "Scalar" if k == 0 else "Scalar%d" % k
            assert r.point_array(name) == [f32(s + 10 * k) for s in SCALARS], (path, name)
    # The last line without a newline, and data after the last tet (a warning).
    text = off_text(2, 1).rstrip("\n")
    r = expect_ok(OFF, write(os.path.join(tmp, "nonewline.off"), text))
    assert r.cells() == TETS
    r = expect_ok(OFF, write(os.path.join(tmp, "trailing.off"), off_text(2, 1) + "9 9 9 9\n"))
    assert r.cells() == TETS and r.warnings, r.warnings
    # NaN scalars are data, not an error.
    text = off_text(2, 1).replace(repr(SCALARS[1]), "nan", 1)
    r = expect_ok(OFF, write(os.path.join(tmp, "nanscalar.off"), text))
    assert math.isnan(r.point_array("Scalar")[1])
    # The reader can be reused after a failure.
    reader = OFF()
    reader.SetFileName(os.path.join(tmp, "missing.off"))
    reader.Update()
    assert reader.GetOutput().GetNumberOfCells() == 0
    reader.SetFileName(os.path.join(tmp, "round0.off"))
    reader.Update()
    assert reader.GetOutput().GetNumberOfCells() == len(TETS)
    reader.SetFileName(os.path.join(tmp, "missing.off"))
    reader.Update()
    assert reader.GetOutput().GetNumberOfCells() == 0
    assert reader.GetOutput().GetNumberOfPoints() == 0
    print("OFF round trips: ok")


def test_off_errors(tmp):
    OFF = tetflow.vtkOFFTetrahedraReader
    good = off_text(2, 1).splitlines()  # header 2 lines, 6 vertices, 4 tets

    def case(name, text, *fragments, mode="w"):
        path = write(os.path.join(tmp, name), text, mode)
        return expect_error(OFF, path, os.path.basename(path), *fragments)

    def lines(replace=None, drop_from=None):
        out = list(good)
        for index, value in (replace or {}).items():
            out[index] = value
        if drop_from is not None:
            out = out[:drop_from]
        return "\n".join(out) + "\n"

    expect_error(OFF, None, "FileName")
    expect_error(OFF, os.path.join(tmp, "does-not-exist.off"), "does-not-exist.off")
    expect_error(OFF, tmp, "directory")
    # A FIFO would block the open for ever: refused as not a regular file,
    # by both readers (which share the parser).  (SIGALRM's default action
    # ends the process: a hang fails the test rather than stalling it.)
    for reader_class, name, opened in ((OFF, "pipe.off", "pipe.off"),
                                       (tetflow.vtkTetGenMeshReader, "pipe.node", "pipe")):
        os.mkfifo(os.path.join(tmp, name))
        signal.alarm(30)
        expect_error(reader_class, os.path.join(tmp, opened), "not a regular file")
        signal.alarm(0)
    case("empty.off", "", "empty")
    case("comments.off", "# nothing\n\n   \n# here\n", "empty")
    case("header-only.off", "6\n", "end of file", "line 2")
    # A file much shorter than its header says fails before anything is allocated...
    case("truncated-short.off", lines(drop_from=5), "line 2", "6 vertices and 4 tetrahedra",
         "can hold")
    # ... one that is long enough (here through a long comment) at its end.
    pad = "#" + "-" * 200 + "\n"
    case("truncated-vertices.off", lines(drop_from=5) + pad, "line 7", "end of file",
         "after 3 of 6 vertices")
    case("truncated-tets.off", lines(drop_from=10) + pad, "line 12", "end of file",
         "after 2 of 4 tetrahedra")
    case("truncated-line.off", lines(drop_from=10) + "1 2", "line 11", "tetrahedron 2")
    case("garbage.off", "hello world\nthis is not a mesh\n", "line 1")
    case("garbage-header.off", "6\nfour\n", "line 2", "'four'")
    case("garbage-vertex.off", lines({4: "1.0 abc 2.0 0.5"}), "line 5", "'abc'", "vertex 2")
    case("garbage-index.off", lines({9: "0 1 2 x3"}), "line 10", "'x3'")
    case("float-index.off", lines({9: "0 1 2 3.5"}), "line 10", "'3.5'")
    case("binary.off", bytes(range(256)) * 8, "line 1", mode="wb")
    case("negative-vertices.off", "-5\n4\n", "line 1", "-5")
    case("negative-tets.off", lines({1: "-4"}), "line 2", "-4")
    case("zero-vertices.off", "0\n0\n", "line 1")
    case("zero-tets.off", lines({1: "0"}), "line 2")
    case("absurd-vertices.off", lines({0: "1000000000000000"}), "1000000000000000", "bytes")
    case("absurd-tets.off", lines({1: "1000000000000000"}), "1000000000000000", "bytes")
    case("overflow-count.off", lines({0: "99999999999999999999999"}), "line 1")
    case("three-counts.off", "6 4 1\n" + "\n".join(good[2:]) + "\n", "line 1")
    case("index-too-large.off", lines({11: "0 1 2 6"}), "line 12", "6 out of range [0, 5]",
         "tetrahedron 3")
    case("index-negative.off", lines({8: "-1 1 2 3"}), "line 9", "-1 out of range")
    case("nan-coordinate.off", lines({3: "0.0 nan 0.0 0.25"}), "line 4",
         "non-finite coordinate at vertex 1")
    case("inf-coordinate.off", lines({7: "-inf 0 0 1"}), "line 8",
         "non-finite coordinate at vertex 5")
    case("huge-coordinate.off", lines({2: "1e400 0 0 1"}), "line 3",
         "non-finite coordinate at vertex 0")
    case("ragged-vertices.off", lines({4: "1 2 3"}), "line 5", "vertex 2", "expected 4")
    case("two-values.off", lines({2: "1 2"}), "line 3", "vertex 0")
    case("extra-index.off", lines({9: "0 1 2 3 4"}), "line 10", "expected 4")
    case("long-line.off", lines({2: " ".join(["1"] * 5000)}), "line 3")
    print("OFF errors: ok")


# --------------------------------------------------------------------- TetGen round trips
def tetgen_files(tmp, base, first=1, attributes=2, markers=1, nodes_per_tet=4, regions=1,
                 header_fields=None, decorate=False, node_lines=None, ele_lines=None):
    """Writes BASE.node and BASE.ele for POINTS/TETS; returns the expected arrays."""
    points = list(POINTS)
    tets = [list(t) for t in TETS]
    if nodes_per_tet == 10:  # mid-edge nodes, appended to the points
        for t in tets:
            for a, b in ((0, 1), (1, 2), (0, 2), (0, 3), (1, 3), (2, 3)):
                pa, pb = POINTS[t[a]], POINTS[t[b]]
                points.append(tuple((pa[k] + pb[k]) / 2 for k in range(3)))
                t.append(len(points) - 1)
    attr = [[0.5 * i + 1.25 * a - 3 for i in range(len(points))] for a in range(attributes)]
    marker = [(i % 3) - 1 for i in range(len(points))]
    region = [[10.0 * t + r for t in range(len(tets))] for r in range(regions)]
    node = ["# TetGen node file"] if decorate else []
    header = [len(points), 3, attributes, markers]
    node.append(" ".join(str(v) for v in header[:header_fields or 4]))
    for i, p in enumerate(points):
        values = [str(i + first)] + [repr(c) for c in p] + [repr(a[i]) for a in attr]
        values += [str(marker[i])] if markers else []
        node.append("  ".join(values) + ("   # point" if decorate else ""))
        if decorate and i == 1:
            node += ["", "  # between the points", "\t"]
    if decorate:
        node.append("# Generated by a test")
    ele = ["%d %d %d" % (len(tets), nodes_per_tet, regions)]
    if header_fields == 1:
        ele = ["%d" % len(tets)]
    for t, ids in enumerate(tets):
        values = [str(t + first)] + [str(v + first) for v in ids] + [repr(r[t]) for r in region]
        ele.append(" ".join(values))
    if node_lines:
        node_lines(node)
    if ele_lines:
        ele_lines(ele)
    write(os.path.join(tmp, base + ".node"), "\n".join(node) + "\n")
    write(os.path.join(tmp, base + ".ele"), "\n".join(ele) + "\n")
    return points, [tuple(t[:4]) for t in tets], attr, marker, region


def test_tetgen_round_trips(tmp):
    TG = tetflow.vtkTetGenMeshReader
    cases = [dict(first=1), dict(first=0), dict(first=1, decorate=True),
             dict(first=0, attributes=0, markers=0, regions=0, header_fields=1),
             dict(first=1, attributes=1, markers=0, regions=2),
             dict(first=1, nodes_per_tet=10, attributes=1, markers=1, regions=0)]
    for n, kw in enumerate(cases):
        base = os.path.join(tmp, "mesh%d" % n)
        points, tets, attr, marker, region = tetgen_files(tmp, "mesh%d" % n, **kw)
        for name in (base, base + ".node", base + ".ele"):
            r = expect_ok(TG, name)
            assert r.points() == points, (name, r.points())
            assert r.cells() == tets, (name, r.cells())
            assert r.reader.GetIndexBase() == kw["first"]
            assert r.reader.GetNodesPerTetrahedron() == kw.get("nodes_per_tet", 4)
            pd, cd = r.output.GetPointData(), r.output.GetCellData()
            nattr = kw.get("attributes", 2)
            for a in range(nattr):
                assert r.point_array("Attribute%d" % a) == attr[a], (name, a)
            if nattr:
                assert pd.GetScalars().GetName() == "Attribute0"
            else:
                assert pd.GetScalars() is None
            if kw.get("markers", 1):
                assert r.point_array("BoundaryMarker") == marker
            else:
                assert pd.GetArray("BoundaryMarker") is None
            nregions = kw.get("regions", 1)
            assert cd.GetNumberOfArrays() == nregions
            for k in range(nregions):
                array = "RegionAttribute" if k == 0 else "RegionAttribute%d" % k
                assert r.cell_array(array) == region[k], (name, array)
    print("TetGen round trips: ok")


def test_tetgen_errors(tmp):
    TG = tetflow.vtkTetGenMeshReader
    count = [0]

    def case(fragments, file_fragment=".node", **kw):
        count[0] += 1
        base = "bad%d" % count[0]
        tetgen_files(tmp, base, **kw)
        return expect_error(TG, os.path.join(tmp, base), base + file_fragment, *fragments)

    def set_line(index, text):
        def edit(lines):
            lines[index] = text
        return edit

    def truncate(n, pad=False):
        def edit(lines):
            del lines[n:]
            if pad:  # long enough to pass the size check, so that the end of file is met
                lines.append("#" + "-" * 200)
        return edit

    expect_error(TG, None, "FileName")
    expect_error(TG, os.path.join(tmp, "nothing"), "nothing.node")
    tetgen_files(tmp, "noele")
    os.remove(os.path.join(tmp, "noele.ele"))
    expect_error(TG, os.path.join(tmp, "noele.node"), "noele.ele")
    tetgen_files(tmp, "nonode")
    os.remove(os.path.join(tmp, "nonode.node"))
    expect_error(TG, os.path.join(tmp, "nonode.ele"), "nonode.node")
    case(["empty"], node_lines=truncate(0))
    case(["empty"], ".ele", ele_lines=truncate(0))
    case(["line 1", "dimension 2"], node_lines=set_line(0, "6 2 2 1"))
    case(["line 1", "dimension 4"], node_lines=set_line(0, "6 4 2 1"))
    case(["line 1", "-6"], node_lines=set_line(0, "-6 3 2 1"))
    case(["line 1", "attributes"], node_lines=set_line(0, "6 3 -2 1"))
    case(["line 1", "boundary markers"], node_lines=set_line(0, "6 3 2 7"))
    case(["line 1", "1000000000000000", "bytes"],
         node_lines=set_line(0, "1000000000000000 3 2 1"))
    case(["line 1", "1000000000000000", "bytes"], ".ele",
         ele_lines=set_line(0, "1000000000000000 4 1"))
    case(["line 1", "-4"], ".ele", ele_lines=set_line(0, "-4 4 1"))
    case(["line 1", "nodes per tetrahedron 8"], ".ele", ele_lines=set_line(0, "4 8 1"))
    case(["line 7", "end of file", "after 4 of 6 points"], node_lines=truncate(5, True))
    case(["line 6", "end of file", "after 3 of 4 tetrahedra"], ".ele", ele_lines=truncate(4, True))
    case(["line 1", "6 points", "can hold"], node_lines=truncate(2))
    case(["line 1", "4 tetrahedra", "can hold"], ".ele", ele_lines=truncate(2))
    case(["line 3", "non-finite coordinate at vertex 2"],
         node_lines=set_line(2, "2 0.0 inf 0.0 1 2 0"))
    case(["line 2", "non-finite coordinate at vertex 0"], first=0,
         node_lines=set_line(1, "0 nan 0.0 0.0 1 2 0"))
    case(["line 2", "first point index is 5"], node_lines=set_line(1, "5 0 0 0 1 2 0"))
    case(["line 4", "point index 7", "consecutive"], node_lines=set_line(3, "7 0 0 0 1 2 0"))
    case(["line 3", "expected 6"], node_lines=set_line(2, "2 0 0 0 1 2"))
    case(["line 3", "'zero'"], node_lines=set_line(2, "2 zero 0 0 1 2 0"))
    case(["line 3", "'1.5'", "boundary marker"], node_lines=set_line(2, "2 0 0 0 1 2 1.5"))
    case(["line 1"], node_lines=set_line(0, "hello tetgen"))
    case(["line 2", "node index 0 out of range [1, 6]", "tetrahedron 1"], ".ele",
         ele_lines=set_line(1, "1 0 2 3 4 0.0"))
    case(["line 3", "node index 7 out of range"], ".ele", ele_lines=set_line(2, "2 2 3 4 7 1.0"))
    case(["line 2", "node index 6 out of range [0, 5]"], ".ele", first=0,
         ele_lines=set_line(1, "0 0 1 2 6 0.0"))
    case(["line 3", "expected 5"], ".ele", ele_lines=set_line(2, "2 2 3 4 5"))
    case(["line 3", "'abc'"], ".ele", ele_lines=set_line(2, "2 2 3 abc 5 1.0"))
    case(["line 3", "tetrahedron index 9"], ".ele", ele_lines=set_line(2, "9 2 3 4 5 1.0"))
    print("TetGen errors: ok")


# --------------------------------------------------------------------- corruption
def test_corruption(tmp):
    """Every truncation and many random corruptions: success, or an error and empty output."""
    rng = random.Random(20240601)
    OFF, TG = tetflow.vtkOFFTetrahedraReader, tetflow.vtkTetGenMeshReader
    off = off_text(2, 2).encode()
    tetgen_files(tmp, "fuzz")
    node = open(os.path.join(tmp, "fuzz.node"), "rb").read()
    ele = open(os.path.join(tmp, "fuzz.ele"), "rb").read()
    junk = [b"", b"\0", b"#", b"\n", b"-", b"nan", b"1e999", b"9999999999999999999", b" ", b"x",
            b"\xff\xfe", b"0x1p3", b"+", b"."]

    def mutate(data):
        data = bytearray(data)
        for _ in range(rng.randint(1, 4)):
            at = rng.randrange(len(data) + 1)
            data[at:at + rng.randint(0, 3)] = rng.choice(junk)
        return bytes(data)

    def check(reader_class, path):
        r = Read(reader_class, path)
        if r.errors:
            assert r.output.GetNumberOfCells() == 0 and r.output.GetNumberOfPoints() == 0, path
        else:
            n = r.output.GetNumberOfPoints()
            for tet in r.cells():
                assert all(0 <= v < n for v in tet), (path, tet)
        return bool(r.errors)

    failures = 0
    off_path = os.path.join(tmp, "fuzz.off")
    for cut in range(len(off)):
        write(off_path, off[:cut], "wb")
        failures += check(OFF, off_path)
    for _ in range(300):
        write(off_path, mutate(off), "wb")
        failures += check(OFF, off_path)
    mesh = os.path.join(tmp, "fuzzed")
    for cut in range(0, len(node), 3):
        write(mesh + ".node", node[:cut], "wb")
        write(mesh + ".ele", ele, "wb")
        failures += check(TG, mesh)
    for cut in range(0, len(ele), 3):
        write(mesh + ".node", node, "wb")
        write(mesh + ".ele", ele[:cut], "wb")
        failures += check(TG, mesh)
    for _ in range(300):
        write(mesh + ".node", mutate(node) if rng.random() < 0.5 else node, "wb")
        write(mesh + ".ele", mutate(ele) if rng.random() < 0.5 else ele, "wb")
        failures += check(TG, mesh)
    assert failures > 0
    print("corruption: ok (%d reads failed cleanly)" % failures)


def main():
    test_spx()
    with tempfile.TemporaryDirectory() as tmp:
        test_off_round_trips(tmp)
        test_off_errors(tmp)
        test_tetgen_round_trips(tmp)
        test_tetgen_errors(tmp)
        test_corruption(tmp)
    print("TestReaders: all passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
