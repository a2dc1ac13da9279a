"""Frame bookkeeping for the slam_gmapping node, free of ROS: the laser's planar pose from a 3D
transform, and the account of scans that could not be used."""
import math
from collections import Counter
from dataclasses import dataclass

OK, WARN, ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels


@dataclass(frozen=True)
class LaserMount:
    x: float
    y: float
    yaw: float
    upside_down: bool

    def beam_angles(self, angle_min, angle_increment):
        """(angle_min, angle_increment) of the beams in an upright laser frame: an upside-down
        laser sweeps the other way."""
        if self.upside_down:
            return -angle_min, -angle_increment
        return angle_min, angle_increment

    @property
    def pose(self):
        return (self.x, self.y, self.yaw)


class LaserMountError(ValueError):
    """The laser's scan plane is not horizontal in the base frame."""


def laser_mount(translation, quaternion, tilt_tolerance=0.1) -> LaserMount:
    """The laser's planar mount from base->laser (translation (x, y, z), quaternion (x, y, z, w)).
    Rejects a scan plane tilted more than ``tilt_tolerance`` rad from horizontal."""
    qx, qy, qz, qw = quaternion
    # from the rotation matrix: the laser x axis (xx, xy) and the z component of its z axis
    xx, xy = 1 - 2 * (qy * qy + qz * qz), 2 * (qx * qy + qz * qw)
    zz = 1 - 2 * (qx * qx + qy * qy)  # z component of the laser z axis
    tilt = math.acos(max(-1.0, min(1.0, abs(zz))))
    if tilt > tilt_tolerance:
        raise LaserMountError(f"the laser's scan plane is tilted {tilt:.3f} rad from the base frame's x-y plane")
    return LaserMount(float(translation[0]), float(translation[1]), math.atan2(xy, xx), zz < 0)


class ScanAccount:
    """Counts scans received, processed and dropped, with the reason of each drop, for the
    node's diagnostics: a dropped scan is never silent."""

    def __init__(self):
        self.received = 0
        self.processed = 0
        self.dropped = Counter()
        self.last_drop = None

    def receive(self):
        self.received += 1

    def process(self):
        self.processed += 1

    def drop(self, reason, detail):
        """``reason`` a short key (e.g. 'no odom -> base_link transform'), ``detail`` the error."""
        self.dropped[reason] += 1
        self.last_drop = f"{reason}: {detail}"

    def status(self):
        """(level, message, [(key, value)]) for a DiagnosticStatus."""
        total = sum(self.dropped.values())
        values = [("scans received", str(self.received)), ("scans processed", str(self.processed)),
                  ("scans dropped", str(total))]
        values += [(f"dropped: {reason}", str(n)) for reason, n in sorted(self.dropped.items())]
        if total == 0:
            return OK, f"{self.received} scans received, none dropped", values
        return WARN, f"{total} of {self.received} scans dropped; last: {self.last_drop}", values
