"""The keepout mask: closed outside the safety zone plus the margin, open inside it."""
import numpy as np
import pytest

from automow_maps.keepout import KEPT_OUT, OPEN, KeepoutParams, keepout_mask
from automow_maps.zones import Perimeter, ZoneParams, compute_zones

LAWN = [(0.0, 0.0), (10.0, 0.0), (10.0, 6.0), (0.0, 6.0)]
BED = [(4.0, 2.0), (6.0, 2.0), (6.0, 4.0), (4.0, 4.0)]


def _value_at(mask, x, y):
    col, row = mask.world_to_cell(x, y)
    return int(mask.data[row, col])


@pytest.fixture(scope="module")
def zones():
    return compute_zones(Perimeter(lawns=[LAWN], no_go=[BED]), ZoneParams())


def test_mask_closes_outside_the_boundary_and_the_island_with_the_margin(zones):
    mask = keepout_mask(zones.safety, zones.boundary, KeepoutParams(margin=0.3, resolution=0.05, border=1.0))
    assert mask.frame_id == "map" and mask.resolution == 0.05
    assert _value_at(mask, 5.0, 1.0) == OPEN              # open lawn
    assert _value_at(mask, 0.4, 3.0) == OPEN              # inside the boundary, near its edge
    assert _value_at(mask, 10.2, 3.0) == KEPT_OUT         # beyond the boundary
    assert _value_at(mask, -0.9, 3.0) == KEPT_OUT         # the border round it is covered too
    assert _value_at(mask, 5.0, 3.0) == KEPT_OUT          # on the bed
    # no-go island: safety keeps 0.55 m off the loop, the mask closes from 0.25 m off it
    assert _value_at(mask, 5.0, 1.80) == KEPT_OUT
    assert _value_at(mask, 5.0, 1.90) == KEPT_OUT
    assert _value_at(mask, 5.0, 1.70) == OPEN
    assert _value_at(mask, 5.0, 1.50) == OPEN              # the safety zone's own edge: 1.45


def test_mask_covers_the_boundary_and_its_border(zones):
    mask = keepout_mask(zones.safety, zones.boundary, KeepoutParams(border=2.0, resolution=0.1))
    x0, y0, _ = mask.origin
    assert x0 <= -2.0 and y0 <= -2.0
    assert x0 + mask.width * mask.resolution >= 12.0 and y0 + mask.height * mask.resolution >= 8.0
    assert set(np.unique(mask.data).tolist()) == {OPEN, KEPT_OUT}


def test_a_larger_margin_opens_more(zones):
    tight = keepout_mask(zones.safety, zones.boundary, KeepoutParams(margin=0.0, resolution=0.05))
    loose = keepout_mask(zones.safety, zones.boundary, KeepoutParams(margin=0.5, resolution=0.05))
    assert (tight.data == OPEN).sum() < (loose.data == OPEN).sum()
    open_area = (tight.data == OPEN).sum() * 0.05 ** 2
    assert open_area == pytest.approx(zones.safety.area, rel=0.02)


@pytest.mark.parametrize("name, value", [("margin", -0.1), ("resolution", 0.0), ("border", "wide")])
def test_bad_parameters_are_rejected_naming_them(name, value):
    with pytest.raises(ValueError, match="~keepout_" + name):
        KeepoutParams.from_params(lambda n, d: value if n == "~keepout_" + name else d)
