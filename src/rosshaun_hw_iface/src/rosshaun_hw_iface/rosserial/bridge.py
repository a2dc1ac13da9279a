"""The host side of rosserial (what rosserial_python's serial_node does), as a ROS-free core.

``Bridge`` turns bytes from the device into ROS actions and ROS traffic into frames for the
device. It knows nothing of serial ports or rospy: the node hands it

* ``ros``: a ``RosPort`` (see below) that resolves types by name and makes publishers,
  subscribers, services, proxies, parameter look-ups and log lines;
* ``write(data)``: sends bytes to the device (an OSError from it means the device is gone);
* ``clock()``: monotonic seconds, for the sync and frame time-outs.

Session: ``connected()`` when the port opens (sends the request-topics frame), ``receive(data)``
for every chunk read, ``tick()`` a few times a second, ``disconnected()`` when the port is lost,
``shutdown()`` at the end (sends TX_STOP). ROS endpoints survive a reconnect, so ROS peers keep
their connections across a USB replug; only the topic-id routes are renegotiated.

Negotiation survives lost frames: a device answers every topic request with all its TopicInfos,
so the bridge keeps requesting (every ``request_retry``) until two answers in a row are the same,
no service has only one of its halves, and no frame came on a topic id the device never announced.
A single lost TopicInfo (a busy host overrunning the port, a frame cut by the frame time-out)
would otherwise leave that endpoint missing for the whole session.
"""
import io
import struct
import threading
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

from rosserial_msgs.msg import Log, TopicInfo
from rosserial_msgs.srv import RequestParamRequest, RequestParamResponse

from . import protocol
from .protocol import FrameDecoder, encode_frame

LOG_DEBUG, LOG_INFO, LOG_WARN, LOG_ERROR, LOG_FATAL = range(5)  # rosserial_msgs/Log levels
DIAG_OK, DIAG_WARN, DIAG_ERROR = 0, 1, 2  # diagnostic_msgs/DiagnosticStatus levels


