#!/usr/bin/env python3
"""Benchmark of the 3sd driver: CPU per sweep, and how much motion compensation straightens scans.

1. cpu_ms_per_sweep: the frames of the emulated Nano in house_ground_floor (robot still) are
   re-encoded to bytes and fed through the decoder and the driver core with its default
   configuration (all filters, motion compensation, partial sectors); process CPU time per
   sweep, best of three passes.
2. deskew_error_ratio: the robot turns in place at 0.5 rad/s; the same frames go to a driver
   with and one without motion compensation (odometry from the issued steps, as the odom TF).
   Each scan's points are placed with the true pose at its stamp; the deviation of a scan is the
   median distance of its points from the true geometry, averaged over the scans after the
   first. The ratio is deviation without / with compensation.

The last line is one JSON object.
"""
import json
import time

import numpy as np

from rosshaun_description.dimensions import load_dimensions
from rosshaun_sim.devices.nano_lidar import scan_world, tall_geometry
from three_sd_lidar.config import DriverConfig
from three_sd_lidar.driver import Driver
from three_sd_lidar.evaluation import distance_to_geometry, scan_points
from three_sd_lidar.protocol import FrameDecoder, encode_frame

WORLD = "house_ground_floor"


def cpu_per_sweep():
    run = scan_world(WORLD, 12.5)
    stream = [(encode_frame(frame), t) for frame, t in run.frames]
    best = None
    for _ in range(3):
        decoder, driver = FrameDecoder(), Driver(DriverConfig.defaults())
        start = time.process_time()
        for data, t in stream:
            for frame in decoder.feed(data):
                driver.add_frame(frame, t, run.odom_poses)
        spent = time.process_time() - start
        best = spent if best is None else min(best, spent)
    return 1000.0 * best / driver.stats.sweeps, driver.stats.sweeps


def deskew(omega=0.5, duration=10.5):
    dims = load_dimensions()
    wheel = omega * dims.drive.wheel_separation / 2.0 / dims.drive.wheel_radius
    configs = {on: DriverConfig.from_params(lambda n, d: on if n == "motion_compensation" else d)
               for on in (False, True)}
    run = scan_world(WORLD, duration, (-wheel, wheel), configs)
    geometry = tall_geometry(run.sim)
    deviation = {}
    for on in configs:
        per_scan = [np.median(distance_to_geometry(scan_points(s, run.true_pose(s.stamp)), *geometry))
                    for s in run.scans[on][1:]]
        deviation[on] = float(np.mean(per_scan))
    return deviation[False], deviation[True], len(run.scans[True]) - 1


def main():
    cpu_ms, sweeps = cpu_per_sweep()
    without, with_, scans = deskew()
    print(f"driver + filters: {cpu_ms:.1f} ms CPU per sweep ({sweeps} sweeps)")
    print(f"turning in place at 0.5 rad/s, {scans} scans: median deviation from the true geometry "
          f"{without * 100:.1f} cm without, {with_ * 100:.1f} cm with motion compensation")
    print(json.dumps({"cpu_ms_per_sweep": round(cpu_ms, 2), "deskew_error_ratio": round(without / with_, 2),
                      "deviation_without_m": round(without, 4), "deviation_with_m": round(with_, 4)}))


if __name__ == "__main__":
    main()
