"""The demo's bookkeeping: frames, pose logs, true coverage, the report and its pictures."""
import json
import math

import pytest
from shapely.geometry import Polygon

from rosshaun_bringup.demo import (REPORT_KEYS, PoseLog, TrueCoverage, WorldFrame, position_rmse, progress_line,
                                   write_report)


def test_world_frame_moves_poses_and_shapes_by_the_start_pose():
    frame = WorldFrame(1.0, 2.0, math.pi / 2)
    x, y, yaw = frame.pose_to_world((1.0, 0.0, 0.0))
    assert (x, y, yaw) == pytest.approx((1.0, 3.0, math.pi / 2))
    square = frame.geometry_to_world(Polygon([(0, 0), (1, 0), (1, 1), (0, 1)]))
    assert square.bounds == pytest.approx((0.0, 2.0, 1.0, 3.0))


def test_world_frame_aligning_recovers_a_shifted_and_turned_map_frame():
    placed = WorldFrame(3.0, -1.0, 0.2)
    map_positions = [(0.0, 0.0, 0.0), (4.0, 0.0, 0.0), (4.0, 3.0, 1.5), (1.0, 5.0, 3.0)]
    world_positions = [placed.pose_to_world(p) for p in map_positions]
    frame = WorldFrame.aligning(map_positions, world_positions)
    assert (frame.x, frame.y, frame.yaw) == pytest.approx((3.0, -1.0, 0.2))
    distance, turn = frame.offset_from(WorldFrame(3.0, 0.0, 0.3))
    assert distance == pytest.approx(1.0) and turn == pytest.approx(0.1)
    with pytest.raises(ValueError, match="at least 3"):
        WorldFrame.aligning(map_positions[:2], world_positions[:2])


def test_pose_log_interpolates_and_ignores_repeated_stamps():
    log = PoseLog()
    log.add(0.0, (0.0, 0.0, 0.0))
    log.add(2.0, (2.0, 4.0, 1.0))
    log.add(2.0, (9.0, 9.0, 9.0))
    assert len(log) == 2
    assert log.at(1.0)[:2] == pytest.approx((1.0, 2.0))
    assert log.at(-0.1) is None and log.at(2.1) is None
    assert log.path_length() == pytest.approx(math.hypot(2, 4))


def test_position_rmse_against_the_truth_at_the_estimates_stamps():
    truth = PoseLog()
    for t in range(11):
        truth.add(float(t), (float(t), 0.0, 0.0))
    estimates = [(2.5, (2.5, 0.3, 0.0)), (7.0, (7.4, 0.0, 0.0)), (20.0, (0.0, 0.0, 0.0))]  # last: no truth
    assert position_rmse(estimates, truth) == pytest.approx(math.sqrt((0.3 ** 2 + 0.4 ** 2) / 2))
    assert position_rmse([], truth) is None


class _Cutter:
    radius = 0.2
    x = 0.0
    y = 0.0


def test_true_coverage_counts_only_while_the_blade_is_on(monkeypatch):
    import rosshaun_bringup.demo as demo

    monkeypatch.setattr(demo, "disc_centre", lambda pose, cutter: pose[:2])
    cut_area = Polygon([(0, 0), (4, 0), (4, 0.4), (0, 0.4)])
    coverage = TrueCoverage(cut_area, _Cutter())
    coverage.add_true_pose((0.0, 0.2, 0.0))
    coverage.add_true_pose((2.0, 0.2, 0.0))  # blade off: nothing cut
    assert coverage.covered_fraction() == 0.0
    coverage.set_blade(True)
    coverage.add_true_pose((2.0, 0.2, 0.0))
    coverage.add_true_pose((4.0, 0.2, 0.0))
    assert 0.45 < coverage.covered_fraction() < 0.56


def test_true_coverage_judges_only_the_cuttable_ground(monkeypatch):
    import rosshaun_bringup.demo as demo

    monkeypatch.setattr(demo, "disc_centre", lambda pose, cutter: pose[:2])
    cut_area = Polygon([(0, 0), (4, 0), (4, 0.4), (0, 0.4)])
    trunk_side = Polygon([(3, 0), (4, 0), (4, 0.4), (3, 0.4)])  # where no blade reaches
    coverage = TrueCoverage(cut_area, _Cutter(), judged=cut_area.difference(trunk_side))
    coverage.set_blade(True)
    coverage.add_true_pose((0.0, 0.2, 0.0))
    coverage.add_true_pose((3.0, 0.2, 0.0))
    assert coverage.covered_fraction() > 0.95
    assert 0.7 < coverage.cut_area_fraction() < 0.8
    assert abs(coverage.judged_area() - 1.2) < 0.05


def test_progress_line_is_one_bounded_line():
    line = progress_line("mowing", 1234.0, 301.0, 0.284, 0.31, width=10)
    assert "\n" not in line and "mowing" in line and "28.4 %" in line and "###" in line
    assert "--" in progress_line("mapping", 10.0, 5.0, None, None)
    assert progress_line("mowing", 0, 0, 1.0, 7.0, width=10).count("#") == 10


def test_report_needs_the_issue_keys_and_is_written_with_its_pictures(tmp_path):
    report = {key: 0.5 for key in REPORT_KEYS}
    report["world"] = "small_lawn"
    with pytest.raises(ValueError, match="map_ate_m"):
        write_report(str(tmp_path), {k: v for k, v in report.items() if k != "map_ate_m"}, {})
    json_path, md_path = write_report(str(tmp_path), report, {"Coverage": "coverage.png"})
    assert json.load(open(json_path)) == report
    text = open(md_path).read()
    assert "small_lawn" in text and "![Coverage](coverage.png)" in text and "`coverage_fraction`" in text


def test_pictures_are_png_files(tmp_path):
    from automow_planning.coverage import CoverageGrid
    from rosshaun_bringup import pictures
    from rosshaun_navigation.occupancy import OccupancyMap

    import numpy as np

    grid = OccupancyMap.empty(40, 30, 0.1, (-0.5, -0.5, 0.0), 0)
    grid.data[0, :] = 100
    frame = WorldFrame(1.0, 1.0, 0.0)
    lawn = Polygon([(0, 0), (3, 0), (3, 2), (0, 2)])
    zones = {"boundary": lawn, "safety": lawn.buffer(-0.3), "cut_area": lawn.buffer(-0.27)}
    coverage = CoverageGrid(zones["cut_area"], 0.2, 0.05)
    coverage.mark_segment((0.5, 1.0), (2.5, 1.0))
    paths = [
        pictures.draw_map_and_zones(str(tmp_path / "a.png"), grid, frame, zones, lawn),
        pictures.draw_plan(str(tmp_path / "b.png"), grid, frame, zones["cut_area"], [(0.5, 0.5, 0.0), (2.5, 0.5, 0.0)]),
        pictures.draw_driven_path(str(tmp_path / "c.png"), grid, frame, zones["cut_area"], np.array([[0.5, 0.5], [1, 1]]),
                                  np.zeros((0, 2))),
        pictures.draw_coverage(str(tmp_path / "d.png"), coverage, zones["cut_area"], lawn, coverage.covered_fraction()),
    ]
    for path in paths:
        assert open(path, "rb").read(8) == b"\x89PNG\r\n\x1a\n"
