"""map_server-format I/O and the grid type: round trips, negate, thresholds, modes, errors."""
import os

import numpy as np
import pytest

from rosshaun_navigation.conversions import from_occupancy_grid, to_occupancy_grid
from rosshaun_navigation.occupancy import FREE, OCCUPIED, UNKNOWN, MapError, OccupancyMap, load_map, save_map


def _grid(seed=3):
    rng = np.random.default_rng(seed)
    data = rng.choice([UNKNOWN, FREE, OCCUPIED], size=(17, 23))
    return OccupancyMap(data, 0.05, (-1.25, 2.5, 0.0))


def test_trinary_roundtrip_is_exact(tmp_path):
    grid = _grid()
    path = save_map(str(tmp_path / "garden"), grid)
    assert os.path.basename(path) == "garden.yaml"
    back = load_map(path)
    np.testing.assert_array_equal(back.data, grid.data)
    assert back.resolution == pytest.approx(0.05)
    assert back.origin == pytest.approx(grid.origin)


def test_image_rows_are_flipped_as_map_server_does(tmp_path):
    grid = OccupancyMap.empty(4, 3, 0.1, value=FREE)
    grid.data[0, 0] = OCCUPIED  # bottom-left cell at the origin
    save_map(str(tmp_path / "m"), grid)
    raw = (tmp_path / "m.pgm").read_bytes()
    pixels = np.frombuffer(raw[-12:], dtype=np.uint8).reshape(3, 4)
    assert pixels[2, 0] == 0, "origin cell is in the image's bottom row"
    assert pixels[0, 0] == 254


def test_negate_and_thresholds(tmp_path):
    from PIL import Image

    # brightness ramp: p = (255 - v) / 255 without negate
    values = np.array([[0, 60, 128, 200, 250]], dtype=np.uint8)
    Image.fromarray(values, mode="L").save(tmp_path / "ramp.png")
    (tmp_path / "ramp.yaml").write_text("image: ramp.png\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                        "negate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    plain = load_map(str(tmp_path / "ramp.yaml")).data[0].tolist()
    assert plain == [OCCUPIED, OCCUPIED, UNKNOWN, UNKNOWN, FREE]
    (tmp_path / "ramp.yaml").write_text("image: ramp.png\nresolution: 0.1\norigin: [0, 0, 0]\n"
                                        "negate: 1\noccupied_thresh: 0.65\nfree_thresh: 0.196\n")
    negated = load_map(str(tmp_path / "ramp.yaml")).data[0].tolist()
    assert negated == [FREE, UNKNOWN, UNKNOWN, OCCUPIED, OCCUPIED]


def test_scale_and_raw_modes(tmp_path):
    grid = OccupancyMap(np.array([[0, 30, 60, 100, -1]]), 0.1)
    back = load_map(save_map(str(tmp_path / "s"), grid, mode="scale"))
    assert back.data[0, 0] == FREE and back.data[0, 3] == OCCUPIED
    assert 0 < back.data[0, 2] < 100
    raw = load_map(save_map(str(tmp_path / "r"), grid, mode="raw"))
    np.testing.assert_array_equal(raw.data, grid.data)


def test_world_and_cell_coordinates_are_inverse():
    grid = OccupancyMap.empty(50, 40, 0.1, origin=(-2.0, -1.0, 0.3))
    cols, rows = np.meshgrid(np.arange(50), np.arange(40))
    x, y = grid.cell_to_world(cols.ravel(), rows.ravel())
    back_c, back_r = grid.world_to_cell(x, y)
    np.testing.assert_array_equal(back_c, cols.ravel())
    np.testing.assert_array_equal(back_r, rows.ravel())
    assert not grid.in_bounds(-1, 0) and grid.in_bounds(49, 39)


@pytest.mark.parametrize("text, message", [
    ("resolution: 0.1\norigin: [0, 0, 0]\n", "missing field 'image'"),
    ("image: x.pgm\norigin: [0, 0, 0]\n", "missing field 'resolution'"),
    ("image: x.pgm\nresolution: 0.1\norigin: [0, 0]\n", "'origin' must be [x, y, yaw]"),
    ("image: x.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nmode: fancy\n", "'mode' must be one of"),
    ("image: missing.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n", "missing.pgm: map image not found"),
    ("image: [unclosed\n", "not valid YAML"),
])
def test_bad_files_are_named(tmp_path, text, message):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(MapError) as err:
        load_map(str(path))
    assert message in str(err.value)
    assert "bad.yaml" in str(err.value) or "missing.pgm" in str(err.value)


def test_save_leaves_no_temporary_files(tmp_path):
    save_map(str(tmp_path / "m"), _grid())
    assert sorted(os.listdir(tmp_path)) == ["m.pgm", "m.yaml"]


def test_occupancy_grid_message_roundtrip():
    grid = _grid()
    msg = to_occupancy_grid(grid)
    assert (msg.info.width, msg.info.height) == (23, 17)
    back = from_occupancy_grid(msg)
    np.testing.assert_array_equal(back.data, grid.data)
    assert back.origin == pytest.approx(grid.origin)


def test_map_saver_pixel_thresholds_decide_trinary_cells(tmp_path):
    grid = OccupancyMap(np.array([[10, 22, 30, 64, 66, -1]]), 0.05)
    back = load_map(save_map(str(tmp_path / "t"), grid, threshold_occupied=65, threshold_free=25))
    # map_saver --occ 65 --free 25: <= 25 free, >= 65 occupied, the rest unknown
    assert list(back.data[0]) == [FREE, FREE, UNKNOWN, UNKNOWN, OCCUPIED, UNKNOWN]
