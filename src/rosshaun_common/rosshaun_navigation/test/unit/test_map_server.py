"""map_server / map_saver core: command lines, writing as map_saver does, errors naming files."""
import os

import numpy as np
import pytest

from rosshaun_navigation.map_server import (SaverOptions, UsageError, load_for_server, parse_saver_args,
                                            parse_server_args, save_occupancy)
from rosshaun_navigation.occupancy import FREE, OCCUPIED, UNKNOWN, MapError, OccupancyMap


def test_saver_arguments_as_ros_map_saver():
    assert parse_saver_args([]) == SaverOptions("map", 65, 25)
    assert parse_saver_args(["-f", "/tmp/garden", "--occ", "70", "--free", "10"]) == SaverOptions("/tmp/garden", 70, 10)
    with pytest.raises(UsageError, match="--free < --occ"):
        parse_saver_args(["--occ", "20", "--free", "30"])
    with pytest.raises(UsageError, match="map_saver"):
        parse_saver_args(["--bogus"])


def test_server_needs_a_map_argument():
    assert parse_server_args(["garden.yaml"]) == "garden.yaml"
    with pytest.raises(UsageError, match="map_server"):
        parse_server_args([])


def test_saved_slam_map_serves_back_unchanged(tmp_path):
    rng = np.random.default_rng(11)
    grid = OccupancyMap(rng.choice([UNKNOWN, FREE, OCCUPIED], size=(31, 45)), 0.05, (-3.2, 1.6, 0.0))
    path = save_occupancy(grid, SaverOptions(str(tmp_path / "garden")))
    assert sorted(os.listdir(tmp_path)) == ["garden.pgm", "garden.yaml"]  # no temp files left behind
    back = load_for_server(path, frame_id="world")
    np.testing.assert_array_equal(back.data, grid.data)
    assert back.origin == pytest.approx(grid.origin) and back.frame_id == "world"
    with open(path) as f:
        text = f.read()
    assert "occupied_thresh: 0.65" in text and "free_thresh: 0.196" in text and "negate: 0" in text


def test_saver_thresholds_apply_to_intermediate_values(tmp_path):
    grid = OccupancyMap(np.array([[0, 20, 40, 80, 100]]), 0.1)
    back = load_for_server(save_occupancy(grid, SaverOptions(str(tmp_path / "m"), 75, 30)))
    assert list(back.data[0]) == [FREE, FREE, UNKNOWN, OCCUPIED, OCCUPIED]


def test_missing_image_and_bad_yaml_name_the_file(tmp_path):
    yaml_path = tmp_path / "lost.yaml"
    yaml_path.write_text("image: lost.pgm\nresolution: 0.05\norigin: [0, 0, 0]\n")
    with pytest.raises(MapError, match="lost.pgm"):
        load_for_server(str(yaml_path))
    bad = tmp_path / "bad.yaml"
    bad.write_text("image: [unclosed\n")
    with pytest.raises(MapError, match="bad.yaml"):
        load_for_server(str(bad))
    with pytest.raises(MapError, match="nowhere"):
        save_occupancy(OccupancyMap.empty(2, 2, 0.1), SaverOptions(str(tmp_path / "nowhere" / "m")))
