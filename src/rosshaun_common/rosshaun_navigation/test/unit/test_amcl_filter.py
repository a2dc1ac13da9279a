"""Augmented MCL: Listing 3.1's averages and injection, tracking, recovery, fixes, seeding."""
import math

import numpy as np
import pytest

from rosshaun_navigation.amcl.filter import AbsoluteFix, AugmentedMcl, LostDetector
from rosshaun_navigation.amcl.params import AmclParams, ParameterError
from rosshaun_navigation.amcl.sensor import select_beams
from rosshaun_navigation.occupancy import OccupancyMap

BEARINGS = np.radians(np.linspace(-110.0, 110.0, 221))


def two_rooms():
    """8 m x 5 m at 0.05 m: two rooms of different size joined by an off-centre door, with
    furniture, so no pose looks like another."""
    grid = OccupancyMap.empty(160, 100, 0.05, (0.0, 0.0, 0.0), value=0)
    d = grid.data
    d[0, :] = d[-1, :] = d[:, 0] = d[:, -1] = 100
    d[:, 70] = 100
    d[15:35, 70] = 0          # door
    d[60:75, 20:45] = 100     # table, left room
    d[85:99, 130:140] = 100   # cupboard, right room
    d[30:34, 110:120] = 100   # box, right room
    return grid


def scan(filt, pose):
    """Noise-free synthetic scan from the filter's own map (laser at the base origin)."""
    ranges = filt.laser.ray_cast(np.full(BEARINGS.shape, pose[0]), np.full(BEARINGS.shape, pose[1]), pose[2] + BEARINGS, 5.0)
    return select_beams(ranges, BEARINGS[0], BEARINGS[1] - BEARINGS[0], 0.05, 5.0, 60, keep_max_range=False)


def make(seed=0, **kw):
    base = dict(max_particles=2000, min_particles=200, laser_max_beams=60, odom_model_type="diff-corrected",
                odom_alpha1=0.05, odom_alpha2=0.05, odom_alpha3=0.05, odom_alpha4=0.05, resample_interval=1)
    base.update(kw)
    return AugmentedMcl(AmclParams(**base), two_rooms(), np.random.default_rng(seed))


def drive(filt, start, steps, step=(0.2, 0.0, 0.1), odom_noise=0.0, rng=None, now=0.0):
    """Drive the true robot by ``step`` (in its frame) ``steps`` times; the odometry the filter
    sees is corrupted by ``odom_noise`` (relative). Returns the true poses and the last report."""
    true = np.array(start, dtype=float)
    odom = np.zeros(3)
    rng = rng or np.random.default_rng(99)
    reports, truths = [], []
    filt.update(odom.copy(), scan(filt, true), (0.0, 0.0, 0.0), now=now, force=filt.odom is None)
    for _ in range(steps):
        dx, dy, dyaw = step
        c, s = math.cos(true[2]), math.sin(true[2])
        true = true + [c * dx - s * dy, s * dx + c * dy, dyaw]
        k = 1.0 + odom_noise * rng.normal()
        c, s = math.cos(odom[2]), math.sin(odom[2])
        odom = odom + [k * (c * dx - s * dy), k * (s * dx + c * dy), dyaw * (1.0 + odom_noise * rng.normal())]
        now += 1.0
        reports.append(filt.update(odom.copy(), scan(filt, true), (0.0, 0.0, 0.0), now=now))
        truths.append(true.copy())
    return truths, reports


def test_averages_follow_listing_3_1():
    f = make(recovery_alpha_slow=0.1, recovery_alpha_fast=0.5)
    f.update_averages(2.0)                   # first w_avg initialises both
    assert (f.w_slow, f.w_fast) == (2.0, 2.0)
    f.update_averages(1.0)                   # w_slow = 2 + 0.1 (1 - 2); w_fast = 2 + 0.5 (1 - 2)
    assert f.w_slow == pytest.approx(1.9)
    assert f.w_fast == pytest.approx(1.5)
    assert f.injection_probability() == pytest.approx(1.0 - 1.5 / 1.9)
    f.update_averages(10.0)                  # likelihood rises: w_fast > w_slow -> no injection
    assert f.injection_probability() == 0.0


