"""Fidelity pinned by tests, so nobody tunes the error model or the world to be easy: raw
odometry after one loop along garden_default's boundary is bad enough that SLAM is needed, as
the thesis found, and about twice as bad on wet grass."""
import math

import numpy as np
import pytest

from rosshaun_sim.scenarios import GARDEN_DEFAULT_LOOP, drive_loop, pose_error
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, load_world

SEEDS = (0, 1, 2, 3)
WORLD = load_world("garden_default")


def loop_errors(wetness):
    out = []
    for seed in SEEDS:
        sim = Simulation(WORLD, config=SimConfig(wetness=wetness), seed=seed, start=Pose2D(0.75, 0.75, 0.0))
        odo, travelled = drive_loop(sim, GARDEN_DEFAULT_LOOP, speed=0.3)
        assert 45.0 < travelled < 52.0  # about 50 m: the loop was driven, not cut short
        assert not sim.robot.blocked
        out.append(pose_error(sim.robot.pose, odo))
    return np.array(out)


@pytest.fixture(scope="module")
def dry():
    return loop_errors(0.0)


def test_dry_loop_odometry_ends_0_3_to_1_5_m_and_3_to_15_deg_off(dry):
    for position, heading in dry:
        assert 0.3 <= position <= 1.5
        assert 3.0 <= math.degrees(heading) <= 15.0


def test_wet_loop_odometry_is_about_twice_as_bad(dry):
    wet = loop_errors(1.0)
    ratio = wet.mean(axis=0) / dry.mean(axis=0)
    assert np.all((1.5 <= ratio) & (ratio <= 3.0))
