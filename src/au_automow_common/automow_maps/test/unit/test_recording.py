"""field_mapper's recorder: corners, extra polygons, and what it refuses to save."""
import pytest

from automow_maps.geometry import ZoneError
from automow_maps.recording import Recorder


def test_lawn_and_no_go_islands_recorded():
    rec = Recorder(min_corner_distance=0.1)
    for p in [(0, 0), (6, 0), (6, 4), (0, 4)]:
        assert rec.add_corner(*p)
    rec.start_polygon("no_go")
    for p in [(2, 1), (3, 1), (3, 2)]:
        rec.add_corner(*p)
    rec.start_polygon("lawn")
    for p in [(10, 0), (12, 0), (12, 2)]:
        rec.add_corner(*p)
    perimeter = rec.to_perimeter()
    assert len(perimeter.lawns) == 2 and len(perimeter.no_go) == 1
    assert perimeter.no_go[0] == [(2.0, 1.0), (3.0, 1.0), (3.0, 2.0)]


def test_double_press_is_ignored_and_undo_works():
    rec = Recorder(min_corner_distance=0.2)
    assert rec.add_corner(0, 0) and not rec.add_corner(0.1, 0.0)
    rec.start_polygon("no_go")
    assert len(rec.polygons) == 2
    assert rec.undo()  # the empty no-go polygon goes, and the lawn's only corner with it
    assert rec.polygons[0].corners == [] and not rec.undo()


def test_incomplete_polygon_is_refused_by_name_and_kept():
    rec = Recorder()
    for p in [(0, 0), (6, 0), (6, 4)]:
        rec.add_corner(*p)
    rec.start_polygon("no_go")
    rec.add_corner(2, 1)
    rec.add_corner(3, 1)
    with pytest.raises(ZoneError, match="no_go\\[0\\]"):
        rec.to_perimeter()
    rec.add_corner(3, 2)
    assert len(rec.to_perimeter().no_go) == 1


def test_nothing_recorded_is_refused():
    with pytest.raises(ZoneError, match="no lawn"):
        Recorder().to_perimeter()
    with pytest.raises(ZoneError, match="kind"):
        Recorder().start_polygon("pond")


def _record_lawn_and_island(rec, island):
    for p in [(0, 0), (10, 0), (10, 8), (0, 8)]:
        rec.add_corner(*p)
    rec.start_polygon("no_go")
    for p in island:
        rec.add_corner(*p)
    return rec.to_perimeter()


def test_no_go_loop_is_saved_shrunk_by_the_inset_and_the_lawn_is_not():
    loop = [(3, 2), (6, 2), (6, 5), (3, 5)]   # driven 0.5 m round a 2 m x 2 m bed
    perimeter = _record_lawn_and_island(Recorder(no_go_inset=0.5), loop)
    assert perimeter.lawns[0] == [(0.0, 0.0), (10.0, 0.0), (10.0, 8.0), (0.0, 8.0)]
    assert len(perimeter.no_go) == 1
    xs, ys = zip(*perimeter.no_go[0])
    assert (min(xs), max(xs), min(ys), max(ys)) == pytest.approx((3.5, 5.5, 2.5, 4.5))
    assert _record_lawn_and_island(Recorder(), loop).no_go[0] == [(3.0, 2.0), (6.0, 2.0), (6.0, 5.0), (3.0, 5.0)]


def test_pinched_no_go_loop_leaves_two_islands():
    # two 2 m squares joined by a 0.4 m neck: 0.3 m inside the loop the neck is gone
    loop = [(1, 1), (3, 1), (3, 1.8), (4, 1.8), (4, 1), (6, 1), (6, 3), (4, 3), (4, 2.2), (3, 2.2), (3, 3), (1, 3)]
    assert len(_record_lawn_and_island(Recorder(no_go_inset=0.3), loop).no_go) == 2


def test_no_go_loop_smaller_than_the_inset_is_refused_by_name():
    with pytest.raises(ZoneError, match="no_go\\[0\\].*inside the recorded loop"):
        _record_lawn_and_island(Recorder(no_go_inset=0.6), [(3, 2), (4, 2), (4, 3), (3, 3)])
    with pytest.raises(ValueError, match="no_go_inset"):
        Recorder(no_go_inset=-0.1)


def test_corners_are_put_back_beside_their_poses_of_the_corrected_trajectory():
    import doctest
    import math

    from automow_maps import recording
    from automow_maps.recording import anchor_to

    assert doctest.testmod(recording).failed == 0
    # online: the robot's newest SLAM poses as it pressed X at three corners, slightly off the
    # corner (odometry since the last processed scan)
    online = {1.0: (0.0, 0.0, 0.0), 2.0: (5.0, 0.0, math.pi / 2), 3.0: (5.0, 4.0, math.pi)}
    corners = [(0.1, 0.0), (5.0, 0.1), (4.9, 4.0)]
    rec = Recorder()
    for (stamp, pose), (x, y) in zip(online.items(), corners):
        assert rec.add_corner(x, y, anchor_to(pose, x, y, stamp))
    rec.add_corner(0.0, 4.0)                     # a corner pressed with no trajectory: stays
    # SLAM corrected the history: the second and third poses lie 0.3 m further north
    final = {1.0: (0.0, 0.0, 0.0), 2.0: (5.0, 0.3, math.pi / 2), 3.0: (5.0, 4.3, math.pi), 4.0: (0.0, 4.3, 0.0)}
    moved = rec.reanchor(final)
    assert moved == pytest.approx([0.0, 0.3, 0.3])
    assert rec.polygons[0].corners == pytest.approx([(0.1, 0.0), (5.0, 0.4), (4.9, 4.3), (0.0, 4.0)])
    # a stamp the trajectory no longer holds (or another SLAM): the corner stays where it was
    rec2 = Recorder()
    rec2.add_corner(1.0, 1.0, anchor_to((0.0, 0.0, 0.0), 1.0, 1.0, 7.5))
    assert rec2.reanchor(final) == [] and rec2.polygons[0].corners == [(1.0, 1.0)]


def test_undo_drops_the_corners_anchor_too():
    from automow_maps.recording import anchor_to

    rec = Recorder()
    rec.add_corner(0.0, 0.0, anchor_to((0.0, 0.0, 0.0), 0.0, 0.0, 1.0))
    rec.add_corner(1.0, 0.0)
    assert rec.undo()
    assert len(rec.polygons[0].corners) == len(rec.polygons[0].anchors) == 1
