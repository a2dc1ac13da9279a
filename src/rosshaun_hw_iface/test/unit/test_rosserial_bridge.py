"""Bridge core against the Python client, both ends in one process (no roscore, no port)."""
import struct
import threading

import pytest
from hypothesis import given, settings, strategies as st
from rosserial_msgs.msg import Log
from rosshaun_msgs.msg import Status, StepperSetpoint
from rosshaun_msgs.srv import MowerState, MowerStateRequest, MowerStateResponse
from std_msgs.msg import String, UInt8MultiArray

from rosshaun_hw_iface.rosserial import protocol
from rosshaun_hw_iface.rosserial.bridge import DIAG_ERROR, DIAG_OK, DIAG_WARN, LOG_ERROR, BridgeConfig, serialize
from rosshaun_hw_iface.rosserial.client import ClientConfig, ClientError
from rosshaun_hw_iface.rosserial.loopback import LoopbackLink as Link


@pytest.fixture
def link():
    link = Link()
    link.status_pub = link.nh.advertise("status", Status)
    link.received = []
    link.nh.subscribe("stepper_setpoint", StepperSetpoint, link.received.append)
    link.connect()
    return link


def test_negotiation_creates_ros_endpoints(link):
    assert link.nh.connected
    assert link.bridge.synced
    assert link.ros.publishers == [("status", Status)]
    assert list(link.ros.subscribers) == ["stepper_setpoint"]
    assert link.bridge.status().level == DIAG_OK


def test_device_publishes_to_ros(link):
    msg = Status(state=2, bumper_left=True, loop_time_us=1234, sync_age_ms=7)
    assert link.status_pub.publish(msg)
    link.pump()
    assert link.ros.published["status"] == [msg]


def test_ros_messages_reach_the_device(link):
    msg = StepperSetpoint(left=1.5, right=-0.25)
    link.ros.subscribers["stepper_setpoint"](msg)
    link.pump()
    assert link.received == [msg]


def test_time_sync_gives_host_time(link):
    secs, nsecs = link.nh.now()
    assert secs == 1000 and abs(nsecs - 500000000) < 200000000


def test_log_goes_to_rosout(link):
    link.nh.logwarn("bumper stuck")
    link.pump()
    assert (Log.WARN, "bumper stuck") in link.ros.logs


def test_parameters_by_type(link):
    link.ros.params.update({"gains": [1.0, 2.5], "name": "mega", "steps": 3200, "flags": [True, False],
                            "mixed": [1, "a"], "table": {"a": 1}})
    assert link.nh.get_param("gains") == ([], pytest.approx([1.0, 2.5]), [])
    assert link.nh.get_param("name") == ([], [], ["mega"])
    assert link.nh.get_param("steps") == ([3200], [], [])
    assert link.nh.get_param("flags") == ([1, 0], [], [])
    assert link.nh.get_param("mixed") == ([], [], [])
    assert link.nh.get_param("table") == ([], [], [])
    assert link.nh.get_param("missing") == ([], [], [])
    assert any("missing" in text and level == LOG_ERROR for level, text in link.ros.logs)


def test_device_serves_a_service():
    link = Link()
    link.nh.advertise_service("mower_state", MowerState,
                              lambda req: MowerStateResponse(accepted=req.start, state=2, message="ok"))
    link.connect()
    result = {}
    caller = threading.Thread(target=lambda: result.update(r=link.ros.servers["mower_state"](
        MowerStateRequest(mask=MowerStateRequest.START, start=True))))
    caller.start()
    while caller.is_alive():
        link.nh.spin_once(timeout=0.02)
    assert result["r"] == MowerStateResponse(accepted=True, state=2, message="ok")


def test_device_calls_a_ros_service():
    link = Link()
    client = link.nh.service_client("mower_state", MowerState)
    link.connect()
    link.ros.proxies["mower_state"] = lambda req: MowerStateResponse(accepted=False, state=5, message=f"mask {req.mask}")
    assert client.call(MowerStateRequest(mask=8, estop=True)) == MowerStateResponse(accepted=False, state=5, message="mask 8")


