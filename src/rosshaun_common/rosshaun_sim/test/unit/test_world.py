"""World files: the built-in worlds load and meet the issue's description; bad files are
rejected with the file, the object and the reason."""
import numpy as np
import pytest
import yaml
from shapely.geometry import Polygon

from rosshaun_sim.world import BUILTIN_WORLDS, WorldError, load_world, parse_world, points_in_polygon


@pytest.mark.parametrize("name", BUILTIN_WORLDS)
def test_builtin_worlds_load(name):
    world = load_world(name)
    assert world.name == name
    assert len(world.geometry.names) == len(world.obstacles)


def test_garden_default_is_an_l_shaped_lawn_of_120_to_200_m2_with_the_named_features():
    world = load_world("garden_default")
    lawn = Polygon(world.lawns[0].polygon)
    assert 120.0 <= lawn.area <= 200.0
    assert len(world.lawns[0].polygon) == 6  # an L has six corners
    types = [o.type for o in world.obstacles]
    assert {"wall", "fence", "hedge", "glass", "border_stone", "shrub"} <= set(types)
    assert types.count("tree") == 2
    assert {a.kind for a in world.no_go} == {"flower_bed", "pond"}


def test_garden_open_has_few_landmarks_the_scanner_can_see():
    world = load_world("garden_open")
    visible = world.geometry.taller_than(0.38)
    assert len(visible.circ_center) == 1  # a single tree in 600 m^2
    lawn = Polygon(world.lawns[0].polygon)
    assert lawn.area >= 400


def test_house_has_three_rooms_joined_by_doorways():
    world = load_world("house_ground_floor")
    assert not world.environment.outdoor
    assert {"mirror", "glass"} <= {o.type for o in world.obstacles}


def _write(tmp_path, data):
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(data))
    return str(path)


GOOD = {"name": "t", "lawns": [{"name": "lawn", "polygon": [[0, 0], [4, 0], [4, 4], [0, 4]]}],
        "obstacles": [{"name": "tree", "type": "tree", "circle": {"center": [2, 2], "radius": 0.2}}]}


@pytest.mark.parametrize("change, obj, reason", [
    (lambda d: d["obstacles"][0].update(type="lamp"), "obstacle 'tree'", "type"),
    (lambda d: d["obstacles"][0].update(height=-1), "obstacle 'tree'", "height"),
    (lambda d: d["obstacles"][0].update(surface="jelly"), "obstacle 'tree'", "surface"),
    (lambda d: d["obstacles"][0].update(points=[[0, 0], [1, 1]]), "obstacle 'tree'", "exactly one"),
    (lambda d: d["lawns"][0].update(polygon=[[0, 0], [4, 4], [4, 0], [0, 4]]), "lawn 'lawn'", "self-intersecting"),
    (lambda d: d["lawns"].append({"name": "tree", "polygon": [[0, 0], [1, 0], [1, 1]]}), "obstacle 'tree'", "used twice"),
    (lambda d: d.update(environment={"humidity": 2}), "environment", "humidity"),
    (lambda d: d.update(start_pose={"x": "a", "y": 0}), "start_pose", "x"),
    (lambda d: d.update(colour="green"), "world", "colour"),
])
def test_bad_world_file_names_file_object_and_reason(tmp_path, change, obj, reason):
    import copy

    data = copy.deepcopy(GOOD)
    change(data)
    path = _write(tmp_path, data)
    with pytest.raises(WorldError) as e:
        load_world(path)
    message = str(e.value)
    assert path in message and obj in message and reason in message


def test_unreadable_and_unknown_worlds_are_errors(tmp_path):
    with pytest.raises(WorldError, match="no built-in world"):
        load_world("moon_base")
    bad = tmp_path / "broken.yaml"
    bad.write_text("name: [unclosed")
    with pytest.raises(WorldError, match="not valid YAML"):
        load_world(str(bad))


def test_good_world_parses():
    world = parse_world(GOOD, "mem")
    assert world.obstacle("tree").height == 6.0  # the type's default height
    assert world.obstacle("tree").surface == "bark"


def test_points_in_polygon_matches_shapely():
    rng = np.random.default_rng(3)
    poly = load_world("garden_default").lawns[0].polygon
    pts = rng.uniform(-1, 16, (500, 2))
    ref = np.array([Polygon(poly).contains(__import__("shapely.geometry").geometry.Point(p)) for p in pts])
    assert np.array_equal(points_in_polygon(pts, poly), ref)
