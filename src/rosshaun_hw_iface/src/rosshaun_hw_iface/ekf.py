"""Odometry fusion, ROS-free: an EKF replacing robot_pose_ekf that fuses the wheel odometry with the
Razor IMU's gyro yaw rate (and, gated, its on-board yaw).

State ``[x, y, yaw, v, w, b, c, k]``: the pose in the odom frame, the body twist, the gyro's z bias,
the offset of the IMU's own yaw from the heading and the wheel odometry's yaw-rate scale error.
Measurements:

* wheel odometry twist ``(v, w (1 + k))``, its yaw rate gated against a gyro-backed filter. Stepper odometry is good on straights and poor in turns
  (the tyres scrub). Scrub is a scale error, not white noise: the wheels over-report every turn on
  the same ground by about the same share, so ``k`` is a slowly wandering state that the gyro
  teaches in turns, and the yaw-rate noise on top grows with the turn rate. Modelled as white
  noise alone, the scrub leaked into the heading: the yaw rate forgets fast between samples
  (``angular_accel_noise``), so each odometry sample pulled it most of the way to the wheels'
  over-count (the odom_fusion rostest's 360 deg turn came out 1.7-5.0 deg long, 0.0-1.3 with
  ``k``). While the steppers stand still
  the robot does too: then both are measured as zero with a tight noise, which is what makes the
  gyro bias observable.
* gyro ``z = w + b``.
* optionally the IMU's own (DCM) yaw ``z = yaw + c``. Its error is not white: it drifts with the
  gyro bias and, on the thesis's Razor, jumped whenever the motors were powered. So the offset
  ``c`` is a state that integrates the gyro bias (the board's DCM fuses the same gyro) and is
  pulled back by its magnetometer with ``imu_yaw_tau``, and every gyro and IMU-yaw measurement passes an innovation
  gate (Mahalanobis distance): a jump is rejected and counted instead of turning the heading.
  When the IMU yaw stays off for ``imu_yaw_reanchor`` samples in a row, the jump was real in the
  IMU's output: ``c`` takes it over and the heading stays where it was.

    >>> ekf = OdomEkf(EkfParams.from_params(lambda name, default: default))
    >>> ekf.update_odometry(0.2, 0.0, 0.0); ekf.predict(1.0); round(ekf.x, 3)
    0.2
"""
import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

X, Y, YAW, V, W, B, C, K = range(8)
N = 8

# name, default, meaning: the one place for odom_fusion's parameters (robot_pose_ekf names kept).
PARAMETERS = (
    ("output_frame", "odom", "frame of the fused pose (robot_pose_ekf: output_frame)"),
    ("base_footprint_frame", "base_link", "robot frame the fused pose is of"),
    ("freq", 30.0, "output rate [Hz]"),
    ("sensor_timeout", 1.0, "a sensor silent for longer is left out [s]"),
    ("delay", 0.15, "measurements are fused in stamp order this long after their stamp [s]"),
    ("odom_used", True, "fuse the wheel odometry"),
    ("imu_used", True, "fuse the IMU gyro yaw rate"),
    ("imu_orientation_used", False, "also fuse the IMU's own yaw, innovation-gated (sensitive to IMU stamp latency)"),
    ("publish_tf", False, "broadcast output_frame -> base_footprint_frame (then disable the interface node's TF)"),
    ("accel_noise", 0.5, "process noise: linear acceleration [m/s^2 / sqrt(Hz)]"),
    ("angular_accel_noise", 1.5, "process noise: angular acceleration [rad/s^2 / sqrt(Hz)]"),
    ("gyro_bias_walk", 0.0005, "process noise: gyro bias random walk [rad/s / sqrt(s)]"),
    ("gyro_bias_initial_std", 0.01, "prior std of the gyro bias [rad/s]"),
    ("odom_v_noise", 0.02, "odometry speed noise [m/s] plus odom_v_noise_per_speed * |v|"),
    ("odom_v_noise_per_speed", 0.05, "odometry speed noise per m/s of speed"),
    ("odom_w_noise", 0.01, "odometry yaw rate noise on straights [rad/s]"),
    ("odom_w_noise_per_rate", 0.1, "odometry yaw rate noise per rad/s of turning (tyre scrub)"),
    ("odom_w_scale_initial_std", 0.1, "prior std of the odometry's yaw-rate scale error (tyre scrub)"),
    ("odom_w_scale_walk", 0.01, "random walk of the odometry's yaw-rate scale error [1 / sqrt(s)]"),
    ("standstill_noise", 0.0005, "noise of the zero twist while the steppers stand still"),
    ("gyro_noise", 0.005, "gyro yaw rate noise [rad/s]"),
    ("imu_yaw_noise", 0.03, "white noise of the IMU's own yaw [rad]"),
    ("imu_yaw_drift", 0.002, "random walk of the IMU yaw's offset from the heading [rad / sqrt(s)]"),
    ("imu_yaw_tau", 60.0, "time constant with which the IMU's magnetometer pulls its yaw offset back [s]"),
    ("imu_yaw_reanchor", 25, "IMU yaw samples rejected in a row after which its offset is re-anchored"),
    ("odom_w_reanchor", 5, "wheel yaw rates rejected in a row (against a gyro accepted within sensor_timeout) after which the wheels are believed again"),
    ("gate", 16.0, "innovation gate: squared Mahalanobis distance above which a measurement is rejected"),
)