def test_device_service_times_out_clearly():
    link = Link(bridge_config=BridgeConfig(service_timeout=0.2))
    link.nh.advertise_service("mower_state", MowerState, lambda req: MowerStateResponse())
    link.connect()
    with pytest.raises(RuntimeError, match="no response within"):
        link.ros.servers["mower_state"](MowerStateRequest())  # nobody spins the device


class WrongStatus(Status):
    _md5sum = "0123456789abcdef0123456789abcdef"


def test_md5_mismatch_refuses_only_that_topic():
    link = Link()
    bad = link.nh.advertise("status", WrongStatus)
    good = link.nh.advertise("chatter", String)
    link.connect()
    assert link.ros.publishers == [("chatter", String)]
    status = link.bridge.status()
    assert status.level == DIAG_WARN and "status" in status.message
    reason = link.bridge.refused["status"]
    assert "md5 mismatch" in reason and WrongStatus._md5sum in reason and Status._md5sum in reason
    assert any(level == LOG_ERROR and "refusing status" in text for level, text in link.ros.logs)
    bad.publish(WrongStatus())
    good.publish(String(data="hi"))
    link.pump()
    assert "status" not in link.ros.published and link.ros.published["chatter"] == [String(data="hi")]
    assert link.bridge.counters.unknown_topic == 1


def test_unknown_type_is_refused():
    class Alien(String):
        _type = "no_such_pkg/Alien"

    link = Link()
    link.nh.advertise("alien", Alien)
    link.connect()
    assert "unknown on the host" in link.bridge.refused["alien"]


def test_tx_stop_silences_the_device(link):
    link.bridge.shutdown()
    link.pump()
    assert not link.nh.connected and link.nh.tx_stopped
    assert not link.status_pub.publish(Status())


def test_reconnect_renegotiates_and_keeps_ros_endpoints(link):
    link.bridge.disconnected()
    assert link.bridge.status().level == DIAG_ERROR
    link.ros.subscribers["stepper_setpoint"](StepperSetpoint(left=1.0))
    assert link.bridge.counters.dropped_not_synced == 1
    link.connect()
    assert link.bridge.synced and link.bridge.counters.connects == 2
    assert link.ros.publishers == [("status", Status)]  # the same rospy publisher, not a second one
    link.status_pub.publish(Status(state=1))
    link.pump()
    assert link.ros.published["status"] == [Status(state=1)]


def test_lost_sync_requests_topics_again(link):
    clock = link.clock
    link.to_device.queue.clear()
    clock.t += 16.0
    link.bridge.tick()
    assert link.to_device.get_nowait() == protocol.REQUEST_TOPICS_FRAME
    assert any("lost sync" in text for _, text in link.ros.logs)


def test_partial_frame_expires_after_silence(link):
    link.bridge.receive(protocol.encode_frame(125, bytes(40))[:10])
    link.bridge.tick()
    assert link.bridge.decoder.pending == 10
    link.clock.t += 1.0
    link.bridge.tick()
    assert link.bridge.decoder.pending == 0 and link.bridge.decoder.stats.truncated >= 1


def test_message_larger_than_device_buffer_is_dropped():
    link = Link(client_config=ClientConfig(input_buffer=16))
    got = []
    link.nh.subscribe("blob", UInt8MultiArray, got.append)
    link.connect()
    link.ros.subscribers["blob"](UInt8MultiArray(data=bytes(64)))
    link.pump()
    assert got == [] and link.bridge.counters.dropped_too_large == 1
    assert any("exceed the device's buffer of 16" in text for _, text in link.ros.logs)


def test_payload_that_does_not_fit_the_type_is_counted(link):
    status_id = link.status_pub.topic_id
    link.bridge.receive(protocol.encode_frame(status_id, b"\x01\x02"))
    link.bridge.receive(protocol.encode_frame(status_id, serialize(Status(state=3))))
    assert link.bridge.counters.bad_messages == 1
    assert link.ros.published["status"] == [Status(state=3)]


