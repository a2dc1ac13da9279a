"""The simulator node's ROS-free parts: parameter validation and real-time pacing."""
import pytest

from rosshaun_sim.pacing import Pacer
from rosshaun_sim.params import SimulatorParams


def getter(values):
    return lambda name, default: values.get(name, default)


def test_defaults_and_device_lists():
    p = SimulatorParams.from_params(getter({"devices": ["nano_lidar", "mega"]}))
    assert p.world == "garden_default" and p.real_time_factor == 1.0
    assert p.devices == {"nano_lidar": {}, "mega": {}}
    p = SimulatorParams.from_params(getter({"devices": {"mega": {"link": "/tmp/x"}}}))
    assert p.devices == {"mega": {"link": "/tmp/x"}}


@pytest.mark.parametrize("values, name", [
    ({"real_time_factor": 0}, "~real_time_factor"),
    ({"real_time_factor": "fast"}, "~real_time_factor"),
    ({"seed": 1.5}, "~seed"),
    ({"physics_dt": 0.1}, "~physics_dt"),
    ({"wetness": 0.5 - 1}, "~wetness"),
    ({"noise": "yes"}, "~noise"),
    ({"devices": "mega"}, "~devices"),
    ({"clock_step": 0.001}, "~clock_step"),
])
def test_bad_parameters_are_rejected_by_name(values, name):
    with pytest.raises(ValueError, match=name):
        SimulatorParams.from_params(getter(values))


def test_pacer_runs_sim_time_at_the_factor():
    pacer = Pacer(10.0, 0.01, wall_now=100.0, sim_now=0.0)
    assert pacer.steps_due(100.0, 0.0) == 0
    assert pacer.steps_due(100.1, 0.0) == 100  # 0.1 s wall = 1 s sim = 100 steps
    assert pacer.wall_until_next(100.1, 1.0) == pytest.approx(0.001)
    assert pacer.steps_due(100.1, 1.0) == 0


def test_pacer_drops_a_backlog_instead_of_bursting():
    pacer = Pacer(1.0, 0.01, wall_now=0.0, sim_now=0.0, max_lag=0.5)
    assert pacer.steps_due(10.0, 0.0) == 1  # 10 s behind: give up the backlog
    assert pacer.dropped == pytest.approx(10.0)
    assert pacer.steps_due(10.05, 0.01) == 4
