"""The blade interlock: on only with the whole disc inside the cut area, in RUN/MOW, localized."""
import math

import pytest
from shapely.geometry import Polygon

import doctest

from automow_planning import blade
from automow_planning.blade import (MOW, RUN, BladeInterlock, BladeParams, ScanFitGate, disc_centre, position_variance,
                                   predict, velocity_between)
from automow_planning.plan import Cutter

CUTTER = Cutter(0.30, 0.12, 0.0)
CUT_AREA = Polygon([(0, 0), (10, 0), (10, 6), (0, 6)], [[(4, 2), (6, 2), (6, 4), (4, 4)]])
PARAMS = BladeParams()


def _decide(pose, state=MOW, variance=0.01, now=10.0, pose_time=10.0, state_time=10.0):
    return BladeInterlock(CUT_AREA, CUTTER, PARAMS).decide(now, pose, pose_time, state, state_time, variance)


def test_on_well_inside():
    assert _decide((2.0, 1.0, 0.0)).on
    assert _decide((2.0, 1.0, 0.0), state=RUN).on


@pytest.mark.parametrize("pose", [
    (10.0 - 0.12 - 0.14, 3.0, 0.0),       # disc centre 0.14 from the edge: rim outside
    (10.0 - 0.12 - 0.16, 3.0, math.pi),   # same place facing away: disc is 0.24 further in
    (3.75, 3.0, 0.0),                     # disc rim over the hole (no-go island)
])
def test_disc_edge_is_checked_not_its_centre(pose):
    expected_on = pose[2] == math.pi
    assert _decide(pose).on == expected_on


@pytest.mark.parametrize("state", [0, 1, 4, 5, 6])
def test_off_in_other_controller_states(state):
    decision = _decide((2.0, 1.0, 0.0), state=state)
    assert not decision.on and str(state) in decision.reason


def test_off_when_uncertain_or_stale():
    assert not _decide((2.0, 1.0, 0.0), variance=PARAMS.max_position_variance).on
    assert not _decide((2.0, 1.0, 0.0), variance=None).on
    assert not _decide((2.0, 1.0, 0.0), pose_time=10.0 - 2 * PARAMS.pose_timeout).on
    assert not _decide((2.0, 1.0, 0.0), state_time=10.0 - 2 * PARAMS.status_timeout).on
    assert not _decide(None).on


def test_position_variance_is_largest_xy_eigenvalue():
    cov = [0.0] * 36
    cov[0], cov[1], cov[6], cov[7], cov[35] = 0.02, 0.01, 0.01, 0.02, 9.0
    assert position_variance(cov) == pytest.approx(0.03)


def test_disc_centre_rotates_with_heading():
    assert disc_centre((1.0, 1.0, math.pi / 2), CUTTER) == pytest.approx((1.0, 1.12))


def test_params_named():
    with pytest.raises(ValueError, match="~rate"):
        BladeParams.from_params(lambda n, d: 0.1 if n == "~rate" else d)


def test_look_ahead_switches_off_before_the_edge():
    interlock = BladeInterlock(CUT_AREA, CUTTER, PARAMS)
    pose = (10.0 - 0.12 - 0.15 - 0.05, 1.0, 0.0)  # disc rim 5 cm from the edge
    assert interlock.decide(10.0, pose, 10.0, MOW, 10.0, 0.01, velocity=(0.0, 0.0)).on
    leaving = interlock.decide(10.0, pose, 10.0, MOW, 10.0, 0.01, velocity=(0.3, 0.0))
    assert not leaving.on and "about to leave" in leaving.reason
    assert interlock.decide(10.0, pose, 10.0, MOW, 10.0, 0.01, velocity=(-0.3, 0.0)).on


def test_predict_and_velocity_are_inverse():
    pose = (1.0, 2.0, 0.3)
    for velocity in [(0.3, 0.0), (0.2, 0.8), (0.0, -1.0)]:
        ahead = predict(pose, velocity, 0.5)
        assert velocity_between(pose, ahead, 0.5) == pytest.approx(velocity, abs=1e-6)


def test_look_ahead_also_checks_straight_on():
    """Curving away from the edge, the disc would stay in; a local planner leaving the arc
    drives straight on, and that takes the disc out within the look-ahead: off already."""
    check = BladeInterlock(CUT_AREA, CUTTER, PARAMS)
    # base_link heading straight for the east edge, disc rim 0.045 inside it
    pose = (10.0 - 0.15 - 0.12 - 0.045, 1.0, 0.0)
    straight = check.decide(10.0, pose, 10.0, MOW, 10.0, 0.01, velocity=(0.3, 0.0))
    assert not straight.on
    # turning hard to the left the arc keeps the disc inside for the whole look-ahead ...
    arc = (0.3, 4.0)
    assert all(check.disc_inside(predict(pose, arc, PARAMS.lookahead * k / 3)) for k in range(1, 4))
    # ... but straight on it would not: the blade stays off
    assert not check.decide(10.0, pose, 10.0, MOW, 10.0, 0.01, velocity=arc).on
    # far from the edge the same arc is fine
    assert check.decide(10.0, (2.0, 1.0, 0.0), 10.0, MOW, 10.0, 0.01, velocity=arc).on


