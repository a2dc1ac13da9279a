#!/usr/bin/env python3
"""The touch-up's spur round round small_lawn's tree, driven by our move_base.

small_lawn as mowing_small_lawn.test records it (rosshaun_bringup.world_maps: the ground-truth
map at scan height, the operator's track 1 m inside the lawn), planning.yaml's parameters. The
plan's exact swaths are the coverage map; the spur round's touch-up (ring spurs at
``--ring-clearance``, then straight spurs at planning.yaml's ``touch_up_spur_clearance``) is
driven in rosshaun_sim's physics by rosshaun_navigation's move_base with ground-truth poses
(bench/coverage_move_base's ``move_base_run``: the goals as path_planner sends them, ring goals
every ``--ring-goal-spacing``). Coverage is judged as the end-to-end test judges it (the cut
area's cuttable part round the true tree, rosshaun_bringup.demo.judged_cuttable), from shapely
swaths with the blade counted on throughout: the plan's exact swaths plus the touch-up's true
path. No amcl: what localization error adds is the end-to-end test's to show.

Figures (last line, JSON): ring_spurs, spurs, goals, goals_failed, contacts, time_s (sim),
min_body_to_trunk_m (the true footprint's closest approach to the true trunk),
covered_plan, covered_planned_touch_up (exact), covered_driven_touch_up (move_base's true path),
cpu_s.

    ./rosshaun bench coverage_ring_spurs [--ring-clearance 0.08] [--ring-goal-spacing 0.15] [--seed 1]
"""
import argparse
import dataclasses
import json
import math
import os
import sys
import tempfile
import time

import numpy as np
import yaml
from shapely.geometry import LineString, Point, Polygon

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import coverage_move_base as cmb  # noqa: E402
from automow_maps.zones import ZoneParams, compute_zones, load_perimeter  # noqa: E402
from automow_planning.coverage import CoverageGrid  # noqa: E402
from automow_planning.mission import select_goals  # noqa: E402
from automow_planning.plan import Cutter, Footprint, PlannerParams, obstacles_from_map, plan_mow, swaths  # noqa: E402
from automow_planning.touch_up import TouchUpParams, plan_touch_up  # noqa: E402
from rosshaun_bringup.demo import judged_cuttable  # noqa: E402
from rosshaun_bringup.world_maps import save_world_maps  # noqa: E402
from rosshaun_description.dimensions import load_dimensions  # noqa: E402
from rosshaun_navigation.map_server import load_for_server  # noqa: E402
from rosshaun_sim.world import Pose2D, load_world  # noqa: E402

PLANNING_YAML = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src", "au_automow_common",
                             "automow_planning", "config", "planning.yaml")


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--ring-clearance", type=float, default=None, help="default: planning.yaml's")
    parser.add_argument("--ring-goal-spacing", type=float, default=None, help="default: planning.yaml's")
    parser.add_argument("--seed", type=int, default=1)
    args = parser.parse_args()

    cfg = yaml.safe_load(open(PLANNING_YAML))["path_planner"]
    params = PlannerParams(**{k: v for k, v in cfg.items() if k in {f.name for f in dataclasses.fields(PlannerParams)}})
    touch_up = TouchUpParams(**{k: v for k, v in cfg.items() if k in {f.name for f in dataclasses.fields(TouchUpParams)}})
    if args.ring_clearance is not None:
        touch_up = dataclasses.replace(touch_up, touch_up_ring_clearance=args.ring_clearance)
    ring_spacing = args.ring_goal_spacing if args.ring_goal_spacing is not None else cfg.get("ring_goal_spacing")

    world = load_world("small_lawn")
    dims = load_dimensions()
    cutter, footprint = Cutter.from_dimensions(dims), Footprint.from_dimensions(dims)
    with tempfile.TemporaryDirectory() as tmp:
        basename = os.path.join(tmp, "lawn")
        grid = load_for_server(save_world_maps(world, basename))
        zones = compute_zones(load_perimeter(basename + "_perimeter.yaml"), ZoneParams())
    obstacles = obstacles_from_map(grid, params.occupied_threshold, params.min_obstacle_size)
    judged = judged_cuttable(zones.cut_area, world, dims)
    plan = plan_mow(zones.safety, zones.cut_area, cutter, params, obstacles, start=(world.start_pose.x + cutter.x,
                                                                                     world.start_pose.y))
    coverage = CoverageGrid(zones.cut_area, cutter.radius)
    for a, b in zip(plan.disc_path[:-1], plan.disc_path[1:]):
        coverage.mark_segment(a, b)
    tu, _ = plan_touch_up(zones.safety, zones.cut_area, coverage.to_map(), cutter, params, touch_up, obstacles,
                          plan.disc_path[-1], ways=[plan.disc_path], spurs=True)
    goals = select_goals(tu.waypoints, cfg.get("goal_spacing", 0.4), line_spacing=cfg.get("line_goal_spacing", 0.4),
                         stop_lead=cfg.get("stop_goal_lead", 0.0), ring_spacing=ring_spacing)
    first = tu.waypoints[0]
    cpu = time.process_time()
    t, poses, failed, contacts = cmb.move_base_run(cmb._navigation_bench(), world, Pose2D(first.x, first.y, first.yaw),
                                                   goals, cfg.get("chain_distance", 0.25), args.seed)
    cpu = time.process_time() - cpu
    p = np.asarray(poses)
    (tx, ty), tr = next((o.center, o.radius) for o in world.obstacles if o.name == "tree")
    trunk = Point(tx, ty).buffer(tr, 32)
    outline = [(-footprint.rear, -footprint.half_width), (footprint.front, -footprint.half_width),
               (footprint.front, footprint.half_width), (-footprint.rear, footprint.half_width)]
    closest = min(Polygon([(x + math.cos(a) * u - math.sin(a) * v, y + math.sin(a) * u + math.cos(a) * v)
                           for u, v in outline]).distance(trunk) for x, y, a in p[::5])
    c, s = np.cos(p[:, 2]), np.sin(p[:, 2])
    driven = LineString(np.column_stack([p[:, 0] + c * cutter.x - s * cutter.y,
                                         p[:, 1] + s * cutter.x + c * cutter.y])[::3]).buffer(cutter.radius, 8)
    planned = swaths(plan.disc_path, cutter)

    def share(area):
        return round(area.intersection(judged).area / judged.area, 4)

    print(json.dumps({
        "ring_clearance": touch_up.touch_up_ring_clearance, "ring_goal_spacing": ring_spacing, "seed": args.seed,
        "ring_spurs": tu.ring_spurs, "spurs": tu.spurs, "goals": len(goals), "goals_failed": failed,
        "contacts": contacts, "time_s": round(t, 1), "min_body_to_trunk_m": round(closest, 3),
        "covered_plan": share(planned), "covered_planned_touch_up": share(planned.union(swaths(tu.disc_path, cutter))),
        "covered_driven_touch_up": share(planned.union(driven)), "cpu_s": round(cpu, 1),
    }))


if __name__ == "__main__":
    main()