@dataclass(frozen=True)
class BridgeConfig:
    """Time-outs and limits of the bridge (defaults as rosserial_python where it has one)."""

    sync_timeout: float = 15.0      # [s] no time request for this long: request topics again (rosserial: 3 x 5 s)
    frame_timeout: float = 0.5      # [s] silence in the middle of a frame before it is dropped as truncated
    service_timeout: float = 10.0   # [s] wait for a device's service response before failing the call
    request_retry: float = 1.0      # [s] request topics again until the answer is complete and repeats
    max_payload: int = protocol.DEFAULT_MAX_PAYLOAD  # [bytes] longer frames are taken as corrupted headers

    def __post_init__(self):
        for name in ("sync_timeout", "frame_timeout", "service_timeout", "request_retry"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be > 0, got {getattr(self, name)}")
        if not 0 < self.max_payload <= 0xFFFF:
            raise ValueError(f"max_payload must be in 1..65535, got {self.max_payload}")


class RosPort:
    """What the bridge needs from ROS. The node implements it with rospy; tests with fakes."""

    def message_class(self, type_name):
        """The Python class of message ``package/Type``; raises LookupError if unknown."""
        raise NotImplementedError

    def service_class(self, type_name):
        """The Python class of service ``package/Type``; raises LookupError if unknown."""
        raise NotImplementedError

    def publisher(self, topic, msg_class):
        """An object with ``publish(msg)``."""
        raise NotImplementedError

    def subscriber(self, topic, msg_class, callback):
        """Calls ``callback(msg)`` per message; returns an object with ``unregister()``."""
        raise NotImplementedError

    def service_server(self, name, srv_class, handler):
        """Serves ``handler(request) -> response`` (raising fails the call); returns an object with ``shutdown()``."""
        raise NotImplementedError

    def service_proxy(self, name, srv_class):
        """A callable ``request -> response`` (raises when the call fails)."""
        raise NotImplementedError

    def get_param(self, name):
        """The parameter's value; raises KeyError if it is not set."""
        raise NotImplementedError

    def log(self, level, text):
        """A log line at a rosserial_msgs/Log level (0 debug .. 4 fatal)."""
        raise NotImplementedError

    def now(self):
        """ROS time as (secs, nsecs)."""
        raise NotImplementedError


def serialize(msg):
    buffer = io.BytesIO()
    msg.serialize(buffer)
    return buffer.getvalue()


def deserialize(msg_class, payload):
    msg = msg_class()
    msg.deserialize(payload)
    return msg


@dataclass
class BridgeCounters:
    frames_out: int = 0
    messages_in: int = 0          # device -> ROS messages published
    messages_out: int = 0         # ROS -> device messages sent
    bad_messages: int = 0         # frames whose payload did not deserialize as the topic's type
    unknown_topic: int = 0        # frames on a topic id nobody negotiated
    dropped_too_large: int = 0    # ROS messages larger than the device's buffer for that topic
    dropped_not_synced: int = 0   # ROS messages while no device was negotiated
    write_errors: int = 0
    negotiations: int = 0
    connects: int = 0


@dataclass(frozen=True)
class LinkStatus:
    """The link as diagnostics shows it: ``level`` is a DiagnosticStatus level."""

    level: int
    message: str
    values: tuple  # (key, value) pairs of strings


class _DeviceService:
    """A service the device serves; ROS callers wait here for the device's response."""

    def __init__(self, srv_class):
        self.srv_class = srv_class
        self.server = None
        self.request_id = None       # device's subscriber id: where requests go
        self.response_id = None      # device's publisher id: where responses come from
        self.buffer_size = 0
        self.call_lock = threading.Lock()
        self.answered = threading.Condition()
        self.response = None
        self.generation = 0


class _DeviceClient:
    """A ROS service the device calls."""

    def __init__(self, srv_class, proxy):
        self.srv_class = srv_class
        self.proxy = proxy
        self.request_id = None       # device's publisher id: where its requests come from
        self.response_id = None      # device's subscriber id: where responses go


class Bridge:
    def __init__(self, ros, write, clock, config=BridgeConfig()):
        self._ros = ros
        self._write = write
        self._clock = clock
        self.config = config
        self.decoder = FrameDecoder(max_payload=config.max_payload)
        self.counters = BridgeCounters()
        self._write_lock = threading.Lock()
        self._state_lock = threading.RLock()
        self._workers = ThreadPoolExecutor(max_workers=1, thread_name_prefix="rosserial_service_client")
        # ROS side, kept across reconnects: topic name -> (type, md5, object)
        self._publishers = {}
        self._subscribers = {}
        self._services = {}
        self._clients = {}
        # Routes of the current negotiation: topic id -> handler; topic name -> (id, buffer size)
        self._inbound = {}
        self._outbound = {}
        self.refused = {}  # topic name -> reason, for diagnostics
        self.connected_now = False
        self.synced = False
        self._last_sync = None
        self._last_rx = None
        self._last_request = None
        # Negotiation rounds: the TopicInfo frames answering the latest request, and the previous answer
        self._answer = set()
        self._previous_answer = None
        self._announced = set()          # topic ids the device announced since connecting
        self._unannounced_traffic = False  # a frame on an id never announced: its TopicInfo was lost
        self.settled = False             # the negotiated set is confirmed complete
        self._stopped = False            # shutdown() told the device to stop: no more requests

    # --- session --------------------------------------------------------------------------
    def connected(self):
        with self._state_lock:
            self.counters.connects += 1
            self.connected_now = True
            self.decoder.reset()
            self._forget_routes()
            self._last_sync = self._last_rx = self._clock()
        self.request_topics()

    def disconnected(self):
        with self._state_lock:
            if self.connected_now:
                self._ros.log(LOG_WARN, "rosserial: device lost; waiting for it to come back")
            self.connected_now = False
            self.synced = False
            self.decoder.reset()
            self._forget_routes()

    def request_topics(self):
        with self._state_lock:
            self._last_request = self._clock()
            self._previous_answer, self._answer = self._answer, set()
            self._unannounced_traffic = False
        self._send_raw(protocol.REQUEST_TOPICS_FRAME)

    def _half_negotiated(self):
        """Names of device services and service clients of which only one half is routed."""
        halves = [(name, entry[2]) for name, entry in list(self._services.items()) + list(self._clients.items())]
        return [name for name, endpoint in halves
                if (endpoint.request_id is None) != (endpoint.response_id is None) and name not in self.refused]

    def _negotiation_settled(self):
        """True once the device's last answer repeats the one before, with nothing missing."""
        return (bool(self._answer) and self._answer == self._previous_answer
                and not self._unannounced_traffic and not self._half_negotiated())

    def shutdown(self):
        """Tell the device to stop sending (TX_STOP), then stop serving."""
        self._stopped = True
        if self.connected_now:
            self._send_raw(protocol.TX_STOP_FRAME)
        self._workers.shutdown(wait=False)
        for _, _, service in list(self._services.values()):
            if service.server is not None:
                service.server.shutdown()
        for _, _, sub in list(self._subscribers.values()):
            sub.unregister()

    def receive(self, data):
        """Bytes read from the device. Never raises on their content."""
        self._last_rx = self._clock()
        for frame in self.decoder.feed(data):
            self._dispatch(frame)

    def tick(self):
        """Time-outs: a half frame that stopped coming, and a device that stopped syncing."""
        now = self._clock()
        if self.decoder.pending and self._last_rx is not None and now - self._last_rx > self.config.frame_timeout:
            for frame in self.decoder.expire():
                self._dispatch(frame)
        if self._stopped:
            return
        if self.connected_now and now - self._last_request > self.config.request_retry:
            if not self.synced:
                self.request_topics()
            elif not self.settled:
                if self._negotiation_settled():
                    self.settled = True
                else:
                    self.request_topics()
        if self.settled and self._unannounced_traffic:  # the device restarted with other endpoints
            self.settled = False
        if self.connected_now and now - self._last_sync > self.config.sync_timeout:
            if self.synced:
                self._ros.log(LOG_ERROR, "rosserial: lost sync with device, requesting topics again")
            else:
                seen = self.decoder.stats.last_bad_version
                hint = (f"; its frames carry protocol version 0x{seen:02x}, "
                        f"{protocol.PROTOCOL_VERSION_NAMES.get(seen, 'unknown')}, we speak 0x{protocol.PROTOCOL_VERSION:02x} "
                        "(rosserial 0.5+, hydro and later): rebuild its firmware with this ros_lib") if seen >= 0 else ""
                self._ros.log(LOG_ERROR, "rosserial: unable to sync with device; possible link problem or a "
                                         "device built for another rosserial protocol version" + hint)
            self.synced = False
            self.settled = False
            self._last_sync = now
            self.request_topics()

    def _forget_routes(self):
        self._inbound.clear()
        self._outbound.clear()
        self.refused.clear()
        self._answer, self._previous_answer = set(), None
        self._announced.clear()
        self._unannounced_traffic = False
        self.settled = False
        for service in self._services.values():
            service[2].request_id = service[2].response_id = None
            with service[2].answered:
                service[2].generation += 1
                service[2].answered.notify_all()
        for client in self._clients.values():
            client[2].request_id = client[2].response_id = None

    # --- sending --------------------------------------------------------------------------
    def _send_raw(self, data):
        with self._write_lock:
            try:
                self._write(data)
            except OSError as exc:
                self.counters.write_errors += 1
                self._ros.log(LOG_WARN, f"rosserial: write to device failed: {exc}")
                return False
        self.counters.frames_out += 1
        return True

    def send(self, topic_id, payload):
        return self._send_raw(encode_frame(topic_id, payload))

    # --- receiving ------------------------------------------------------------------------
    def _dispatch(self, frame):
        topic_id = frame.topic_id
        handler = self._reserved.get(topic_id)
        try:
            if handler is not None:
                if topic_id in self._negotiation_ids:
                    with self._state_lock:
                        self._answer.add((topic_id, bytes(frame.payload)))
                handler(self, frame.payload)
                return
            route = self._inbound.get(topic_id)
            if route is None:
                self.counters.unknown_topic += 1
                if topic_id not in self._announced:
                    self._unannounced_traffic = True
                return
            route(frame.payload)
        except Exception as exc:  # noqa: BLE001 - genpy raises several kinds on a payload of the wrong shape
            self.counters.bad_messages += 1
            self._ros.log(LOG_WARN, f"rosserial: dropped a bad message on topic id {topic_id}: {exc!r}")

    def _topic_info(self, payload):
        info = deserialize(TopicInfo, payload)
        with self._state_lock:
            self._announced.add(info.topic_id)
            self._last_sync = self._clock()
            if not self.synced:
                self.counters.negotiations += 1
            self.synced = True
        return info

    def _refuse(self, info, reason):
        self.refused[info.topic_name] = reason
        self._ros.log(LOG_ERROR, f"rosserial: refusing {info.topic_name} [{info.message_type}]: {reason}")

    def _resolve(self, info, service):
        try:
            return (self._ros.service_class if service else self._ros.message_class)(info.message_type)
        except (LookupError, ValueError, ImportError) as exc:
            self._refuse(info, f"type {info.message_type} is unknown on the host ({exc})")
            return None

    def _md5_matches(self, info, expected, what):
        if info.md5sum == expected:
            return True
        self._refuse(info, f"md5 mismatch for {what}: device has {info.md5sum}, host has {expected}; "
                           "rebuild the firmware's ros_lib against the host's message definitions")
        return False

    def _cached(self, table, info, make):
        """The ROS object for this topic: reused when name, type and md5 are the same as before."""
        entry = table.get(info.topic_name)
        if entry is not None and entry[:2] == (info.message_type, info.md5sum):
            return entry[2]
        if entry is not None and hasattr(entry[2], "unregister"):
            entry[2].unregister()
        obj = make()
        table[info.topic_name] = (info.message_type, info.md5sum, obj)
        return obj

    def _setup_publisher(self, payload):
        info = self._topic_info(payload)
        msg_class = self._resolve(info, service=False)
        if msg_class is None or not self._md5_matches(info, msg_class._md5sum, "the message"):
            return
        pub = self._cached(self._publishers, info, lambda: self._ros.publisher(info.topic_name, msg_class))

        def forward(data):
            pub.publish(deserialize(msg_class, data))
            self.counters.messages_in += 1

        self._inbound[info.topic_id] = forward
        self.refused.pop(info.topic_name, None)

    def _setup_subscriber(self, payload):
        info = self._topic_info(payload)
        msg_class = self._resolve(info, service=False)
        if msg_class is None or not self._md5_matches(info, msg_class._md5sum, "the message"):
            return
        topic = info.topic_name
        self._cached(self._subscribers, info,
                     lambda: self._ros.subscriber(topic, msg_class, lambda msg: self._to_device(topic, msg)))
        self._outbound[topic] = (info.topic_id, info.buffer_size)
        self.refused.pop(topic, None)

    def _to_device(self, topic, msg):
        route = self._outbound.get(topic)
        if route is None:
            self.counters.dropped_not_synced += 1
            return
        topic_id, buffer_size = route
        data = serialize(msg)
        if buffer_size > 0 and len(data) > buffer_size:
            self.counters.dropped_too_large += 1
            self._ros.log(LOG_WARN, f"rosserial: dropped a message for {topic}: {len(data)} bytes exceed the "
                                    f"device's buffer of {buffer_size}")
            return
        if self.send(topic_id, data):
            self.counters.messages_out += 1

    # device-side service servers: ROS calls -> request frame -> device -> response frame -> ROS
    def _service_endpoint(self, payload, part):
        """TopicInfo of a service endpoint, its resolved class, or (info, None) when refused.
        ``part`` is "_request_class" or "_response_class": the half whose md5 the device sent."""
        info = self._topic_info(payload)
        srv_class = self._resolve(info, service=True)
        what = "the service request" if part == "_request_class" else "the service response"
        if srv_class is None or not self._md5_matches(info, getattr(srv_class, part)._md5sum, what):
            return info, None
        return info, srv_class

    def _device_service(self, info, srv_class):
        entry = self._services.get(info.topic_name)
        if entry is None or entry[0] != info.message_type:
            if entry is not None and entry[2].server is not None:
                entry[2].server.shutdown()
            self._services[info.topic_name] = entry = (info.message_type, None, _DeviceService(srv_class))
        return entry[2]

    def _serve_when_complete(self, name, service):
        """The ROS service exists once both halves were accepted (a refused half leaves it out)."""
        if service.request_id is None or service.response_id is None:
            return
        self.refused.pop(name, None)
        if service.server is None:
            service.server = self._ros.service_server(name, service.srv_class,
                                                      lambda req: self._call_device(name, service, req))

    def _setup_service_server_publisher(self, payload):
        info, srv_class = self._service_endpoint(payload, "_response_class")
        if srv_class is not None:
            service = self._device_service(info, srv_class)
            service.response_id = info.topic_id
            self._inbound[info.topic_id] = lambda data: self._device_answered(service, data)
            self._serve_when_complete(info.topic_name, service)

    def _setup_service_server_subscriber(self, payload):
        info, srv_class = self._service_endpoint(payload, "_request_class")
        if srv_class is not None:
            service = self._device_service(info, srv_class)
            service.request_id = info.topic_id
            service.buffer_size = info.buffer_size
            self._serve_when_complete(info.topic_name, service)

    def _call_device(self, name, service, request):
        with service.call_lock:  # the device answers one request at a time
            with service.answered:
                if service.request_id is None or service.response_id is None:
                    raise RuntimeError(f"rosserial: service {name} is not negotiated with the device")
                generation = service.generation
                service.response = None
                request_id = service.request_id
            if not self.send(request_id, serialize(request)):
                raise RuntimeError(f"rosserial: could not send the request for {name} to the device")
            with service.answered:
                done = service.answered.wait_for(
                    lambda: service.response is not None or service.generation != generation,
                    timeout=self.config.service_timeout)
                if service.response is None:
                    reason = "the device was lost" if done else f"no response within {self.config.service_timeout} s"
                    raise RuntimeError(f"rosserial: service {name}: {reason}")
                return service.response

    def _device_answered(self, service, data):
        response = deserialize(service.srv_class._response_class, data)
        with service.answered:
            service.response = response
            service.answered.notify_all()

    # device-side service clients: device request frame -> ROS service -> response frame
    def _device_client(self, info, srv_class):
        entry = self._clients.get(info.topic_name)
        if entry is None or entry[0] != info.message_type:
            client = _DeviceClient(srv_class, self._ros.service_proxy(info.topic_name, srv_class))
            self._clients[info.topic_name] = (info.message_type, None, client)
            entry = self._clients[info.topic_name]
        self.refused.pop(info.topic_name, None)
        return entry[2]

    def _setup_service_client_publisher(self, payload):
        info, srv_class = self._service_endpoint(payload, "_request_class")
        if srv_class is not None:
            client = self._device_client(info, srv_class)
            client.request_id = info.topic_id
            name = info.topic_name
            self._inbound[info.topic_id] = lambda data: self._workers.submit(self._call_ros, name, client, data)

    def _setup_service_client_subscriber(self, payload):
        info, srv_class = self._service_endpoint(payload, "_response_class")
        if srv_class is not None:
            self._device_client(info, srv_class).response_id = info.topic_id

    def _call_ros(self, name, client, data):
        try:
            request = deserialize(client.srv_class._request_class, data)
            response = client.proxy(request)
        except Exception as exc:  # noqa: BLE001 - any failed call is reported, the device just gets no answer
            self._ros.log(LOG_ERROR, f"rosserial: the device's call of {name} failed: {exc}")
            return
        if client.response_id is not None:
            self.send(client.response_id, serialize(response))

    # reserved topics
    def _parameter_request(self, payload):
        name = deserialize(RequestParamRequest, payload).name
        response = RequestParamResponse()
        try:
            value = self._ros.get_param(name)
        except KeyError:
            self._ros.log(LOG_ERROR, f"rosserial: the device asked for parameter {name}, which does not exist")
            value = []
        values = value if isinstance(value, list) else [value]
        kinds = {type(v) for v in values}
        if isinstance(value, dict) or len(kinds) > 1:
            self._ros.log(LOG_ERROR, f"rosserial: parameter {name} cannot be sent: only a scalar or a list of "
                                     "one type (int, bool, float, str) can")
            values = []
        elif kinds <= {int, bool}:
            response.ints = [int(v) for v in values]
        elif kinds == {float}:
            response.floats = values
        elif kinds == {str}:
            response.strings = values
        else:
            self._ros.log(LOG_ERROR, f"rosserial: parameter {name} has type {kinds.pop().__name__}, which cannot be sent")
        self.send(protocol.ID_PARAMETER_REQUEST, serialize(response))

    def _log(self, payload):
        log = deserialize(Log, payload)
        self._ros.log(min(max(log.level, LOG_DEBUG), LOG_FATAL), log.msg)

    def _time_request(self, payload):
        with self._state_lock:  # a device asks for the time only once it is configured
            self._last_sync = self._clock()
            self.synced = True
        secs, nsecs = self._ros.now()
        self.send(protocol.ID_TIME, struct.pack("<II", secs, nsecs))

    def _tx_stop(self, payload):
        self._ros.log(LOG_INFO, "rosserial: device sent TX_STOP")

    _reserved = {
        protocol.ID_PUBLISHER: _setup_publisher,
        protocol.ID_SUBSCRIBER: _setup_subscriber,
        protocol.ID_SERVICE_SERVER + protocol.ID_PUBLISHER: _setup_service_server_publisher,
        protocol.ID_SERVICE_SERVER + protocol.ID_SUBSCRIBER: _setup_service_server_subscriber,
        protocol.ID_SERVICE_CLIENT + protocol.ID_PUBLISHER: _setup_service_client_publisher,
        protocol.ID_SERVICE_CLIENT + protocol.ID_SUBSCRIBER: _setup_service_client_subscriber,
        protocol.ID_PARAMETER_REQUEST: _parameter_request,
        protocol.ID_LOG: _log,
        protocol.ID_TIME: _time_request,
        protocol.ID_TX_STOP: _tx_stop,
    }
    _negotiation_ids = frozenset((
        protocol.ID_PUBLISHER, protocol.ID_SUBSCRIBER,
        protocol.ID_SERVICE_SERVER + protocol.ID_PUBLISHER, protocol.ID_SERVICE_SERVER + protocol.ID_SUBSCRIBER,
        protocol.ID_SERVICE_CLIENT + protocol.ID_PUBLISHER, protocol.ID_SERVICE_CLIENT + protocol.ID_SUBSCRIBER))

    # --- diagnostics ----------------------------------------------------------------------
    def status(self):
        stats = self.decoder.stats
        if not self.connected_now:
            level, message = DIAG_ERROR, "device not connected"
        elif not self.synced:
            level, message = DIAG_ERROR, "no sync with device"
        elif self._half_negotiated():
            level, message = DIAG_WARN, "negotiating: half of " + ", ".join(sorted(self._half_negotiated()))
        elif self.refused:
            level, message = DIAG_WARN, f"{len(self.refused)} topic(s) refused: " + ", ".join(sorted(self.refused))
        else:
            level, message = DIAG_OK, "synced"
        values = [("connected", str(self.connected_now)), ("synced", str(self.synced)),
                  ("negotiation settled", str(self.settled))]
        values += [(k, str(v)) for k, v in stats.as_dict().items()]
        if stats.last_bad_version >= 0:
            values.append(("foreign protocol version seen", protocol.PROTOCOL_VERSION_NAMES.get(
                stats.last_bad_version, f"unknown (0x{stats.last_bad_version:02x})")))
        values += [(k, str(v)) for k, v in vars(self.counters).items()]
        values += [(f"refused {topic}", reason) for topic, reason in sorted(self.refused.items())]
        return LinkStatus(level, message, tuple(values))