def test_a_stopped_robot_next_to_the_edge_may_turn_either_way():
    """Stopped with the disc rim 2 mm inside the edge (a lap's corner), a turn in place about to
    start would swing the disc out before the relay opens: off; driving on along the edge, on."""
    check = BladeInterlock(CUT_AREA, CUTTER, PARAMS)
    along = (10.0 - 0.15 - 0.002, 3.0 - 0.12, math.pi / 2)  # facing north along the east edge
    assert check.disc_inside(along)
    assert check.decide(10.0, along, 10.0, MOW, 10.0, 0.01, velocity=(0.3, 0.0)).on
    stopped = check.decide(10.0, along, 10.0, MOW, 10.0, 0.01, velocity=(0.0, 0.0))
    assert not stopped.on and "about to leave" in stopped.reason
    # well inside, a stopped robot keeps its blade
    assert check.decide(10.0, (2.0, 1.0, 0.0), 10.0, MOW, 10.0, 0.01, velocity=(0.0, 0.0)).on


def test_a_robot_braking_to_a_stop_next_to_the_edge_counts_as_stopped():
    """At 0.08 m/s, braking at move_base's acc_lim_x (0.5 m/s^2), the robot stands still within
    the look-ahead and may then turn before the next decision reaches the relay: off next to
    the edge (the coverage bench caught the blade on for the first 0.06 s of such a turn)."""
    check = BladeInterlock(CUT_AREA, CUTTER, PARAMS)
    along = (10.0 - 0.15 - 0.002, 3.0 - 0.12, math.pi / 2)
    braking = check.decide(10.0, along, 10.0, MOW, 10.0, 0.01, velocity=(0.08, 0.0))
    assert not braking.on and "about to leave" in braking.reason
    assert check.decide(10.0, (2.0, 1.0, 0.0), 10.0, MOW, 10.0, 0.01, velocity=(0.08, 0.0)).on


def test_stale_pose_is_carried_on_along_the_motion():
    interlock = BladeInterlock(CUT_AREA, CUTTER, BladeParams(lookahead=0.0))
    age = 0.8 * PARAMS.pose_timeout
    pose = (10.0 - 0.12 - 0.15 - 0.05, 1.0, 0.0)  # disc rim 5 cm from the edge when the pose was taken
    standing = interlock.decide(10.0, pose, 10.0 - age, MOW, 10.0, 0.01, velocity=(0.0, 0.0))
    assert standing.on
    # driving at 0.2 m/s towards the edge it has crossed it by now, though the stale pose is in
    moved = interlock.decide(10.0, pose, 10.0 - age, MOW, 10.0, 0.01, velocity=(0.2, 0.0))
    assert not moved.on and "not inside" in moved.reason
    assert interlock.decide(10.0, pose, 10.0 - age, MOW, 10.0, 0.01, velocity=(-0.2, 0.0)).on


def test_module_doctests():
    assert doctest.testmod(blade).failed == 0


def test_scans_that_stop_fitting_the_map_switch_the_blade_off_until_one_fits_again():
    gate = ScanFitGate(PARAMS.min_scan_fit, PARAMS.scan_fit_misses)
    check = BladeInterlock(CUT_AREA, CUTTER, PARAMS)

    def on():
        return check.decide(10.0, (2.0, 1.0, 0.0), 10.0, MOW, 10.0, 0.01, scan_fit=gate).on

    assert on()                                  # no scan_fit yet: another localization, or none
    for fit in (0.95, 0.3):                      # a single poor scan: beside a tree, now and then
        gate.feed(fit)
        assert on()
    gate.feed(0.2)                               # two in a row: lost
    decision = check.decide(10.0, (2.0, 1.0, 0.0), 10.0, MOW, 10.0, 0.01, scan_fit=gate)
    assert not decision.on and "do not fit the map" in decision.reason and "0.20" in decision.reason
    for _ in range(5):
        gate.feed(float("nan"))                  # open lawn, too few end points: still lost
        assert not on()
    gate.feed(0.49)
    assert not on()
    gate.feed(0.5)
    assert on()


def test_min_scan_fit_zero_disables_the_gate():
    gate = ScanFitGate(0.0, 1)
    gate.feed(0.0)
    assert gate.ok
