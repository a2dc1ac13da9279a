#!/usr/bin/env python3
"""Coverage benchmark: the planned mow against a random-bounce mower in the simulator.

For each seed, the rosshaun_sim Simulation of ``garden_default`` (robot physics with its wheel
slip and radius errors) is driven along automow_planning's plan by this bench's path follower
(an idealised local planner: heading, lateral error and curvature feedback, braking only where
the plan turns sharply and turning in place there, from the robot's start to the first waypoint
first; within move_base's configured limits: rosshaun_navigation's LocalPlannerParams
max_vel_x, max_vel_theta, acc_lim_x, acc_lim_theta, braking for arcs ahead within acc_lim_x),
with ground-truth localization (the simulator's true pose). The blade is switched by automow_planning's BladeInterlock at
cutter_control's rate, from the true pose and velocity; each decision reaches the relay
RELAY_LATENCY later. Coverage is read from the simulator's grass raster (its own ground truth
of where the disc passed while on), counted over the cells of the cuttable area (the cut area
minus the ring around each map obstacle the blade cannot physically reach, see
automow_planning's README); blade-on moments outside the cut area are checked against the whole
disc at every physics step.

The random-bounce baseline (a bench baseline, not a product mode) drives straight until its
reference point would leave the safety zone or its bumper touches a tree, then turns in place
by a random angle, with the same blade interlock, until 99 % of the cuttable area is cut or a
time cap. It runs on a unicycle model with the simulator's GrassRaster, not the full physics:
hours of random mowing at the physics' ~12x real time would not fit the bench (see
``Kinematic``).

Figures (the last line, JSON): covered_fraction_gt_localization (mean over seeds),
covered_fraction_full_stack (not run here: the full stack - mapping drive, recorded perimeter,
amcl, move_base, path_planner, cutter_control - is what the lead's ``./rosshaun demo`` runs;
``--full-stack-report out/report.json`` takes that run's ``coverage_fraction``, the truly cut
share of the robot's own cut area, if its ``world`` is this bench's world, else it is an error;
without the option it is null. Its denominator is the cut area the robot recorded, not the
cuttable area of the world's cut area used above, and it is one seed),
run_time_s, path_length_m (base_link), overlap_fraction (1 - cut area gained / area swept by
the blade while on), rate_m2_per_h (cuttable area cut per hour of run), rate_fraction_of_ideal
(rate / (cruise speed x cut width)), random_time_to_95_s / random_time_to_99_s (mean; null if
the cap was reached first), blade_on_outside_cut_area (physics steps, all runs),
boundary_crossings (base_link leaving the boundary, all runs). COVERAGE_BENCH_DUMP=<prefix>
saves each planned run's grass raster to <prefix>_<seed>.npz. Each planned run logs where its
time went per run of waypoints of one kind (each lane, U-turn, lap or ring, transit: count,
seconds, metres, the turning in place before them) and the plan's floor (``time_floor``: no
follower within these limits is faster); COVERAGE_BENCH_RUNS=<prefix> writes those runs to
<prefix>_<seed>.json.

    ./rosshaun bench coverage [--seeds 0 1 2] [--random-cap-s 28800] [--world garden_default] [--jobs 3]
                              [--skip-random] [--full-stack-report out/report.json]
"""
import argparse
import json
import math
import multiprocessing
import os
import sys
import time
from types import SimpleNamespace

import numpy as np
from shapely.geometry import Point
from shapely.prepared import prep

from automow_maps.geometry import contains_points
from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.blade import BladeInterlock, BladeParams, disc_centre
from automow_planning.plan import Cutter, Footprint, PlannerParams, cuttable_area, obstacles_from_map, plan_mow
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.move_base.params import LocalPlannerParams, MoveBaseParams
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, load_world

