"""Builds Rosshaun's URDF from its dimensions (xacro is not in Debian, and one YAML should hold
every length, so the model is generated rather than written by hand).

Frames (REP 105 / REP 120): base_link at the centre of the drive axle, the tree's root (the
interface node publishes odom -> base_link, so base_link must have no parent in the URDF);
base_footprint on the ground below it; left_wheel_link, right_wheel_link (continuous); caster_link; laser_link (the
3sd turret's scan plane); imu_link; bumper_link; srf02_<name> for each front ultrasonic sensor
(x along the sensor's axis, as sensor_msgs/Range expects); cutter_link at the blade disc.
"""
import math
import xml.etree.ElementTree as ET

from .dimensions import SRF02_NAMES, RobotDimensions

ROOT_LINK = "base_link"


def srf02_frame(name: str) -> str:
    """TF frame of the SRF02 sensor that publishes on ``srf02/<name>``."""
    return f"srf02_{name}"


def _fmt(*values) -> str:
    return " ".join(f"{v:.6g}" for v in values)


def _material(parent, name, rgba):
    mat = ET.SubElement(parent, "material", name=name)
    ET.SubElement(mat, "color", rgba=_fmt(*rgba))


def _link(robot, name, geometry=None, origin=(0, 0, 0, 0, 0, 0), material=None, mass=None):
    link = ET.SubElement(robot, "link", name=name)
    if geometry is not None:
        for tag in ("visual", "collision"):
            el = ET.SubElement(link, tag)
            ET.SubElement(el, "origin", xyz=_fmt(*origin[:3]), rpy=_fmt(*origin[3:]))
            geom = ET.SubElement(el, "geometry")
            kind, attrs = geometry
            ET.SubElement(geom, kind, {k: _fmt(*v) if isinstance(v, tuple) else _fmt(v) for k, v in attrs.items()})
            if tag == "visual" and material:
                ET.SubElement(el, "material", name=material)
    if mass is not None:
        inertial = ET.SubElement(link, "inertial")
        ET.SubElement(inertial, "mass", value=_fmt(mass))
        # A coarse diagonal inertia: rviz and robot_state_publisher ignore it; it keeps the model
        # loadable by tools that require one.
        i = mass * 0.01
        ET.SubElement(inertial, "inertia", ixx=_fmt(i), iyy=_fmt(i), izz=_fmt(i), ixy="0", ixz="0", iyz="0")
    return link


def _joint(robot, name, parent, child, xyz, rpy=(0, 0, 0), kind="fixed", axis=None):
    joint = ET.SubElement(robot, "joint", name=name, type=kind)
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_fmt(*xyz), rpy=_fmt(*rpy))
    if axis is not None:
        ET.SubElement(joint, "axis", xyz=_fmt(*axis))
    return joint


def build_urdf(dims: RobotDimensions, name: str = "rosshaun") -> str:
    """Return the robot's URDF as an XML string."""
    d = dims
    axle_z = d.axle_height
    robot = ET.Element("robot", name=name)
    _material(robot, "green", (0.1, 0.55, 0.2, 1.0))
    _material(robot, "black", (0.05, 0.05, 0.05, 1.0))
    _material(robot, "grey", (0.6, 0.6, 0.6, 1.0))
    _material(robot, "orange", (1.0, 0.5, 0.0, 1.0))
    _material(robot, "red", (0.8, 0.1, 0.1, 0.6))

    chassis_z = d.chassis.ground_clearance + d.chassis.height / 2.0 - axle_z
    _link(robot, ROOT_LINK, ("box", {"size": (d.chassis.length, d.chassis.width, d.chassis.height)}),
          origin=(d.chassis.x, 0, chassis_z, 0, 0, 0), material="green", mass=12.0)
    _link(robot, "base_footprint")
    _joint(robot, "base_footprint_joint", ROOT_LINK, "base_footprint", (0, 0, -axle_z))

    for side, sign in (("left", 1.0), ("right", -1.0)):
        link = f"{side}_wheel_link"
        _link(robot, link, ("cylinder", {"radius": d.drive.wheel_radius, "length": d.drive.wheel_width}),
              origin=(0, 0, 0, math.pi / 2, 0, 0), material="black", mass=1.0)
        _joint(robot, f"{side}_wheel_joint", "base_link", link, (0, sign * d.drive.wheel_separation / 2.0, 0),
               kind="continuous", axis=(0, 1, 0))

    _link(robot, "caster_link", ("sphere", {"radius": d.caster.radius}), material="grey", mass=0.2)
    _joint(robot, "caster_joint", "base_link", "caster_link", (d.caster.x, 0, d.caster.radius - axle_z))

    turret_z = d.turret.height_above_ground - axle_z
    _link(robot, "laser_link", ("cylinder", {"radius": d.turret.radius, "length": 0.08}), material="orange", mass=0.5)
    _joint(robot, "laser_joint", "base_link", "laser_link", (d.turret.x, d.turret.y, turret_z))

    _link(robot, "imu_link", ("box", {"size": (0.03, 0.03, 0.01)}), material="grey")
    _joint(robot, "imu_joint", "base_link", "imu_link", (d.imu.x, d.imu.y, d.imu.z))

    _link(robot, "bumper_link", ("box", {"size": (0.02, d.bumper.width, 0.04)}), material="grey")
    _joint(robot, "bumper_joint", "base_link", "bumper_link", (d.bumper.x, 0, d.bumper.height_above_ground - axle_z))

    srf_z = d.srf02.height_above_ground - axle_z
    for sensor in SRF02_NAMES:
        pose = d.srf02.sensors[sensor]
        frame = srf02_frame(sensor)
        _link(robot, frame)
        _joint(robot, f"{frame}_joint", "base_link", frame, (pose.x, pose.y, srf_z), rpy=(0, 0, pose.yaw))

    _link(robot, "cutter_link", ("cylinder", {"radius": d.cutter.diameter / 2.0, "length": 0.005}), material="red")
    _joint(robot, "cutter_joint", "base_link", "cutter_link",
           (d.cutter.x, d.cutter.y, d.cutter.height_above_ground - axle_z))

    ET.indent(robot)
    return '<?xml version="1.0"?>\n' + ET.tostring(robot, encoding="unicode") + "\n"
