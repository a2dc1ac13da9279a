"""The device side of rosserial in Python, for device emulators (the emulated Mega).

It behaves on the wire like rosserial_client's NodeHandle on an Arduino: it numbers its endpoints
from 100, announces them when the host requests topics, requests the time after negotiating and
every ``time_sync_interval``, considers itself disconnected when the host stops answering, stops
sending on TX_STOP, and drops messages larger than its buffers. It uses the same frame codec as
the bridge (``protocol``).

Transport: ``write(data)`` sends bytes to the host; ``read(timeout)`` (optional) returns the bytes
that arrived within ``timeout`` seconds (b"" if none). Without ``read`` the owner calls
``receive(data)`` itself and only the non-blocking calls are available. ``FdLink`` adapts a file
descriptor (e.g. the master side of a pty) to this.

    link = FdLink(master_fd)
    nh = NodeHandle(link.write, read=link.read)
    status = nh.advertise("status", Status)
    nh.subscribe("stepper_setpoint", StepperSetpoint, on_setpoint)
    nh.advertise_service("mower_state", MowerState, handle_mower_state)
    while running:
        nh.spin_once(timeout=0.01)
        if nh.connected:
            status.publish(make_status(nh.now()))
"""
import os
import select
import struct
import time
from dataclasses import dataclass

from rosserial_msgs.msg import Log, TopicInfo
from rosserial_msgs.srv import RequestParamRequest, RequestParamResponse

from . import protocol
from .bridge import deserialize, serialize
from .protocol import FrameDecoder, encode_frame


@dataclass(frozen=True)
class ClientConfig:
    """Sizes and time-outs of the emulated device (defaults as rosserial_client on an ATmega2560)."""

    max_subscribers: int = 25
    max_publishers: int = 25
    input_buffer: int = 512          # [bytes] largest payload the device accepts
    output_buffer: int = 512         # [bytes] largest payload the device sends
    time_sync_interval: float = 2.5  # [s] between time requests while connected
    sync_lost_after: float = 11.0    # [s] without a time answer: the host is gone (rosserial: 2.2 x 5 s)

    def __post_init__(self):
        for name in ("max_subscribers", "max_publishers", "input_buffer", "output_buffer"):
            if getattr(self, name) < 1:
                raise ValueError(f"{name} must be >= 1, got {getattr(self, name)}")
        if not 0 < self.time_sync_interval < self.sync_lost_after:
            raise ValueError("time_sync_interval must be > 0 and below sync_lost_after")


class ClientError(RuntimeError):
    """A device-side call that cannot be done (too many endpoints, no read function, time-out)."""


class FdLink:
    """A file descriptor as the client's transport (non-blocking reads with a time-out)."""

    def __init__(self, fd):
        self.fd = fd

    def write(self, data):
        view = memoryview(data)
        while view:
            written = os.write(self.fd, view)
            view = view[written:]

    def read(self, timeout):
        ready, _, _ = select.select([self.fd], [], [], max(timeout, 0.0))
        return os.read(self.fd, 4096) if ready else b""


class Publisher:
    def __init__(self, nh, topic, msg_class, topic_id, kind, type_name):
        self._nh = nh
        self.topic, self.msg_class, self.topic_id, self.kind, self.type_name = topic, msg_class, topic_id, kind, type_name

    def publish(self, msg):
        """Sends ``msg``; False when not connected or larger than the output buffer (as ros_lib)."""
        return self._nh._publish(self.topic_id, msg)


class _Subscriber:
    def __init__(self, topic, msg_class, callback, topic_id, kind, type_name):
        self.topic, self.msg_class, self.callback, self.topic_id = topic, msg_class, callback, topic_id
        self.kind, self.type_name = kind, type_name