# The follower keeps to move_base's configured limits (its local planner's defaults)
_LIMITS = LocalPlannerParams()
CRUISE = _LIMITS.max_vel_x           # [m/s] follower's straight-line speed
REVERSE_SPEED = MoveBaseParams().straight_reverse_speed   # [m/s] backing out of a spur
TURN_RATE = _LIMITS.max_vel_theta    # [rad/s] largest in-place / steering yaw rate
PHYSICS_DT = 0.02     # [s] the simulator's largest allowed step, to keep the bench short
RELAY_LATENCY = 0.1   # [s] cutter_control's decision to the blade relay switching


def log(*args):
    print(*args, file=sys.stderr, flush=True)


def static_map(world, dims, resolution=0.05):
    """The map SLAM would build: obstacles tall enough for the scan plane, rasterised."""
    g = world.geometry
    minx, miny, maxx, maxy = world.bounds(margin=1.0)
    width, height = int(math.ceil((maxx - minx) / resolution)), int(math.ceil((maxy - miny) / resolution))
    grid = OccupancyMap.empty(width, height, resolution, (minx, miny, 0.0), FREE)
    xs = minx + (np.arange(width) + 0.5) * resolution
    ys = miny + (np.arange(height) + 0.5) * resolution
    gx, gy = np.meshgrid(xs, ys)
    scan_height = dims.turret.height_above_ground
    occupied = np.zeros(gx.shape, dtype=bool)
    half_cell = resolution * math.sqrt(0.5)
    for a, b, h in zip(g.seg_a, g.seg_b, g.seg_height):
        if h < scan_height:
            continue
        d = b - a
        t = np.clip(((gx - a[0]) * d[0] + (gy - a[1]) * d[1]) / max(float(d @ d), 1e-12), 0.0, 1.0)
        occupied |= np.hypot(gx - (a[0] + t * d[0]), gy - (a[1] + t * d[1])) <= half_cell
    for c, r, h in zip(g.circ_center, g.circ_radius, g.circ_height):
        if h >= scan_height:
            occupied |= np.hypot(gx - c[0], gy - c[1]) <= r + half_cell
    grid.data[occupied] = OCCUPIED
    return grid


def zones_of(world):
    perimeter = Perimeter(lawns=[[tuple(p) for p in a.polygon] for a in world.lawns],
                          no_go=[[tuple(p) for p in a.polygon] for a in world.no_go])
    return compute_zones(perimeter, ZoneParams())


class Audit:
    """Checks every physics step: blade on with the disc not wholly inside the cut area, and
    base_link leaving the boundary; sums base_link path length and blade-on disc travel."""

    def __init__(self, zones, cutter):
        self.cut = prep(zones.cut_area)
        self.cut_outline = zones.cut_area.boundary
        self.boundary = prep(zones.boundary)
        self.cutter = cutter
        self.blade_outside = 0
        self.crossings = 0
        self.contact_steps = 0
        self.inside = True
        self.path_length = 0.0
        self.blade_travel = 0.0
        self.last = None
        self.last_disc = None

    def __call__(self, sim):
        p = sim.robot.pose
        self.contact_steps += int(getattr(sim.robot, "blocked", False))
        if self.last is not None:
            self.path_length += math.hypot(p.x - self.last[0], p.y - self.last[1])
        self.last = (p.x, p.y)
        inside = self.boundary.contains(Point(p.x, p.y))
        if self.inside and not inside:
            self.crossings += 1
        self.inside = inside
        disc = sim.cutter_center()
        if sim.blade_on:
            c = Point(disc)
            if not (self.cut.contains(c) and self.cut_outline.distance(c) >= self.cutter.radius):
                self.blade_outside += 1
                log(f"audit: blade on with the disc at ({disc[0]:.3f}, {disc[1]:.3f}) outside the cut area, "
                    f"base ({p.x:.3f}, {p.y:.3f}, {p.yaw:.2f}), v {sim.robot.v:.2f}, omega {sim.robot.omega:.2f}")
            if self.last_disc is not None:
                self.blade_travel += math.hypot(disc[0] - self.last_disc[0], disc[1] - self.last_disc[1])
            self.last_disc = disc
        else:
            self.last_disc = None