def test_recovery_off_when_alphas_are_zero():
    f = make()
    f.w_slow, f.w_fast = 1.0, 0.1
    assert f.injection_probability() == 0.0


def test_tracking_follows_the_robot_with_noisy_odometry():
    f = make(seed=1)
    start = (1.0, 1.2, 0.3)
    f.init_gaussian(start, np.diag([0.04, 0.04, 0.01]))
    truths, reports = drive(f, start, 25, step=(0.2, 0.0, 0.05), odom_noise=0.1)
    errors = [r.jump for r in reports]
    est = f.estimate.mean
    assert math.hypot(est[0] - truths[-1][0], est[1] - truths[-1][1]) < 0.15
    assert abs(math.remainder(est[2] - truths[-1][2], 2 * math.pi)) < math.radians(5)
    assert all(e is None for e in errors)     # no pose jumps while tracking
    assert f.estimate.covariance[0, 0] < 0.05


def test_random_injection_when_w_fast_drops_below_w_slow_recovers_a_kidnapped_robot():
    f = make(seed=2, recovery_alpha_slow=0.01, recovery_alpha_fast=0.3, laser_model_type="likelihood_field_prob")
    start = (1.5, 2.0, 0.0)
    f.init_gaussian(start, np.diag([0.01, 0.01, 0.005]))
    _, before = drive(f, start, 10, step=(0.0, 0.0, 0.6))
    # kidnap: carry the robot into the other room and turn it round; odometry sees nothing
    odom = f.odom.copy()
    after = []
    for i in range(15):
        odom = odom + [0.0, 0.0, 0.6]
        kidnapped = (5.5, 2.0, math.pi + 0.6 * (i + 1))
        after.append(f.update(odom.copy(), scan(f, kidnapped), (0.0, 0.0, 0.0)))
    assert after[0].w_avg < 0.8 * before[-1].w_avg
    assert max(r.injection_probability for r in before) < 0.1
    assert after[0].injection_probability > 0.2       # w_fast fell below w_slow at once
    assert sum(r.injected for r in after) > 1000
    assert any("recovery" in r.jump.cause for r in after if r.jump is not None)
    est = f.estimate.mean
    assert math.hypot(est[0] - 5.5, est[1] - 2.0) < 0.3
    assert abs(math.remainder(est[2] - kidnapped[2], 2 * math.pi)) < math.radians(10)
    assert after[-1].injection_probability < after[2].injection_probability


def test_global_localization_converges_in_asymmetric_rooms():
    converged = 0
    for seed in range(5):
        f = make(seed=seed, max_particles=5000, min_particles=500, laser_model_type="likelihood_field_prob",
                 recovery_alpha_slow=0.01, recovery_alpha_fast=0.3)
        f.init_uniform()
        assert len(f.poses) == 5000
        truths, _ = drive(f, (2.5, 1.5, 0.0), 20, step=(0.2, 0.0, 0.3))
        est = f.estimate.mean
        converged += math.hypot(est[0] - truths[-1][0], est[1] - truths[-1][1]) < 0.3
        assert len(f.poses) < 5000            # KLD shrank the set
    assert converged >= 4


def test_absolute_fix_weights_particles_and_seeds_recovery():
    f = make(seed=4, recovery_alpha_slow=0.01, recovery_alpha_fast=0.3)
    f.init_gaussian((2.0, 2.0, 0.0), np.diag([1.0, 1.0, 0.01]))
    fix = AbsoluteFix(2.5, 2.2, 0.0, np.diag([0.02 ** 2, 0.02 ** 2, 1e9]), stamp=0.0)
    f.add_fix(fix)
    empty = select_beams([], 0.0, 0.0, 0.1, 5.0, 60, False)
    report = f.update(np.zeros(3), empty, (0.0, 0.0, 0.0), now=0.5, force=True)
    assert report.used_fix
    assert f.estimate.mean[:2] == pytest.approx([2.5, 2.2], abs=0.1)
    # recovery particles are drawn around a recent fix, not over the whole map
    seeded = f.recovery_poses(500, now=1.0)
    assert np.all(np.hypot(seeded[:, 0] - 2.5, seeded[:, 1] - 2.2) < 0.5)
    assert np.std(seeded[:, 2]) > 1.0         # the fix has no heading: uniform yaw
    assert f.recent_fix(now=10.0) is None     # stale after absolute_pose_timeout


def test_same_seed_repeats_the_run():
    runs = []
    for _ in range(2):
        f = make(seed=7)
        f.init_gaussian((1.0, 1.2, 0.3), np.diag([0.04, 0.04, 0.01]))
        drive(f, (1.0, 1.2, 0.3), 5)
        runs.append(f.poses.copy())
    assert np.array_equal(runs[0], runs[1])


def test_initial_pose_jump_is_reported_with_its_cause():
    f = make()
    f.init_gaussian((1.0, 1.0, 0.0), np.diag([0.01, 0.01, 0.01]))
    jump = f.init_gaussian((6.0, 3.0, 0.0), np.diag([0.01, 0.01, 0.01]), cause="initialpose from rviz")
    assert jump is not None and jump.distance == pytest.approx(math.hypot(5.0, 2.0), abs=0.1)
    assert "initialpose from rviz" in jump.cause


def test_parameters_are_validated_by_name():
    with pytest.raises(ParameterError, match="laser_model_type"):
        AmclParams(laser_model_type="sonar")
    with pytest.raises(ParameterError, match="max_particles"):
        AmclParams(min_particles=500, max_particles=100)
    with pytest.raises(ParameterError, match="recovery_alpha_fast"):
        AmclParams(recovery_alpha_slow=0.1, recovery_alpha_fast=0.05)
    with pytest.raises(ParameterError, match="laser_max_beams"):
        AmclParams.from_params(lambda name, default: "many" if name == "laser_max_beams" else default)
    p = AmclParams.from_params(lambda name, default: {"odom_model_type": "diff-corrected", "min_particles": 300.0}.get(name, default))
    assert p.odom_model_type == "diff-corrected" and p.min_particles == 300


def test_scan_without_valid_beams_leaves_the_averages():
    f = make(recovery_alpha_slow=0.01, recovery_alpha_fast=0.3)
    f.init_gaussian((1.5, 2.0, 0.0), np.diag([0.01, 0.01, 0.005]))
    f.update(np.zeros(3), scan(f, (1.5, 2.0, 0.0)), (0.0, 0.0, 0.0), force=True)
    slow, fast = f.w_slow, f.w_fast
    nothing = select_beams([np.inf, np.nan, 0.0], -0.1, 0.1, 0.05, 5.0, 60, keep_max_range=False)
    report = f.update(np.array([0.3, 0.0, 0.0]), nothing, (0.0, 0.0, 0.0))
    assert report.updated
    assert (f.w_slow, f.w_fast) == (slow, fast)


def test_kld_shrinks_a_converged_set_and_grows_a_spread_one():
    f = make(seed=5, min_particles=100, max_particles=3000)
    f.init_gaussian((1.7, 2.2, 0.1), np.diag([0.0004, 0.0004, 0.0001]))  # inside one bin
    f.resample()
    tight = len(f.poses)
    f.init_uniform()
    f.resample()
    assert tight < 300
    assert len(f.poses) == 3000


def _split_cloud(f, near_weight, rng):
    """Half the particles round (2, 2, 0), where the estimate was, half round (6, 3, 1.6)."""
    n = 200
    near = np.column_stack([2.0 + 0.02 * rng.standard_normal(n), 2.0 + 0.02 * rng.standard_normal(n),
                            0.01 * rng.standard_normal(n)])
    far = np.column_stack([6.0 + 0.02 * rng.standard_normal(n), 3.0 + 0.02 * rng.standard_normal(n),
                           1.6 + 0.01 * rng.standard_normal(n)])
    f.poses = np.vstack([near, far])
    f.weights = np.concatenate([np.full(n, near_weight / n), np.full(n, (1.0 - near_weight) / n)])


@pytest.mark.parametrize("ratio, near_weight, expected", [
    (1.0, 0.46, (6.0, 3.0)),   # amcl: the heaviest cluster, 4.1 m away
    (3.0, 0.46, (2.0, 2.0)),   # a near even split: stay where odometry predicts the robot
    (3.0, 0.20, (6.0, 3.0)),   # the far cluster weighs four times as much: switch
])
def test_a_split_cloud_keeps_the_estimate_where_odometry_predicts_it(ratio, near_weight, expected):
    f = make(cluster_switch_ratio=ratio)
    f.init_gaussian((2.0, 2.0, 0.0), np.diag([1e-4, 1e-4, 1e-4]))
    _split_cloud(f, near_weight, np.random.default_rng(1))
    jump = f._update_estimate()
    assert f.estimate.mean[:2] == pytest.approx(expected, abs=0.05)
    assert (jump is not None) == (expected != (2.0, 2.0))