class ServiceClient:
    """Calls a ROS service from the device: ``call(request)`` blocks until the host answers."""

    def __init__(self, nh, name, srv_class):
        self._nh = nh
        self.name, self.srv_class = name, srv_class
        self.response = None
        self.request_pub = None
        self.response_sub = None

    def call(self, request, timeout=5.0):
        self.response = None
        if not self.request_pub.publish(request):
            raise ClientError(f"service {self.name}: not connected")
        self._nh._wait_for(lambda: self.response is not None, timeout, f"service {self.name}")
        return self.response


class NodeHandle:
    def __init__(self, write, clock=time.monotonic, read=None, config=ClientConfig()):
        self._write = write
        self._read = read
        self._clock = clock
        self.config = config
        self.decoder = FrameDecoder(max_payload=config.input_buffer)
        self._publishers = []
        self._subscribers = []
        self._by_id = {}
        self.connected = False
        self._time_offset = None
        self._sync_request_at = None
        self._last_sync_answer = None
        self._param_response = None
        self.tx_stopped = False
        self.bad_messages = 0  # frames whose payload did not fit their topic's type

    # --- endpoints (declare before spinning, as on the Arduino) -----------------------------
    def advertise(self, topic, msg_class):
        """A publisher of ``msg_class`` (a genpy message class) on ``topic``."""
        return self._advertise(topic, msg_class, protocol.ID_PUBLISHER, msg_class._type)

    def subscribe(self, topic, msg_class, callback):
        """Calls ``callback(msg)`` for each message the host forwards on ``topic``."""
        return self._subscribe(topic, msg_class, callback, protocol.ID_SUBSCRIBER, msg_class._type)

    def _advertise(self, topic, msg_class, kind, type_name):
        if len(self._publishers) >= self.config.max_publishers:
            raise ClientError(f"cannot advertise {topic}: max_publishers={self.config.max_publishers} reached")
        topic_id = protocol.FIRST_USER_TOPIC_ID + self.config.max_subscribers + len(self._publishers)
        pub = Publisher(self, topic, msg_class, topic_id, kind, type_name)
        self._publishers.append(pub)
        return pub

    def _subscribe(self, topic, msg_class, callback, kind, type_name):
        if len(self._subscribers) >= self.config.max_subscribers:
            raise ClientError(f"cannot subscribe {topic}: max_subscribers={self.config.max_subscribers} reached")
        sub = _Subscriber(topic, msg_class, callback, protocol.FIRST_USER_TOPIC_ID + len(self._subscribers), kind,
                          type_name)
        self._subscribers.append(sub)
        self._by_id[sub.topic_id] = sub
        return sub

    def advertise_service(self, name, srv_class, handler):
        """Serves ``handler(request) -> response`` on the device."""
        response_pub = self._advertise(name, srv_class._response_class,
                                       protocol.ID_SERVICE_SERVER + protocol.ID_PUBLISHER, srv_class._type)

        def serve(request):
            response_pub.publish(handler(request))

        self._subscribe(name, srv_class._request_class, serve, protocol.ID_SERVICE_SERVER + protocol.ID_SUBSCRIBER,
                        srv_class._type)

    def service_client(self, name, srv_class):
        client = ServiceClient(self, name, srv_class)
        client.request_pub = self._advertise(name, srv_class._request_class,
                                             protocol.ID_SERVICE_CLIENT + protocol.ID_PUBLISHER, srv_class._type)

        def answered(response):
            client.response = response

        client.response_sub = self._subscribe(name, srv_class._response_class, answered,
                                              protocol.ID_SERVICE_CLIENT + protocol.ID_SUBSCRIBER, srv_class._type)
        return client

    # --- loop --------------------------------------------------------------------------------
    def spin_once(self, timeout=0.0):
        """Reads what arrives within ``timeout`` (when a read function was given) and keeps time sync."""
        if self._read is not None:
            data = self._read(timeout)
            if data:
                self.receive(data)
        now = self._clock()
        if self.connected:
            if now - self._last_sync_answer > self.config.sync_lost_after:
                self.connected = False
            elif now - self._sync_request_at > self.config.time_sync_interval:
                self.request_time()

    def receive(self, data):
        for frame in self.decoder.feed(data):
            self._dispatch(frame)

    def _dispatch(self, frame):
        topic_id = frame.topic_id
        try:
            if topic_id == protocol.ID_PUBLISHER:
                self._negotiate()
            elif topic_id == protocol.ID_TX_STOP:
                self.connected = False
                self.tx_stopped = True
            elif topic_id == protocol.ID_TIME:
                self._time_answer(frame.payload)
            elif topic_id == protocol.ID_PARAMETER_REQUEST:
                self._param_response = deserialize(RequestParamResponse, frame.payload)
            if topic_id not in self._by_id:
                return
            sub = self._by_id[topic_id]
            msg = deserialize(sub.msg_class, frame.payload)
        except Exception:  # noqa: BLE001 - genpy raises several kinds; the frame is dropped, as on the device
            self.bad_messages += 1
            return
        sub.callback(msg)  # the emulator's own errors are not hidden

    def _negotiate(self):
        for endpoint in self._publishers + self._subscribers:
            buffer_size = self.config.output_buffer if endpoint in self._publishers else self.config.input_buffer
            info = TopicInfo(topic_id=endpoint.topic_id, topic_name=endpoint.topic,
                             message_type=endpoint.type_name,
                             md5sum=endpoint.msg_class._md5sum, buffer_size=buffer_size)
            self._send(endpoint.kind, serialize(info))
        self.connected = True
        self.tx_stopped = False
        self._last_sync_answer = self._clock()
        self.request_time()

    def request_time(self):
        self._sync_request_at = self._clock()
        self._send(protocol.ID_TIME, struct.pack("<II", 0, 0))

    def _time_answer(self, payload):
        secs, nsecs = struct.unpack("<II", payload)
        now = self._clock()
        half_round_trip = (now - self._sync_request_at) / 2 if self._sync_request_at is not None else 0.0
        self._time_offset = secs + nsecs * 1e-9 + half_round_trip - now
        self._last_sync_answer = now

    def now(self):
        """Host ROS time estimate as (secs, nsecs); None before the first time sync."""
        if self._time_offset is None:
            return None
        t = self._clock() + self._time_offset
        secs = int(t)
        return secs, int(round((t - secs) * 1e9)) % 1000000000

    # --- sending -------------------------------------------------------------------------------
    def _send(self, topic_id, payload):
        self._write(encode_frame(topic_id, payload))

    def _publish(self, topic_id, msg):
        if not self.connected:
            return False
        data = serialize(msg)
        if len(data) > self.config.output_buffer:
            return False
        self._send(topic_id, data)
        return True

    def log(self, level, text):
        if self.connected:
            self._send(protocol.ID_LOG, serialize(Log(level=level, msg=text)))

    def logdebug(self, text):
        self.log(Log.ROSDEBUG, text)

    def loginfo(self, text):
        self.log(Log.INFO, text)

    def logwarn(self, text):
        self.log(Log.WARN, text)

    def logerror(self, text):
        self.log(Log.ERROR, text)

    def logfatal(self, text):
        self.log(Log.FATAL, text)

    def get_param(self, name, timeout=2.0):
        """The parameter as (ints, floats, strings) lists from the host; raises ClientError on time-out."""
        if not self.connected:
            raise ClientError(f"parameter {name}: not connected")
        self._param_response = None
        self._send(protocol.ID_PARAMETER_REQUEST, serialize(RequestParamRequest(name=name)))
        self._wait_for(lambda: self._param_response is not None, timeout, f"parameter {name}")
        r = self._param_response
        return list(r.ints), list(r.floats), list(r.strings)

    def _wait_for(self, condition, timeout, what):
        if self._read is None:
            raise ClientError(f"{what}: a blocking call needs the NodeHandle's read function")
        deadline = self._clock() + timeout
        while not condition():
            left = deadline - self._clock()
            if left <= 0:
                raise ClientError(f"{what}: no answer from the host within {timeout} s")
            self.spin_once(timeout=min(left, 0.05))
