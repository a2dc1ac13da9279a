"""What the safety rostests share: the simulated robot base of sim.launch seen as the operator and
the simulator's ground truth see it. Requests go in where the PS3 pad's would (ps3/<state> into
state_mux, joy_vel into the velocity mux); out come the Mega's status (through serial_node and the
interface node), its step counts and commanded wheel speeds, and the true pose and bumper.

Every time here is ROS (= simulation) time: a message's header stamp (the simulator's for ground
truth, the interface node's arrival for status, the Mega's for step counts), or the arrival in
the test where a message has no header."""
import math
import threading
import time

import rospy
from geometry_msgs.msg import Twist
from nav_msgs.msg import Odometry
from rosshaun_msgs.msg import ControllerState, Status, StepperFeedback
from std_msgs.msg import Bool

TIMEOUT = 240.0  # [s wall] generous: six people share two cores
STATES = {getattr(ControllerState, n): n for n in ("INIT", "IDLE", "RUN", "MOW", "BLOCKED", "ERROR", "SLEEP")}


class Chain:
    def __init__(self):
        self.cond = threading.Condition()
        self.status = None        # last rosshaun_msgs/Status
        self.status_log = []      # (stamp, Status) since the last clear_logs()
        self.transitions = []     # (stamp, state name): every change of the Mega's state seen
        self.feedback = None      # last StepperFeedback
        self.feedback_log = []    # (stamp, StepperFeedback)
        self.truth = None         # last ground truth Odometry
        self.truth_log = []       # (stamp, x, y, forward speed)
        self.bumper = None        # last true bumper contact
        self._velocity = None     # what the pad's stick commands, published at 10 Hz while not None
        self.ps3 = {s: rospy.Publisher(f"ps3/{s}", Bool, queue_size=5) for s in ("reset", "start", "mow", "estop")}
        self.joy_vel = rospy.Publisher("joy_vel", Twist, queue_size=1)
        rospy.Subscriber("status", Status, self._on_status, queue_size=20)
        rospy.Subscriber("stepper_feedback", StepperFeedback, self._on_feedback, queue_size=50)
        rospy.Subscriber("/ground_truth/odom", Odometry, self._on_truth, queue_size=50)
        rospy.Subscriber("sim/bumper", Bool, self._on_bumper, queue_size=50)
        threading.Thread(target=self._stick, daemon=True).start()

    # --- inputs ---------------------------------------------------------------------------------
    def _on_status(self, msg):
        with self.cond:
            if self.status is None or msg.state != self.status.state:
                self.transitions.append((round(stamp_or_now(msg), 3), STATES.get(msg.state, str(msg.state))))
            self.status = msg
            self.status_log.append((stamp_or_now(msg), msg))
            self.cond.notify_all()

    def _on_feedback(self, msg):
        with self.cond:
            self.feedback = msg
            self.feedback_log.append((stamp_or_now(msg), msg))
            self.cond.notify_all()

    def _on_truth(self, msg):
        with self.cond:
            self.truth = msg
            p = msg.pose.pose.position
            self.truth_log.append((stamp_or_now(msg), p.x, p.y, msg.twist.twist.linear.x))
            self.cond.notify_all()

    def _on_bumper(self, msg):
        with self.cond:
            self.bumper = msg.data
            self.cond.notify_all()

    def _stick(self):
        while not rospy.is_shutdown():
            velocity = self._velocity
            if velocity is not None:
                twist = Twist()
                twist.linear.x = velocity
                self.joy_vel.publish(twist)
            time.sleep(0.1)

    # --- waiting ------------------------------------------------------------------------------------
    def wait(self, predicate, timeout=TIMEOUT):
        """Wait until ``predicate(self)`` holds (checked on every message); returns whether it did."""
        with self.cond:
            return self.cond.wait_for(lambda: predicate(self), timeout)

    def state(self):
        return STATES.get(self.status.state, str(self.status.state)) if self.status is not None else None

    def position(self):
        p = self.truth.pose.pose.position
        return p.x, p.y

    def clear_logs(self):
        with self.cond:
            self.status_log, self.feedback_log, self.truth_log = [], [], []

    def wait_until_up(self, test):
        """The chain is up: the Mega left INIT (reached IDLE) through the bridge, ground truth and the
        step counts flow, and state_mux and the velocity mux listen to the pad's topics."""
        test.assertTrue(self.wait(lambda c: c.state() not in (None, "INIT") and c.truth is not None and c.feedback is not None),
                        f"the chain never came up: state {self.state()}, truth {self.truth is not None}, "
                        f"feedback {self.feedback is not None}")
        deadline = time.monotonic() + TIMEOUT
        publishers = list(self.ps3.values()) + [self.joy_vel]
        while any(p.get_num_connections() == 0 for p in publishers) and time.monotonic() < deadline:
            time.sleep(0.1)
        test.assertTrue(all(p.get_num_connections() > 0 for p in publishers), "state_mux or cmd_vel_mux not listening")

    # --- the pad ------------------------------------------------------------------------------------
    def press(self, button, value=True):
        self.ps3[button].publish(Bool(data=value))

    def press_until(self, button, state, test, timeout=TIMEOUT):
        """Press ``button`` every 0.5 s until the Mega reports ``state`` (a request can be lost while
        a fresh connection is still being set up)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and not rospy.is_shutdown():
            self.press(button)
            if self.wait(lambda c: c.state() == state, timeout=0.5):
                return
        test.fail(f"ps3/{button}: the Mega stayed in {self.state()}, expected {state}; {self.describe()}")

    def describe(self):
        """For failure messages: the Mega's state changes, its wheel commands, the true pose."""
        f = self.feedback
        return (f"state changes {self.transitions[-8:]}, wheel commands "
                f"{(f.left, f.right) if f is not None else None}, truth {self.position() if self.truth else None}")

    def stick(self, velocity):
        """Hold the drive stick at ``velocity`` [m/s] (None: let go, nothing is published)."""
        self._velocity = velocity

    def sim_wait(self, seconds):
        """Wait ``seconds`` of simulation time (the clock may run slower than the wall's)."""
        end = rospy.get_time() + seconds
        self.wait(lambda c: rospy.get_time() >= end, timeout=TIMEOUT)


def stamp_or_now(msg):
    """The message's stamp [s], or now when it has none (the Mega's before its first time sync)."""
    return msg.header.stamp.to_sec() if not msg.header.stamp.is_zero() else rospy.get_time()


def steps_moved(log):
    """Largest change of either wheel's step counter across a StepperFeedback log."""
    if not log:
        return 0
    first, last = log[0][1], log[-1][1]
    return max(abs(last.left_steps - first.left_steps), abs(last.right_steps - first.right_steps))


def wheel_angle(q):
    """Rotation about y [rad] of a quaternion that only turns about y (a wheel joint)."""
    return 2.0 * math.atan2(q.y, q.w)
