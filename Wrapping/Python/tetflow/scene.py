"""Transfer functions, cameras and the images the command line needs."""

import json
import math
import os

import numpy as np
from vtkmodules.vtkCommonDataModel import vtkPiecewiseFunction
from vtkmodules.vtkRenderingCore import vtkColorTransferFunction, vtkVolumeProperty, vtkRenderer, vtkCamera

from .io import TetFlowError, check_json_file

# A few of ParaView's presets, in ParaView's colour-map JSON form (RGBPoints:
# x, r, g, b, ... on [0, 1] or on data values; ColorSpace as ParaView names it).
PRESETS = {
    "Cool to Warm": {"ColorSpace": "Diverging", "RGBPoints": [
        0.0, 0.231373, 0.298039, 0.752941, 0.5, 0.865003, 0.865003, 0.865003,
        1.0, 0.705882, 0.0156863, 0.14902]},
    "Jet": {"ColorSpace": "RGB", "RGBPoints": [
        0.0, 0.0, 0.0, 0.5625, 0.111111, 0.0, 0.0, 1.0, 0.365079, 0.0, 1.0, 1.0,
        0.492063, 0.5, 1.0, 0.5, 0.619048, 1.0, 1.0, 0.0, 0.873016, 1.0, 0.0, 0.0,
        1.0, 0.5, 0.0, 0.0]},
    "Grayscale": {"ColorSpace": "RGB", "RGBPoints": [0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0]},
    "X Ray": {"ColorSpace": "RGB", "RGBPoints": [0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0]},
    "Blue to Red Rainbow": {"ColorSpace": "HSV", "RGBPoints": [0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 0.0, 0.0]},
    "Rainbow Uniform": {"ColorSpace": "RGB", "RGBPoints": [
        0.0, 0.020, 0.381, 0.998, 0.2, 0.020, 0.750, 0.691, 0.4, 0.301, 0.867, 0.198,
        0.6, 0.894, 0.760, 0.135, 0.8, 0.996, 0.413, 0.079, 1.0, 0.902, 0.008, 0.122]},
    "Viridis (matplotlib)": {"ColorSpace": "Diverging", "RGBPoints": [
        0.0, 0.267004, 0.004874, 0.329415, 0.125, 0.282623, 0.140926, 0.457517,
        0.25, 0.253935, 0.265254, 0.529983, 0.375, 0.206756, 0.371758, 0.553117,
        0.5, 0.163625, 0.471133, 0.558148, 0.625, 0.127568, 0.566949, 0.550556,
        0.75, 0.134692, 0.658636, 0.517649, 0.875, 0.477504, 0.821444, 0.318195,
        1.0, 0.993248, 0.906157, 0.143936]},
    "Inferno (matplotlib)": {"ColorSpace": "Diverging", "RGBPoints": [
        0.0, 0.001462, 0.000466, 0.013866, 0.125, 0.087411, 0.044556, 0.224813,
        0.25, 0.258234, 0.038571, 0.406485, 0.375, 0.416331, 0.090203, 0.432943,
        0.5, 0.578304, 0.148039, 0.404411, 0.625, 0.735683, 0.215906, 0.330245,
        0.75, 0.865006, 0.316822, 0.226055, 0.875, 0.954506, 0.468744, 0.099874,
        1.0, 0.988362, 0.998364, 0.644924]},
}
DEFAULT_COLORMAP = "Cool to Warm"
_SPACES = {"RGB": 0, "HSV": 1, "Lab": 2, "Diverging": 3, "CIELAB": 2, "Lab/CIELAB": 2}


def _load_colormap(spec):
    """A ParaView preset name, or a ParaView colour-map JSON file."""
    if spec in PRESETS:
        return PRESETS[spec], True
    lowered = {k.lower(): k for k in PRESETS}
    if spec.lower() in lowered:
        return PRESETS[lowered[spec.lower()]], True
    if not os.path.exists(spec):
        raise TetFlowError("unknown colour map '%s' (presets: %s; or a ParaView .json file)"
                           % (spec, ", ".join(sorted(PRESETS))))
    try:
        check_json_file(spec)
        with open(spec) as f:
            data = json.load(f)
    except (OSError, ValueError, RecursionError) as e:
        raise TetFlowError("%s: not a ParaView colour-map JSON file (%s)" % (spec, e))
    if isinstance(data, list):
        data = data[0] if data else {}
    points = data.get("RGBPoints") if isinstance(data, dict) else None
    if not points or len(points) % 4 or len(points) < 8:
        raise TetFlowError("%s: the colour map needs RGBPoints (x, r, g, b, ...) with two points or more" % spec)
    try:
        points = [float(v) for v in points]
    except (TypeError, ValueError):
        raise TetFlowError("%s: RGBPoints must be numbers" % spec)
    if not all(math.isfinite(v) for v in points):
        raise TetFlowError("%s: RGBPoints must be finite" % spec)
    space = data.get("ColorSpace", "RGB")
    if not isinstance(space, str):
        raise TetFlowError("%s: ColorSpace must be a name (%s), not %s" % (spec, ", ".join(_SPACES), json.dumps(space)))
    return {"ColorSpace": space, "RGBPoints": points}, False


