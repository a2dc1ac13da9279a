"""The simulator node: runs a Simulation on sim time and wires it to ROS.

Publishes /clock (rosgraph_msgs/Clock) at the real-time factor, /ground_truth/odom
(nav_msgs/Odometry, map frame), sim/bumper (std_msgs/Bool), sim/grass_coverage
(std_msgs/Float32, fraction of the lawn cut). Subscribes the test-only inputs
sim/test/wheel_speeds (rosshaun_msgs/StepperSetpoint, rad/s) and sim/test/blade (std_msgs/Bool),
which the full stack never uses. Starts the device emulators named in ~devices on ptys and
reports their paths on ~device_paths/<name> and in the log. Parameters: see
rosshaun_sim.params.SimulatorParams.
"""
import os
import time

import rospy
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from rosshaun_msgs.msg import StepperSetpoint
from std_msgs.msg import Bool, Float32

from .conversions import clock_message, ground_truth_odometry
from .pacing import Pacer
from .params import SimulatorParams
from .robot import RobotNoise
from .sensors import ImuConfig, SensorConfig
from .simulation import SimConfig, Simulation
from .world import load_world


def build_simulation(params: SimulatorParams) -> Simulation:
    world = load_world(params.world)
    config = SimConfig(physics_dt=params.physics_dt, robot_noise=RobotNoise() if params.noise else RobotNoise.none(),
                       wetness=None if params.wetness < 0 else params.wetness)
    sim = Simulation(world, config=config, seed=params.seed)
    sim.sensors.configure(SensorConfig(imu=ImuConfig(yaw_jumps=params.imu_yaw_jumps)))
    return sim


class SimulatorNode:
    def __init__(self, params: SimulatorParams):
        from .devices import start_device
        from .devices.mega import LINK_TIMEOUT_MS

        self.params = params
        self.sim = build_simulation(params)
        self.clock_pub = rospy.Publisher("/clock", Clock, queue_size=10)
        self.odom_pub = rospy.Publisher("/ground_truth/odom", Odometry, queue_size=10)
        self.bumper_pub = rospy.Publisher("sim/bumper", Bool, queue_size=10)
        self.coverage_pub = rospy.Publisher("sim/grass_coverage", Float32, queue_size=1, latch=True)
        self._last_test_command = None
        rospy.Subscriber("sim/test/wheel_speeds", StepperSetpoint, self._on_wheel_speeds, queue_size=10)
        rospy.Subscriber("sim/test/blade", Bool, self._on_blade, queue_size=10)
        self.devices = []
        for name, options in params.devices.items():
            options = dict(options)
            link = options.pop("link", os.path.join(params.device_dir, name))
            if name == "mega" and params.real_time_factor > 1.0:
                # The host's heartbeat crosses a real pty and real processes whose stalls last
                # wall time; counted in sim time the firmware's 0.45 s watchdog would trip on a
                # 0.11 s stall of a loaded machine at real-time factor 4. Keep it 0.45 s of wall time.
                options.setdefault("link_timeout_ms", int(LINK_TIMEOUT_MS * params.real_time_factor))
            device = start_device(name, self.sim, link=link, **options)
            self.devices.append(device)
            rospy.set_param(f"~device_paths/{name}", device.port.path)
            rospy.loginfo("simulator: device %s on %s (link %s)", name, device.port.path, link)
        if params.true_map:
            from .truth import save_true_map

            path = save_true_map(self.sim.world, params.true_map)
            rospy.loginfo("simulator: true occupancy map written to %s", path)
        rospy.loginfo("simulator: world %s, real-time factor %.3g, seed %d", self.sim.world.name,
                      params.real_time_factor, params.seed)

    def _on_wheel_speeds(self, msg):
        self.sim.set_wheel_speeds(msg.left, msg.right)
        self._last_test_command = self.sim.time

    def _on_blade(self, msg):
        self.sim.blade_on = msg.data

    def run(self):
        p, sim = self.params, self.sim
        pacer = Pacer(p.real_time_factor, p.physics_dt, time.monotonic(), sim.time)
        next_clock = sim.time
        next_truth = sim.time
        next_coverage = sim.time
        self.clock_pub.publish(clock_message(sim.time))
        while not rospy.is_shutdown():
            for _ in range(pacer.steps_due(time.monotonic(), sim.time)):
                sim.step()
                if self._last_test_command is not None and sim.time - self._last_test_command > p.test_command_timeout:
                    sim.set_wheel_speeds(0.0, 0.0)
                    self._last_test_command = None
                if sim.time >= next_clock - 1e-9:
                    self.clock_pub.publish(clock_message(sim.time))
                    next_clock += p.clock_step
                if sim.time >= next_truth - 1e-9:
                    r = sim.robot
                    self.odom_pub.publish(ground_truth_odometry(sim.time, r.pose, r.v, r.omega))
                    self.bumper_pub.publish(Bool(data=r.bumper_closed))
                    next_truth += 1.0 / p.ground_truth_rate
                if sim.time >= next_coverage - 1e-9:
                    self.coverage_pub.publish(Float32(data=sim.lawn_coverage()))
                    next_coverage += p.coverage_period
            # at high factors run the due steps in small batches rather than waking per step
            time.sleep(min(max(pacer.wall_until_next(time.monotonic(), sim.time), 0.002), 0.05))

    def shutdown(self):
        for device in self.devices:
            device.close()
        if self.params.render_on_exit:
            from .render import render_simulation

            render_simulation(self.sim, self.params.render_on_exit)


def main():
    rospy.init_node("simulator")
    try:
        params = SimulatorParams.from_params(lambda name, default: rospy.get_param("~" + name, default))
        node = SimulatorNode(params)
    except (ValueError, LookupError) as e:
        rospy.logfatal("simulator: %s", e)
        raise SystemExit(1)
    try:
        node.run()
    finally:
        node.shutdown()
