"""The emulated Mega end to end without ROS: the rosserial bridge (in-process loopback) on one
side, the simulated robot on the other; the bytes are the firmware's protocol."""
import threading

import pytest
from rosshaun_msgs.msg import StepperSetpoint
from rosshaun_msgs.srv import MowerStateRequest

from rosshaun_hw_iface.rosserial.loopback import LoopbackLink
from rosshaun_sim.devices import create_device
from rosshaun_sim.devices.mega import EmulatedMega
from rosshaun_sim.robot import RobotNoise
from rosshaun_sim.simulation import SimConfig, Simulation
from rosshaun_sim.world import Pose2D, load_world


class LoopbackPort:
    """The emulator's port on a LoopbackLink: bytes go to the in-process bridge and back."""

    def __init__(self, link):
        self.link = link
        self.path = "<loopback>"

    def write(self, data):
        self.link.to_bridge.put(bytes(data))
        return len(data)

    def read(self):
        return self.link.read(0.0)

    def close(self):
        pass


class Rig:
    def __init__(self, start=Pose2D(1.0, 2.0, 0.0)):
        self.sim = Simulation(load_world("small_lawn"), config=SimConfig(robot_noise=RobotNoise.none()), seed=1,
                              start=start)
        self.link = LoopbackLink()
        self.mega = create_device("mega", self.sim)
        assert isinstance(self.mega, EmulatedMega)
        self.mega.attach(LoopbackPort(self.link))
        self.sim.add_device(self.mega)
        self.link.bridge.connected()
        self.run(0.2)
        assert "stepper_setpoint" in self.link.ros.subscribers

    def run(self, seconds, setpoint=None):
        """Advance sim time; the host sends ``setpoint`` at 20 Hz meanwhile (None: nothing)."""
        end = self.sim.time + seconds
        next_send = self.sim.time
        while self.sim.time < end:
            if setpoint is not None and self.sim.time >= next_send:
                self.link.ros.subscribers["stepper_setpoint"](StepperSetpoint(left=setpoint[0], right=setpoint[1]))
                next_send += 0.05
            self.sim.step()
            self.link.deliver_to_bridge()

    def mower_state(self, **fields):
        """Calls the device's service through the bridge while the simulation keeps running."""
        mask = sum(bit for name, bit in (("reset", 1), ("start", 2), ("mow", 4), ("estop", 8)) if name in fields)
        request = MowerStateRequest(mask=mask, **fields)
        result = {}
        call = threading.Thread(target=lambda: result.update(r=self.link.ros.servers["mower_state"](request)))
        call.start()
        for _ in range(20000):
            if not call.is_alive():
                break
            self.run(0.01, setpoint=(0.0, 0.0))
        call.join(5.0)
        return result["r"]

    def published(self, topic):
        return self.link.ros.published.get(topic, [])


def test_link_up_start_drive_and_step_feedback():
    rig = Rig()
    rig.run(0.3, setpoint=(0.0, 0.0))
    assert rig.mega.state == "IDLE"
    response = rig.mower_state(start=True)
    assert response.accepted and response.state == 2 and rig.mega.state == "RUN"
    x0 = rig.sim.robot.pose.x
    rig.run(2.0, setpoint=(2.0, 2.0))
    assert rig.sim.robot.pose.x - x0 == pytest.approx(2.0 * 0.0975 * 2.0, rel=0.05)
    feedback = rig.published("stepper_feedback")[-1]
    issued = rig.sim.robot.issued_steps
    assert abs(feedback.left_steps - issued[0]) <= 2 * 0.05 * 2.0 * 3200 / 6.2832 + 1
    assert feedback.left_steps == feedback.right_steps > 0
    status = rig.published("ardu_status")[-1]
    assert status.state == 2 and status.relay_drive and not status.relay_cutter
    assert len(rig.published("srf_raw")) > 10


def test_motors_stay_off_in_idle_and_the_setpoint_stream_stopping_means_sleep():
    rig = Rig()
    rig.run(1.0, setpoint=(2.0, 2.0))
    assert rig.mega.state == "IDLE" and rig.sim.robot.pose.x == pytest.approx(1.0)
    rig.mower_state(start=True)
    rig.run(1.0, setpoint=(2.0, 2.0))
    assert tuple(rig.sim.robot.commanded) == (2.0, 2.0)
    t_last = rig.sim.time
    rig.run(0.45)  # the host goes quiet
    assert rig.mega.state == "SLEEP"
    assert tuple(rig.sim.robot.commanded) == (0.0, 0.0)
    assert rig.sim.time - t_last <= 0.5
    rig.run(0.3, setpoint=(2.0, 2.0))
    assert rig.mega.state == "IDLE" and tuple(rig.sim.robot.commanded) == (0.0, 0.0)


def test_bumper_stops_blade_and_motors_and_only_reversing_drives():
    rig = Rig(start=Pose2D(5.0, 2.0, 0.0))  # fence 1.3 m ahead, bumper 0.43 m ahead of the axle
    rig.run(0.3, setpoint=(0.0, 0.0))
    assert rig.mower_state(start=True, mow=True).state == 3
    assert rig.sim.blade_on
    rig.run(6.0, setpoint=(2.0, 2.0))
    assert rig.sim.robot.bumper_closed and rig.mega.state == "BLOCKED"
    assert not rig.sim.blade_on and tuple(rig.sim.robot.commanded) == (0.0, 0.0)
    x_blocked = rig.sim.robot.pose.x
    rig.run(1.0, setpoint=(2.0, 2.0))  # forward is refused
    assert rig.sim.robot.pose.x == pytest.approx(x_blocked, abs=1e-3)
    rig.run(1.0, setpoint=(-1.0, -1.0))  # backing off is accepted, the bumper opens: RUN
    assert rig.sim.robot.pose.x < x_blocked - 0.05
    assert rig.mega.state == "RUN" and not rig.sim.blade_on


def test_e_switch_latches_error_until_reset_with_the_switch_released():
    rig = Rig()
    rig.run(0.3, setpoint=(0.0, 0.0))
    rig.mower_state(start=True)
    rig.mega.e_switch = True
    rig.run(0.2, setpoint=(2.0, 2.0))
    assert rig.mega.state == "ERROR" and tuple(rig.sim.robot.commanded) == (0.0, 0.0)
    refused = rig.mower_state(reset=True)
    assert not refused.accepted and "e-switch" in refused.message
    rig.mega.e_switch = False
    rig.run(0.5, setpoint=(2.0, 2.0))
    assert rig.mega.state == "ERROR"
    assert rig.mower_state(reset=True).accepted and rig.mega.state == "IDLE"


def test_the_simulator_finds_both_emulators_by_name():
    from rosshaun_sim.devices import available_devices

    assert {"mega", "razor_imu"} <= set(available_devices())
