"""Reading input datasets by file name, and writing outputs atomically."""

import contextlib
import os
import re
import shutil
import stat
import sys
import tempfile

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkDataSet, vtkCompositeDataSet
from vtkmodules.vtkFiltersCore import vtkAppendFilter


class TetFlowError(Exception):
    """A user-facing error: printed as 'tetflow: error: ...' by the command."""


class _ErrorCatcher:
    """Collects VTK error events of an algorithm instead of printing them."""

    # (VTK reads the call data's type from the observer itself: for an
    # instance, from its class, not from its __call__.)
    CallDataType = 'string0'

    def __init__(self, algorithm):
        self.messages = []
        algorithm.AddObserver(vtkCommand.ErrorEvent, self)
        algorithm.AddObserver(vtkCommand.WarningEvent, self._warning)

    def __call__(self, obj, event, calldata=None):
        self.messages.append(str(calldata) if calldata else "")

    def _warning(self, obj, event, calldata=None):
        pass

    _warning.CallDataType = 'string0'

    def check(self, what, failure="failed"):
        """TetFlowError('what: message') if an error came (the message's
        last line, less VTK's 'vtkClass (0x...): ' prefix)."""
        if self.messages:
            lines = [m.strip().splitlines()[-1] for m in self.messages if m.strip()]
            text = " ".join(re.sub(r"^\w+ \(0x[0-9a-fA-F]+\): ", "", line) for line in lines)
            raise TetFlowError("%s: %s" % (what, text or failure))


def run(algorithm, what, failure="failed"):
    """Updates an algorithm, turning VTK errors into TetFlowError (failure:
    the words for an error that came without a message)."""
    catcher = _ErrorCatcher(algorithm)
    algorithm.Update()
    catcher.check(what, failure)
    return algorithm


def _merge_blocks(data, what):
    if isinstance(data, vtkDataSet):
        return data
    if isinstance(data, vtkCompositeDataSet):
        blocks = []
        it = data.NewIterator()
        it.InitTraversal()
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            if isinstance(block, vtkDataSet) and block.GetNumberOfCells() > 0:
                blocks.append(block)
            it.GoToNextItem()
        if len(blocks) == 1:
            # Keep a single structured block structured: it then splits into
            # the classic alternating five tetrahedra per hexahedron.
            return blocks[0]
        if not blocks:
            raise TetFlowError("%s: the file holds no cells" % what)
        append = vtkAppendFilter()
        for block in blocks:
            append.AddInputData(block)
        append.Update()
        return append.GetOutput()
    raise TetFlowError("%s: unsupported data type %s" % (what, data.GetClassName()))


