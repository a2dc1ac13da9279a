"""The RBPF SLAM core on synthetic data: matcher, weights and resampling, map update, tiles."""
import math

import numpy as np
import pytest
from scipy.ndimage import distance_transform_edt

from rosshaun_navigation.slam import GridSlam, ParamError, SlamParams, TileMap
from rosshaun_navigation.slam import effective_sample_size, low_variance_resample, normalized_weights
from rosshaun_navigation.slam.geometry import compose, relative
from rosshaun_navigation.slam.matcher import LikelihoodField, cholesky3, clipped_distance, determinant3, inverse3
from rosshaun_navigation.slam.rbpf import Particle
from rosshaun_navigation.slam.scan import prepare_scan
from rosshaun_navigation.slam.tilemap import TILE

from rosshaun_navigation.slam.synthetic import cast, drifting_odometry, loop_path, room_world

ANGLES = np.linspace(-1.9199, 1.9199, 470)  # the 3sd sweep
LASER = np.array([0.3, 0.0, 0.0])
MAX_RANGE = 6.0


def _scan(world, pose, rng=None, noise=0.0):
    r = cast(world, compose(pose, LASER), ANGLES, MAX_RANGE)
    if rng is not None and noise:
        r = r + rng.normal(0.0, noise, r.size)
    return r


def _prepared(ranges, params):
    usable, max_range = params.usable_range(MAX_RANGE)
    return prepare_scan(ranges, ANGLES[0], ANGLES[1] - ANGLES[0], 0.05, MAX_RANGE, LASER, usable, max_range,
                        params.delta)


def _mapped_particle(params, pose, world):
    slam = GridSlam(params, LASER)
    particle = Particle(np.asarray(pose, dtype=float), TileMap(params.delta))
    slam._register(particle, _prepared(_scan(world, pose), params))
    return slam, particle


def test_scan_matcher_converges_from_a_known_offset():
    params = SlamParams(maxUrange=MAX_RANGE, matchMinimumHits=1)  # a map of one scan: cells hit once
    world = room_world()
    truth = np.array([2.0, 2.0, 0.3])
    slam, particle = _mapped_particle(params, truth, world)
    scan = _prepared(_scan(world, truth), params)
    start = truth + np.array([0.12, -0.10, 0.07])
    field = slam.matcher.field(particle.map, start, scan.match_points)
    matched, _ = slam.matcher.optimize(field, start, scan.match_points)
    assert np.hypot(*(matched[:2] - truth[:2])) < 0.03
    assert abs(matched[2] - truth[2]) < 0.015
    # the start was worse by both measures the filter uses
    l_start, s_start, _ = slam.matcher.evaluate(field, start[None], scan.match_points)
    l_best, s_best, near = slam.matcher.evaluate(field, matched[None], scan.match_points)
    assert l_best[0] > l_start[0] and s_best[0] > s_start[0]
    assert near[0] > 0.9 * scan.match_points.shape[0]


def test_fused_proposal_keeps_odometry_along_a_wall_and_the_match_across_it():
    # one long straight fence: the scan fixes the distance to it and the heading, hardly the
    # position along it (the degenerate direction of a fence-only view)
    fence = np.array([(-20.0, 0.0, 20.0, 0.0)])
    params = SlamParams(maxUrange=4.0)
    truth = np.array([0.0, 1.5, 0.0])
    slam, particle = _mapped_particle(params, truth, fence)
    scan = _prepared(_scan(fence, truth), params)
    previous = truth - np.array([0.3, 0.0, 0.0])
    odometry = relative(previous, truth)
    predicted = truth + np.array([0.05, 0.06, 0.0])  # odometry off both along and across the fence
    field = slam.matcher.field(particle.map, predicted, scan.match_points)
    info = slam.matcher.information(field, truth, scan.match_points)
    eigenvalues, eigenvectors = np.linalg.eigh(info[:2, :2])
    assert eigenvalues[0] < 0.2 * eigenvalues[1]  # only the rasterised fence's ends and gaps constrain x
    assert abs(eigenvectors[0, 0]) > 0.99  # the weak direction is along the fence (x)
    matched, _ = slam.matcher.optimize(field, predicted, scan.match_points)
    assert abs(matched[1] - truth[1]) < 0.03  # the match found the fence (to half a cell)
    mean, cov, _ = slam.matcher.fused_proposal(field, matched, scan.match_points, predicted,
                                               slam.motion.covariance(previous, odometry))
    # the share of the way from the prediction to the match the proposal goes: along the fence
    # little, wherever the matcher slid; across it far more
    along = (predicted[0] - mean[0]) / (predicted[0] - matched[0])
    across = (predicted[1] - mean[1]) / (predicted[1] - matched[1])
    assert along < 0.2 and across > 0.25 and across > 2.0 * along
    assert cov[0, 0] > cov[1, 1]