def diagonal(bounds):
    """The length of a bounding box's diagonal (1 for an empty or flat-to-a-point box)."""
    b = bounds
    return math.sqrt((b[1] - b[0]) ** 2 + (b[3] - b[2]) ** 2 + (b[5] - b[4]) ** 2) or 1.0


# The unit distance of the opacity unless told: a tenth of the diagonal.
UNIT_FRACTION = 0.1


def default_property(tets):
    """The transfer function of the generic view (bench, tests): the default
    colour map and opacity over the scalars' range, unit distance a tenth of
    the bounds' diagonal."""
    arr = tets.GetPointData().GetScalars() or tets.GetCellData().GetScalars()
    if arr is None:
        raise TetFlowError("no scalars to map (a Delaunay tetrahedralization keeps the points' data only)")
    return make_property(arr.GetRange(), None, None, diagonal(tets.GetBounds()) * UNIT_FRACTION)


def make_property(scalar_range, colormap=None, opacity=None, unit_distance=1.0):
    """vtkVolumeProperty from a colour map and an opacity spec.

    opacity: None (a linear ramp 0 -> 1 over the range), a number (that ramp
    scaled), or 'v1:o1,v2:o2,...' points in data values.
    """
    lo, hi = float(scalar_range[0]), float(scalar_range[1])
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise TetFlowError("the scalar range is not finite")
    if hi <= lo:
        hi = lo + 1.0
    cmap, normalized = _load_colormap(colormap or DEFAULT_COLORMAP)
    pts = cmap["RGBPoints"]
    xs = pts[0::4]
    x0, x1 = min(xs), max(xs)
    ctf = vtkColorTransferFunction()
    space = _SPACES.get(cmap.get("ColorSpace", "RGB"), 0)
    ctf.SetColorSpace(space)
    for i in range(0, len(pts), 4):
        # Presets and maps on [0, 1] are stretched over the data range, as
        # ParaView does when it applies a preset.
        t = (pts[i] - x0) / (x1 - x0) if x1 > x0 else 0.0
        ctf.AddRGBPoint(lo + t * (hi - lo), *[min(1.0, max(0.0, c)) for c in pts[i + 1:i + 4]])
    otf = vtkPiecewiseFunction()
    if opacity is None or _is_number(opacity):
        scale = 1.0 if opacity is None else float(opacity)
        if not math.isfinite(scale) or scale < 0:
            raise TetFlowError("--opacity scale must be a finite number >= 0, not %s" % opacity)
        otf.AddPoint(lo, 0.0)
        otf.AddPoint(hi, scale)
    else:
        try:
            pairs = [tuple(float(v) for v in p.split(":")) for p in str(opacity).split(",") if p.strip()]
        except ValueError:
            pairs = []
        if not pairs or any(len(p) != 2 or not all(math.isfinite(v) for v in p) or p[1] < 0 for p in pairs):
            raise TetFlowError("--opacity takes a scale or value:opacity points (e.g. 0.2:0,0.8:1), not '%s'"
                               % opacity)
        for v, o in pairs:
            otf.AddPoint(v, o)
    prop = vtkVolumeProperty()
    prop.SetColor(ctf)
    prop.SetScalarOpacity(otf)
    prop.SetInterpolationTypeToLinear()
    prop.SetScalarOpacityUnitDistance(unit_distance)
    return prop


def _is_number(text):
    try:
        float(text)
        return True
    except (TypeError, ValueError):
        return False


def make_camera(bounds, width, height, azimuth=0.0, elevation=0.0, zoom=1.0, parallel=False):
    """The camera vtkRenderer.ResetCamera gives for bounds, then turned."""
    renderer = vtkRenderer()
    camera = vtkCamera()
    camera.SetParallelProjection(1 if parallel else 0)
    renderer.SetActiveCamera(camera)
    renderer.ResetCamera(bounds)
    camera.Azimuth(azimuth)
    camera.Elevation(elevation)
    camera.OrthogonalizeViewUp()
    if zoom <= 0 or not math.isfinite(zoom):
        raise TetFlowError("--zoom must be a positive number, not %s" % zoom)
    camera.Zoom(zoom)
    return camera


def composite_over(rgba, background):
    """Premultiplied float RGBA (H x W x 4) over an opaque background -> uint8 RGB."""
    bg = np.asarray(background, dtype=np.float32).reshape(1, 1, 3)
    rgb = rgba[..., :3] + (1.0 - rgba[..., 3:4]) * bg
    return np.clip(np.rint(rgb * 255.0), 0, 255).astype(np.uint8)
