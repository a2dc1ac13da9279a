"""The generated URDF parses, forms one tree rooted at base_link (odom -> base_link comes from
the interface node), and puts every frame where
robot.yaml says."""
import math
import xml.etree.ElementTree as ET

import pytest
import yaml

from rosshaun_description.dimensions import SRF02_NAMES, DimensionsError, default_path, load_dimensions, parse_dimensions
from rosshaun_description.urdf import build_urdf, srf02_frame

DIMS = load_dimensions()


@pytest.fixture(scope="module")
def urdf():
    return ET.fromstring(build_urdf(DIMS))


def _joints(root):
    out = {}
    for j in root.findall("joint"):
        origin = j.find("origin")
        xyz = [float(v) for v in origin.get("xyz").split()]
        rpy = [float(v) for v in origin.get("rpy").split()]
        out[j.find("child").get("link")] = (j.find("parent").get("link"), j.get("type"), xyz, rpy)
    return out


def _position_in_footprint(joints, link):
    """Translation of ``link`` in base_footprint; valid because only leaf frames (srf02) are rotated."""
    x = y = z = 0.0
    while link != "base_link":
        parent, _, xyz, rpy = joints[link]
        x, y, z = x + xyz[0], y + xyz[1], z + xyz[2]
        link = parent
    footprint = joints["base_footprint"][2]
    return x - footprint[0], y - footprint[1], z - footprint[2]


def test_tree_has_all_frames_and_one_root(urdf):
    links = {l.get("name") for l in urdf.findall("link")}
    expected = {"base_footprint", "base_link", "left_wheel_link", "right_wheel_link", "caster_link", "laser_link",
                "imu_link", "bumper_link", "cutter_link"} | {srf02_frame(n) for n in SRF02_NAMES}
    assert expected == links
    joints = _joints(urdf)
    assert set(joints) == links - {"base_link"}, "every link but the root has exactly one parent"
    for link in links:  # every chain ends at the root, no cycles
        seen = set()
        while link != "base_link":
            assert link not in seen
            seen.add(link)
            link = joints[link][0]


def test_base_link_is_at_axle_height(urdf):
    parent, kind, xyz, _ = _joints(urdf)["base_footprint"]
    assert (parent, kind) == ("base_link", "fixed")
    assert xyz == pytest.approx([0, 0, -DIMS.drive.wheel_radius])


def test_wheels_match_separation_and_radius(urdf):
    joints = _joints(urdf)
    for side, sign in (("left", 1), ("right", -1)):
        parent, kind, xyz, _ = joints[f"{side}_wheel_link"]
        assert (parent, kind) == ("base_link", "continuous")
        assert xyz == pytest.approx([0, sign * DIMS.drive.wheel_separation / 2, 0])
    wheel = urdf.find("link[@name='left_wheel_link']/visual/geometry/cylinder")
    assert float(wheel.get("radius")) == pytest.approx(DIMS.drive.wheel_radius)


def test_laser_link_at_turret_height_and_offset(urdf):
    x, y, z = _position_in_footprint(_joints(urdf), "laser_link")
    assert (x, y, z) == pytest.approx((DIMS.turret.x, DIMS.turret.y, DIMS.turret.height_above_ground), abs=1e-6)


def test_srf02_frames_point_along_their_axes(urdf):
    joints = _joints(urdf)
    for name in SRF02_NAMES:
        _, _, xyz, rpy = joints[srf02_frame(name)]
        pose = DIMS.srf02.sensors[name]
        assert xyz[:2] == pytest.approx([pose.x, pose.y])
        assert rpy[2] == pytest.approx(pose.yaw, abs=1e-5)
    left, right = joints[srf02_frame("left_front")][2], joints[srf02_frame("right_front")][2]
    assert left[1] > 0 > right[1], "REP 103: y points left"


def test_cutter_and_bumper(urdf):
    joints = _joints(urdf)
    x, _, z = _position_in_footprint(joints, "cutter_link")
    assert (x, z) == pytest.approx((DIMS.cutter.x, DIMS.cutter.height_above_ground), abs=1e-6)
    disc = urdf.find("link[@name='cutter_link']/visual/geometry/cylinder")
    assert 2 * float(disc.get("radius")) == pytest.approx(DIMS.cutter.diameter)
    _, _, bz = _position_in_footprint(joints, "bumper_link")
    assert bz == pytest.approx(DIMS.bumper.height_above_ground, abs=1e-6)


def test_steps_per_revolution_follows_thesis_equation():
    d = DIMS.drive
    assert d.steps_per_wheel_rev == d.motor_steps_per_rev * d.microsteps * d.gear_ratio
    assert d.metres_per_step == pytest.approx(2 * math.pi * d.wheel_radius / d.steps_per_wheel_rev)


def _raw():
    with open(default_path()) as f:
        return yaml.safe_load(f)


@pytest.mark.parametrize("mutate, message", [
    (lambda d: d["drive"].update(wheel_radius=-0.1), "drive.wheel_radius: must be > 0"),
    (lambda d: d["drive"].pop("wheel_separation"), "drive.wheel_separation: missing"),
    (lambda d: d["cutter"].update(diameter="wide"), "cutter.diameter: expected a finite number"),
    (lambda d: d["turret"].update(colour=1), "turret: unknown field(s) colour"),
    (lambda d: d["srf02"]["sensors"].pop("left_front"), "srf02.sensors: expected exactly"),
    (lambda d: d["drive"].update(microsteps=2.5), "drive.microsteps: expected a whole number"),
    (lambda d: d.pop("imu"), "missing section(s) imu"),
])
def test_bad_dimensions_name_file_and_field(mutate, message):
    data = _raw()
    mutate(data)
    with pytest.raises(DimensionsError) as err:
        parse_dimensions(data, "robot.yaml")
    assert str(err.value).startswith("robot.yaml")
    assert message in str(err.value)


def test_unreadable_file_is_named(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("drive: [unclosed")
    with pytest.raises(DimensionsError, match="bad.yaml: not valid YAML"):
        load_dimensions(str(bad))
    with pytest.raises(DimensionsError, match="missing.yaml: cannot read"):
        load_dimensions(str(tmp_path / "missing.yaml"))