def test_fused_proposal_weight_prefers_the_prediction_that_fits():
    world = room_world()
    params = SlamParams(maxUrange=MAX_RANGE)
    truth = np.array([2.0, 2.0, 0.3])
    slam, particle = _mapped_particle(params, truth, world)
    scan = _prepared(_scan(world, truth), params)
    previous = truth - np.array([0.3, 0.0, 0.0])
    odometry = relative(previous, truth)
    cov = slam.motion.covariance(previous, odometry)
    weights = []
    for offset in ([0.0, 0.0, 0.0], [0.25, -0.2, 0.1]):
        predicted = truth + offset
        field = slam.matcher.field(particle.map, predicted, scan.match_points)
        matched, _ = slam.matcher.optimize(field, predicted, scan.match_points)
        mean, proposal_cov, log_eta = slam.matcher.fused_proposal(field, matched, scan.match_points, predicted, cov)
        weights.append(log_eta)
        assert np.all(np.linalg.eigvalsh(proposal_cov) > 0)
    assert weights[1] < weights[0] - 5.0


def test_proposal_gain_tempers_the_proposal_but_not_the_weight():
    # proposalGain below ogain: the proposal trusts the scan more (its mean nearer the match, its
    # covariance narrower), while the particle's weight keeps ogain's tempering
    world = room_world()
    truth = np.array([2.0, 2.0, 0.3])
    previous = truth - np.array([0.3, 0.0, 0.0])
    odometry = relative(previous, truth)
    predicted = truth + np.array([0.04, -0.03, 0.02])
    results = {}
    for proposal_gain in (0.0, 8.0, 1.0):
        params = SlamParams(maxUrange=MAX_RANGE, ogain=8.0, proposalGain=proposal_gain)
        slam, particle = _mapped_particle(params, truth, world)
        scan = _prepared(_scan(world, truth), params)
        field = slam.matcher.field(particle.map, predicted, scan.match_points)
        matched, _ = slam.matcher.optimize(field, predicted, scan.match_points)
        results[proposal_gain] = (matched,) + slam.matcher.fused_proposal(
            field, matched, scan.match_points, predicted, slam.motion.covariance(previous, odometry))
    matched, mean_8, cov_8, weight_8 = results[8.0]
    np.testing.assert_allclose(results[0.0][1], mean_8)  # 0 = ogain
    _, mean_1, cov_1, weight_1 = results[1.0]
    assert abs(mean_1[2] - matched[2]) < abs(mean_8[2] - matched[2])
    assert np.linalg.norm(mean_1[:2] - matched[:2]) < np.linalg.norm(mean_8[:2] - matched[:2])
    assert np.all(np.diag(cov_1) < np.diag(cov_8))
    assert weight_1 == pytest.approx(weight_8)


def test_effective_sample_size():
    assert effective_sample_size(np.full(10, 0.1)) == pytest.approx(10.0)
    assert effective_sample_size([0.0, 1.0, 0.0]) == pytest.approx(1.0)
    assert effective_sample_size(normalized_weights([0.0, 0.0, -1000.0, -1000.0])) == pytest.approx(2.0)


def test_low_variance_resampling_follows_the_weights():
    rng = np.random.default_rng(7)
    assert list(low_variance_resample([0.0, 1.0, 0.0, 0.0], rng)) == [1, 1, 1, 1]
    weights = np.array([0.5, 0.25, 0.125, 0.125])
    counts = np.bincount(low_variance_resample(weights, rng), minlength=4)
    # systematic resampling with n * w integral reproduces the proportions exactly
    assert list(counts) == [2, 1, 0, 1] or list(counts) == [2, 1, 1, 0]
    big = np.bincount(low_variance_resample(np.repeat(weights, 25) / 25, rng), minlength=100)
    assert big.sum() == 100


