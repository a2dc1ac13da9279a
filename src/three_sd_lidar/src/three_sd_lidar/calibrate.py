"""Command line: fit the Sharp equation to a measured table and print coefficients and residuals.

    rosrun three_sd_lidar calibrate_sharp [TABLE]

TABLE has one ``distance_cm voltage`` pair per line (commas or whitespace; ``#`` comments).
Without it the thesis's table 4.6(a) is fitted. The printed ``slope`` and ``offset`` go into the
firmware's SHARP_SLOPE / SHARP_OFFSET and the emulated Nano's parameters.
"""
import argparse
import sys
from typing import List, Sequence, Tuple

from three_sd_lidar.sharp import THESIS_TABLE, fit, thesis_two_point_fit


def read_table(path: str) -> List[Tuple[float, float]]:
    rows = []
    with open(path) as f:
        for number, line in enumerate(f, 1):
            text = line.split("#", 1)[0].replace(",", " ").split()
            if not text:
                continue
            try:
                distance, voltage = (float(x) for x in text)
            except ValueError:
                raise ValueError(f"{path}:{number}: expected 'distance_cm voltage', got {line.strip()!r}")
            rows.append((distance, voltage))
    return rows


def report(table: Sequence[Tuple[float, float]]) -> str:
    calibration = fit(table)
    eq = calibration.equation
    lines = [f"V = {eq.slope:.6f} / L + {eq.offset:.6f}   (L in cm; L = slope / (V - offset))",
             f"slope  {eq.slope:.6f}", f"offset {eq.offset:.6f}",
             "distance_cm  voltage  fitted_v  residual_v  distance_error_cm"]
    fitted = eq.voltage(calibration.distances_cm)
    for d, v, f_v, r, e in zip(calibration.distances_cm, calibration.voltages, fitted,
                               calibration.residuals_v, calibration.distance_errors_cm):
        lines.append(f"{d:11.1f}  {v:7.4f}  {f_v:8.4f}  {r:+10.5f}  {e:+17.2f}")
    rms = float((calibration.residuals_v ** 2).mean() ** 0.5)
    lines.append(f"rms residual {rms:.5f} V, max |distance error| "
                 f"{abs(calibration.distance_errors_cm).max():.2f} cm")
    two = thesis_two_point_fit()
    lines.append(f"(thesis two-point fit: slope {two.slope:.6f}, offset {two.offset:.6f})")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("table", nargs="?", help="file of 'distance_cm voltage' rows")
    args = parser.parse_args(argv)
    try:
        table = read_table(args.table) if args.table else THESIS_TABLE
        print(report(table))
    except (OSError, ValueError) as error:
        print(f"calibrate_sharp: {error}", file=sys.stderr)
        return 2
    return 0
