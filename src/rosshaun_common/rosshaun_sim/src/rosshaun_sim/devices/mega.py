"""The emulated Arduino Mega controller: the firmware's behaviour on a pseudo-terminal.

It speaks rosserial's device side (``rosshaun_hw_iface.rosserial.client``, the same codec as the
bridge) on the master side of a pty, so the bridge opens the slave path exactly as it opens
/dev/ttyACM0 on the robot. Inside it runs the firmware's state machine twin
(``rosshaun_hw_iface.mega_fsm``, checked against the same transition table as controller.cpp) on
the simulation's clock, and is wired to the simulated robot:

* stepper setpoints -> the state machine -> ``sim.set_wheel_speeds`` (only what the firmware
  would drive: nothing outside RUN/MOW, only backing off in BLOCKED, all stopped in SLEEP);
* the wheels' issued microsteps (``sim.robot.issued_steps``, what the step ISR counts) ->
  ``stepper_feedback`` at 20 Hz;
* the SRF02 bar pinged one sensor after another (70 ms each) -> ``srf_raw``;
* the simulated bumper, the ``e_switch`` and the buttons (set by tests or the simulator node) ->
  the state machine's events; the cutter relay -> ``sim.blade_on``;
* ``ardu_status`` at 10 Hz and the ``mower_state`` service.

It is the registered device ``mega`` of the device layer (bytes paced at 57600 baud on sim time)::

    mega = start_device("mega", sim, link="/tmp/rosshaun/mega")   # serial_node ~port: that link
    mega.e_switch = True                                          # press the e-switch
"""
import math

import numpy as np
from rosshaun_msgs.msg import SrfRaw, Status, StepperFeedback, StepperSetpoint
from rosshaun_msgs.srv import MowerState, MowerStateResponse

from rosshaun_hw_iface.mega_fsm import MegaController
from rosshaun_hw_iface.rosserial.client import NodeHandle

from . import register_device
from .base import SerialDevice

FEEDBACK_PERIOD = 0.05   # [s] stepper_feedback, as the firmware
STATUS_PERIOD = 0.1      # [s] ardu_status
SRF_PING_TIME = 0.07     # [s] one SRF02 ranging
LINK_TIMEOUT_MS = 450    # the firmware's link watchdog
SRF_ORDER = ("left_front", "left_middle_front", "right_middle_front", "right_front")  # SrfRaw indices


