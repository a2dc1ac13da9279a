"""Zone buffers: the requested margin everywhere, whatever the shape and recording direction."""
import math

import numpy as np
import pytest
from shapely.geometry import Point, Polygon

from automow_maps.geometry import ZoneError, clean_polygon, shrink
from automow_maps.zones import (Perimeter, ZoneParams, compute_zones, load_perimeter, parse_perimeter,
                                perimeter_file_from_params, perimeter_path_for_map, save_perimeter)

CONVEX = [(0.0, 0.0), (8.0, 0.0), (9.0, 5.0), (4.0, 8.0), (-1.0, 5.0)]
CONCAVE = [(0.0, 0.0), (10.0, 0.0), (10.0, 8.0), (6.0, 8.0), (6.0, 3.0), (4.0, 3.0), (4.0, 8.0), (0.0, 8.0)]
# A 10 degree spike and a sharp notch: the corners where offsetting corner points goes wrong.
SHARP = [(0.0, 0.0), (12.0, 0.0), (12.0, 1.0), (2.0, 2.8), (12.0, 4.0), (12.0, 6.0), (0.0, 6.0)]
SHAPES = {"convex": CONVEX, "concave": CONCAVE, "sharp": SHARP}


def _densify(ring, step):
    pts = []
    coords = list(ring.coords)
    for (x0, y0), (x1, y1) in zip(coords, coords[1:]):
        n = max(1, int(math.ceil(math.hypot(x1 - x0, y1 - y0) / step)))
        for k in range(n):
            pts.append((x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n))
    return pts


def _assert_margin(outer, inner, margin):
    """Every point of inner's outline lies ``margin`` from outer's outline (within the round
    join's chord sag), and every point of outer at least ``margin`` deep lies in inner."""
    tolerance = 2e-3 * margin + 1e-9
    outline = outer.boundary
    for ring in [inner.exterior, *inner.interiors]:
        for x, y in _densify(ring, 0.05):
            d = outline.distance(Point(x, y))
            assert margin - tolerance <= d <= margin + 1e-6, (x, y, d)
    rng = np.random.default_rng(7)
    minx, miny, maxx, maxy = outer.bounds
    for x, y in zip(rng.uniform(minx, maxx, 3000), rng.uniform(miny, maxy, 3000)):
        p = Point(x, y)
        if outer.contains(p) and outline.distance(p) > margin + tolerance:
            assert inner.contains(p), (x, y)
        if inner.contains(p):
            assert outer.contains(p) and outline.distance(p) >= margin - tolerance


@pytest.mark.parametrize("name", sorted(SHAPES))
@pytest.mark.parametrize("clockwise", [False, True])
@pytest.mark.parametrize("margin", [0.3, 0.8])
def test_shrink_keeps_margin_everywhere(name, clockwise, margin):
    corners = SHAPES[name][::-1] if clockwise else SHAPES[name]
    outer = clean_polygon(corners, name)
    assert outer.exterior.is_ccw
    inner = shrink(outer, margin)
    assert inner.geom_type == "Polygon"
    _assert_margin(outer, inner, margin)


@pytest.mark.parametrize("name", sorted(SHAPES))
def test_recording_direction_does_not_change_zones(name):
    params = ZoneParams(safety_offset=0.4, cut_offset=0.2, no_go_margin=0.1)
    ccw = compute_zones(Perimeter(lawns=[SHAPES[name]]), params)
    cw = compute_zones(Perimeter(lawns=[SHAPES[name][::-1]]), params)
    for a, b in ((ccw.safety, cw.safety), (ccw.cut_area, cw.cut_area), (ccw.boundary, cw.boundary)):
        assert a.symmetric_difference(b).area < 1e-9


def test_zones_keep_offsets_from_no_go_island():
    island = [(4.0, 2.0), (6.0, 2.0), (5.0, 4.5)]
    zones = compute_zones(Perimeter(lawns=[CONVEX], no_go=[island[::-1]]), ZoneParams(0.5, 0.25, 0.2))
    island_poly = Polygon(island)
    assert zones.boundary.intersection(island_poly).area < 1e-9
    assert zones.safety.distance(island_poly) == pytest.approx(0.7, abs=2e-3)
    assert zones.cut_area.distance(island_poly) == pytest.approx(0.45, abs=2e-3)
    assert zones.safety.within(zones.cut_area.buffer(1e-6))


def test_second_lawn_zone_is_added():
    second = [(20.0, 0.0), (24.0, 0.0), (24.0, 3.0), (20.0, 3.0)]
    zones = compute_zones(Perimeter(lawns=[CONVEX, second]), ZoneParams(0.3, 0.3, 0.0))
    assert zones.safety.geom_type == "MultiPolygon"
    assert zones.safety.contains(Point(22.0, 1.5))


def test_self_intersection_is_repaired_with_warning():
    warnings = []
    bowtie = [(0.0, 0.0), (4.0, 4.0), (4.0, 0.0), (0.0, 4.0)]
    poly = clean_polygon(bowtie, "lawns[0]", warn=warnings.append)
    assert poly.is_valid and poly.area == pytest.approx(8.0)
    assert len(warnings) == 1 and "lawns[0]" in warnings[0]


@pytest.mark.parametrize("corners", [[(0, 0), (1, 1)], [(0, 0), (1, 1), (1, 1), (0, 0)],
                                     [(0, 0), (1, 1), (2, 2)]])
def test_degenerate_polygons_are_rejected(corners):
    with pytest.raises(ZoneError, match="lawns\\[0\\]"):
        clean_polygon(corners, "lawns[0]")


def test_offset_larger_than_lawn_is_rejected():
    with pytest.raises(ZoneError, match="safety"):
        compute_zones(Perimeter(lawns=[[(0, 0), (1, 0), (1, 1), (0, 1)]]), ZoneParams(0.6, 0.1))


def test_params_validated_by_name():
    assert ZoneParams.from_params(lambda n, d: d) == ZoneParams()
    with pytest.raises(ValueError, match="field/cut_offset"):
        ZoneParams.from_params(lambda n, d: -1.0 if n == "field/cut_offset" else d)
    got = ZoneParams.from_params(lambda n, d: {"field/safety_offset": 0.5}.get(n, d))
    assert got == ZoneParams(safety_offset=0.5)


def test_perimeter_file_follows_the_map():
    assert perimeter_file_from_params(lambda n, d: {"field/map": "/m/garden.yaml"}.get(n, d)) == \
        "/m/garden_perimeter.yaml"
    assert perimeter_file_from_params(lambda n, d: {"field/perimeter_file": "/p.yaml"}.get(n, d)) == "/p.yaml"


def test_perimeter_round_trip_is_atomic(tmp_path):
    perimeter = Perimeter(lawns=[CONVEX], no_go=[[(1, 1), (2, 1), (2, 2)]])
    path = perimeter_path_for_map(str(tmp_path / "garden.yaml"))
    assert path.endswith("garden_perimeter.yaml")
    save_perimeter(path, perimeter)
    back = load_perimeter(path)
    assert back.lawns == [list(map(tuple, p)) for p in perimeter.to_dict()["lawns"]]
    assert len(back.no_go) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["garden_perimeter.yaml"]


def test_bad_perimeter_file_names_field():
    with pytest.raises(ZoneError, match="lawns\\[0\\]\\[1\\]"):
        parse_perimeter({"lawns": [[[0, 0], [1], [1, 1]]]}, "p.yaml")
    with pytest.raises(ZoneError, match="'lawns'"):
        parse_perimeter({"no_go": []}, "p.yaml")
