#!/usr/bin/env python3
"""Coverage benchmark: the planned mow against a random-bounce mower in the simulator.

For each seed, the rosshaun_sim Simulation of ``garden_default`` (robot physics with its wheel
slip and radius errors) is driven along automow_planning's plan by a simple path follower of
this bench, with ground-truth localization (the simulator's true pose). The blade is switched
by automow_planning's BladeInterlock at cutter_control's rate, from the true pose. Coverage is
read from the simulator's grass raster (its own ground truth of where the disc passed while
on), counted over the cut area's cells.

The random-bounce baseline (a bench baseline, not a product mode) drives straight until its
reference point would leave the safety zone or its bumper touches a tree, then turns in place
by a random angle, with the same blade interlock, until 99 % of the cut area is cut or a time
cap. It runs on a unicycle model with the simulator's GrassRaster, not the full physics: hours
of random mowing at the physics' ~12x real time would not fit the bench (see ``Kinematic``).

Figures (the last line, JSON): covered_fraction_gt_localization (mean over seeds),
covered_fraction_full_stack (null: needs move_base + amcl + drivers, not on this branch yet),
run_time_s, path_length_m (base_link), overlap_fraction (1 - cut area gained / area swept by
the blade while on), rate_m2_per_h (cut area cut per hour of run), rate_fraction_of_ideal
(rate / (cruise speed x cut width)), random_time_to_95_s / random_time_to_99_s (mean; null if
the cap was reached first), blade_on_outside_cut_area (physics steps, all runs),
boundary_crossings (base_link leaving the boundary, all runs).

    ./rosshaun bench coverage [--seeds 0 1 2] [--random-cap-s 28800] [--world garden_default] [--jobs 3]
"""
import argparse
import json
import math
import multiprocessing
import sys
import time
from types import SimpleNamespace

import numpy as np
from shapely.geometry import Point
from shapely.prepared import prep

from automow_maps.geometry import contains_points, union
from automow_maps.zones import Perimeter, ZoneParams, compute_zones
from automow_planning.blade import BladeInterlock, BladeParams, disc_centre
from automow_planning.plan import Cutter, PlannerParams, obstacles_from_map, plan_mow, reachable_area
from rosshaun_description.dimensions import load_dimensions
from rosshaun_navigation.occupancy import FREE, OCCUPIED, OccupancyMap
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, load_world

CRUISE = 0.30         # [m/s] follower's straight-line speed
TURN_RATE = 1.2       # [rad/s] largest in-place / steering yaw rate
PHYSICS_DT = 0.02     # [s] the simulator's largest allowed step, to keep the bench short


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
        self.inside = True
        self.path_length = 0.0
        self.blade_travel = 0.0
        self.last = None
        self.last_disc = None

    def __call__(self, sim):
        p = sim.robot.pose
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
            if self.last_disc is not None:
                self.blade_travel += math.hypot(disc[0] - self.last_disc[0], disc[1] - self.last_disc[1])
            self.last_disc = disc
        else:
            self.last_disc = None


class Blade:
    """BladeInterlock at cutter_control's rate, from the true pose (ground-truth localization)."""

    def __init__(self, zones, cutter):
        self.params = BladeParams()
        self.interlock = BladeInterlock(zones.cut_area, cutter, self.params)
        self.next_time = 0.0

    def __call__(self, sim):
        if sim.time + 1e-9 < self.next_time:
            return
        self.next_time = sim.time + 1.0 / self.params.rate
        p = sim.robot.pose
        pose = (p.x, p.y, p.yaw)
        decision = self.interlock.decide(sim.time, pose, sim.time, 3, sim.time, 0.0,
                                         velocity=(sim.robot.v, sim.robot.omega))
        sim.blade_on = decision.on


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


def follow(sim, waypoints, max_time):
    """Drive base_link through the waypoints: turn in place towards the next one when far off
    its bearing, else steer proportionally; slow down only where the path turns. A waypoint not
    reached within 30 s + 10 s/m (path_planner's default goal timeout) is given up; returns how
    many were."""
    dims = sim.dims
    given_up = 0
    for i, wp in enumerate(waypoints):
        p = sim.robot.pose
        deadline = min(max_time, sim.time + 30.0 + 10.0 * math.hypot(wp.x - p.x, wp.y - p.y))
        nxt = waypoints[i + 1] if i + 1 < len(waypoints) else None
        corner = True
        if nxt is not None:
            out = math.atan2(nxt.y - wp.y, nxt.x - wp.x)
            corner = abs(angle_diff(out, wp.yaw)) > 0.35
        reach = 0.02 if corner else 0.06
        while True:
            if sim.time >= deadline:
                given_up += 1
                log(f"follower: waypoint {i} ({wp.x:.2f}, {wp.y:.2f}) not reached, robot at "
                    f"({sim.robot.pose.x:.2f}, {sim.robot.pose.y:.2f}); given up")
                break
            p = sim.robot.pose
            dx, dy = wp.x - p.x, wp.y - p.y
            dist = math.hypot(dx, dy)
            if dist < reach:
                break
            bearing = math.atan2(dy, dx)
            err = angle_diff(bearing, p.yaw)
            along = dx * math.cos(p.yaw) + dy * math.sin(p.yaw)
            if dist < 0.1 and along < 0.0:
                break  # passed it sideways within tolerance
            if abs(err) > 0.25 and dist > 0.05:
                v, omega = 0.0, max(-TURN_RATE, min(TURN_RATE, 3.0 * err))
            else:
                v = CRUISE if not corner else min(CRUISE, 0.05 + 1.2 * dist)
                omega = max(-TURN_RATE, min(TURN_RATE, 4.0 * err))
            sim.set_wheel_speeds(*wheel_speeds(v, omega, dims))
            sim.step()
    sim.set_wheel_speeds(0.0, 0.0)
    sim.step()
    return given_up


def planned_run(world, seed, zones, plan, cutter):
    sim = Simulation(world, config=SimConfig(physics_dt=PHYSICS_DT), seed=seed)
    audit = Audit(zones, cutter)
    sim.add_step_hook(Blade(zones, cutter))
    sim.add_step_hook(audit)
    covered = Covered(sim, zones.cut_area)
    given_up = follow(sim, plan.waypoints, max_time=4 * 3600.0)
    area = covered.area()
    swept = audit.blade_travel * cutter.diameter
    return {
        "covered": covered.fraction(), "run_time": sim.time, "path_length": audit.path_length,
        "overlap": 1.0 - area / swept if swept > 0 else 0.0, "rate": area / sim.time * 3600.0,
        "blade_outside": audit.blade_outside, "crossings": audit.crossings,
        "given_up": given_up,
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


def random_bounce(world, seed, zones, cutter, cap_s, dims):
    """Straight at cruise speed until the safety zone's edge or a bumper hit, then turn in
    place by a random angle (45..180 deg, random side); blade by the same interlock."""
    dt = 0.05
    robot = Kinematic(world, dims, world.start_pose, dt)
    rng = np.random.default_rng(1000 + seed)
    safety = prep(zones.safety)
    interlock = BladeInterlock(zones.cut_area, cutter, BladeParams())
    audit = Audit(zones, cutter)
    covered = Covered(robot, zones.cut_area)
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
    """World, cutter, zones and the plan (deterministic: every worker computes the same)."""
    world = load_world(world_name)
    dims = load_dimensions()
    cutter = Cutter.from_dimensions(dims)
    zones = zones_of(world)
    obstacles = obstacles_from_map(static_map(world, dims))
    start = world.start_pose
    t0 = time.time()
    plan = plan_mow(zones.safety, zones.cut_area, cutter, PlannerParams(), obstacles,
                    start=disc_centre((start.x, start.y, start.yaw), cutter))
    log(f"plan: {len(plan.waypoints)} waypoints, {plan.n_lanes} lanes, {plan.n_cells} cells, angle "
        f"{math.degrees(plan.lane_angle):.0f} deg, disc path {plan.length:.1f} m, planned in {time.time() - t0:.1f} s; "
        f"cut area {zones.cut_area.area:.1f} m^2, reachable {reachable_area(plan.domain, cutter).area:.1f} m^2")
    return world, dims, cutter, zones, plan


def run_job(kind, seed, world_name, random_cap_s):
    world, dims, cutter, zones, plan = setup(world_name)
    t0 = time.time()
    if kind == "planned":
        r = planned_run(world, seed, zones, plan, cutter)
        log(f"planned seed {seed}: covered {r['covered']:.4f}, {r['run_time']:.0f} s, {r['path_length']:.0f} m, "
            f"overlap {r['overlap']:.3f}, rate {r['rate']:.0f} m^2/h, blade outside {r['blade_outside']}, "
            f"crossings {r['crossings']}, waypoints given up {r['given_up']} ({time.time() - t0:.0f} s wall)")
        return r
    b = random_bounce(world, seed, zones, cutter, random_cap_s, dims)
    log(f"random seed {seed}: t95 {b['t95']}, t99 {b['t99']}, covered {b['covered']:.4f} after "
        f"{b['time']:.0f} s, blade outside {b['blade_outside']}, crossings {b['crossings']} "
        f"({time.time() - t0:.0f} s wall)")
    return b


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--world", default="garden_default")
    parser.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    parser.add_argument("--random-cap-s", type=float, default=8 * 3600.0)
    parser.add_argument("--skip-random", action="store_true")
    parser.add_argument("--jobs", type=int, default=3, help="runs in parallel processes")
    args = parser.parse_args()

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
        "covered_fraction_full_stack": None,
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
