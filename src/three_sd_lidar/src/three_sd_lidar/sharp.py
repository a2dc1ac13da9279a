"""The Sharp GP2Y0A710K0F equation (thesis 4.2.2) and its least-squares calibration.

The sensor's output voltage is close to linear in the inverse distance, V = m / L + b. The
thesis fitted m and b through two points of its calibration table; :func:`fit` uses all points.
Distances here are in centimetres, as in the thesis's table and firmware.
"""
from dataclasses import dataclass
from typing import Sequence, Tuple

import numpy as np

# Thesis table 4.6(a): reflector distance [cm] -> mean sensor voltage [V] (3.3 V reference).
THESIS_TABLE: Tuple[Tuple[float, float], ...] = (
    (80, 2.94573), (100, 2.64070), (120, 2.38183), (140, 2.18129), (160, 2.03883),
    (180, 1.92894), (200, 1.84637), (220, 1.7778), (240, 1.706532), (260, 1.64771),
    (280, 1.60003), (300, 1.5499), (320, 1.513241))


@dataclass(frozen=True)
class SharpEquation:
    """V = slope / L + offset, inverted as L = slope / (V - offset) (thesis eq. 4.2)."""
    slope: float = 163.99403636     # [V cm]
    offset: float = 1.000759        # [V]
    max_voltage: float = 3.0        # above it the curve folds over: no distance (thesis listing 4.1)

    def distance_cm(self, voltage):
        """Distance [cm] for a voltage [V]; 0 where there is none (above max_voltage, or at or
        below the offset, where the equation has no positive solution)."""
        v = np.asarray(voltage, dtype=float)
        valid = (v <= self.max_voltage) & (v > self.offset)
        out = np.zeros_like(v)
        np.divide(self.slope, v - self.offset, out=out, where=valid)
        return out if out.ndim else float(out)

    def voltage(self, distance_cm):
        """Sensor voltage [V] the equation predicts at a distance [cm]."""
        return self.slope / np.asarray(distance_cm, dtype=float) + self.offset


def thesis_two_point_fit() -> SharpEquation:
    """The thesis's own fit, through (100 cm, 2.64070 V) and (320 cm, 1.513241 V)."""
    (l1, v1), (l2, v2) = (100.0, 2.64070), (320.0, 1.513241)
    slope = (v1 - v2) / (1.0 / l1 - 1.0 / l2)
    return SharpEquation(slope=slope, offset=v1 - slope / l1)


@dataclass(frozen=True)
class Calibration:
    equation: SharpEquation
    distances_cm: np.ndarray
    voltages: np.ndarray

    @property
    def residuals_v(self) -> np.ndarray:
        """Measured minus fitted voltage [V] per table row."""
        return self.voltages - self.equation.voltage(self.distances_cm)

    @property
    def distance_errors_cm(self) -> np.ndarray:
        """Distance the fitted equation gives for each measured voltage, minus the true one [cm]."""
        return self.equation.distance_cm(self.voltages) - self.distances_cm


def fit(table: Sequence[Tuple[float, float]], max_voltage: float = 3.0) -> Calibration:
    """Least-squares fit of V = m / L + b to (distance [cm], voltage [V]) rows."""
    rows = np.asarray(table, dtype=float)
    if rows.ndim != 2 or rows.shape[1] != 2 or len(rows) < 2:
        raise ValueError("a calibration table needs at least two (distance_cm, voltage) rows")
    if np.any(rows[:, 0] <= 0):
        raise ValueError("calibration distances must be positive")
    design = np.column_stack([1.0 / rows[:, 0], np.ones(len(rows))])
    (slope, offset), *_ = np.linalg.lstsq(design, rows[:, 1], rcond=None)
    return Calibration(SharpEquation(float(slope), float(offset), max_voltage), rows[:, 0], rows[:, 1])
