"""Reading input datasets by file name, and writing outputs atomically."""

import os
import tempfile

from vtkmodules.vtkCommonCore import vtkCommand, vtkOutputWindow
from vtkmodules.vtkCommonDataModel import vtkDataSet, vtkMultiBlockDataSet, vtkCompositeDataSet
from vtkmodules.vtkFiltersCore import vtkAppendFilter


class TetFlowError(Exception):
    """A user-facing error: printed as 'tetflow: error: ...' by the command."""


class _ErrorCatcher:
    """Collects VTK error events of an algorithm instead of printing them."""

    def __init__(self, algorithm):
        self.messages = []
        algorithm.AddObserver(vtkCommand.ErrorEvent, self)
        algorithm.AddObserver(vtkCommand.WarningEvent, self._warning)

    def __call__(self, obj, event, calldata=None):
        self.messages.append(str(calldata) if calldata else "unknown error")

    __call__.CallDataType = 'string0'

    def _warning(self, obj, event, calldata=None):
        pass

    _warning.CallDataType = 'string0'

    def check(self, what):
        if self.messages:
            text = " ".join(m.strip().splitlines()[-1] for m in self.messages if m.strip())
            raise TetFlowError("%s: %s" % (what, text or "failed"))


def run(algorithm, what):
    """Updates an algorithm, turning VTK errors into TetFlowError."""
    catcher = _ErrorCatcher(algorithm)
    algorithm.Update()
    catcher.check(what)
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
        append = vtkAppendFilter()
        it = data.NewIterator()
        it.InitTraversal()
        count = 0
        while not it.IsDoneWithTraversal():
            block = it.GetCurrentDataObject()
            if isinstance(block, vtkDataSet) and block.GetNumberOfCells() > 0:
                append.AddInputData(block)
                count += 1
            it.GoToNextItem()
        if count == 0:
            raise TetFlowError("%s: the file holds no cells" % what)
        append.Update()
        return append.GetOutput()
    raise TetFlowError("%s: unsupported data type %s" % (what, data.GetClassName()))


def read_dataset(path, q=None, progress=None):
    """Returns a vtkDataSet read from path, choosing the reader by extension.

    .vtu (XML unstructured grid), .vtk (legacy), .ex2/.exo/.e (Exodus II),
    PLOT3D (.bin/.xyz/.x/.p3d, with q naming the solution file), .off (the
    ZSweep/HAVS tetrahedral format), .node/.ele (TetGen).
    """
    import tetflow
    if not os.path.exists(path):
        raise TetFlowError("%s: no such file" % path)
    if os.path.isdir(path):
        raise TetFlowError("%s: is a directory" % path)
    if os.path.getsize(path) == 0:
        raise TetFlowError("%s: the file is empty" % path)
    ext = os.path.splitext(path)[1].lower()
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
        if not reader.CanReadFile(path):
            raise TetFlowError("%s: not an Exodus II file" % path)
        reader.SetFileName(path)
        reader.UpdateInformation()
        for kind in (vtkExodusIIReader.NODAL, vtkExodusIIReader.ELEM_BLOCK):
            for i in range(reader.GetNumberOfObjectArrays(kind)):
                reader.SetObjectArrayStatus(kind, reader.GetObjectArrayName(kind, i), 1)
        reader.SetAllArrayStatus(vtkExodusIIReader.NODAL, 1)
        reader.SetAllArrayStatus(vtkExodusIIReader.ELEM_BLOCK_ELEM_CONN, 1)
    elif ext in (".bin", ".xyz", ".x", ".p3d", ".q"):
        from vtkmodules.vtkIOParallel import vtkMultiBlockPLOT3DReader
        if q is None:
            raise TetFlowError("%s: PLOT3D needs the solution file: pass --q FILE" % path)
        if not os.path.exists(q):
            raise TetFlowError("%s: no such file" % q)
        reader = vtkMultiBlockPLOT3DReader()
        reader.SetXYZFileName(path)
        reader.SetQFileName(q)
        reader.AutoDetectFormatOn()
        reader.SetIBlanking(1 if "post" in os.path.basename(path).lower() else 0)
        # Every PLOT3D function that the reader derives, so --array can pick one.
        for fn in (100, 110, 120, 130, 140, 144, 153, 163, 170, 184, 200, 201, 202, 210, 211, 212):
            reader.AddFunction(fn)
    elif ext == ".off":
        reader = tetflow.vtkOFFTetrahedraReader()
        reader.SetFileName(path)
    elif ext in (".node", ".ele"):
        reader = tetflow.vtkTetGenMeshReader()
        reader.SetFileName(path)
    else:
        raise TetFlowError("%s: unknown file type '%s' (expected .vtu, .vtk, .ex2/.exo/.e, "
                           "PLOT3D .bin/.xyz with --q, .off, .node/.ele)" % (path, ext))
    if progress:
        progress.watch(reader, "reading")
    run(reader, path)
    data = _merge_blocks(reader.GetOutputDataObject(0), path)
    if data.GetNumberOfCells() == 0 or data.GetNumberOfPoints() == 0:
        raise TetFlowError("%s: the file holds no cells" % path)
    return data


def atomic_output(path):
    """A temporary file name next to path, for writing then os.replace()."""
    directory = os.path.dirname(os.path.abspath(path))
    if not os.path.isdir(directory):
        raise TetFlowError("%s: the directory does not exist" % path)
    fd, tmp = tempfile.mkstemp(prefix=".tetflow-", suffix=os.path.splitext(path)[1], dir=directory)
    os.close(fd)
    # mkstemp makes the file private; an output gets the usual permissions.
    umask = os.umask(0)
    os.umask(umask)
    os.chmod(tmp, 0o666 & ~umask)
    return tmp