def read_dataset(path, q=None, progress=None, isolated=False):
    """Returns a vtkDataSet read from path, choosing the reader by extension.

    .vtu (XML unstructured grid), .vtk (legacy), .ex2/.exo/.e (Exodus II),
    PLOT3D (.bin/.xyz/.x/.p3d, with q naming the solution file), .off (the
    ZSweep/HAVS tetrahedral format), .node/.ele (TetGen).  With isolated
    (the command), in a child process (tetflow.isolated_read): a reader's
    crash or runaway allocation on a corrupt file is then an error.
    """
    import tetflow
    if not os.path.exists(path):
        raise TetFlowError("%s: no such file" % path)
    if os.path.isdir(path):
        raise TetFlowError("%s: is a directory" % path)
    if not stat.S_ISREG(os.stat(path).st_mode):
        raise TetFlowError("%s: not a regular file" % path)
    if os.path.getsize(path) == 0:
        raise TetFlowError("%s: the file is empty" % path)
    ext = os.path.splitext(path)[1].lower()
    plot3d = (".bin", ".xyz", ".x", ".p3d", ".q")
    known = (".vtu", ".vtk", ".ex2", ".exo", ".e", ".exii", ".g", ".off", ".node", ".ele") + plot3d
    if q is not None and ext not in plot3d:
        raise TetFlowError("%s: --q names a PLOT3D solution file, for a PLOT3D grid file (.bin/.xyz), not '%s'"
                           % (path, ext or "no extension"))
    if ext not in known:
        raise TetFlowError("%s: unknown file type '%s' (expected .vtu, .vtk, .ex2/.exo/.e, "
                           "PLOT3D .bin/.xyz with --q, .off, .node/.ele)" % (path, ext))
    if ext in plot3d and q is None:
        raise TetFlowError("%s: PLOT3D needs the solution file: pass --q FILE" % path)
    if q is not None and not os.path.exists(q):
        raise TetFlowError("%s: no such file" % q)
    if isolated:
        return _read_in_child(path, q)
    if ext == ".vtu":
        from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
        reader = vtkXMLUnstructuredGridReader()
        reader.SetFileName(path)
    elif ext == ".vtk":
        from vtkmodules.vtkIOLegacy import vtkDataSetReader
        reader = vtkDataSetReader()
        reader.SetFileName(path)
        reader.ReadAllScalarsOn()
        reader.ReadAllVectorsOn()
        reader.ReadAllFieldsOn()
    elif ext in (".ex2", ".exo", ".e", ".exii", ".g"):
        from vtkmodules.vtkIOExodus import vtkExodusIIReader
        reader = vtkExodusIIReader()
        # (NetCDF's library prints its own complaints about other files.)
        with open(path, "rb") as f:
            magic = f.read(8)
        if not (magic[:3] == b"CDF" and magic[3:4] in (b"\x01", b"\x02", b"\x05")) and magic != b"\x89HDF\r\n\x1a\n":
            raise TetFlowError("%s: not an Exodus II file (not NetCDF)" % path)
        with quiet_stderr():
            readable = reader.CanReadFile(path)
        if not readable:
            raise TetFlowError("%s: not an Exodus II file" % path)
        reader.SetFileName(path)
        reader.UpdateInformation()
        for kind in (vtkExodusIIReader.NODAL, vtkExodusIIReader.ELEM_BLOCK):
            for i in range(reader.GetNumberOfObjectArrays(kind)):
                reader.SetObjectArrayStatus(kind, reader.GetObjectArrayName(kind, i), 1)
        reader.SetAllArrayStatus(vtkExodusIIReader.NODAL, 1)
        reader.SetAllArrayStatus(vtkExodusIIReader.ELEM_BLOCK_ELEM_CONN, 1)
    elif ext in plot3d:
        from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
        reader = vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(path)
        reader.SetQFileName(q)
        # (Byte order, precision, multiple grids and IBlanking read from the
        # file itself: Oxygen Post's grid has IBlanking, Blunt Fin's none,
        # whatever IBlanking is set to.)
        reader.AutoDetectFormatOn()
        # Every PLOT3D function that the reader derives, so --array can pick one.
        for fn in (100, 110, 120, 130, 140, 144, 153, 163, 170, 184, 200, 201, 202, 210, 211, 212):
            reader.AddFunction(fn)
    elif ext == ".off":
        reader = tetflow.vtkOFFTetrahedraReader()
        reader.SetFileName(path)
    else:  # .node, .ele
        reader = tetflow.vtkTetGenMeshReader()
        reader.SetFileName(path)
    if progress:
        progress.watch(reader, "reading")
    run(reader, path, "could not be read")
    data = reader.GetOutputDataObject(0)
    if data is None:
        raise TetFlowError("%s: could not be read" % path)
    data = _merge_blocks(data, path)
    if data.GetNumberOfCells() == 0 or data.GetNumberOfPoints() == 0:
        raise TetFlowError("%s: the file holds no cells" % path)
    return data


def available_memory():
    """Bytes that can be allocated without swapping: Linux's MemAvailable
    (free memory and the page cache that can be dropped; the free pages
    alone would refuse a size on a machine whose cache holds the rest),
    else the free pages, else None."""
    try:
        with open("/proc/meminfo") as f:
            for line in f:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    try:
        return os.sysconf("SC_AVPHYS_PAGES") * os.sysconf("SC_PAGE_SIZE")
    except (ValueError, OSError):
        return None


def _read_in_child(path, q):
    """read_dataset in a child process, under an address-space limit of
    most of the memory available (see tetflow.isolated_read)."""
    import subprocess
    from vtkmodules.vtkIOXML import vtkXMLGenericDataObjectReader
    available = available_memory()
    # (Above what the interpreter and VTK's libraries map at start.)
    limit = int(0.85 * available) + (2 << 30) if available else 0
    if "libasan" in os.environ.get("LD_PRELOAD", ""):
        limit = 0  # (AddressSanitizer maps terabytes of shadow memory: the tests' sanitized run)
    with tempfile.TemporaryDirectory(prefix="tetflow-read-") as tmp:
        out = os.path.join(tmp, "input.vtkxml")
        child = subprocess.run([sys.executable, "-m", "tetflow.isolated_read", path, q or "", out, str(limit)],
                               stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, errors="replace")
        if child.returncode == 3:
            raise TetFlowError(child.stdout.strip() or "%s: could not be read" % path)
        if child.returncode != 0 or not os.path.exists(out):
            how = ("killed by signal %d" % -child.returncode if child.returncode < 0
                   else "exit status %d" % child.returncode)
            raise TetFlowError("%s: the reader failed (%s): the file is corrupt, or not what its extension says"
                               % (path, how))
        reader = vtkXMLGenericDataObjectReader()
        reader.SetFileName(out)
        run(reader, path, "could not be read back")
        data = reader.GetOutputDataObject(0)
        if not isinstance(data, vtkDataSet):
            raise TetFlowError("%s: could not be read back" % path)
        copy = data.NewInstance()
        copy.ShallowCopy(data)
        return copy


