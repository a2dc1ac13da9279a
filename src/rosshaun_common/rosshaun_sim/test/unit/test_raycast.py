"""Ray casts against analytic distances."""
import math

import numpy as np

from rosshaun_sim.raycast import NO_HIT, cast_rays
from rosshaun_sim.world import SURFACE_INDEX, parse_world

WORLD = parse_world({"name": "t", "obstacles": [
    {"name": "wall", "type": "wall", "points": [[5, -10], [5, 10]]},
    {"name": "post", "type": "tree", "circle": {"center": [0, 3], "radius": 0.5}},
    {"name": "stone", "type": "border_stone", "points": [[-2, -10], [-2, 10]], "height": 0.1},
    {"name": "pane", "type": "glass", "points": [[-10, -4], [10, -4]]},
]}, "mem")


def test_perpendicular_and_oblique_distances_to_a_wall():
    angles = np.array([0.0, math.radians(30), math.radians(-35)])
    hits = cast_rays(WORLD.geometry, (0.0, 0.0), angles, 20.0, 0.38)
    assert np.allclose(hits.ranges, 5.0 / np.cos(angles))
    assert np.allclose(hits.incidence, np.abs(angles))
    assert np.all(hits.surface == SURFACE_INDEX["plaster"])


def test_circle_distance_and_normal():
    hits = cast_rays(WORLD.geometry, (0.0, 0.0), [math.pi / 2], 20.0, 0.38)
    assert math.isclose(hits.ranges[0], 2.5)
    assert math.isclose(hits.incidence[0], 0.0, abs_tol=1e-9)
    assert WORLD.geometry.names[hits.obstacle[0]] == "post"
    # a tangent-ish ray: offset 0.3 from the centre line, distance 3 - sqrt(0.5^2 - 0.3^2)
    hits = cast_rays(WORLD.geometry, (0.3, 0.0), [math.pi / 2], 20.0, 0.38)
    assert math.isclose(hits.ranges[0], 3.0 - 0.4)
    assert math.isclose(hits.incidence[0], math.asin(0.3 / 0.5))


def test_low_obstacles_are_below_the_beam_and_max_range_cuts():
    hits = cast_rays(WORLD.geometry, (0.0, 0.0), [math.pi], 20.0, 0.38)
    assert hits.surface[0] == NO_HIT and math.isinf(hits.ranges[0])
    hits = cast_rays(WORLD.geometry, (0.0, 0.0), [math.pi], 20.0, 0.05)
    assert math.isclose(hits.ranges[0], 2.0)
    hits = cast_rays(WORLD.geometry, (0.0, 0.0), [0.0], 4.0, 0.38)
    assert hits.surface[0] == NO_HIT


def test_transparent_surfaces_are_skipped_on_request_and_origins_per_ray():
    down = [-math.pi / 2]
    assert math.isclose(cast_rays(WORLD.geometry, (0, 0), down, 20, 0.38).ranges[0], 4.0)
    assert math.isinf(cast_rays(WORLD.geometry, (0, 0), down, 20, 0.38,
                                skip_surfaces=[SURFACE_INDEX["glass"]]).ranges[0])
    hits = cast_rays(WORLD.geometry, np.array([[0.0, 0.0], [4.0, 0.0]]), np.array([0.0, 0.0]), 20, 0.38)
    assert np.allclose(hits.ranges, [5.0, 1.0])


def _reference_range(origin, angle):
    """Scalar ray cast, one obstacle at a time, solved with numpy.linalg (independent code)."""
    o = np.asarray(origin, dtype=float)
    d = np.array([math.cos(angle), math.sin(angle)])
    best = math.inf
    for a, b in (((5, -10), (5, 10)), ((-10, -4), (10, -4))):
        a, b = np.array(a, float), np.array(b, float)
        m = np.column_stack([d, a - b])
        if abs(np.linalg.det(m)) < 1e-12:
            continue
        t, u = np.linalg.solve(m, a - o)
        if t >= 0 and 0 <= u <= 1:
            best = min(best, t)
    f = o - np.array([0.0, 3.0])
    disc = (f @ d) ** 2 - (f @ f - 0.25)
    if disc >= 0:
        t = -(f @ d) - math.sqrt(disc)
        if t >= 0:
            best = min(best, t)
    return best


def test_random_rays_against_a_scalar_reference():
    rng = np.random.default_rng(7)
    angles = rng.uniform(-math.pi, math.pi, 300)
    hits = cast_rays(WORLD.geometry, (1.0, 0.5), angles, 30.0, 0.38)
    ref = np.array([_reference_range((1.0, 0.5), a) for a in angles])
    ref[ref > 30.0] = math.inf
    assert np.array_equal(np.isinf(hits.ranges), np.isinf(ref))
    finite = np.isfinite(ref)
    assert np.allclose(hits.ranges[finite], ref[finite], atol=1e-9)


def test_compiled_and_numpy_casts_agree():
    from rosshaun_sim.raycast import cast_rays_numpy
    from rosshaun_sim.world import load_world

    world = load_world("garden_default")
    rng = np.random.default_rng(11)
    origins = rng.uniform(0, 12, (400, 2))
    angles = rng.uniform(-math.pi, math.pi, 400)
    for height, skip in ((0.38, ()), (0.05, ()), (0.38, (SURFACE_INDEX["glass"],))):
        a = cast_rays(world.geometry, origins, angles, 8.0, height, skip_surfaces=skip)
        b = cast_rays_numpy(world.geometry, origins, angles, 8.0, height, skip_surfaces=skip)
        for x, y in zip(a, b):
            assert np.allclose(x, y, equal_nan=True)
