"""The main job's bookkeeping without ROS: what ``./rosshaun demo`` measures and reports.

The demo maps a simulated garden, mows it, and judges the result against the simulator's ground
truth. The robot's map frame starts where SLAM started (the world's start pose), but the map it
builds may end up rigidly shifted or turned against that start, and amcl later localizes against
the map's content, not its origin. ``WorldFrame`` places the map frame in the world by the
mapping run's corrected SLAM trajectory against the true poses (``WorldFrame.aligning``), and
moves map-frame geometry (the recorded perimeter, the cut area, amcl's poses) into the world so
it can be compared with the ground truth.

* ``TrueCoverage`` - the blade disc swept along the true pose while the Mega reports the blade
  relay closed in MOW, over a cut area (world frame), judged over its cuttable part;
* ``PoseLog`` - stamped poses, interpolated at other stamps (for amcl's error and the map's ATE);
* ``progress_line`` - the console's one-line progress bar;
* ``write_report`` - ``report.json`` and ``report.md``, written atomically.
"""
import bisect
import json
import math
import os
from dataclasses import dataclass
from typing import Dict, List, Optional, Sequence, Tuple

import numpy as np
from shapely import affinity

from automow_planning.blade import disc_centre
from automow_planning.coverage import CoverageGrid
from automow_planning.plan import Cutter, Footprint, PlannerParams, cuttable_area
from rosshaun_navigation.occupancy import atomic_write
from rosshaun_navigation.slam.evaluation import align_rigid

Pose = Tuple[float, float, float]

# report.json's keys the bringup issue names; more follow them
REPORT_KEYS = ("world", "coverage_fraction", "robot_coverage_fraction", "mow_time_s", "wall_time_s",
               "path_length_m", "localization_rmse_m", "map_ate_m")


@dataclass(frozen=True)
class WorldFrame:
    """The map frame's pose in the world."""

    x: float
    y: float
    yaw: float

    @classmethod
    def aligning(cls, map_positions, world_positions) -> "WorldFrame":
        """The rigid transform that best lays map-frame positions onto the true world positions at
        the same moments (least squares, no scale): where the map really lies in the world."""
        if len(map_positions) < 3 or len(map_positions) != len(world_positions):
            raise ValueError("aligning the map frame needs at least 3 corresponding positions")
        rotation, translation = align_rigid(map_positions, world_positions)
        return cls(float(translation[0]), float(translation[1]), math.atan2(rotation[1, 0], rotation[0, 0]))

    def offset_from(self, other: "WorldFrame") -> Tuple[float, float]:
        """(distance [m], |yaw difference| [rad]) between two placements of the map frame."""
        return math.hypot(self.x - other.x, self.y - other.y), abs(_wrap(self.yaw - other.yaw))

    def pose_to_world(self, pose: Pose) -> Pose:
        c, s = math.cos(self.yaw), math.sin(self.yaw)
        x, y, yaw = pose
        return self.x + c * x - s * y, self.y + s * x + c * y, _wrap(yaw + self.yaw)

    def geometry_to_world(self, geometry):
        rotated = affinity.rotate(geometry, self.yaw, origin=(0.0, 0.0), use_radians=True)
        return affinity.translate(rotated, self.x, self.y)


def judged_cuttable(cut_area_world, world, dimensions):
    """The ground the demo and the end-to-end tests judge: ``cut_area_world`` minus what no blade
    reaches round the world's real obstacles (a trunk, the shrub, and the ring the body keeps off
    them at the planner's default body clearance, fixed here so that a larger configured
    clearance cannot shrink what is judged)."""
    from rosshaun_bringup.operator import obstacle_shapes
    return cuttable_area(cut_area_world, obstacle_shapes(world), Cutter.from_dimensions(dimensions),
                         Footprint.from_dimensions(dimensions), PlannerParams.body_clearance)


class TrueCoverage:
    """Where the blade really cut: the disc along the true pose while the relay is closed in MOW,
    judged over ``judged`` (default: the whole cut area; the demo passes the cut area's cuttable
    part, without the trunks and the ring round them no blade reaches)."""

    def __init__(self, cut_area_world, cutter: Cutter, resolution: float = 0.05, judged=None):
        self.cutter = cutter
        self.grid = CoverageGrid(cut_area_world, cutter.radius, resolution)
        self.judged = (self.grid.in_cut_area if judged is None
                       else self.grid.in_cut_area & self.grid.cells_in(judged))
        self.blade_on = False
        self._last_disc = None

    def set_blade(self, on: bool):
        self.blade_on = on
        if not on:
            self._last_disc = None

    def add_true_pose(self, pose: Pose):
        disc = disc_centre(pose, self.cutter)
        if self.blade_on and self._last_disc is not None:
            self.grid.mark_segment(self._last_disc, disc)
        self._last_disc = disc if self.blade_on else None

    def covered_fraction(self) -> float:
        """The cut share of the judged ground."""
        return self.grid.covered_fraction(self.judged)

    def cut_area_fraction(self) -> float:
        """The cut share of the whole cut area."""
        return self.grid.covered_fraction()

    def judged_area(self) -> float:
        """[m^2] the judged ground."""
        return float(self.judged.sum()) * self.grid.grid.resolution ** 2