def test_selective_resampling_only_when_neff_is_low():
    params = SlamParams(particles=8, resampleThreshold=0.5)
    slam = GridSlam(params, LASER, rng=np.random.default_rng(1))
    slam.particles = [Particle(np.zeros(3), TileMap(0.05), log_weight=-0.01 * i) for i in range(8)]
    slam._resample_if_needed()
    assert slam.stats.resamples == 0
    assert [p.log_weight for p in slam.particles] == pytest.approx([-0.01 * i for i in range(8)])
    slam.particles[3].log_weight = 50.0
    slam._resample_if_needed()
    assert slam.stats.resamples == 1
    assert all(p.log_weight == 0.0 for p in slam.particles)
    assert slam.best_index == 0 and len(slam.particles) == 8


def test_map_update_marks_walls_free_space_and_leaves_the_rest_unknown():
    params = SlamParams(maxUrange=4.0, maxRange=MAX_RANGE)
    world = room_world()
    pose = np.array([1.0, 1.0, 0.0])  # laser at (1.3, 1.0) looking +x at the partition 2.7 m away
    ranges = _scan(world, pose)
    ranges[:10] = np.nan
    ranges[10:20] = 0.0
    ranges[20:30] = -np.inf
    _, particle = _mapped_particle(params, pose, world)
    particle.map = TileMap(params.delta)
    GridSlam(params, LASER)._register(particle, _prepared(ranges, params))
    grid = particle.map.to_occupancy(params.occ_thresh)
    at = lambda x, y: grid.data[grid.world_to_cell(x, y)[::-1]]  # noqa: E731
    assert at(4.0 - 0.01, 1.0) == 100 or at(4.0 + 0.01, 1.0) == 100  # the partition, straight ahead
    assert at(2.5, 1.0) == 0  # between laser and wall
    c, r = grid.world_to_cell(5.0, 1.0)  # behind the partition: never seen
    assert not grid.in_bounds(c, r) or grid.data[r, c] == -1


def test_free_margin_stops_free_space_short_of_the_endpoint():
    ranges = np.full(ANGLES.size, 2.0)
    for margin, last in ((0.0, 2.0 - 0.025), (0.1, 2.0 - 0.1)):
        params = SlamParams(maxUrange=4.0, freeMargin=margin)
        usable, max_range = params.usable_range(MAX_RANGE)
        scan = prepare_scan(ranges, ANGLES[0], ANGLES[1] - ANGLES[0], 0.05, MAX_RANGE, np.zeros(3), usable, max_range,
                            params.delta, free_margin=params.freeMargin)
        reach = np.hypot(scan.free_points[:, 0], scan.free_points[:, 1])
        assert last - params.delta < reach.max() < last
        np.testing.assert_allclose(np.hypot(scan.hit_points[:, 0], scan.hit_points[:, 1]), 2.0)


def test_free_margin_keeps_the_near_side_of_a_surfaces_endpoint_band():
    # one direction, ranges spread over five cells (x 1.90-2.15) as a noisy sensor's endpoints on
    # one surface: without a margin the beams that end long clear the band's near cells
    ranges = np.tile([1.912, 1.962, 2.012, 2.062, 2.112], 20)
    band = {}
    for margin in (0.0, 0.1):
        params = SlamParams(maxUrange=4.0, freeMargin=margin)
        usable, max_range = params.usable_range(MAX_RANGE)
        scan = prepare_scan(ranges, 0.0, 0.0, 0.05, MAX_RANGE, np.zeros(3), usable, max_range, params.delta,
                            free_margin=params.freeMargin)
        particle = Particle(np.zeros(3), TileMap(params.delta))
        GridSlam(params)._register(particle, scan)
        grid = particle.map.to_occupancy(params.occ_thresh)
        band[margin] = [int(grid.data[grid.world_to_cell(x, 0.01)[::-1]]) for x in (1.925, 1.975, 2.025, 2.075, 2.125)]
    assert band[0.0] == [0, 0, 100, 100, 100]  # hits/visits 0.2, 0.25: free
    assert band[0.1] == [0, 100, 100, 100, 100]