@settings(max_examples=60, derandomize=True, deadline=None)
@given(st.lists(st.tuples(st.binary(max_size=80), st.integers(0, 255)), min_size=1, max_size=6))
def test_garbage_between_device_frames_never_breaks_the_bridge(chunks):
    link = Link()
    pub = link.nh.advertise("status", Status)
    link.connect()
    sent = []
    for noise, state in chunks:
        link.bridge.receive(noise)
        link.clock.t += 1.0  # the line goes quiet after the noise
        link.bridge.tick()
        sent.append(Status(state=state, loop_time_us=state * 3))
        raw = protocol.encode_frame(pub.topic_id, serialize(sent[-1]))
        link.bridge.receive(raw)
    assert link.ros.published.get("status", []) == sent
    assert link.bridge.status().level in (DIAG_OK, DIAG_WARN)


def test_time_request_answer_is_std_msgs_time(link):
    link.to_device.queue.clear()
    link.bridge.receive(protocol.encode_frame(protocol.ID_TIME, struct.pack("<II", 0, 0)))
    frame = protocol.FrameDecoder().feed(link.to_device.get_nowait())[0]
    assert frame == protocol.Frame(protocol.ID_TIME, struct.pack("<II", 1000, 500000000))


def test_blocking_client_call_needs_read():
    from rosshaun_hw_iface.rosserial.client import NodeHandle
    nh = NodeHandle(lambda data: None)
    nh.connected = True
    with pytest.raises(ClientError, match="read function"):
        nh.get_param("x")



reserved_or_known = st.sampled_from([0, 1, 2, 3, 4, 5, 6, 7, 10, 11, 99, 100, 125, 126, 65535])


@settings(max_examples=150, derandomize=True, deadline=None)
@given(st.lists(st.tuples(reserved_or_known, st.binary(max_size=60)), min_size=1, max_size=10))
def test_random_payloads_on_any_topic_id_never_break_either_end(frames):
    link = Link()
    pub = link.nh.advertise("status", Status)
    got = []
    link.nh.subscribe("stepper_setpoint", StepperSetpoint, got.append)
    link.connect()
    for topic_id, payload in frames:
        link.bridge.receive(protocol.encode_frame(topic_id, payload))  # device -> bridge
        link.nh.receive(protocol.encode_frame(topic_id, payload))      # bridge -> device
    link.pump()
    link.bridge.connected()  # whatever happened, a new negotiation brings the link back
    link.pump()
    assert link.nh.connected and link.bridge.synced
    assert pub.publish(Status(state=4))
    link.pump()
    assert link.ros.published["status"][-1] == Status(state=4)
    link.ros.subscribers["stepper_setpoint"](StepperSetpoint(left=2.0))
    link.pump()
    assert got[-1] == StepperSetpoint(left=2.0)


def test_client_counts_payloads_that_do_not_fit(link):
    link.nh.receive(protocol.encode_frame(protocol.ID_TIME, b"\x01"))
    link.nh.receive(protocol.encode_frame(100, b"\x01"))  # stepper_setpoint needs more bytes
    assert link.nh.bad_messages == 2 and link.received == []


def test_unanswered_request_is_repeated_until_the_device_answers():
    link = Link()
    link.nh.advertise("status", Status)
    link.bridge.connected()
    assert link.to_device.get_nowait() == protocol.REQUEST_TOPICS_FRAME  # lost: the device is in its bootloader
    link.bridge.tick()
    assert link.to_device.empty()  # not yet
    link.clock.t += 1.1
    link.bridge.tick()
    assert link.to_device.get_nowait() == protocol.REQUEST_TOPICS_FRAME
    link.to_device.put(protocol.REQUEST_TOPICS_FRAME)
    link.pump()
    assert link.bridge.synced
    link.clock.t += 1.1
    link.bridge.tick()
    assert link.to_device.queue[-1] == protocol.REQUEST_TOPICS_FRAME  # once more, to confirm the set
    link.pump()
    link.clock.t += 1.1
    link.bridge.tick()
    assert link.bridge.settled
    link.clock.t += 1.1
    link.bridge.tick()
    assert link.to_device.empty()  # the same answer twice: no more requests


def test_service_with_wrong_md5_is_not_served():
    class OldMowerState(MowerState):
        class _request_class(MowerStateRequest):
            _md5sum = "ffffffffffffffffffffffffffffffff"

    link = Link()
    link.nh.advertise_service("mower_state", OldMowerState, lambda req: MowerStateResponse())
    link.connect()
    assert "mower_state" not in link.ros.servers
    assert "md5 mismatch for the service request" in link.bridge.refused["mower_state"]