class Blade:
    """BladeInterlock at cutter_control's rate, from the true pose (ground-truth localization);
    each decision reaches the relay RELAY_LATENCY later (state_mux, the serial link and the
    Mega's loop), which the interlock's look-ahead has to cover."""

    def __init__(self, zones, cutter):
        self.params = BladeParams()
        self.interlock = BladeInterlock(zones.cut_area, cutter, self.params)
        self.next_time = 0.0
        self.pending = []   # (time it reaches the relay, on)

    def __call__(self, sim):
        while self.pending and self.pending[0][0] <= sim.time + 1e-9:
            sim.blade_on = self.pending.pop(0)[1]
        if sim.time + 1e-9 < self.next_time:
            return
        self.next_time = sim.time + 1.0 / self.params.rate
        p = sim.robot.pose
        pose = (p.x, p.y, p.yaw)
        decision = self.interlock.decide(sim.time, pose, sim.time, 3, sim.time, 0.0,
                                         velocity=(sim.robot.v, sim.robot.omega))
        self.pending.append((sim.time + RELAY_LATENCY, decision.on))


def wheel_speeds(v, omega, dims):
    half = dims.drive.wheel_separation / 2.0
    r = dims.drive.wheel_radius
    return (v - omega * half) / r, (v + omega * half) / r


def angle_diff(a, b):
    return math.atan2(math.sin(a - b), math.cos(a - b))


class Covered:
    """The grass raster's cut cells over the cut area's cells."""

    def __init__(self, sim, cut_area):
        ys, xs = sim.grass.cell_centers()
        gx, gy = np.meshgrid(xs, ys)
        self.mask = contains_points(cut_area, gx, gy)
        self.total = int(self.mask.sum())
        self.cell_area = sim.grass.resolution ** 2
        self.grass = sim.grass

    def fraction(self):
        return float(np.count_nonzero(self.grass.cut & self.mask)) / self.total

    def area(self):
        return float(np.count_nonzero(self.grass.cut & self.mask)) * self.cell_area


CORNER = 0.5          # [rad] heading change at a waypoint that is taken stopped, turning in place
ACCEL = _LIMITS.acc_lim_x            # [m/s^2] along the path
YAW_ACCEL = _LIMITS.acc_lim_theta    # [rad/s^2] turning in place
K_HEADING = 3.0       # [1/s] heading error gain
K_LATERAL = 25.0      # [1/m^2] lateral error gain (with K_HEADING: critically damped at cruise)


def _segments(waypoints):
    """The base path as (points, headings, lengths, curvatures, stop flags), repeated points
    dropped. A vertex is a stop where the heading turns by more than CORNER; the curvature of a
    segment is its end vertices' turning spread over it (a polygonised arc's own curvature)."""
    pts = [(waypoints[0].x, waypoints[0].y)]
    kinds = []
    for wp in waypoints[1:]:
        if math.hypot(wp.x - pts[-1][0], wp.y - pts[-1][1]) > 1e-4:
            pts.append((wp.x, wp.y))
            kinds.append(getattr(wp, "kind", "transit"))
    pts = np.asarray(pts)
    d = np.diff(pts, axis=0)
    headings = np.arctan2(d[:, 1], d[:, 0])
    lengths = np.hypot(d[:, 0], d[:, 1])
    backwards = np.array([k == "reverse" for k in kinds], bool)
    # the way the robot faces: on a leg backed up (a spur's way out), against the way it goes
    facing = np.where(backwards, headings + math.pi, headings)
    turns = np.array([angle_diff(b, a) for a, b in zip(facing[:-1], facing[1:])])
    # stop[k]: at the vertex between segment k and k + 1 (also where the robot changes direction)
    stop = (np.abs(turns) > CORNER) | (backwards[:-1] != backwards[1:])
    smooth = np.where(stop, 0.0, turns)
    curvature = np.zeros(len(lengths))
    curvature[:-1] += 0.5 * smooth / lengths[:-1]
    curvature[1:] += 0.5 * smooth / lengths[1:]
    return pts, headings, lengths, curvature, stop, kinds, backwards