def test_max_range_beams_mark_free_space_up_to_max_urange():
    params = SlamParams(maxUrange=3.0, maxRange=MAX_RANGE)
    ranges = np.full(ANGLES.size, np.inf)
    ranges[::2] = MAX_RANGE  # at maxRange: a no-return as well
    particle = Particle(np.zeros(3), TileMap(params.delta))
    GridSlam(params, LASER)._register(particle, _prepared(ranges, params))
    grid = particle.map.to_occupancy(params.occ_thresh)
    assert not grid.occupied().any()
    at = lambda x, y: grid.data[grid.world_to_cell(x, y)[::-1]]  # noqa: E731
    assert at(0.3 + 2.8, 0.0) == 0
    c, r = grid.world_to_cell(0.3 + 3.3, 0.0)
    assert not grid.in_bounds(c, r) or grid.data[r, c] == -1


def test_forked_maps_share_tiles_until_written():
    params = SlamParams(maxUrange=MAX_RANGE)
    world = room_world()
    _, particle = _mapped_particle(params, np.array([2.0, 2.0, 0.0]), world)
    parent = particle.map
    before = parent.to_occupancy().data.copy()
    child = parent.fork()
    assert child.tile_ids() == parent.tile_ids()
    child_particle = Particle(np.array([2.0, 2.0, math.pi]), child)
    GridSlam(params, LASER)._register(child_particle, _prepared(_scan(world, child_particle.pose), params))
    np.testing.assert_array_equal(parent.to_occupancy().data, before)  # the parent is untouched
    shared = child.tile_ids() & parent.tile_ids()
    assert 0 < len(shared) < parent.tile_count  # untouched tiles still shared, rescanned ones copied


def test_map_grows_wherever_scans_reach():
    params = SlamParams(maxUrange=MAX_RANGE)
    tm = TileMap(params.delta)
    far = Particle(np.array([-350.0, 420.0, 1.0]), tm)  # far outside gmapping's default +-100 m
    world = room_world() + np.array([-354.0, 418.0, -354.0, 418.0])
    GridSlam(params, LASER)._register(far, _prepared(_scan(world, far.pose), params))
    grid = tm.to_occupancy()
    assert grid.occupied().sum() > 50
    assert grid.origin[0] < -350.0 < grid.origin[0] + grid.width * grid.resolution
    assert grid.width * grid.height < 400 * 400  # only the explored area is allocated
    assert tm.tile_count * TILE * TILE >= grid.width * grid.height


def _run(world, truth, odom, params, every=4, noise=0.01, seed=3):
    rng = np.random.default_rng(seed)
    slam = GridSlam(params, LASER)
    for k in range(0, len(truth), every):
        slam.add_scan(_scan(world, truth[k], rng, noise), ANGLES[0], ANGLES[1] - ANGLES[0], 0.05, MAX_RANGE,
                      odom[k], 0.1 * k)
    traj = slam.trajectory()
    index = [int(round(stamp / 0.1)) for stamp, _ in traj]
    est = np.array([pose for _, pose in traj])
    return slam, est, truth[index], odom[index]


def _rmse(a, b):
    return float(np.sqrt(np.mean(np.sum((a[:, :2] - b[:, :2]) ** 2, axis=1))))


def test_slam_beats_drifting_odometry_around_a_room():
    world = room_world()
    truth = loop_path([(1, 1), (3, 1), (3, 3), (5, 4.5), (7, 4.5), (7, 0.6), (5, 0.6), (5, 3), (1, 3), (1, 1)],
                      step=0.05, turn_step=0.05)
    odom = drifting_odometry(truth, np.random.default_rng(1))
    params = SlamParams(particles=10, maxUrange=MAX_RANGE, maxRange=MAX_RANGE, linearUpdate=0.3,
                        angularUpdate=0.25, seed=2)
    slam, est, gt, od = _run(world, truth, odom, params)
    assert len(est) == slam.stats.scans_processed
    assert _rmse(od, gt) > 0.3  # the odometry really drifts
    assert _rmse(est, gt) < 0.12
    assert slam.stats.matches_accepted > 0.9 * (slam.stats.scans_processed - 1) * params.particles
    stamps = [s for s, _ in slam.trajectory()]
    assert stamps == sorted(stamps)


def test_featureless_lawn_degrades_to_odometry_without_inventing_obstacles():
    # an open lawn: one thin post, seen by a handful of beams at a time
    empty = np.array([(3.0, 1.5, 3.0, 1.55)])
    truth = loop_path([(0, 0), (5, 0), (5, 3)], step=0.05, turn_step=0.05)
    odom = drifting_odometry(truth, np.random.default_rng(4))
    params = SlamParams(particles=5, maxUrange=4.0, maxRange=MAX_RANGE, linearUpdate=0.3, angularUpdate=0.25,
                        srr=0.01, srt=0.01, str=0.01, stt=0.01, seed=5)
    slam, est, gt, od = _run(empty, truth, odom, params)
    assert slam.stats.matches_accepted == 0
    assert slam.stats.matches_rejected == (slam.stats.scans_processed - 1) * params.particles
    assert _rmse(est, od) < 0.2  # follows odometry, up to the motion model's own noise
    assert _rmse(est, gt) < _rmse(od, gt) + 0.1
    grid = slam.best_map()
    assert grid.occupied().sum() < 10 and grid.free().sum() > 1000


def _hits(tilemap):
    return sum(float(t[0].sum()) for t in tilemap._tiles.values())


@pytest.mark.parametrize("turn_max_translation", [0.0, 0.1])
def test_an_on_the_spot_turn_matches_against_the_map_from_before_it(turn_max_translation):
    world = room_world()
    params = SlamParams(particles=3, maxUrange=MAX_RANGE, maxRange=MAX_RANGE, linearUpdate=0.2,
                        angularUpdate=0.2, turnMaxTranslation=turn_max_translation, seed=3)
    slam = GridSlam(params, LASER)
    increment = ANGLES[1] - ANGLES[0]
    # a straight step, two scans of an on-the-spot turn, a straight step again
    poses = [(2.0, 1.5, 0.0), (2.3, 1.5, 0.0), (2.3, 1.5, 0.6), (2.3, 1.5, 1.2), (2.3, 1.8, 1.2)]
    hits_before_turn = None
    for k, pose in enumerate(poses):
        assert slam.add_scan(_scan(world, np.array(pose)), ANGLES[0], increment, 0.05, MAX_RANGE, np.array(pose),
                             float(k))
        if k == 1:
            hits_before_turn = [_hits(p.map) for p in slam.particles]
        if k in (2, 3) and turn_max_translation:
            # both of the turn's scans were matched against the maps as they were before it
            assert [_hits(m) for m in slam._turn_maps] == hits_before_turn
            assert all(_hits(p.map) > h for p, h in zip(slam.particles, hits_before_turn))
        else:
            assert slam._turn_maps is None


def _straight_run(params, poses, world):
    slam = GridSlam(params, LASER)
    for k, pose in enumerate(poses):
        assert slam.add_scan(_scan(world, np.array(pose)), ANGLES[0], ANGLES[1] - ANGLES[0], 0.05, MAX_RANGE,
                             np.array(pose), float(k))
    return slam


def _trajectory_nodes(slam):
    nodes, node = [], slam.best.node
    while node is not None:
        nodes.append(node)
        node = node.parent
    return nodes[::-1]


def _room_run_with_a_misplaced_scan(**refine):
    world = room_world()
    params = SlamParams(particles=1, maxUrange=MAX_RANGE, maxRange=MAX_RANGE, linearUpdate=0.2, angularUpdate=0.2,
                        srr=0.0, srt=0.0, str=0.0, stt=0.0, seed=1, **refine)
    truth = np.array([(1.0 + 0.3 * k, 2.0, 0.05 * k) for k in range(8)])
    slam = _straight_run(params, truth, world)
    nodes = _trajectory_nodes(slam)
    assert len(nodes) == len(truth) == len(slam._scan_inputs)
    assert np.abs(np.array([n.pose for n in nodes]) - truth).max() < 0.02
    offset = np.array([0.06, -0.05, 0.02])  # as if the filter had placed scan 4 off
    nodes[4].pose = nodes[4].pose + offset
    return slam, truth, np.array([n.pose for n in nodes]), offset


