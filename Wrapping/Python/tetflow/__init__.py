"""TetFlow: exact projected-tetrahedra volume rendering on composition networks.

Every wrapped class is at the top level: ``tetflow.vtkCompositionNetworkVolumeMapper``,
``tetflow.vtkCompositionNetworkImageFilter``, the visibility sorts, the readers and filters.
"""

# The VTK modules our classes derive from must be imported first.
import vtkmodules.vtkCommonCore  # noqa: F401
import vtkmodules.vtkCommonDataModel  # noqa: F401
import vtkmodules.vtkCommonExecutionModel  # noqa: F401
import vtkmodules.vtkRenderingCore  # noqa: F401
import vtkmodules.vtkRenderingVolume  # noqa: F401

from .tetflowFilters import *  # noqa: F401,F403
from .tetflowRendering import *  # noqa: F401,F403
from .tetflowSimulator import *  # noqa: F401,F403

__version__ = "0.1.0"
