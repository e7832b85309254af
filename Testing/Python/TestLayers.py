"""`tetflow render --renderers R --layers OUT.exr`: one multi-part OpenEXR file,
a part per board plus the composite, readable by OpenEXR's own exrheader and
by Examples/ReadLayers.py, whose re-composition in the stored order equals
the stored composite."""

import os
import subprocess
import sys
import tempfile

from tetflow_testing import DATA, check

EXAMPLE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "Examples", "ReadLayers.py")


def run(*args):
    return subprocess.run(list(args), capture_output=True, text=True, timeout=600)


with tempfile.TemporaryDirectory() as tmp:
    png, exr = os.path.join(tmp, "out.png"), os.path.join(tmp, "layers.exr")
    for boards in (1, 5, 16):
        p = run(sys.executable, "-m", "tetflow.cli", "render", os.path.join(DATA, "spx", "spx.off"), "-o", png,
                "--size", "200x160", "--renderers", str(boards), "--layers", exr)
        check(p.returncode == 0 and os.path.exists(exr), "R=%d: render with layers (%s)" % (boards, p.stderr.strip()))
        h = run("exrheader", exr)
        names = [l for l in h.stdout.splitlines() if l.startswith("name ")]
        check(h.returncode == 0 and len(names) == boards + 1, "R=%d: exrheader reads %d parts" % (boards, len(names)))
        e = run(sys.executable, EXAMPLE, exr, os.path.join(tmp, "sheet.png"))
        check(e.returncode == 0, "R=%d: the example composites the layers back (%s)" % (boards, e.stdout.strip().splitlines()[-1]))
        os.unlink(exr)
    p = run(sys.executable, "-m", "tetflow.cli", "render", "demo", "-o", png, "--renderers", "3", "--layers", exr,
            "--layers-half")
    h = run("exrheader", exr)
    check(p.returncode == 0 and "16-bit floating-point" in h.stdout, "half-float layers")
    # The example reads them back within half floats' bound (it failed on every half-float file).
    e = run(sys.executable, EXAMPLE, exr)
    check(e.returncode == 0 and "half floats" in e.stdout,
          "half-float layers: the example composites them back (%s)" % e.stdout.strip().splitlines()[-1])
    # A file rewritten after ReadInformation(): GetPart refuses, rather than
    # hand out a part under another's name.
    import vtk
    import tetflow
    reader = tetflow.vtkMultiPartEXRReader()
    reader.SetFileName(exr)
    check(reader.ReadInformation() and reader.GetNumberOfParts() == 4 and reader.GetPartHalfFloat(0),
          "half-float layers: 4 parts, read as half floats")
    writer = tetflow.vtkMultiPartEXRWriter()
    writer.SetFileName(exr)
    one = vtk.vtkImageData()
    reader.GetPart(3, one)
    writer.AddPart("only", one)
    check(writer.Write(), "the file rewritten with one part")
    errors = []
    reader.AddObserver("ErrorEvent", lambda o, e: errors.append(e))
    check(not reader.GetPart(0, vtk.vtkImageData()) and errors, "GetPart after the file changed: an error")
    os.unlink(exr)
    chart = os.path.join(tmp, "timeline.png")
    p = run(sys.executable, "-m", "tetflow.cli", "render", "demo", "-o", png, "--renderers", "6",
            "--topology", "binary-swap", "--timeline", chart)
    with open(chart, "rb") as f:
        check(p.returncode == 0 and f.read(8) == b"\x89PNG\r\n\x1a\n", "timeline chart written (%s)" % p.stderr.strip())
    p = run(sys.executable, "-m", "tetflow.cli", "render", "demo", "-o", png, "--layers", os.path.join(tmp, "no", "x.exr"))
    check(p.returncode == 2 and p.stderr.startswith("tetflow: error:"), "layers into a missing directory: an error")
