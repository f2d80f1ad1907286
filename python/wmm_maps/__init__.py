"""Occupancy grids in map_server's format (map.yaml + its image), read as map_server reads them:
the YAML with a YAML parser, the image (PGM with or without comment lines, PNG, ...) with
OpenCV, and each pixel turned into an occupancy by negate, occupied_thresh, free_thresh and mode.
ROS-free: the caller builds its nav_msgs/OccupancyGrid from a MapServerMap."""
import dataclasses
import math
import os
from typing import List, Tuple

import cv2
import yaml

UNKNOWN = -1


class MapFileError(ValueError):
    """A map.yaml or image that map_server would refuse; the message names the file."""


@dataclasses.dataclass
class MapServerMap:
    resolution: float  # metres per cell
    origin: Tuple[float, float, float]  # x, y (m), yaw (rad) of the lower-left cell
    width: int
    height: int
    # Row-major occupancies (0 free .. 100 occupied, -1 unknown), rows from the origin upwards
    # as in nav_msgs/OccupancyGrid: the image's bottom row first.
    data: List[int]


def _occupancy(value, negate, occupied, free, mode):
    if mode == "raw":
        return int(value)
    p = value / 255.0 if negate else (255.0 - value) / 255.0
    if p > occupied:
        return 100
    if p < free:
        return 0
    if mode == "scale":
        return int(round(99.0 * (p - free) / (occupied - free)))
    return UNKNOWN


def _field(meta, key, path, default=None):
    if key not in meta:
        if default is None:
            raise MapFileError("%s: missing key '%s'" % (path, key))
        return default
    return meta[key]


def load_map(yaml_path):
    """Reads map.yaml and the image it names (relative to the YAML's folder)."""
    try:
        with open(yaml_path, encoding="utf-8") as f:
            meta = yaml.safe_load(f)
    except (OSError, yaml.YAMLError) as error:
        raise MapFileError("%s: %s" % (yaml_path, error)) from error
    if not isinstance(meta, dict):
        raise MapFileError("%s: not a map_server YAML mapping" % yaml_path)
    image = os.path.join(os.path.dirname(os.path.abspath(yaml_path)), str(_field(meta, "image", yaml_path)))
    try:
        resolution = float(_field(meta, "resolution", yaml_path))
        origin = [float(v) for v in _field(meta, "origin", yaml_path)]
        negate = bool(int(_field(meta, "negate", yaml_path, 0)))
        occupied = float(_field(meta, "occupied_thresh", yaml_path, 0.65))
        free = float(_field(meta, "free_thresh", yaml_path, 0.196))
    except (TypeError, ValueError) as error:
        raise MapFileError("%s: %s" % (yaml_path, error)) from error
    mode = str(_field(meta, "mode", yaml_path, "trinary"))
    if len(origin) != 3 or not all(math.isfinite(v) for v in origin):
        raise MapFileError("%s: origin must be [x, y, yaw]" % yaml_path)
    if not resolution > 0 or mode not in ("trinary", "scale", "raw"):
        raise MapFileError("%s: resolution must be > 0 and mode trinary, scale or raw" % yaml_path)
    pixels = cv2.imread(image, cv2.IMREAD_GRAYSCALE)
    if pixels is None:
        raise MapFileError("%s: cannot read the image (named in %s)" % (image, yaml_path))
    height, width = pixels.shape
    data = [_occupancy(int(v), negate, occupied, free, mode)
            for row in range(height - 1, -1, -1) for v in pixels[row]]
    return MapServerMap(resolution, tuple(origin), width, height, data)