class ParameterError(ValueError):
    """An odom_fusion parameter is out of range (the parameter is named)."""


@dataclass(frozen=True)
class EkfParams:
    output_frame: str
    base_footprint_frame: str
    freq: float
    sensor_timeout: float
    delay: float
    odom_used: bool
    imu_used: bool
    imu_orientation_used: bool
    publish_tf: bool
    accel_noise: float
    angular_accel_noise: float
    gyro_bias_walk: float
    gyro_bias_initial_std: float
    odom_v_noise: float
    odom_v_noise_per_speed: float
    odom_w_noise: float
    odom_w_noise_per_rate: float
    odom_w_scale_initial_std: float
    odom_w_scale_walk: float
    standstill_noise: float
    gyro_noise: float
    imu_yaw_noise: float
    imu_yaw_drift: float
    imu_yaw_tau: float
    imu_yaw_reanchor: float
    odom_w_reanchor: float
    gate: float

    @classmethod
    def from_params(cls, get: Callable) -> "EkfParams":
        values = {}
        for name, default, _ in PARAMETERS:
            value = get(name, default)
            if isinstance(default, bool):
                if not isinstance(value, bool):
                    raise ParameterError(f"~{name}: must be true or false, got {value!r}")
            elif isinstance(default, str):
                if not isinstance(value, str) or not value:
                    raise ParameterError(f"~{name}: must be a frame name, got {value!r}")
            else:
                if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
                        or value <= 0:
                    raise ParameterError(f"~{name}: must be a number > 0, got {value!r}")
                value = float(value)
            values[name] = value
        return cls(**values)


def wrap(angle: float) -> float:
    return math.atan2(math.sin(angle), math.cos(angle))