@register_device("mega")
class EmulatedMega(SerialDevice):
    baudrate = 57600  # rosserial_arduino's default, as serial_node's ~baud

    def __init__(self, sim, link_timeout_ms: int = LINK_TIMEOUT_MS, **options):
        super().__init__(sim, **options)
        self.controller = MegaController(int(link_timeout_ms))
        self.e_switch = False      # the hardware e-switch (True = pressed)
        self.button_start = False
        self.button_reset = False
        self._buttons_were = (False, False)
        # The owner feeds the client (on_receive); its bytes leave through send() at the baud rate.
        self.nh = NodeHandle(self.send, clock=self._clock)
        self._feedback = self.nh.advertise("stepper_feedback", StepperFeedback)
        self._status = self.nh.advertise("ardu_status", Status)
        self._srf = self.nh.advertise("srf_raw", SrfRaw)
        self.nh.subscribe("stepper_setpoint", StepperSetpoint, self._on_setpoint)
        self.nh.advertise_service("mower_state", MowerState, self._on_mower_state)
        self._next_feedback = 0.0
        self._next_status = 0.0
        self._srf_index = 0
        self._srf_due = SRF_PING_TIME
        self._srf_cm = [0, 0, 0, 0]
        self._srf_time = [0.0, 0.0, 0.0, 0.0]
        self._applied = None
        self.last_setpoint_time = None  # sim time of the host's last setpoint
        self.state_since = 0.0          # sim time of the last change of state
        self._last_state = self.controller.state

    @property
    def port_path(self) -> str:
        return self.port.path

    def on_receive(self, data, now):
        self.nh.receive(data)

    @property
    def state(self) -> str:
        return self.controller.state

    def _clock(self):
        return self.sim.time

    def _now_ms(self):
        return int(self.sim.time * 1000.0) & 0xFFFFFFFF

    def _stamp(self, header):
        now = self.nh.now()
        if now is not None:
            header.stamp.secs, header.stamp.nsecs = now

    # --- host side -----------------------------------------------------------------------------
    def _on_setpoint(self, msg):
        self.last_setpoint_time = self.sim.time
        self.controller.note_sync(self._now_ms())
        left, right = float(msg.left), float(msg.right)
        if math.isfinite(left) and math.isfinite(right):
            self.controller.setpoint(left, right)
        self._apply()

    def _on_mower_state(self, req):
        accepted, why = self.controller.request(req.mask, req.reset, req.start, req.mow, req.estop, self.e_switch)
        self._apply()
        return MowerStateResponse(accepted=accepted, state=self.controller.state_code, message=why)

    # --- one physics step --------------------------------------------------------------------------
    def update(self, time):
        self.nh.spin_once()  # time sync upkeep (the bytes came in through on_receive)
        self._read_buttons()
        self.controller.update(self._now_ms(), bumper=bool(self.sim.robot.bumper_closed), e_switch=self.e_switch)
        self._apply()
        self._ping_srf(time)
        if not self.nh.connected:
            return
        if time >= self._next_feedback:
            self._next_feedback = time + FEEDBACK_PERIOD
            self._publish_feedback()
        if time >= self._next_status:
            self._next_status = time + STATUS_PERIOD
            self._publish_status()

    def _read_buttons(self):
        start, reset = self.button_start, self.button_reset
        if start and not self._buttons_were[0]:
            self.controller.handle("START" if self.controller.state == "IDLE" else "STOP", self.e_switch)
        if reset and not self._buttons_were[1]:
            self.controller.handle("RESET", self.e_switch)
        self._buttons_were = (start, reset)

    def _apply(self):
        if self.controller.state != self._last_state:
            self._last_state = self.controller.state
            self.state_since = self.sim.time
        # The blade relay opens in the same loop as the bumper closes: the firmware does it.
        self.sim.blade_on = self.controller.cutter_relay
        command = self.controller.command if self.controller.drive_relay else (0.0, 0.0)
        if command != self._applied:
            self._applied = command
            self.sim.set_wheel_speeds(*command)

    def _ping_srf(self, time):
        if time < self._srf_due:
            return
        name = SRF_ORDER[self._srf_index]
        metres = self.sim.sensors.srf02_ranges([name])[name]
        self._srf_cm[self._srf_index] = int(round(metres * 100.0)) if metres > 0 else 0
        self._srf_time[self._srf_index] = time
        self._srf_index = (self._srf_index + 1) % len(SRF_ORDER)
        self._srf_due = time + SRF_PING_TIME
        if self.nh.connected:
            msg = SrfRaw(range_cm=list(self._srf_cm),
                         age_ms=[int((time - t) * 1000.0) for t in self._srf_time])
            self._stamp(msg.header)
            self._srf.publish(msg)

    def _publish_feedback(self):
        steps = np.floor(self.sim.robot.issued_steps).astype(np.int64)
        wrap = lambda n: int((n + 2 ** 31) % 2 ** 32 - 2 ** 31)  # the firmware's int32 counters
        left, right = self.controller.command
        msg = StepperFeedback(left_steps=wrap(steps[0]), right_steps=wrap(steps[1]), left=left, right=right)
        self._stamp(msg.header)
        self._feedback.publish(msg)

    def _publish_status(self):
        r = self.sim.robot
        c = self.controller
        msg = Status(state=c.state_code, last_event=c.last_event, bumper_left=bool(r.bumper_closed),
                     bumper_right=bool(r.bumper_closed), e_switch=self.e_switch, button_start=self.button_start,
                     button_reset=self.button_reset, relay_drive=c.drive_relay, relay_cutter=c.cutter_relay,
                     loop_time_us=0, sync_age_ms=min(c.sync_age(self._now_ms()), 0xFFFFFFFF))
        self._stamp(msg.header)
        self._status.publish(msg)
