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
