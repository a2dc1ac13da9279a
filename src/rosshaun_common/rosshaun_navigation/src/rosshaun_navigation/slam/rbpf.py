"""Grid SLAM with a Rao-Blackwellized particle filter (Grisetti, Stachniss, Burgard 2007), the
algorithm of gmapping, with no ROS dependency.

For each processed scan, every particle
1. predicts its pose from odometry,
2. scan-matches around the prediction against its own map (hill climbing on the likelihood field),
3. samples its new pose from the improved proposal — the Gaussian product of the match (with
   the scan's Gauss-Newton information, so directions the scan cannot constrain, along a long
   straight fence or everything on an open lawn, carry no weight) and the odometry prediction —
   and multiplies its weight by the integral of likelihood x motion density
   (with too few endpoints near mapped obstacles it draws from the motion model instead, so the
   map degrades toward odometry rather than being bent by a bad match);
then the filter resamples only when N_eff = 1 / sum(w^2) falls below resampleThreshold * N
(low-variance resampling; children share their parent's map tiles and trajectory) and every
particle adds the scan to its map.

The published map is the best particle's own (gmapping's) or, with ``refineIterations`` > 0,
drawn from its trajectory after refining it: each scan was matched only against the scans before
it, so a scan placed a little off when its room was new stays there in the particle's map; the
refinement matches every scan against the map of all the others (leave-one-out), fused with a
Gaussian prior round the filter's pose, for a few rounds, and draws the map at those poses.
"""
from dataclasses import dataclass

import numpy as np

from .geometry import compose, inverse, relative, transform_points, wrap
from .matcher import LikelihoodField, Matcher, MotionModel, cholesky3
from .params import SlamParams
from .scan import prepare_scan
from .tilemap import TileMap, Window


class TrajectoryNode:
    """One processed scan's pose in a particle's history; particles share their common past."""

    __slots__ = ("pose", "stamp", "parent")

    def __init__(self, pose, stamp, parent):
        self.pose, self.stamp, self.parent = pose, stamp, parent


class Particle:
    __slots__ = ("pose", "map", "log_weight", "node")

    def __init__(self, pose, tilemap, log_weight=0.0, node=None):
        self.pose, self.map, self.log_weight, self.node = pose, tilemap, log_weight, node


@dataclass
class SlamStats:
    scans_received: int = 0
    scans_processed: int = 0
    matches_accepted: int = 0   # particle updates that used the scan match
    matches_rejected: int = 0   # particle updates that kept odometry (too little structure)
    resamples: int = 0
    last_neff: float = 0.0


def normalized_weights(log_weights):
    lw = np.asarray(log_weights, dtype=float)
    w = np.exp(lw - lw.max())
    return w / w.sum()


def effective_sample_size(weights):
    """N_eff = 1 / sum(w_i^2) of normalized weights."""
    w = np.asarray(weights, dtype=float)
    return 1.0 / float(np.sum(w * w))


def low_variance_resample(weights, rng):
    """Indices drawn with probability ``weights`` (systematic resampling: one random offset)."""
    w = np.asarray(weights, dtype=float)
    n = w.size
    positions = (rng.random() + np.arange(n)) / n
    cumulative = np.cumsum(w)
    cumulative[-1] = 1.0
    return np.searchsorted(cumulative, positions, side="right").clip(0, n - 1)