def _turn_in_place(sim, target, deadline, spent):
    dims = sim.dims
    start = sim.time
    while sim.time < deadline:
        err = angle_diff(target, sim.robot.pose.yaw)
        if abs(err) < 0.02:
            if sim.time > start:
                spent["turn in place"] = spent.get("turn in place", 0.0) + sim.time - start
                spent["stops"] = spent.get("stops", 0) + 1
            return True
        omega = math.copysign(min(TURN_RATE, math.sqrt(2.0 * YAW_ACCEL * abs(err)),
                                  abs(sim.robot.omega) + YAW_ACCEL * sim.config.physics_dt), err)
        sim.set_wheel_speeds(*wheel_speeds(0.0, omega, dims))
        sim.step()
    return False


def follow(sim, waypoints, max_time, spent=None, runs=None):
    """Drive base_link along the waypoints' polyline the way a path-following local planner
    would (the plan's lane ends are goals, points in between only shape the path): heading and
    lateral error feedback plus the path's curvature, at cruise speed where straight, slower on
    arcs (yaw rate <= TURN_RATE), braking to a stop only at vertices that turn by more than
    CORNER, where it turns in place. A stretch between stops not done within 30 s + 10 s/m
    (path_planner's default goal timeout) is given up; returns how many were. ``spent`` (a dict)
    sums the time driven on each kind of waypoint, turning in place and the number of stops;
    ``runs`` (a list) gets one dict per run of consecutive waypoints of one kind (a lane, a
    U-turn, a ring, a transit): kind, start, length, time driven, turning in place before it."""
    dims = sim.dims
    spent = {} if spent is None else spent
    # move_base takes the robot from wherever it stands to the first waypoint: straight, here
    p = sim.robot.pose
    pts, headings, lengths, curvature, stop, kinds, backwards = _segments([SimpleNamespace(x=p.x, y=p.y)]
                                                                          + list(waypoints))
    given_up = 0
    n = len(lengths)
    run_of = np.cumsum([0] + [int(a != b) for a, b in zip(kinds[:-1], kinds[1:])])
    if runs is not None:
        for k in range(n):
            if k == 0 or run_of[k] != run_of[k - 1]:
                runs.append({"kind": kinds[k], "start": [round(float(pts[k][0]), 3), round(float(pts[k][1]), 3)],
                             "length": 0.0, "time": 0.0, "turn_in_place": 0.0, "stops": 0})
            runs[-1]["length"] += float(lengths[k])
        runs_base = len(runs) - int(run_of[-1]) - 1 if n else len(runs)
    j = 0
    while j < n and sim.time < max_time:
        # a stretch is driven one way (a leg backed up facing its start, as move_base's straight
        # reverse does at its straight_reverse_speed)
        back = bool(backwards[j])
        sign = -1.0 if back else 1.0
        t_turn, stops = sim.time, spent.get("stops", 0)
        if not _turn_in_place(sim, headings[j] + (math.pi if back else 0.0), min(max_time, sim.time + 30.0), spent):
            given_up += 1
        if runs is not None:
            runs[runs_base + run_of[j]]["turn_in_place"] += sim.time - t_turn
            runs[runs_base + run_of[j]]["stops"] += spent.get("stops", 0) - stops
        # the stretch: segments j..k, k the last before a stop (or the end)
        k = j
        while k < n - 1 and not stop[k]:
            k += 1
        stretch = float(lengths[j:k + 1].sum())
        deadline = min(max_time, sim.time + 30.0 + 10.0 * stretch)
        seg = j
        v = max(0.0, sign * sim.robot.v)
        cruise = REVERSE_SPEED if back else CRUISE
        while True:
            if sim.time >= deadline:
                given_up += 1
                log(f"follower: stretch to ({pts[k + 1][0]:.2f}, {pts[k + 1][1]:.2f}) not done, robot at "
                    f"({sim.robot.pose.x:.2f}, {sim.robot.pose.y:.2f}); given up")
                break
            p = sim.robot.pose
            # project onto the current segment, moving on when past its end
            while True:
                a, h, length = pts[seg], headings[seg], lengths[seg]
                along = (p.x - a[0]) * math.cos(h) + (p.y - a[1]) * math.sin(h)
                if along < length or seg == k:
                    break
                seg += 1
            lateral = -(p.x - a[0]) * math.sin(h) + (p.y - a[1]) * math.cos(h)
            remaining = max(0.0, length - along) + float(lengths[seg + 1:k + 1].sum())
            if remaining < 0.01:
                break
            kappa = curvature[seg]
            v_target = min(cruise, math.sqrt(2.0 * ACCEL * remaining) + 0.02)
            # brake in time (within ACCEL) for the arcs ahead, as for the stop at the end
            ahead = max(0.0, length - along)
            for m in range(seg, k + 1):
                if m > seg and ahead > CRUISE ** 2 / (2.0 * ACCEL):
                    break
                if abs(curvature[m]) > 1e-6:
                    v_arc = 0.8 * TURN_RATE / abs(curvature[m])
                    v_target = min(v_target, math.sqrt(v_arc ** 2 + 2.0 * ACCEL * (ahead if m > seg else 0.0)))
                if m > seg:
                    ahead += lengths[m]
            v = min(v_target, v + ACCEL * sim.config.physics_dt)
            # backing up: the same feedback about the way the robot faces, with v < 0 (stable alike)
            omega = (sign * v * kappa + K_HEADING * angle_diff(h + (math.pi if back else 0.0), p.yaw)
                     - K_LATERAL * v * lateral)
            omega = max(-TURN_RATE, min(TURN_RATE, omega))
            sim.set_wheel_speeds(*wheel_speeds(sign * v, omega, dims))
            sim.step()
            spent[kinds[seg]] = spent.get(kinds[seg], 0.0) + sim.config.physics_dt
            if runs is not None:
                runs[runs_base + run_of[seg]]["time"] += sim.config.physics_dt
        sim.set_wheel_speeds(0.0, 0.0)
        sim.step()
        j = k + 1
    sim.set_wheel_speeds(0.0, 0.0)
    sim.step()
    return given_up


