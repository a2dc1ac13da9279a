"""Shapely zones <-> ROS messages (message classes only; no node or roscore needed)."""
import math

from geometry_msgs.msg import Point, Point32, PolygonStamped
from std_msgs.msg import ColorRGBA
from visualization_msgs.msg import Marker

from .geometry import polygons_of


def main_ring(geom):
    """The outer ring of ``geom``'s largest polygon (what fits in one PolygonStamped)."""
    parts = polygons_of(geom)
    if not parts:
        return []
    return list(max(parts, key=lambda p: p.area).exterior.coords)[:-1]


def to_polygon_stamped(geom, frame_id, stamp=None) -> PolygonStamped:
    msg = PolygonStamped()
    msg.header.frame_id = frame_id
    if stamp is not None:
        msg.header.stamp = stamp
    msg.polygon.points = [Point32(float(x), float(y), 0.0) for x, y in main_ring(geom)]
    return msg


def ring_markers(geom, frame_id, ns, colour, width=0.05, stamp=None, start_id=0):
    """One LINE_STRIP per ring (outer rings and holes of every part) of ``geom``."""
    markers = []
    rings = []
    for poly in polygons_of(geom):
        rings.append(list(poly.exterior.coords))
        rings.extend(list(r.coords) for r in poly.interiors)
    for i, ring in enumerate(rings):
        m = Marker()
        m.header.frame_id = frame_id
        if stamp is not None:
            m.header.stamp = stamp
        m.ns, m.id, m.type, m.action = ns, start_id + i, Marker.LINE_STRIP, Marker.ADD
        m.pose.orientation.w = 1.0
        m.scale.x = width
        m.color = ColorRGBA(*colour)
        m.points = [Point(float(x), float(y), 0.0) for x, y in ring]
        markers.append(m)
    return markers


def points_marker(points, frame_id, ns, colour, marker_id=0, size=0.15, stamp=None):
    m = Marker()
    m.header.frame_id = frame_id
    if stamp is not None:
        m.header.stamp = stamp
    m.ns, m.id, m.type, m.action = ns, marker_id, Marker.SPHERE_LIST, Marker.ADD
    m.pose.orientation.w = 1.0
    m.scale.x = m.scale.y = m.scale.z = size
    m.color = ColorRGBA(*colour)
    m.points = [Point(float(x), float(y), 0.0) for x, y in points]
    return m


def _yaw(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def transform_to_pose(transform):
    """(x, y, yaw) of a geometry_msgs/TransformStamped (e.g. map -> base_link)."""
    t = transform.transform.translation
    return t.x, t.y, _yaw(transform.transform.rotation)


def pose_of(pose):
    """(x, y, yaw) of a geometry_msgs/Pose (e.g. one of a nav_msgs/Path's)."""
    return pose.position.x, pose.position.y, _yaw(pose.orientation)


def line_marker(points, frame_id, ns, colour, marker_id=0, width=0.05, stamp=None):
    m = points_marker(points, frame_id, ns, colour, marker_id, width, stamp)
    m.type = Marker.LINE_STRIP
    m.scale.y = m.scale.z = 0.0
    return m


def delete_all_marker(frame_id):
    m = Marker()
    m.header.frame_id = frame_id
    m.action = Marker.DELETEALL
    return m
