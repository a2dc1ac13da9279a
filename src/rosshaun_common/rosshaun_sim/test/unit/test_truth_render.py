"""Ground truth outputs: occupancy map files, grass coverage, PNG rendering."""
import math
import os

import numpy as np
import pytest
from rosshaun_navigation.occupancy import OCCUPIED, load_map

from rosshaun_sim.grass import GrassRaster
from rosshaun_sim.render import render, render_simulation
from rosshaun_sim.robot import RobotNoise
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.truth import save_true_map, true_occupancy
from rosshaun_sim.world import Pose2D, load_world


def test_true_map_round_trips_through_map_server_format(tmp_path):
    world = load_world("small_lawn")
    yaml_path = save_true_map(world, str(tmp_path / "truth"), resolution=0.05)
    grid = load_map(yaml_path)
    col, row = grid.world_to_cell(4.5, 2.0)  # the tree
    assert grid.data[row, col] == OCCUPIED
    col, row = grid.world_to_cell(-0.3, 2.0)  # the fence
    assert grid.data[row, col] == OCCUPIED
    col, row = grid.world_to_cell(2.0, 2.0)  # open lawn
    assert grid.data[row, col] == 0
    assert os.path.exists(tmp_path / "truth.pgm")


def test_true_map_at_scan_height_omits_border_stones():
    world = load_world("garden_default")
    everything = true_occupancy(world)
    scan = true_occupancy(world, min_height=0.38)
    col, row = everything.world_to_cell(8.95, 4.5)  # the flower bed's border stones
    assert everything.data[row, col] == OCCUPIED and scan.data[row, col] == 0
    col, row = everything.world_to_cell(8.5, 9.0)  # inside the shed: filled
    assert scan.data[row, col] == OCCUPIED


def test_grass_raster_counts_a_swept_strip():
    grass = GrassRaster((0.0, 0.0, 10.0, 4.0), 0.05)
    for x in np.arange(1.0, 9.0, 0.003):
        grass.cut_sweep(x, 2.0, 0.15)
    strip = np.array([[1.0, 1.85], [9.0, 1.85], [9.0, 2.15], [1.0, 2.15]])
    assert grass.covered_fraction(strip) > 0.97
    assert grass.covered_fraction(np.array([[0, 0], [10, 0], [10, 4], [0, 4]])) == pytest.approx(8 * 0.3 / 40, rel=0.1)


def test_blade_cuts_only_while_on_and_coverage_grows():
    sim = Simulation(load_world("small_lawn"), config=SimConfig(robot_noise=RobotNoise.none()), seed=0,
                     start=Pose2D(0.5, 1.0, 0.0))
    sim.set_wheel_speeds(3.0, 3.0)
    sim.run_for(3.0)
    assert sim.lawn_coverage() == 0.0
    sim.blade_on = True
    sim.run_for(5.0)
    cut_width = sim.dims.cutter.diameter
    travelled = 5.0 * 3.0 * sim.dims.drive.wheel_radius
    swept = travelled * cut_width + math.pi * (cut_width / 2) ** 2  # a strip with round ends
    assert sim.lawn_coverage() == pytest.approx(swept / 24.0, rel=0.05)


def test_render_writes_a_png_with_overlays(tmp_path):
    sim = Simulation(load_world("garden_default"), seed=0)
    sim.blade_on = True
    sim.set_wheel_speeds(2.0, 2.5)
    sim.run_for(5.0)
    out = render_simulation(sim, str(tmp_path / "sim.png"), occupancy=true_occupancy(sim.world),
                            estimated_path=[(p[1] + 0.1, p[2]) for p in sim.path],
                            lanes=[np.array([[1, 1], [14, 1]]), np.array([[14, 1.3], [1, 1.3]])])
    with open(out, "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    assert os.path.getsize(out) > 10000
    out2 = render(load_world("house_ground_floor"), str(tmp_path / "house.png"))
    assert os.path.getsize(out2) > 5000