def runs_summary(runs):
    """Log lines: per kind of run, how many, their driving time and length, the turning in place
    before them; for U-turns the spread of one's time; the slowest runs against cruise speed."""
    lines = []
    for kind in sorted({r["kind"] for r in runs}):
        rs = [r for r in runs if r["kind"] == kind]
        t = np.array([r["time"] for r in rs])
        length = sum(r["length"] for r in rs)
        lines.append(f"{kind}: {len(rs)} runs, {t.sum():.0f} s driving over {length:.1f} m (at cruise "
                     f"{length / CRUISE:.0f} s), each {np.median(t):.1f} s median ({t.min():.1f}..{t.max():.1f}), "
                     f"turning in place before them {sum(r['turn_in_place'] for r in rs):.0f} s at "
                     f"{sum(r['stops'] for r in rs)} stops")
    return lines


def time_floor(waypoints, start):
    """The least time any follower within the bench's limits needs for the plan (no acceleration
    limits, exact following): each segment at cruise or at its share of the smooth turning at the
    arc limit (0.8 x TURN_RATE), whichever is slower, plus the turns at stops at TURN_RATE.
    Returns (floor, seconds at cruise, seconds turning in place)."""
    pts, headings, lengths, curvature, stop, kinds, backwards = _segments(
        [SimpleNamespace(x=start.x, y=start.y)] + list(waypoints))
    facing = np.where(backwards, headings + math.pi, headings)
    turns = np.array([angle_diff(b, a) for a, b in zip(facing[:-1], facing[1:])])
    smooth = np.abs(np.where(stop, 0.0, turns))
    spread = np.zeros(len(lengths))
    spread[:-1] += 0.5 * smooth
    spread[1:] += 0.5 * smooth
    speed = np.where(backwards, REVERSE_SPEED, CRUISE)
    driving = float(np.maximum(lengths / speed, spread / (0.8 * TURN_RATE)).sum())
    in_place = float(np.abs(turns[stop]).sum() / TURN_RATE)
    return driving + in_place, float((lengths / speed).sum()), in_place