class GridSlam:
    """``laser_pose``: the laser's (x, y, yaw) in base_link. Feed scans with ``add_scan``; the
    odometry pose is base_link's pose in the odom frame at the scan's time."""

    def __init__(self, params: SlamParams, laser_pose=(0.0, 0.0, 0.0), rng=None):
        self.p = params
        self.laser_pose = np.asarray(laser_pose, dtype=float)
        self.rng = rng if rng is not None else np.random.default_rng(params.seed)
        self.matcher = Matcher(params)
        self.motion = MotionModel(params)
        self.particles = []
        self.stats = SlamStats()
        self.best_index = 0
        self._odom_last = None       # odometry at the last processed scan
        self._odom_prev_scan = None  # odometry at the last received scan
        self._stamp_last = None
        self._linear = 0.0
        self._angular = 0.0
        self._turn_maps = None       # per particle: its map before the current on-the-spot turn
        # the processed scans' raw inputs, kept only for the map refinement (refineIterations):
        # (ranges, angle_min, angle_increment, range_min, range_max), one per processed scan
        self._scan_inputs = []

    # --- input --------------------------------------------------------------------------------

    def add_scan(self, ranges, angle_min, angle_increment, range_min, range_max, odom_pose, stamp):
        """Consider one scan; returns True when it was processed (moved or waited enough)."""
        odom_pose = np.asarray(odom_pose, dtype=float)
        self.stats.scans_received += 1
        if self._odom_prev_scan is not None:
            step = relative(self._odom_prev_scan, odom_pose)
            self._linear += float(np.hypot(step[0], step[1]))
            self._angular += abs(float(step[2]))
        self._odom_prev_scan = odom_pose
        if self.particles:
            moved = self._linear >= self.p.linearUpdate or self._angular >= self.p.angularUpdate
            waited = self.p.temporalUpdate >= 0 and stamp - self._stamp_last >= self.p.temporalUpdate
            if not (moved or waited):
                return False
        usable, max_range = self.p.usable_range(range_max)
        scan = prepare_scan(ranges, angle_min, angle_increment, range_min, range_max, self.laser_pose,
                            usable, max_range, self.p.delta, self.p.lskip, self.p.freeMargin)
        if not self.particles:
            self.particles = [Particle(odom_pose.copy(), TileMap(self.p.delta)) for _ in range(self.p.particles)]
        else:
            odometry = relative(self._odom_last, odom_pose)
            if self._turning_on_the_spot(odometry):
                if self._turn_maps is None:  # the turn's first scan: keep the maps as they are now
                    self._turn_maps = [p.map.fork() for p in self.particles]
            else:
                self._turn_maps = None
            self._move_and_weight(scan, odometry)
            self._resample_if_needed()
        for particle in self.particles:
            self._register(particle, scan)
            particle.node = TrajectoryNode(particle.pose.copy(), stamp, particle.node)
        if self.p.refineIterations > 0:
            self._scan_inputs.append((np.array(ranges, dtype=float), float(angle_min), float(angle_increment),
                                      float(range_min), float(range_max)))
        self._odom_last = odom_pose
        self._stamp_last = stamp
        self._linear = self._angular = 0.0
        self.stats.scans_processed += 1
        return True

    def _turning_on_the_spot(self, odometry):
        """A step that turns (at least angularUpdate / 2) while moving less than
        turnMaxTranslation; never with turnMaxTranslation 0."""
        return (float(np.hypot(odometry[0], odometry[1])) < self.p.turnMaxTranslation
                and abs(float(odometry[2])) >= 0.5 * self.p.angularUpdate)

    def _move_and_weight(self, scan, odometry):
        enough_points = scan.match_points.shape[0] >= max(self.p.minimumMatchedBeams, 1)
        for i, particle in enumerate(self.particles):
            previous = particle.pose
            if not enough_points:
                particle.pose = self.motion.sample(previous, odometry, self.rng)
                self.stats.matches_rejected += 1
                continue
            predicted = compose(previous, odometry)
            # in an on-the-spot turn: against the map from before the turn (turnMaxTranslation)
            reference = particle.map if self._turn_maps is None else self._turn_maps[i]
            field = self.matcher.field(reference, predicted, scan.match_points)
            matched, _ = self.matcher.optimize(field, predicted, scan.match_points)
            _, score, near = self.matcher.evaluate(field, matched[None], scan.match_points)
            if near[0] < self.p.minimumMatchedBeams or score[0] <= self.p.minimumScore:
                pose = self.motion.sample(previous, odometry, self.rng)
                particle.pose = pose
                particle.log_weight += self.matcher.loglik(field, pose[None], scan.match_points)[0] / self.p.ogain
                self.stats.matches_rejected += 1
                continue
            mean, cov, log_eta = self.matcher.fused_proposal(field, matched, scan.match_points, predicted,
                                                              self.motion.covariance(previous, odometry))
            chol = cholesky3(cov + np.diag([1e-12, 1e-12, 1e-14]))
            pose = mean + chol @ self.rng.standard_normal(3)
            pose[2] = wrap(pose[2])
            particle.pose = pose
            particle.log_weight += log_eta
            self.stats.matches_accepted += 1

    def _resample_if_needed(self):
        w = normalized_weights([p.log_weight for p in self.particles])
        best = int(np.argmax(w))
        neff = effective_sample_size(w)
        self.stats.last_neff = neff
        if neff >= self.p.resampleThreshold * len(self.particles):
            self.best_index = best
            return
        indices = low_variance_resample(w, self.rng)
        if self._turn_maps is not None:  # each child keeps its parent's map from before the turn
            self._turn_maps = [self._turn_maps[i] for i in indices]
        children = []
        for i in indices:
            parent = self.particles[i]
            children.append(Particle(parent.pose.copy(), parent.map.fork(), 0.0, parent.node))
        self.particles = children
        self.best_index = int(np.nonzero(indices == best)[0][0]) if np.any(indices == best) else 0
        self.stats.resamples += 1

    def _register(self, particle, scan):
        """Add the scan to the particle's map at its pose: visits along every beam, hits at the
        endpoints."""
        _add_scan_to(particle.map, particle.pose, scan)

    # --- output -------------------------------------------------------------------------------

    @property
    def initialized(self):
        return bool(self.particles)

    @property
    def best(self) -> Particle:
        return self.particles[self.best_index]

    def best_pose(self):
        return self.best.pose.copy()

    def map_to_odom(self):
        """The map -> odom transform (x, y, yaw) implied by the best particle at the last
        processed scan."""
        if not self.particles:
            return np.zeros(3)
        return compose(self.best.pose, inverse(self._odom_last))

    def best_map(self, frame_id="map"):
        """The best particle's own map (gmapping's published map)."""
        if not self.particles:
            return None
        return self.best.map.to_occupancy(self.p.occ_thresh, frame_id, self.p.occMinimumHits)

    def published_map(self, frame_id="map"):
        """The map to publish: the best particle's own, or with refineIterations > 0 the map drawn
        from its refined trajectory (see ``refined_poses``)."""
        return self.map_job(frame_id)()

    def map_job(self, frame_id="map"):
        """A callable returning ``published_map``'s map from the filter's state now: with
        refineIterations > 0 the refinement (the costly part) runs when it is called, on a snapshot,
        so a node can run it outside its lock while scans go on being processed."""
        if self.p.refineIterations <= 0 or not self.particles:
            grid = self.best_map(frame_id)
            return lambda: grid
        filtered, inputs = self._refinement_snapshot()

        def job():
            poses = self._refine(inputs, filtered, self.p.refineIterations)
            return _render(self._prepared_scans(inputs), poses, self.p.delta).to_occupancy(
                self.p.occ_thresh, frame_id, self.p.occMinimumHits)
        return job

    def refined_poses(self, iterations=None):
        """The best particle's poses of every processed scan (oldest first) after ``iterations``
        (default refineIterations) rounds of refinement: in each round every scan is matched
        against the map of all the other scans at their current poses (hill climbing from its
        current pose), and its new pose is the product of that match's Gaussian (the scan's
        Gauss-Newton information tempered by ogain) with N(filter pose, diag(refineSigmaXY^2,
        refineSigmaXY^2, refineSigmaYaw^2)); the prior stays at the filter's pose, so the rounds
        cannot carry the map away from it. A scan with too little structure in view keeps its
        current pose. None before the first scan; needs refineIterations > 0 while scanning (the
        raw scans are kept only then)."""
        if not self.particles:
            return None
        filtered, inputs = self._refinement_snapshot()
        iterations = self.p.refineIterations if iterations is None else int(iterations)
        return self._refine(inputs, filtered, iterations)

    def _refinement_snapshot(self):
        filtered = [pose for _, pose in self.trajectory()]
        if len(self._scan_inputs) != len(filtered):
            raise RuntimeError("the map refinement needs the processed scans: set refineIterations > 0 before scanning")
        return filtered, list(self._scan_inputs)

    def _prepared_scans(self, inputs):
        """The kept scans prepared again, one at a time (a prepared scan's free-space samples take
        about 0.5 MB, so they are not kept)."""
        for ranges, angle_min, increment, range_min, range_max in inputs:
            usable, max_range = self.p.usable_range(range_max)
            yield prepare_scan(ranges, angle_min, increment, range_min, range_max, self.laser_pose, usable,
                               max_range, self.p.delta, self.p.lskip, self.p.freeMargin)

    def _refine(self, inputs, filtered, iterations):
        prior = np.diag([self.p.refineSigmaXY ** 2, self.p.refineSigmaXY ** 2, self.p.refineSigmaYaw ** 2])
        margin = (self.p.kernelSize + 1.5) * self.p.delta
        enough = max(self.p.minimumMatchedBeams, 1)
        poses = [np.array(pose, dtype=float) for pose in filtered]
        for _ in range(iterations):
            everything = _render(self._prepared_scans(inputs), poses, self.p.delta)
            new = []
            for scan, pose, anchor in zip(self._prepared_scans(inputs), poses, filtered):
                if scan.match_points.shape[0] < enough:
                    new.append(pose)
                    continue
                window = _without(everything, pose, scan, margin)
                field = LikelihoodField(window, self.p.delta, self.p.matchThreshold, self.p.kernelSize,
                                        self.p.matchMinimumHits)
                matched, _ = self.matcher.optimize(field, pose, scan.match_points)
                _, _, near = self.matcher.evaluate(field, matched[None], scan.match_points)
                if near[0] < enough:
                    new.append(pose)
                    continue
                mean, _, _ = self.matcher.fused_proposal(field, matched, scan.match_points, anchor, prior)
                new.append(mean)
            poses = new
        return poses

    def trajectory(self):
        """[(stamp, pose)] of the best particle for every processed scan, oldest first."""
        out = []
        node = self.best.node if self.particles else None
        while node is not None:
            out.append((node.stamp, node.pose))
            node = node.parent
        out.reverse()
        return out

    def entropy(self):
        """Entropy of the normalized particle weights (gmapping's ~entropy)."""
        if not self.particles:
            return 0.0
        w = normalized_weights([p.log_weight for p in self.particles])
        w = w[w > 0]
        return float(-(w * np.log(w)).sum())

    def shared_tile_fraction(self):
        """Fraction of the particles' tile references that point at a tile shared with another
        particle (1 right after resampling from one parent, 0 for independent maps)."""
        refs = {}
        total = 0
        for p in self.particles:
            for i in p.map.tile_ids():
                refs[i] = refs.get(i, 0) + 1
                total += 1
        shared = sum(c for c in refs.values() if c > 1)
        return shared / total if total else 0.0