def test_refinement_matches_a_misplaced_scan_against_all_the_others():
    # one round with a prior too wide to matter: the other scans' map alone places scan 4
    slam, truth, filtered, _ = _room_run_with_a_misplaced_scan(refineIterations=1, refineSigmaXY=1.0,
                                                                refineSigmaYaw=1.0)
    refined = np.array(slam.refined_poses())
    assert np.hypot(*(refined[4, :2] - truth[4, :2])) < 0.03  # about half a cell: the grid's own bias
    assert abs(refined[4, 2] - truth[4, 2]) < 0.008
    others = np.arange(len(truth)) != 4
    assert np.abs(refined[others, :2] - truth[others, :2]).max() < 0.04
    assert np.array_equal(np.array(slam.refined_poses(iterations=0)), filtered)


def test_refinement_is_the_product_of_the_match_and_a_prior_at_the_filter_pose():
    slam, truth, filtered, _ = _room_run_with_a_misplaced_scan(refineIterations=2)  # 0.05 m, 0.01 rad
    refined = np.array(slam.refined_poses())
    error_before, error_after = np.abs(filtered[4] - truth[4]), np.abs(refined[4] - truth[4])
    assert np.all(error_after < 0.9 * error_before)  # pulled towards the others in x, y and yaw
    wide = _room_run_with_a_misplaced_scan(refineIterations=1, refineSigmaXY=1.0, refineSigmaYaw=1.0)[0]
    assert error_after[2] > abs(wide.refined_poses()[4][2] - truth[4, 2]) + 0.005  # the prior holds the yaw back
    others = np.arange(len(truth)) != 4
    assert np.abs(refined[others] - filtered[others]).max() < 0.025  # the consistent scans stay about put


def test_refinement_keeps_the_filter_pose_along_a_fence():
    # a long fence only: a scan fixes the distance to it, not the position along it
    fence = np.array([(-20.0, 0.0, 20.0, 0.0)])
    params = SlamParams(particles=1, maxUrange=4.0, maxRange=MAX_RANGE, linearUpdate=0.2, angularUpdate=0.2,
                        srr=0.0, srt=0.0, str=0.0, stt=0.0, refineIterations=3, seed=1)
    slam = _straight_run(params, [(0.3 * k, 1.5, 0.0) for k in range(6)], fence)
    nodes = _trajectory_nodes(slam)
    nodes[3].pose = nodes[3].pose + np.array([0.08, 0.05, 0.0])  # off along and across the fence
    anchor = nodes[3].pose.copy()
    refined = np.array(slam.refined_poses())
    assert abs(refined[3, 0] - anchor[0]) < 0.01  # along: where the filter put it
    assert abs(refined[3, 1] - 1.5) < abs(anchor[1] - 1.5) - 0.015  # across: towards the fence the others saw
    grid = slam.published_map()
    assert grid.occupied().sum() > 0 and not np.array_equal(grid.data, slam.best_map().data)


def test_published_map_is_the_best_particles_without_refinement():
    world = room_world()
    params = SlamParams(particles=2, maxUrange=MAX_RANGE, linearUpdate=0.2, angularUpdate=0.2, seed=1)
    slam = _straight_run(params, [(1.0, 2.0, 0.0), (1.3, 2.0, 0.0)], world)
    assert np.array_equal(slam.published_map().data, slam.best_map().data)
    assert slam._scan_inputs == []  # nothing kept for a refinement that never runs
    with pytest.raises(RuntimeError, match="refineIterations"):
        slam.refined_poses()


def test_entropy_and_map_to_odom():
    params = SlamParams(particles=4, maxUrange=MAX_RANGE)
    slam = GridSlam(params, LASER)
    odom = np.array([1.0, 2.0, 0.5])
    slam.add_scan(_scan(room_world(), np.array([2.0, 2.0, 0.5])), ANGLES[0], ANGLES[1] - ANGLES[0], 0.05,
                  MAX_RANGE, odom, 0.0)
    assert slam.entropy() == pytest.approx(math.log(4))
    np.testing.assert_allclose(slam.map_to_odom(), 0.0, atol=1e-12)  # starts at the odometry pose
    slam.particles[0].pose = compose(np.array([0.5, 0.0, 0.1]), odom)
    slam.particles[0].log_weight = 10.0
    slam._resample_if_needed()
    np.testing.assert_allclose(compose(slam.map_to_odom(), odom), slam.best_pose(), atol=1e-9)