def test_lost_detector_spreads_after_scans_in_a_row_that_do_not_fit_and_ignores_open_lawn():
    detector = LostDetector(min_fit=0.5, scans=3, min_points=10)
    assert [detector.feed(40, 10), detector.feed(40, 10)] == [False, False]
    assert not detector.feed(5, 0)                 # too few end points: says nothing, keeps the count
    assert not detector.feed(40, 30)               # a scan that fits starts the count afresh
    assert [detector.feed(40, 19) for _ in range(3)] == [False, False, True]
    assert not detector.feed(40, 0)                # counts afresh after a spread
    assert not any(LostDetector(0.0, 1, 10).feed(40, 0) for _ in range(5))   # 0 disables


def test_a_filter_thrown_off_beside_its_true_pose_finds_it_again_after_a_spread():
    truth = np.array([2.0, 2.5, 0.3])
    filt = make(seed=3)
    filt.init_gaussian(truth, np.diag([0.01, 0.01, 0.003]))
    filt.update(truth, scan(filt, truth), (0.0, 0.0, 0.0), force=True)   # odometry = truth here
    filt.init_gaussian(truth + [0.6, -0.5, 0.4], np.diag([0.01, 0.01, 0.003]))
    filt.update(truth, scan(filt, truth), (0.0, 0.0, 0.0), force=True)
    assert np.hypot(*(filt.estimate.mean[:2] - truth[:2])) > 0.5      # a tight cloud stays wrong
    filt.spread_around_estimate(0.5, 0.35)
    for _ in range(10):                                                # drives on, 0.2 m a scan
        truth = truth + [0.2 * math.cos(truth[2]), 0.2 * math.sin(truth[2]), 0.0]
        filt.update(truth, scan(filt, truth), (0.0, 0.0, 0.0))
    # (seeds 0-3: 0.76 m / 23 deg -> 0.01-0.04 m / 1.1-1.7 deg; the tempered weights take ~8 scans)
    assert np.hypot(*(filt.estimate.mean[:2] - truth[:2])) < 0.1
    assert abs(filt.estimate.mean[2] - truth[2]) < math.radians(4.0)


def test_check_fit_spreads_the_particles_after_lost_scans_poor_fits_at_the_published_estimate():
    truth = np.array([2.0, 2.5, 0.3])
    filt = make(seed=3, lost_fit=0.5, lost_scans=2)
    every = lambda pose: select_beams(filt.laser.ray_cast(np.full(BEARINGS.shape, pose[0]), np.full(BEARINGS.shape, pose[1]),
                                                          pose[2] + BEARINGS, 5.0),
                                      BEARINGS[0], BEARINGS[1] - BEARINGS[0], 0.05, 5.0, len(BEARINGS), keep_max_range=False)
    assert filt.check_fit(truth, every(truth), scan(filt, truth), (0.0, 0.0, 0.0)) == (0, 0, None)   # no update yet
    filt.init_gaussian(truth, np.diag([0.01, 0.01, 0.003]))
    filt.update(truth, scan(filt, truth), (0.0, 0.0, 0.0), force=True)
    points, fitting, spread = filt.check_fit(truth, every(truth), scan(filt, truth), (0.0, 0.0, 0.0))
    assert spread is None and fitting > 0.9 * points
    filt.init_gaussian(truth + [0.6, -0.5, 0.4], np.diag([0.01, 0.01, 0.003]))
    first = filt.check_fit(truth, every(truth), scan(filt, truth), (0.0, 0.0, 0.0))
    assert first[2] is None and first[1] < 0.5 * first[0]
    points, fitting, spread = filt.check_fit(truth, every(truth), scan(filt, truth), (0.0, 0.0, 0.0))
    assert spread is not None and spread.updated and len(filt.poses) >= filt.params.min_particles
