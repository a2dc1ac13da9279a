"""Laser mount geometry and the dropped-scan account of the slam_gmapping node."""
import math

import pytest

from rosshaun_navigation.slam.frames import OK, WARN, LaserMountError, ScanAccount, laser_mount


def _quat_rpy(roll, pitch, yaw):
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def test_upright_and_upside_down_mounts():
    m = laser_mount((0.3, 0.0, 0.38), _quat_rpy(0, 0, 0.2))
    assert (m.x, m.y, m.yaw, m.upside_down) == pytest.approx((0.3, 0.0, 0.2, False))
    assert m.beam_angles(-1.9, 0.01) == (-1.9, 0.01)
    flipped = laser_mount((0.3, 0.0, 0.38), _quat_rpy(math.pi, 0, 0.2))
    assert flipped.upside_down
    # a beam at +a in an upside-down laser points at yaw - a in the base frame
    a_min, inc = flipped.beam_angles(-1.9, 0.01)
    assert (a_min, inc) == (1.9, -0.01)
    with pytest.raises(LaserMountError, match="tilted"):
        laser_mount((0, 0, 0), _quat_rpy(0, 0.5, 0))


def test_dropped_scans_are_counted_and_explained():
    account = ScanAccount()
    account.receive()
    account.process()
    level, message, _ = account.status()
    assert level == OK and "none dropped" in message
    account.receive()
    account.drop("no transform odom -> base_link at the scan's time", "Lookup would require extrapolation")
    level, message, values = account.status()
    assert level == WARN
    assert "1 of 2 scans dropped" in message and "odom -> base_link" in message and "extrapolation" in message
    assert ("dropped: no transform odom -> base_link at the scan's time", "1") in values
