"""The command's input read in a child process (python -m
tetflow.isolated_read PATH Q OUT LIMIT), so that a corrupt file that
crashes one of VTK's readers, or makes it ask for more memory than there is,
is an error of the command, not its crash: the child reads the file with
read_dataset under an address-space limit, checks that the cells' lists
fit the points (VTK's readers accept offsets past the connectivity, which
later reads run off), and hands the dataset back as a binary VTK XML file.
Exit status: 0 written, 3 a TetFlowError (its message on stdout), anything
else a crash."""

import os
import resource
import sys


def check_cells(data, path):
    """TetFlowError unless every cell's point ids index the points and an
    unstructured grid's offsets run within its connectivity."""
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid
    from vtkmodules.util import numpy_support as ns
    from .io import TetFlowError
    if not isinstance(data, vtkUnstructuredGrid) or data.GetCells() is None:
        return
    cells = data.GetCells()
    offsets = ns.vtk_to_numpy(cells.GetOffsetsArray())
    connectivity = ns.vtk_to_numpy(cells.GetConnectivityArray())
    if len(offsets) == 0:
        return
    if offsets[0] != 0 or (len(offsets) > 1 and (offsets[1:] < offsets[:-1]).any()) or \
            offsets[-1] != len(connectivity):
        raise TetFlowError("%s: corrupt cells: their point lists do not fit the connectivity (%d ids for "
                           "offsets up to %d)" % (path, len(connectivity), int(offsets.max())))
    if len(connectivity) and (connectivity.min() < 0 or connectivity.max() >= data.GetNumberOfPoints()):
        raise TetFlowError("%s: corrupt cells: point ids from %d to %d, with %d points"
                           % (path, int(connectivity.min()), int(connectivity.max()), data.GetNumberOfPoints()))


def main(argv):
    path, q, out, limit = argv[1], argv[2] or None, argv[3], int(argv[4])
    if limit > 0:
        resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    from vtkmodules.vtkCommonCore import vtkFileOutputWindow, vtkOutputWindow
    from vtkmodules.vtkIOXML import vtkXMLDataSetWriter
    from .io import TetFlowError, read_dataset
    # VTK's warnings to a file: a truncated legacy file says "Error reading
    # ascii/binary data" there, and its arrays would be garbage.
    log = out + ".log"
    window = vtkFileOutputWindow()
    window.SetFileName(log)
    window.FlushOn()
    vtkOutputWindow.SetInstance(window)
    try:
        data = read_dataset(path, q)
        said = []
        if os.path.exists(log):  # (made at the first message)
            with open(log, errors="replace") as f:
                said = [line.strip() for line in f if "Error reading" in line]
        if said:
            raise TetFlowError("%s: truncated or corrupt: %s" % (path, said[0].split(": ", 1)[-1]))
        check_cells(data, path)
        writer = vtkXMLDataSetWriter()
        writer.SetInputData(data)
        writer.SetFileName(out)
        writer.SetDataModeToAppended()
        writer.EncodeAppendedDataOff()
        writer.SetCompressorTypeToNone()
        if not writer.Write():
            raise TetFlowError("%s: could not be passed on (temporary file)" % path)
    except TetFlowError as error:
        sys.stdout.write(str(error))
        sys.stdout.flush()
        os._exit(3)
    except MemoryError:
        sys.stdout.write("%s: reading it needs more memory than there is (a corrupt size?)" % path)
        sys.stdout.flush()
        os._exit(3)
    sys.stdout.flush()
    os._exit(0)


if __name__ == "__main__":
    main(sys.argv)