def test_groovy_device_is_named_in_the_sync_error():
    link = Link()
    link.bridge.connected()
    old_frame = bytearray(protocol.encode_frame(protocol.ID_TIME, bytes(8)))
    old_frame[1] = 0xFF  # rosserial 0.4 and earlier sent ff ff
    link.bridge.receive(bytes(old_frame))
    link.clock.t += 16.0
    link.bridge.tick()
    errors = [text for level, text in link.ros.logs if level == LOG_ERROR]
    assert any("unable to sync" in text and "0xff" in text and "groovy" in text for text in errors)
    assert link.bridge.status().level == DIAG_ERROR


def drop_first_frame(link, topic_id, name):
    """The device's next frame on ``topic_id`` naming ``name`` is lost on the wire (a busy host)."""
    send = link.nh._write
    lost = []

    def write(frame):
        if not lost and frame[5:7] == topic_id.to_bytes(2, "little") and name.encode() in frame:
            lost.append(frame)
            return
        send(frame)

    link.nh._write = write
    return lost


def negotiate_with_retries(link, seconds=5):
    link.bridge.connected()
    for _ in range(seconds):
        link.pump()
        link.clock.t += 1.1
        link.bridge.tick()
    link.pump()


@pytest.mark.parametrize("half", [protocol.ID_SERVICE_SERVER + protocol.ID_PUBLISHER,
                                  protocol.ID_SERVICE_SERVER + protocol.ID_SUBSCRIBER])
def test_lost_topic_info_of_a_service_half_still_ends_served(half):
    link = Link()
    link.nh.advertise("status", Status)
    link.nh.advertise_service("mower_state", MowerState, lambda req: MowerStateResponse(accepted=True, message="ok"))
    lost = drop_first_frame(link, half, "mower_state")
    negotiate_with_retries(link)
    assert lost, "the test must really lose the frame"
    assert "mower_state" in link.ros.servers
    assert link.bridge.settled and link.bridge.status().level == DIAG_OK


def test_lost_topic_info_of_a_device_client_half_is_negotiated_again():
    link = Link()
    client = link.nh.service_client("mower_state", MowerState)
    lost = drop_first_frame(link, protocol.ID_SERVICE_CLIENT + protocol.ID_SUBSCRIBER, "mower_state")
    negotiate_with_retries(link)
    assert lost and link.bridge.settled
    link.ros.proxies["mower_state"] = lambda req: MowerStateResponse(state=3)
    assert client.call(MowerStateRequest()) == MowerStateResponse(state=3)


def test_lost_topic_info_of_a_publisher_is_requested_again():
    link = Link()
    pub = link.nh.advertise("status", Status)
    lost = drop_first_frame(link, protocol.ID_PUBLISHER, "status")
    link.bridge.connected()
    link.pump()
    assert lost and link.ros.publishers == []
    pub.publish(Status(state=2))  # on an id the bridge never heard of
    negotiate_with_retries(link)
    assert link.ros.publishers == [("status", Status)] and link.bridge.settled
    pub.publish(Status(state=3))
    link.pump()
    assert link.ros.published["status"] == [Status(state=3)]


def test_lost_topic_info_of_a_subscriber_is_found_by_the_confirming_request():
    link = Link()
    link.nh.advertise("status", Status)
    link.nh.subscribe("stepper_setpoint", StepperSetpoint, lambda msg: None)
    lost = drop_first_frame(link, protocol.ID_SUBSCRIBER, "stepper_setpoint")
    negotiate_with_retries(link)
    assert lost and list(link.ros.subscribers) == ["stepper_setpoint"] and link.bridge.settled


def test_no_topic_requests_after_shutdown():
    link = Link()
    link.nh.advertise("status", Status)
    link.connect()
    link.bridge.shutdown()
    assert link.to_device.queue[-1] == protocol.TX_STOP_FRAME
    link.to_device.queue.clear()
    for _ in range(20):  # past request_retry and sync_timeout: a stopped device stays stopped
        link.clock.t += 1.1
        link.bridge.tick()
    assert link.to_device.empty()