def test_parameters_are_validated_by_name():
    with pytest.raises(ParamError, match="particles"):
        SlamParams(particles=0)
    with pytest.raises(ParamError, match="resampleThreshold"):
        SlamParams.from_params(lambda name, default: 1.5 if name == "resampleThreshold" else default)
    with pytest.raises(ParamError, match="xmin"):
        SlamParams(xmin=5.0, xmax=1.0)
    p = SlamParams.from_params(lambda name, default: 3.0 if name == "iterations" else default)
    assert p.iterations == 3 and isinstance(p.iterations, int)
    assert "`~maxUrange`" in SlamParams.table()


def test_matcher_obstacles_are_cells_hit_twice_however_often_beams_crossed_them():
    params = SlamParams()
    tm = TileMap(params.delta)
    window = tm.window(0, 0, 10, 10)
    cols = window.shape[1]
    once, twice_grazed, solid = 2 * cols + 2, 5 * cols + 5, 8 * cols + 8
    # a stray echo (one hit), a wall cell hit twice and crossed by 18 beams (hits/visits 0.1, free in
    # the published map), a wall cell hit 5 times
    tm.add(window, np.array([once, twice_grazed, twice_grazed] + [solid] * 5), np.array([twice_grazed] * 18))
    field = LikelihoodField(tm.window(0, 0, 10, 10), params.delta, params.matchThreshold, params.kernelSize,
                            params.matchMinimumHits)
    centre = lambda cell: ((cell % cols + 0.5) * params.delta, (cell // cols + 0.5) * params.delta)
    d = [float(field.distances_at(*map(np.atleast_1d, centre(c)))[0]) for c in (once, twice_grazed, solid)]
    assert d[0] == pytest.approx(field.radius)  # the stray echo attracts nothing
    assert d[1] == pytest.approx(0.0) and d[2] == pytest.approx(0.0)
    published = tm.to_occupancy(params.occ_thresh)  # keeps gmapping's rule
    c, r = published.world_to_cell(*map(np.atleast_1d, centre(twice_grazed)))
    assert not published.occupied()[r[0], c[0]]
    c, r = published.world_to_cell(*map(np.atleast_1d, centre(solid)))
    assert published.occupied()[r[0], c[0]]


def test_published_map_can_require_more_than_one_hit():
    tm = TileMap(0.05)
    window = tm.window(0, 0, 10, 10)
    cols = window.shape[1]
    once, twice = 2 * cols + 2, 5 * cols + 5
    tm.add(window, np.array([once, twice, twice]), np.array([], dtype=np.int64))
    cell = lambda grid, i: grid.world_to_cell((i % cols + 0.5) * 0.05, (i // cols + 0.5) * 0.05)[::-1]
    gmapping = tm.to_occupancy(0.25)
    assert gmapping.occupied()[cell(gmapping, once)] and gmapping.occupied()[cell(gmapping, twice)]
    strict = tm.to_occupancy(0.25, min_hits=SlamParams(occMinimumHits=2).occMinimumHits)
    assert not strict.occupied()[cell(strict, once)] and strict.occupied()[cell(strict, twice)]
    assert strict.data[cell(strict, once)] == 0  # seen, so free rather than unknown


@pytest.mark.parametrize("kernel_size", [0, 1, 2, 3, 5])
def test_clipped_distance_equals_the_clipped_distance_transform(kernel_size):
    rng = np.random.default_rng(kernel_size)
    for density in (0.002, 0.03, 0.3):
        occupied = rng.random((41, 67)) < density
        expected = np.minimum(distance_transform_edt(~occupied), kernel_size + 0.5)
        np.testing.assert_allclose(clipped_distance(occupied, kernel_size), expected, atol=1e-12)


def test_closed_form_3x3_algebra_matches_lapack():
    rng = np.random.default_rng(3)
    for _ in range(20):
        a = rng.normal(size=(3, 3))
        spd = a @ a.T + 0.1 * np.eye(3)
        np.testing.assert_allclose(inverse3(a), np.linalg.inv(a), rtol=1e-9, atol=1e-9)
        assert determinant3(a) == pytest.approx(np.linalg.det(a), rel=1e-9, abs=1e-12)
        np.testing.assert_allclose(cholesky3(spd), np.linalg.cholesky(spd), rtol=1e-9, atol=1e-12)
