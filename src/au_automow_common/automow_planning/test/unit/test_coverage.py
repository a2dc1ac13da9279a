"""The coverage grid: the swept capsule is marked, the fraction counts the cut area only."""
import numpy as np
import pytest
from shapely.geometry import LineString, box

from automow_planning.coverage import CUT, OUTSIDE, UNCUT, CoverageGrid


def test_capsule_marks_match_the_swept_area():
    area = box(0, 0, 4, 2)
    grid = CoverageGrid(area, radius=0.15, resolution=0.01, margin=0.2)
    grid.mark_segment((0.5, 1.0), (3.0, 1.0))
    expected = LineString([(0.5, 1.0), (3.0, 1.0)]).buffer(0.15).area / area.area
    assert grid.covered_fraction() == pytest.approx(expected, rel=0.01)


def test_full_sweep_covers_everything_and_map_values():
    area = box(0, 0, 2, 1)
    grid = CoverageGrid(area, radius=0.15, resolution=0.05)
    for y in np.arange(0.1, 1.0, 0.25):
        grid.mark_segment((-0.1, y), (2.1, y))
    assert grid.covered_fraction() == pytest.approx(1.0)
    data = grid.to_map().data
    assert set(np.unique(data)) <= {CUT, UNCUT, OUTSIDE}
    assert (data[grid.in_cut_area] == CUT).all()
    assert (data == OUTSIDE).any()


def test_nothing_marked_is_zero():
    grid = CoverageGrid(box(0, 0, 1, 1), radius=0.1)
    grid.mark_segment((50.0, 50.0), (51.0, 50.0))
    assert grid.covered_fraction() == 0.0
