#!/usr/bin/env python3
"""How our move_base drives an automow plan, against the coverage bench's follower.

A rectangular lawn (``--lawn W H`` m, its corner at (1, 1)) in garden_open, zones from
automow_maps, the plan from automow_planning (code defaults). The plan is driven twice in
rosshaun_sim's physics with ground-truth localization: by rosshaun_navigation's move_base
(bench/navigation's ``Run``: costmaps, global planner, DWA, the sim's sensors) with the goals sent
the way path_planner sends them (``select_goals``, a stretch goal chained once the robot is within
``--chain-distance``, a stop goal waited for), and by bench/coverage's path follower. Coverage is
the share of the cut area the blade disc's swath covers along the true path (the blade counted on
throughout; no interlock), from shapely, not the grass raster.

Figures (last line, JSON): move_base_time_s, move_base_covered_fraction, follower_time_s,
follower_covered_fraction, goals, stop_goals, goals_failed, contacts, move_base_cpu_s (this
process's CPU time for the move_base run: navigator, costmaps and the simulation).

    ./rosshaun bench coverage_move_base [--lawn 4 2] [--line-goal-spacing 0.4] [--seed 1]
"""
import argparse
import importlib.machinery
import importlib.util
import json
import math
import os
import sys
import time

import numpy as np
from shapely.geometry import LineString

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import coverage as cb  # noqa: E402  (bench/coverage.py: the follower)
from automow_maps.zones import Perimeter, ZoneParams, compute_zones  # noqa: E402
from automow_planning.blade import disc_centre  # noqa: E402
from automow_planning.mission import select_goals  # noqa: E402
from automow_planning.plan import Cutter, Footprint, PlannerParams, plan_mow  # noqa: E402
from rosshaun_description.dimensions import load_dimensions  # noqa: E402
from rosshaun_navigation.move_base.navigator import GoalStatus  # noqa: E402
from rosshaun_sim.simulation import SimConfig, Simulation  # noqa: E402
from rosshaun_sim.world import Pose2D, load_world  # noqa: E402


def _navigation_bench():
    path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "navigation")
    loader = importlib.machinery.SourceFileLoader("navigation_bench", path)
    spec = importlib.util.spec_from_loader("navigation_bench", loader)
    module = importlib.util.module_from_spec(spec)
    loader.exec_module(module)
    return module


def covered(poses, zones, cutter):
    p = np.asarray(poses)
    c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
    discs = np.column_stack([p[:, 0] + c * cutter.x - s * cutter.y, p[:, 1] + s * cutter.x + c * cutter.y])
    swath = LineString(discs[::3]).buffer(cutter.radius, 8)
    return swath.intersection(zones.cut_area).area / zones.cut_area.area


def move_base_run(nav, world, start, goals, chain_distance, seed, timeout=60.0):
    """Each goal to the navigator; a stretch goal counts as passed within ``chain_distance``
    (path_planner's chaining), a stop goal when move_base finishes it."""
    run = nav.Run(world, nav.rasterise(world), seed=seed, start=start)
    sim = run.sim
    poses = []
    sim.add_step_hook(lambda s: poses.append((s.robot.pose.x, s.robot.pose.y, s.robot.pose.yaw)))
    drive = run.dims.drive
    half = drive.wheel_separation / 2.0
    failed = 0
    for goal in goals:
        w = goal.waypoint
        run.nav.set_goal(sim.time, (w.x, w.y, w.yaw))
        began = sim.time
        while True:
            if sim.time - began > timeout:
                run.nav.cancel()
                failed += 1
                break
            x, y, yaw = run.pose()
            if not goal.stop and math.hypot(w.x - x, w.y - y) < chain_distance:
                break
            run._sense()
            run.local_costmap.update_origin(x, y)
            run.local_costmap.update((x, y, yaw))
            if sim.time >= run.next_update:
                run.global_costmap.update((x, y, yaw))
                run.next_update = sim.time + 1.0 / nav.CostmapParams().update_frequency
            result = run.nav.step(sim.time, (x, y, yaw), (x, y, yaw), (sim.robot.v, sim.robot.omega))
            if result.status != GoalStatus.ACTIVE:
                failed += int(result.status != GoalStatus.SUCCEEDED)
                break
            sim.set_wheel_speeds((result.v - result.w * half) / drive.wheel_radius,
                                 (result.v + result.w * half) / drive.wheel_radius)
            sim.run_for(run.period)
    sim.set_wheel_speeds(0.0, 0.0)
    return sim.time, poses, failed, run.contacts


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--lawn", type=float, nargs=2, default=[4.0, 2.0], metavar=("W", "H"))
    parser.add_argument("--line-goal-spacing", type=float, default=0.4, help="path_planner's ~line_goal_spacing")
    parser.add_argument("--goal-spacing", type=float, default=0.4, help="path_planner's ~goal_spacing")
    parser.add_argument("--chain-distance", type=float, default=0.25, help="path_planner's ~chain_distance")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    world = load_world("garden_open")
    dims = load_dimensions()
    cutter, footprint = Cutter.from_dimensions(dims), Footprint.from_dimensions(dims)
    w, h = args.lawn
    zones = compute_zones(Perimeter(lawns=[[(1.0, 1.0), (1.0 + w, 1.0), (1.0 + w, 1.0 + h), (1.0, 1.0 + h)]],
                                    no_go=[]), ZoneParams())
    start = Pose2D(1.6, 1.6, 0.0)
    plan = plan_mow(zones.safety, zones.cut_area, cutter, PlannerParams(), None,
                    start=disc_centre((start.x, start.y, start.yaw), cutter), footprint=footprint)
    goals = select_goals(plan.waypoints, args.goal_spacing, line_spacing=args.line_goal_spacing)
    cb.log(f"lawn {w} x {h} m: {plan.n_lanes} lanes, {len(plan.waypoints)} waypoints, {len(goals)} goals "
           f"({sum(g.stop for g in goals)} stops)")

    sim = Simulation(world, config=SimConfig(physics_dt=cb.PHYSICS_DT), seed=args.seed, start=start)
    follower_poses = []
    sim.add_step_hook(lambda s: follower_poses.append((s.robot.pose.x, s.robot.pose.y, s.robot.pose.yaw)))
    cb.follow(sim, plan.waypoints, 3600.0)
    follower = (sim.time, covered(follower_poses, zones, cutter))
    cb.log(f"follower: {follower[0]:.1f} s, covered {follower[1]:.4f}")

    cpu = time.process_time()
    t, poses, failed, contacts = move_base_run(_navigation_bench(), world, start, goals, args.chain_distance,
                                               args.seed)
    cpu = time.process_time() - cpu
    fraction = covered(poses, zones, cutter)
    cb.log(f"move_base: {t:.1f} s, covered {fraction:.4f}, {failed} goals failed, {contacts} contacts")
    print(json.dumps({
        "move_base_time_s": round(t, 1), "move_base_covered_fraction": round(fraction, 4),
        "follower_time_s": round(follower[0], 1), "follower_covered_fraction": round(follower[1], 4),
        "goals": len(goals), "stop_goals": sum(g.stop for g in goals), "goals_failed": failed, "contacts": contacts,
        "move_base_cpu_s": round(cpu, 1),
    }))


if __name__ == "__main__":
    main()
