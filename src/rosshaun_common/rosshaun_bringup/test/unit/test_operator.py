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
    drive = MappingDrive.around(track, DriveParams(corner_tolerance=0.1))
    saved, maps = simulate(drive, (1.0, 1.0, 0.0))
    assert maps
    assert len(saved) == len(track)
    for (sx, sy), (tx, ty) in zip(saved, track):
        assert math.hypot(sx - tx, sy - ty) < 0.1
    assert drive.step(1.0, 1.0, 0.0).done


def test_commands_respect_the_slow_mapping_speeds():
    params = DriveParams()
    drive = MappingDrive.around(inset_track(SMALL_LAWN, 1.0), params)
    drive.step(1, 1, 0)
    for pose in [(1, 1, 0.0), (1, 1, 2.0), (2, 1.2, -0.1), (4.9, 1.0, 0.0)]:
        cmd = drive.step(*pose)
        assert abs(cmd.linear) <= params.speed and abs(cmd.angular) <= params.turn_rate


def drive_route(drive, pose, dt=0.1, limit=200000):
    """Like `simulate`, also returning the driven positions and the commands' no-go starts."""
    x, y, yaw = pose
    path, saved, no_go_starts = [(x, y)], [], []
    for _ in range(limit):
        cmd = drive.step(x, y, yaw)
        if cmd.start_no_go:
            no_go_starts.append(len(saved))
        if cmd.save_pose:
            saved.append((x, y))
        if cmd.done:
            return path, saved, no_go_starts
        yaw += cmd.angular * dt
        x += cmd.linear * math.cos(yaw) * dt
        y += cmd.linear * math.sin(yaw) * dt
        path.append((x, y))
    raise AssertionError("the drive did not finish")


def test_garden_route_records_the_lawn_and_both_islands_without_touching_anything():
    from shapely.geometry import LineString, Polygon

    from rosshaun_bringup.operator import body_radius, mapping_route, obstacle_shapes
    from rosshaun_description.dimensions import load_dimensions
    from rosshaun_sim.world import load_world

    world = load_world("garden_default")
    radius = body_radius(load_dimensions())
    track, route = mapping_route(world, (1.0, 1.0), radius + 0.08)
    assert len(track) == 6  # the L's corners, 1 m inside
    drive = MappingDrive(route, DriveParams(corner_tolerance=0.1))
    path, saved, no_go_starts = drive_route(drive, (1.0, 1.0, 0.0))
    # the shrub stands on the x = 6 m leg of the track: the driven path goes round it with the
    # chassis' turning radius to spare, and never over the flower bed or into the pond
    closest = LineString(path).distance(obstacle_shapes(world))
    assert closest > radius, closest
    assert Polygon(world.lawns[0].polygon).buffer(-radius).contains(LineString(path))
    # one lawn of six corners, then one polygon per island, each round its island
    assert no_go_starts == [6, 6 + 4]
    assert len(saved) > 6 + 4 + 3
    for (sx, sy), (tx, ty) in zip(saved[:6], track):
        assert math.hypot(sx - tx, sy - ty) < 0.1
    bed = Polygon(world.no_go[0].polygon)
    recorded_bed = Polygon(saved[6:10])
    assert recorded_bed.contains(bed) and recorded_bed.exterior.distance(bed) > 0.5
    assert Polygon(saved[10:]).contains(Polygon(world.no_go[1].polygon))
    assert math.hypot(path[-1][0] - 1.0, path[-1][1] - 1.0) < 0.1  # parked at the start


def test_route_planner_reports_an_unreachable_goal():
    from shapely.geometry import LineString, Polygon

    from rosshaun_bringup.operator import RoutePlanner

    wall = LineString([(5.0, -1.0), (5.0, 11.0)])  # cuts the lawn in two
    planner = RoutePlanner(Polygon([(0, 0), (10, 0), (10, 10), (0, 10)]), wall, 0.5)
    assert planner.path((1.0, 1.0), (1.0, 9.0)) == [(1.0, 9.0)]
    with pytest.raises(RouteError):
        planner.path((1.0, 1.0), (9.0, 9.0))