class PoseLog:
    """Stamped 2-D poses in time order; ``at`` interpolates positions between them."""

    def __init__(self):
        self.stamps: List[float] = []
        self.poses: List[Pose] = []

    def add(self, stamp: float, pose: Pose):
        if self.stamps and stamp <= self.stamps[-1]:
            return  # a repeated or late stamp adds nothing
        self.stamps.append(stamp)
        self.poses.append(pose)

    def __len__(self):
        return len(self.stamps)

    def at(self, stamp: float) -> Optional[Pose]:
        """The pose at `stamp` (linear in x, y; nearest yaw); None outside the logged span."""
        if not self.stamps or stamp < self.stamps[0] or stamp > self.stamps[-1]:
            return None
        i = bisect.bisect_left(self.stamps, stamp)
        if self.stamps[i] == stamp or i == 0:
            return self.poses[i]
        t0, t1 = self.stamps[i - 1], self.stamps[i]
        a = (stamp - t0) / (t1 - t0)
        (x0, y0, yaw0), (x1, y1, yaw1) = self.poses[i - 1], self.poses[i]
        return x0 + a * (x1 - x0), y0 + a * (y1 - y0), yaw0 if a < 0.5 else yaw1

    def path_length(self, since: float = -math.inf) -> float:
        xy = np.array([p[:2] for t, p in zip(self.stamps, self.poses) if t >= since])
        if len(xy) < 2:
            return 0.0
        return float(np.sum(np.hypot(*np.diff(xy, axis=0).T)))


def position_rmse(estimates: Sequence[Tuple[float, Pose]], truth: PoseLog) -> Optional[float]:
    """RMSE [m] of estimated positions (stamp, pose) against the true ones at the same stamps."""
    errors = []
    for stamp, pose in estimates:
        true = truth.at(stamp)
        if true is not None:
            errors.append((pose[0] - true[0]) ** 2 + (pose[1] - true[1]) ** 2)
    return math.sqrt(sum(errors) / len(errors)) if errors else None


def progress_line(phase: str, sim_time: float, wall_time: float, coverage: Optional[float],
                  progress: Optional[float], width: int = 30) -> str:
    """``[mowing   |#########.........|  31 %] sim 1234 s  wall 301 s  robot's map 28.4 % cut``:
    `coverage` is the robot's own (cutting_coverage's) share, not the ground truth's."""
    done = 0.0 if progress is None else min(max(progress, 0.0), 1.0)
    filled = int(round(done * width))
    bar = "#" * filled + "." * (width - filled)
    cover = "  --  " if coverage is None else f"{100.0 * coverage:5.1f} % cut"
    return (f"[{phase:<8}|{bar}|{100.0 * done:4.0f} %] sim {sim_time:6.0f} s  wall {wall_time:5.0f} s"
            f"  robot's map {cover}")


def write_report(out_dir: str, report: Dict, pictures: Dict[str, str]) -> Tuple[str, str]:
    """Writes ``report.json`` (the figures) and ``report.md`` (figures and pictures) into
    `out_dir`; returns both paths. `pictures` maps a caption to a file name in `out_dir`."""
    missing = [key for key in REPORT_KEYS if key not in report]
    if missing:
        raise ValueError(f"report lacks {', '.join(missing)}")
    json_path = os.path.join(out_dir, "report.json")
    md_path = os.path.join(out_dir, "report.md")
    atomic_write(json_path, (json.dumps(report, indent=2, sort_keys=False) + "\n").encode())
    atomic_write(md_path, markdown_report(report, pictures).encode())
    return json_path, md_path


def markdown_report(report: Dict, pictures: Dict[str, str]) -> str:
    lines = [f"# Rosshaun demo: {report['world']}", ""]
    verdict = report.get("verdict")
    if verdict:
        lines += [f"**{verdict}**", ""]
    lines += ["| figure | value |", "|---|---|"]
    for key, value in report.items():
        if key in ("verdict", "phases"):
            continue
        lines.append(f"| `{key}` | {_format(value)} |")
    for phase in report.get("phases", []):
        lines.append(f"| phase `{phase['name']}` | sim {phase['sim_s']:.0f} s, wall {phase['wall_s']:.0f} s |")
    lines.append("")
    for caption, name in pictures.items():
        lines += [f"## {caption}", "", f"![{caption}]({name})", ""]
    return "\n".join(lines)


def _format(value) -> str:
    if value is None:
        return "n/a"
    if isinstance(value, float):
        return f"{value:.4g}"
    return str(value)


def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi
