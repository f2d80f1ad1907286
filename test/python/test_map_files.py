"""python/wmm_maps: map_server's map.yaml + image as the demo's grid replay reads them, on the
files the grid mapper writes (a PGM with a comment line) and those OpenCV writes."""
import os
import sys

import pytest

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
sys.path.insert(0, os.path.join(ROOT, "python"))

cv2 = pytest.importorskip("cv2")
np = pytest.importorskip("numpy")
from wmm_maps import MapFileError, load_map  # noqa: E402

# What src/grid_mapper/map_files.cpp writes: 0 occupied, 254 free, 205 unknown, top row first.
GRID_MAPPER_YAML = ("image: map.pgm\nresolution: 0.05\norigin: [-1.5, 2.25, 0.5]\nnegate: 0\n"
                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n")
TOP_ROW, BOTTOM_ROW = [0, 254, 205], [254, 254, 0]


def write(folder, yaml_text, pgm_bytes, image="map.pgm"):
    (folder / "map.yaml").write_text(yaml_text)
    (folder / image).write_bytes(pgm_bytes)
    return folder / "map.yaml"


def grid_mapper_pgm(comment=b"# wifi_map_merge grid_mapper\n"):
    return b"P5\n" + comment + b"3 2\n255\n" + bytes(TOP_ROW + BOTTOM_ROW)


def test_reads_the_grid_mappers_pgm_with_its_comment_line(tmp_path):
    grid = load_map(write(tmp_path, GRID_MAPPER_YAML, grid_mapper_pgm()))
    assert (grid.width, grid.height, grid.resolution) == (3, 2, 0.05)
    assert grid.origin == (-1.5, 2.25, 0.5)
    # Bottom image row first, as nav_msgs/OccupancyGrid counts rows from the origin.
    assert grid.data == [0, 0, 100, 100, 0, -1]


def test_a_comment_that_looks_like_numbers_is_still_a_comment(tmp_path):
    grid = load_map(write(tmp_path, GRID_MAPPER_YAML, grid_mapper_pgm(b"# 7 9 255 made by hand\n")))
    assert (grid.width, grid.height) == (3, 2)
    assert grid.data == [0, 0, 100, 100, 0, -1]


def test_reads_what_opencv_writes_and_the_yaml_in_any_layout(tmp_path):
    image = np.array([TOP_ROW, BOTTOM_ROW], dtype=np.uint8)
    assert cv2.imwrite(str(tmp_path / "office.pgm"), image, [cv2.IMWRITE_PXM_BINARY, 1])
    (tmp_path / "map.yaml").write_text(
        "# the simulator's world map\nimage: office.pgm\nresolution: 0.05\n"
        "origin:\n  - 0.0\n  - 0.0\n  - 0.0\n")
    grid = load_map(tmp_path / "map.yaml")
    assert grid.data == [0, 0, 100, 100, 0, -1]


def test_negate_and_scale_follow_map_server(tmp_path):
    yaml_text = GRID_MAPPER_YAML.replace("negate: 0", "negate: 1") + "mode: scale\n"
    grid = load_map(write(tmp_path, yaml_text, grid_mapper_pgm()))
    # negate: white (254) is occupied, black (0) free; 205 -> p = 0.80 > 0.65, occupied.
    assert grid.data == [100, 100, 0, 0, 100, 100]


@pytest.mark.parametrize("yaml_text, reason", [
    ("image: map.pgm\nresolution: 0.05\n", "missing key 'origin'"),
    ("image: map.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution must be > 0"),
    ("image: map.pgm\nresolution: 0.05\norigin: [0, 0]\n", "origin must be [x, y, yaw]"),
    ("image: other.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n", "cannot read the image"),
    ("[not, a, mapping]\n", "not a map_server YAML mapping"),
])
def test_bad_files_are_refused_naming_the_file(tmp_path, yaml_text, reason):
    path = write(tmp_path, yaml_text, grid_mapper_pgm())
    with pytest.raises(MapFileError) as error:
        load_map(path)
    assert reason in str(error.value)
