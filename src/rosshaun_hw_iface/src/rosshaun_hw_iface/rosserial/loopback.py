"""Bridge and device client joined in one process, with a RosPort that records instead of talking ROS.

For tests and benchmarks of anything built on the client (the emulated Mega) without a serial
port or a roscore::

    link = LoopbackLink()
    pub = link.nh.advertise("status", Status)
    link.connect()                       # the bridge requests topics, the client negotiates
    pub.publish(Status(state=1)); link.pump()
    link.ros.published["status"]         # -> [Status(state=1)]
    link.ros.subscribers["cmd"](msg)     # what a ROS publisher on "cmd" would do
"""
import queue
import threading

import roslib.message

from .bridge import Bridge, BridgeConfig, RosPort
from .client import ClientConfig, NodeHandle


class ManualClock:
    """A clock that moves only when told (``clock.t += dt``)."""

    def __init__(self, t=100.0):
        self.t = t

    def __call__(self):
        return self.t


class RecordingRos(RosPort):
    """Records what the bridge publishes and logs; keeps subscriber callbacks and service handlers."""

    def __init__(self):
        self.published = {}     # topic -> [msg]
        self.publishers = []    # (topic, class)
        self.subscribers = {}   # topic -> callback
        self.unregistered = []
        self.servers = {}       # name -> handler
        self.proxies = {}       # name -> callable, set by the test
        self.params = {}
        self.logs = []
        self.time = (1000, 500000000)

    def message_class(self, type_name):
        cls = roslib.message.get_message_class(type_name)
        if cls is None:
            raise LookupError(type_name)
        return cls

    def service_class(self, type_name):
        cls = roslib.message.get_service_class(type_name)
        if cls is None:
            raise LookupError(type_name)
        return cls

    def publisher(self, topic, msg_class):
        self.publishers.append((topic, msg_class))
        ros = self

        class Pub:
            def publish(self, msg):
                ros.published.setdefault(topic, []).append(msg)

        return Pub()

    def subscriber(self, topic, msg_class, callback):
        self.subscribers[topic] = callback
        ros = self

        class Sub:
            def unregister(self):
                ros.unregistered.append(topic)

        return Sub()

    def service_server(self, name, srv_class, handler):
        self.servers[name] = handler

        class Server:
            def shutdown(self):
                pass

        return Server()

    def service_proxy(self, name, srv_class):
        return lambda request: self.proxies[name](request)

    def get_param(self, name):
        return self.params[name]

    def log(self, level, text):
        self.logs.append((level, text))

    def now(self):
        return self.time


class LoopbackLink:
    """Bridge and client joined in one process. The client's read() delivers its pending bytes to
    the bridge, then waits for the bridge's answer, so spinning the client drives both ends."""

    def __init__(self, bridge_config=BridgeConfig(), client_config=ClientConfig(), clock=None):
        self.ros = RecordingRos()
        self.to_bridge = queue.Queue()
        self.to_device = queue.Queue()
        self.bridge_lock = threading.Lock()
        self.clock = clock or ManualClock()
        self.bridge = Bridge(self.ros, self.to_device.put, self.clock, bridge_config)
        self.nh = NodeHandle(self.to_bridge.put, read=self.read, config=client_config)

    def deliver_to_bridge(self):
        while True:
            try:
                data = self.to_bridge.get_nowait()
            except queue.Empty:
                return
            with self.bridge_lock:
                self.bridge.receive(data)

    def read(self, timeout):
        self.deliver_to_bridge()
        chunks = []
        try:
            chunks.append(self.to_device.get(timeout=timeout))
            while True:
                chunks.append(self.to_device.get_nowait())
        except queue.Empty:
            pass
        return b"".join(chunks)

    def pump(self, rounds=6):
        for _ in range(rounds):
            self.nh.spin_once(timeout=0.0)
        self.deliver_to_bridge()

    def connect(self):
        self.bridge.connected()
        self.pump()