class OdomEkf:
    """Times in seconds; call the update methods in time order (each predicts up to its stamp)."""

    def __init__(self, params: EkfParams):
        self.params = params
        self.state = np.zeros(N)
        self.cov = np.diag([1e-6, 1e-6, 1e-6, 0.01, 0.01, params.gyro_bias_initial_std ** 2, 1e-6,
                            params.odom_w_scale_initial_std ** 2])
        self._imu_yaw_misses = 0
        self._odom_w_misses = 0
        self._gyro_time = None      # when a gyro sample was last accepted
        self.time = None
        self._imu_yaw_offset = None
        self.rejected = {"odometry": 0, "gyro": 0, "imu_yaw": 0}
        self.accepted = {"odometry": 0, "odometry_speed": 0, "gyro": 0, "imu_yaw": 0}
        self.reanchored = 0

    @property
    def x(self) -> float:
        return float(self.state[X])

    @property
    def y(self) -> float:
        return float(self.state[Y])

    @property
    def yaw(self) -> float:
        return float(self.state[YAW])

    def predict(self, t: float) -> None:
        if self.time is None:
            self.time = t
            return
        dt = t - self.time
        if dt <= 0.0:
            return
        self.time = t
        p = self.params
        s = self.state
        c, sn = math.cos(s[YAW]), math.sin(s[YAW])
        s[X] += s[V] * c * dt
        s[Y] += s[V] * sn * dt
        s[YAW] = wrap(s[YAW] + s[W] * dt)
        # The IMU's DCM integrates the same biased gyro; its magnetometer pulls the offset back.
        s[C] += (s[B] - s[C] / p.imu_yaw_tau) * dt
        F = np.eye(N)
        F[X, YAW] = -s[V] * sn * dt
        F[X, V] = c * dt
        F[Y, YAW] = s[V] * c * dt
        F[Y, V] = sn * dt
        F[YAW, W] = dt
        F[C, B] = dt
        F[C, C] = 1.0 - dt / p.imu_yaw_tau
        Q = np.zeros((N, N))
        # Constant-velocity model driven by white acceleration noise.
        for i, j, q in ((V, X, p.accel_noise ** 2), (W, YAW, p.angular_accel_noise ** 2)):
            Q[i, i] += q * dt
            Q[j, j] += q * dt ** 3 / 3.0
            Q[i, j] = Q[j, i] = q * dt ** 2 / 2.0
        Q[B, B] = p.gyro_bias_walk ** 2 * dt
        Q[C, C] = p.imu_yaw_drift ** 2 * dt
        Q[K, K] = p.odom_w_scale_walk ** 2 * dt
        self.cov = F @ self.cov @ F.T + Q

    def _update(self, kind: str, z, H, R, innovation=None, gated=True) -> bool:
        H = np.atleast_2d(np.asarray(H, dtype=float))
        R = np.atleast_2d(np.asarray(R, dtype=float))
        y = np.atleast_1d(np.asarray(z, dtype=float) - H @ self.state if innovation is None else innovation)
        S = H @ self.cov @ H.T + R
        S_inv = np.linalg.inv(S)
        if gated and float(y @ S_inv @ y) > self.params.gate * len(y):
            self.rejected[kind] += 1
            return False
        K = self.cov @ H.T @ S_inv
        self.state = self.state + K @ y
        self.state[YAW] = wrap(self.state[YAW])
        I_KH = np.eye(N) - K @ H
        self.cov = I_KH @ self.cov @ I_KH.T + K @ R @ K.T  # Joseph form keeps it symmetric positive
        self.accepted[kind] += 1
        return True

    def update_odometry(self, v: float, w: float, t: float) -> bool:
        """Wheel odometry twist [m/s], [rad/s], its yaw rate ``(1 + k) w``. The speed is never
        gated: it is the reference the others are checked against. The yaw rate is gated against
        the filter's, but only while the gyro backs that (a gyro sample accepted within
        ``sensor_timeout``) and for at most ``odom_w_reanchor`` samples in a row, so a lone spike
        (the Mega's step counts stamped across a clock step, a burst of counts) is rejected and
        counted while the wheels cannot be locked out for good. Returns whether the yaw rate was
        used."""
        self.predict(t)
        p = self.params
        if v == 0.0 and w == 0.0:
            sv = sw = p.standstill_noise
        else:
            sv = p.odom_v_noise + p.odom_v_noise_per_speed * abs(v)
            sw = p.odom_w_noise + p.odom_w_noise_per_rate * abs(w)
        s = self.state
        H = np.zeros((2, N))
        H[0, V] = 1.0
        H[1, W] = 1.0 + s[K]
        H[1, K] = s[W]
        innovation = [v - s[V], w - (1.0 + s[K]) * s[W]]
        gyro_backed = self._gyro_time is not None and t - self._gyro_time <= p.sensor_timeout
        if gyro_backed and self._odom_w_misses < p.odom_w_reanchor:
            S = float(H[1] @ self.cov @ H[1] + sw ** 2)
            if innovation[1] ** 2 / S > p.gate:
                self._odom_w_misses += 1
                self.rejected["odometry"] += 1
                self._update("odometry_speed", None, H[:1], [[sv ** 2]], innovation=innovation[:1], gated=False)
                return False
        self._odom_w_misses = 0
        return self._update("odometry", None, H, np.diag([sv ** 2, sw ** 2]), innovation=innovation, gated=False)

    def update_gyro(self, rate: float, t: float) -> bool:
        """Gyro yaw rate in base_link's z [rad/s]."""
        self.predict(t)
        H = np.zeros(N)
        H[W] = 1.0
        H[B] = 1.0
        if self._update("gyro", [rate], H, [[self.params.gyro_noise ** 2]]):
            self._gyro_time = t
            return True
        return False

    def update_imu_yaw(self, yaw: float, t: float) -> bool:
        """The IMU's own yaw [rad] (about north); its first sample aligns it with the odom frame."""
        self.predict(t)
        if self._imu_yaw_offset is None:
            self._imu_yaw_offset = wrap(yaw - self.state[YAW])
            return False
        H = np.zeros(N)
        H[YAW] = 1.0
        H[C] = 1.0
        innovation = wrap(yaw - self._imu_yaw_offset - self.state[YAW] - self.state[C])
        if self._update("imu_yaw", None, H, [[self.params.imu_yaw_noise ** 2]], innovation=[innovation]):
            self._imu_yaw_misses = 0
            return True
        self._imu_yaw_misses += 1
        if self._imu_yaw_misses >= self.params.imu_yaw_reanchor:
            # The IMU's output really jumped: its offset takes the jump, the heading does not.
            self.state[C] = wrap(self.state[C] + innovation)
            self.cov[C, :] = 0.0
            self.cov[:, C] = 0.0
            self.cov[C, C] = self.params.imu_yaw_noise ** 2
            self._imu_yaw_misses = 0
            self.reanchored += 1
        return False

    def pose_covariance(self):
        """Row-major 6x6 covariance of (x, y, z, roll, pitch, yaw) for PoseWithCovariance."""
        out = np.zeros((6, 6))
        idx = [X, Y, YAW]
        at = [0, 1, 5]
        for i, a in zip(idx, at):
            for j, b in zip(idx, at):
                out[a, b] = self.cov[i, j]
        out[2, 2] = out[3, 3] = out[4, 4] = 1e6  # not estimated (planar robot)
        return tuple(out.ravel())