def _cell_ids(window, pose, scan, res):
    """Flat indices into ``window`` of the scan's hits and of the cells its beams visit (consecutive
    samples of one beam in one cell count once), with the scan at ``pose``."""
    cols = window.shape[1]

    def ids(xy):
        c = np.floor(xy[:, 0] / res).astype(np.int64) - window.col0
        r = np.floor(xy[:, 1] / res).astype(np.int64) - window.row0
        return r * cols + c

    free_ids = ids(transform_points(pose, scan.free_points))
    if free_ids.size:
        keep = np.ones(free_ids.size, dtype=bool)
        keep[1:] = free_ids[1:] != free_ids[:-1]
        free_ids = free_ids[keep]
    return ids(transform_points(pose, scan.hit_points)), free_ids


def _scan_window(tilemap, pose, scan, margin):
    """The window of ``tilemap`` round everything the scan at ``pose`` touches, plus ``margin``."""
    hits = transform_points(pose, scan.hit_points)
    free = transform_points(pose, scan.free_points)
    everything = np.concatenate([hits, free, np.asarray(pose, dtype=float)[None, :2]])
    return tilemap.window_around(everything[:, 0], everything[:, 1], margin)


def _add_scan_to(tilemap, pose, scan):
    """Count the scan at ``pose`` into ``tilemap``: visits along every beam, hits at the endpoints."""
    res = tilemap.resolution
    window = _scan_window(tilemap, pose, scan, res)
    hit_ids, free_ids = _cell_ids(window, pose, scan, res)
    tilemap.add(window, hit_ids, free_ids)


def _render(scans, poses, res):
    """A fresh map of ``scans`` at ``poses``."""
    tilemap = TileMap(res)
    for scan, pose in zip(scans, poses):
        _add_scan_to(tilemap, pose, scan)
    return tilemap


def _without(tilemap, pose, scan, margin):
    """The window of ``tilemap`` round the scan at ``pose`` with that scan's own counts taken out
    (the map of all the other scans, when ``tilemap`` holds them all)."""
    res = tilemap.resolution
    window = _scan_window(tilemap, pose, scan, margin)
    hit_ids, free_ids = _cell_ids(window, pose, scan, res)
    rows, cols = window.shape
    hits = np.bincount(hit_ids, minlength=rows * cols).reshape(rows, cols)
    visits = np.bincount(free_ids, minlength=rows * cols).reshape(rows, cols) + hits
    return Window(window.row0, window.col0, window.hits - hits, window.visits - visits)
