import math

import pytest

from rosshaun_bringup.operator import DriveParams, MappingDrive, RouteError, inset_track, start_at_nearest

SMALL_LAWN = [(0, 0), (6, 0), (6, 4), (0, 4)]
L_LAWN = [(0, 0), (15, 0), (15, 7), (7, 7), (7, 12), (0, 12)]


def test_inset_track_keeps_corners_and_runs_counter_clockwise():
    track = inset_track(list(reversed(SMALL_LAWN)), 1.0)
    assert sorted(track) == sorted([(1, 1), (5, 1), (5, 3), (1, 3)])
    area = sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1) in zip(track, track[1:] + track[:1]))
    assert area > 0


def test_l_shaped_lawn_has_six_track_corners():
    track = start_at_nearest(inset_track(L_LAWN, 1.0), (1.0, 1.0))
    assert track[0] == pytest.approx((1.0, 1.0))
    assert len(track) == 6 and (6.0, 6.0) in [tuple(map(float, p)) for p in track]


def test_too_large_an_inset_is_refused():
    with pytest.raises(RouteError):
        inset_track(SMALL_LAWN, 2.5)


def simulate(drive, pose, dt=0.1, limit=20000):
    """Unicycle under the drive's commands; returns the saved corners and whether save_maps came."""
    x, y, yaw = pose
    saved, maps = [], False
    for _ in range(limit):
        cmd = drive.step(x, y, yaw)
        if cmd.save_pose:
            saved.append((x, y))
        if cmd.save_maps:
            maps = True
        if cmd.done:
            return saved, maps
        yaw += cmd.angular * dt
        x += cmd.linear * math.cos(yaw) * dt
        y += cmd.linear * math.sin(yaw) * dt
    raise AssertionError("the drive did not finish")


def test_drive_saves_every_corner_once_and_saves_the_maps_back_at_the_start():
    track = start_at_nearest(inset_track(SMALL_LAWN, 1.0), (1.0, 1.0))
    drive = MappingDrive(track, DriveParams(corner_tolerance=0.1))
    saved, maps = simulate(drive, (1.0, 1.0, 0.0))
    assert maps
    assert len(saved) == len(track)
    for (sx, sy), (tx, ty) in zip(saved, track):
        assert math.hypot(sx - tx, sy - ty) < 0.1
    assert drive.step(1.0, 1.0, 0.0).done


def test_commands_respect_the_slow_mapping_speeds():
    params = DriveParams()
    drive = MappingDrive(inset_track(SMALL_LAWN, 1.0), params)
    drive.step(1, 1, 0)
    for pose in [(1, 1, 0.0), (1, 1, 2.0), (2, 1.2, -0.1), (4.9, 1.0, 0.0)]:
        cmd = drive.step(*pose)
        assert abs(cmd.linear) <= params.speed and abs(cmd.angular) <= params.turn_rate