def planned_run(world, seed, zones, cuttable, plan, cutter):
    sim = Simulation(world, config=SimConfig(physics_dt=PHYSICS_DT), seed=seed)
    audit = Audit(zones, cutter)
    sim.add_step_hook(Blade(zones, cutter))
    sim.add_step_hook(audit)
    covered = Covered(sim, cuttable)
    spent = {}
    runs = []
    given_up = follow(sim, plan.waypoints, max_time=4 * 3600.0, spent=spent, runs=runs)
    log("planned seed %d: time by waypoint kind: %s" % (seed, ", ".join(
        f"{k} {v:.0f} s" if k != "stops" else f"{v} stops" for k, v in sorted(spent.items()))))
    for line in runs_summary(runs):
        log(f"planned seed {seed}: {line}")
    floor, cruise, in_place = time_floor(plan.waypoints, world.start_pose)
    log(f"planned seed {seed}: the plan's floor {floor:.0f} s (its path at cruise {cruise:.0f} s, the arcs' yaw limit "
        f"{floor - cruise - in_place:.0f} s more, turning in place {in_place:.0f} s)")
    if os.environ.get("COVERAGE_BENCH_RUNS"):
        with open(f"{os.environ['COVERAGE_BENCH_RUNS']}_{seed}.json", "w") as f:
            json.dump(runs, f)
    area = covered.area()
    if os.environ.get("COVERAGE_BENCH_DUMP"):
        np.savez_compressed(f"{os.environ['COVERAGE_BENCH_DUMP']}_{seed}.npz", cut=sim.grass.cut, mask=covered.mask,
                            path=np.asarray(sim.path))
    swept = audit.blade_travel * cutter.diameter
    return {
        "covered": covered.fraction(), "run_time": sim.time, "path_length": audit.path_length,
        "overlap": 1.0 - area / swept if swept > 0 else 0.0, "rate": area / sim.time * 3600.0,
        "blade_outside": audit.blade_outside, "crossings": audit.crossings,
        "given_up": given_up, "contact_steps": audit.contact_steps,
    }


class Kinematic:
    """A unicycle with the simulator's GrassRaster, for the long random-bounce runs (hours of
    mowing; the full physics runs at about 12x real time here, too slow for three seeds). The
    bumper closes when the bar's front touches a tree or shrub of the world; the robot's
    reference point never leaves the safety zone (the baseline's boundary wire)."""

    def __init__(self, world, dims, start, dt):
        from rosshaun_sim.grass import GrassRaster

        self.grass = GrassRaster(world.bounds(margin=1.0), SimConfig().grass_resolution)
        self.dims = dims
        self.x, self.y, self.yaw = start.x, start.y, start.yaw
        self.time = 0.0
        self.dt = dt
        g = world.geometry
        self.trees = [(c[0], c[1], r) for c, r, h in zip(g.circ_center, g.circ_radius, g.circ_height)
                      if h > dims.bumper.height_above_ground]
        self.blade_on = False

    def cutter_center(self):
        return disc_centre((self.x, self.y, self.yaw), Cutter.from_dimensions(self.dims))

    def bumper_hit(self, x, y, yaw):
        bx, by = x + self.dims.bumper.x * math.cos(yaw), y + self.dims.bumper.x * math.sin(yaw)
        half = self.dims.bumper.width / 2.0
        for tx, ty, r in self.trees:
            # distance from the tree centre to the bumper bar (a segment across the robot)
            ux, uy = -math.sin(yaw), math.cos(yaw)
            t = max(-half, min(half, (tx - bx) * ux + (ty - by) * uy))
            if math.hypot(tx - (bx + t * ux), ty - (by + t * uy)) <= r:
                return True
        return False

    def advance(self, v, omega):
        self.yaw += omega * self.dt
        self.x += v * self.dt * math.cos(self.yaw)
        self.y += v * self.dt * math.sin(self.yaw)
        self.time += self.dt
        if self.blade_on:
            cx, cy = self.cutter_center()
            self.grass.cut_sweep(cx, cy, self.dims.cutter.diameter / 2.0)
        else:
            self.grass.lift()


def random_bounce(world, seed, zones, cuttable, cutter, cap_s, dims):
    """Straight at cruise speed until the safety zone's edge or a bumper hit, then turn in
    place by a random angle (45..180 deg, random side); blade by the same interlock."""
    dt = 0.05
    robot = Kinematic(world, dims, world.start_pose, dt)
    rng = np.random.default_rng(1000 + seed)
    safety = prep(zones.safety)
    interlock = BladeInterlock(zones.cut_area, cutter, BladeParams())
    audit = Audit(zones, cutter)
    covered = Covered(robot, cuttable)
    times = {0.95: None, 0.99: None}
    next_check = next_blade = 0.0
    turn_left = 0.0
    while robot.time < cap_s and times[0.99] is None:
        if turn_left != 0.0:
            step = math.copysign(min(abs(turn_left), TURN_RATE * dt), turn_left)
            v, omega = 0.0, step / dt
            turn_left -= step
            if abs(turn_left) < 1e-9:
                turn_left = 0.0
        else:
            nx = robot.x + CRUISE * dt * math.cos(robot.yaw)
            ny = robot.y + CRUISE * dt * math.sin(robot.yaw)
            if not safety.contains(Point(nx, ny)) or robot.bumper_hit(nx, ny, robot.yaw):
                turn_left = math.copysign(rng.uniform(math.pi / 4, math.pi), rng.uniform(-1, 1))
                v, omega = 0.0, 0.0
            else:
                v, omega = CRUISE, 0.0
        if robot.time >= next_blade:
            next_blade += 1.0 / BladeParams().rate
            robot.blade_on = interlock.decide(robot.time, (robot.x, robot.y, robot.yaw), robot.time, 3, robot.time,
                                              0.0, velocity=(v, omega)).on
        robot.advance(v, omega)
        audit(_KinematicView(robot))
        if robot.time >= next_check:
            next_check += 10.0
            f = covered.fraction()
            for level in times:
                if times[level] is None and f >= level:
                    times[level] = robot.time
    return {"t95": times[0.95], "t99": times[0.99], "covered": covered.fraction(), "time": robot.time,
            "blade_outside": audit.blade_outside, "crossings": audit.crossings}


class _KinematicView:
    """What Audit reads from a Simulation, for the kinematic robot."""

    def __init__(self, robot):
        self.robot = SimpleNamespace(pose=Pose2D(robot.x, robot.y, robot.yaw))
        self.blade_on = robot.blade_on
        self._disc = robot.cutter_center()

    def cutter_center(self):
        return self._disc


def setup(world_name):
    """World, cutter, zones, the cuttable part of the cut area and the plan (deterministic: every
    worker computes the same)."""
    world = load_world(world_name)
    dims = load_dimensions()
    cutter = Cutter.from_dimensions(dims)
    footprint = Footprint.from_dimensions(dims)
    zones = zones_of(world)
    obstacles = obstacles_from_map(static_map(world, dims))
    params = PlannerParams()
    cuttable = cuttable_area(zones.cut_area, obstacles, cutter, footprint, params.body_clearance)
    start = world.start_pose
    t0 = time.time()
    plan = plan_mow(zones.safety, zones.cut_area, cutter, params, obstacles,
                    start=disc_centre((start.x, start.y, start.yaw), cutter), footprint=footprint)
    log(f"plan: {len(plan.waypoints)} waypoints, {plan.n_lanes} lanes, {plan.n_cells} cells, {plan.islands} island "
        f"rings ({plan.islands_skipped} islands skipped), {plan.trees} trees bent round, {plan.fill_passes} gap passes, angle {math.degrees(plan.lane_angle):.0f} deg, disc path "
        f"{plan.length:.1f} m, planned in {time.time() - t0:.1f} s; cut area {zones.cut_area.area:.1f} m^2, "
        f"cuttable {cuttable.area:.1f} m^2")
    return world, dims, cutter, zones, cuttable, plan


def run_job(kind, seed, world_name, random_cap_s):
    world, dims, cutter, zones, cuttable, plan = setup(world_name)
    t0 = time.time()
    if kind == "planned":
        r = planned_run(world, seed, zones, cuttable, plan, cutter)
        log(f"planned seed {seed}: covered {r['covered']:.4f}, {r['run_time']:.0f} s, {r['path_length']:.0f} m, "
            f"overlap {r['overlap']:.3f}, rate {r['rate']:.0f} m^2/h, blade outside {r['blade_outside']}, "
            f"crossings {r['crossings']}, stretches given up {r['given_up']}, steps in contact with an obstacle "
            f"{r['contact_steps']} ({time.time() - t0:.0f} s wall)")
        return r
    b = random_bounce(world, seed, zones, cuttable, cutter, random_cap_s, dims)
    log(f"random seed {seed}: t95 {b['t95']}, t99 {b['t99']}, covered {b['covered']:.4f} after "
        f"{b['time']:.0f} s, blade outside {b['blade_outside']}, crossings {b['crossings']} "
        f"({time.time() - t0:.0f} s wall)")
    return b


def full_stack_coverage(path, world_name):
    """``coverage_fraction`` of a demo's report.json (rosshaun_bringup), checked to be a run of
    ``world_name``; None without a path."""
    if path is None:
        return None
    try:
        with open(path) as f:
            report = json.load(f)
    except (OSError, ValueError) as e:
        raise SystemExit(f"--full-stack-report {path}: cannot read it as JSON ({e})")
    if report.get("world") != world_name:
        raise SystemExit(f"--full-stack-report {path}: a run of world {report.get('world')!r}, not {world_name!r}")
    value = report.get("coverage_fraction")
    if not isinstance(value, (int, float)):
        raise SystemExit(f"--full-stack-report {path}: no numeric coverage_fraction (got {value!r})")
    return round(float(value), 4)


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--world", default="garden_default")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--random-cap-s", type=float, default=8 * 3600.0)
    parser.add_argument("--skip-random", action="store_true")
    parser.add_argument("--jobs", type=int, default=3, help="runs in parallel processes")
    parser.add_argument("--full-stack-report", metavar="PATH",
                        help="a ./rosshaun demo report.json of the same world: its coverage_fraction is "
                             "covered_fraction_full_stack (null without)")
    args = parser.parse_args()
    full_stack = full_stack_coverage(args.full_stack_report, args.world)

    jobs = [("planned", seed) for seed in args.seeds]
    if not args.skip_random:
        jobs += [("random", seed) for seed in args.seeds]
    with multiprocessing.Pool(max(1, min(args.jobs, len(jobs)))) as pool:
        results = pool.starmap(run_job, [(kind, seed, args.world, args.random_cap_s) for kind, seed in jobs])
    runs = [r for (kind, _), r in zip(jobs, results) if kind == "planned"]
    bounces = [r for (kind, _), r in zip(jobs, results) if kind == "random"]
    cutter = Cutter.from_dimensions(load_dimensions())

    def mean(key, rows):
        values = [row[key] for row in rows]
        if not values or any(v is None for v in values):
            return None
        return float(np.mean(values))

    ideal = CRUISE * cutter.diameter * 3600.0
    rate = mean("rate", runs)
    result = {
        "covered_fraction_gt_localization": round(mean("covered", runs), 4),
        "covered_fraction_full_stack": full_stack,
        "run_time_s": round(mean("run_time", runs), 1),
        "path_length_m": round(mean("path_length", runs), 1),
        "overlap_fraction": round(mean("overlap", runs), 4),
        "rate_m2_per_h": round(rate, 1),
        "rate_fraction_of_ideal": round(rate / ideal, 4),
        "random_time_to_95_s": None if not bounces else mean("t95", bounces),
        "random_time_to_99_s": None if not bounces else mean("t99", bounces),
        "blade_on_outside_cut_area": int(sum(r["blade_outside"] for r in runs + bounces)),
        "boundary_crossings": int(sum(r["crossings"] for r in runs + bounces)),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