def check_json_file(path, most=64 << 20):
    """ValueError unless path is a regular file of at most `most` bytes (a
    colour map or a report: /dev/zero would be read until memory ran out)."""
    mode = os.stat(path).st_mode
    if not stat.S_ISREG(mode):
        raise ValueError("not a regular file")
    if os.path.getsize(path) > most:
        raise ValueError("%d bytes, more than the %d a JSON file here may hold" % (os.path.getsize(path), most))


@contextlib.contextmanager
def quiet_stderr():
    """The process's stderr (file descriptor 2, where C libraries such as
    libpng and NetCDF print) sent to /dev/null while inside."""
    sys.stderr.flush()
    saved = os.dup(2)
    try:
        with open(os.devnull, "w") as null:
            os.dup2(null.fileno(), 2)
        yield
    finally:
        os.dup2(saved, 2)
        os.close(saved)


def check_outputs(outputs, inputs=()):
    """Refuses, before any work, outputs that cannot be written: in a
    directory that does not exist, a directory themselves, one file named
    twice, or an input (which the output would destroy)."""
    # What each real path already is: an input, then the outputs so far.
    taken = {os.path.realpath(i): "an input" for i in inputs if i and os.path.exists(i)}
    for out in outputs:
        if os.path.isdir(out):
            raise TetFlowError("%s: is a directory" % out)
        if not os.path.isdir(os.path.dirname(os.path.abspath(out))):
            raise TetFlowError("%s: the directory does not exist" % out)
        real = os.path.realpath(out)
        if real in taken:
            raise TetFlowError("%s: is also %s; refusing to write over it" % (out, taken[real]))
        taken[real] = "an output named before it"


class OutputFiles:
    """A command's output files, all or none: each is written under a
    temporary name beside it (temporary(path)) and renamed into place when
    the block ends without an error, one after another; an error removes
    them all, so that a failure leaves no output, and none half-written.
    (A device or FIFO named as an output gets the temporary file's bytes
    copied into it: renamed over, it would be replaced, and VTK's writers
    delete the file they fail to write, which as root removed /dev/full.)"""

    def __init__(self):
        self._pending = []
        self._copied = []

    def __enter__(self):
        return self

    def temporary(self, path):
        if os.path.exists(path) and not stat.S_ISREG(os.stat(path).st_mode):
            fd, tmp = tempfile.mkstemp(prefix="tetflow-", suffix=os.path.splitext(path)[1])
            os.close(fd)
            self._copied.append((tmp, path))
            return tmp
        tmp = atomic_output(path)
        self._pending.append((tmp, path))
        return tmp

    def __exit__(self, kind, value, traceback):
        failed = None  # the device being written
        try:
            if kind is None:
                # On disk before the renames, so that a crash after them
                # cannot leave an empty or partial file under a name.
                for tmp, _ in self._pending:
                    fd = os.open(tmp, os.O_RDONLY)
                    try:
                        os.fsync(fd)
                    finally:
                        os.close(fd)
                # (The devices first: a device that refuses its bytes
                # then leaves no file renamed into place.)
                for tmp, path in self._copied:
                    failed = path
                    with open(tmp, "rb") as source, open(path, "wb") as sink:
                        shutil.copyfileobj(source, sink)
                for tmp, path in self._pending:
                    os.replace(tmp, path)
        except OSError as error:
            value = error
            if not error.filename:
                error.filename = failed
        finally:
            for tmp, _ in self._pending + self._copied:
                if os.path.exists(tmp):
                    os.unlink(tmp)
        if isinstance(value, OSError):
            # (A write's failure names the output, not its temporary file;
            # one without a file name, the outputs.)
            names = dict(self._pending + self._copied)
            name = names.get(value.filename, value.filename) or ", ".join(names.values())
            raise TetFlowError("%s: cannot be written: %s" % (name, value.strerror or value)) from value
        return False


def write_atomically(path, writer):
    """writer(name) writes one output; it appears at path only if it succeeds."""
    with OutputFiles() as outputs:
        writer(outputs.temporary(path))


def atomic_output(path):
    """A temporary file name next to path, for writing then os.replace()."""
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise TetFlowError("%s: the directory does not exist" % path)
    if os.path.isdir(path):
        raise TetFlowError("%s: is a directory" % path)
    try:
        fd, tmp = tempfile.mkstemp(prefix=".tetflow-", suffix=os.path.splitext(path)[1], dir=directory)
    except OSError as error:
        raise TetFlowError("%s: cannot be written: %s" % (path, error.strerror or error)) from error
    os.close(fd)
    # mkstemp makes the file private; an output gets the usual permissions.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return tmp
