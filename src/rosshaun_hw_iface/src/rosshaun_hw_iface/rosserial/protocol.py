"""rosserial wire protocol, version 2 ("hydro" and later): frame layout, reserved topic ids, codec.

A frame on the wire::

    0xff  0xfe  len_lo len_hi  len_chk  topic_lo topic_hi  payload[len]  chk

* ``0xff`` is the sync flag, ``0xfe`` the protocol version (rosserial 0.5+; 0xff was rev 0).
* ``len`` is the payload length, unsigned 16 bit little endian; ``len_chk = 255 - (len_lo + len_hi) % 256``.
* ``topic`` is the topic id, unsigned 16 bit little endian.
* ``chk = 255 - (topic_lo + topic_hi + sum(payload)) % 256``.

Both ends use the same frame; what a topic id means depends on the direction (see the ``ID_*``
constants, which are those of rosserial_msgs/TopicInfo). No ROS import: pure bytes.
"""
from dataclasses import dataclass, field

SYNC_FLAG = 0xFF
PROTOCOL_VERSION = 0xFE
PROTOCOL_VERSION_NAMES = {
    0xFF: "rev 0 (rosserial 0.4 and earlier, groovy)",
    0xFE: "rev 1 (rosserial 0.5 and later, hydro+)",
    0xFD: "a future rosserial version",
}
HEADER_SIZE = 7  # sync, version, 2 length bytes, length checksum, 2 topic id bytes
OVERHEAD = HEADER_SIZE + 1  # plus the trailing checksum

# Reserved topic ids (rosserial_msgs/TopicInfo constants). Device endpoints are announced with a
# TopicInfo sent on the id of their kind; service endpoints are a publisher/subscriber pair.
ID_PUBLISHER = 0
ID_SUBSCRIBER = 1
ID_SERVICE_SERVER = 2  # + ID_PUBLISHER: the device's responses; + ID_SUBSCRIBER: requests to it
ID_SERVICE_CLIENT = 4  # + ID_PUBLISHER: the device's requests; + ID_SUBSCRIBER: responses to it
ID_PARAMETER_REQUEST = 6
ID_LOG = 7
ID_TIME = 10
ID_TX_STOP = 11
FIRST_USER_TOPIC_ID = 100  # rosserial_client numbers its subscribers from 100, publishers after them

# The host's "tell me your topics" request: an empty frame on ID_PUBLISHER.
DEFAULT_MAX_PAYLOAD = 4096


class FrameError(ValueError):
    """A frame that cannot be encoded (payload too long, topic id out of range)."""


def checksum(data):
    """rosserial's checksum byte: 255 minus the byte sum modulo 256."""
    return 255 - (sum(data) % 256)


def encode_frame(topic_id, payload=b""):
    """The bytes of one frame carrying ``payload`` on ``topic_id``."""
    payload = bytes(payload)
    if not 0 <= topic_id <= 0xFFFF:
        raise FrameError(f"topic id {topic_id} outside 0..65535")
    if len(payload) > 0xFFFF:
        raise FrameError(f"payload of {len(payload)} bytes exceeds the 16-bit length field")
    length = len(payload).to_bytes(2, "little")
    topic = topic_id.to_bytes(2, "little")
    return (bytes((SYNC_FLAG, PROTOCOL_VERSION)) + length + bytes((checksum(length),)) + topic + payload
            + bytes((checksum(topic + payload),)))


@dataclass(frozen=True)
class Frame:
    topic_id: int
    payload: bytes


@dataclass
class DecoderStats:
    """What the decoder saw. A bad frame is dropped (and counted); skipped bytes are noise between frames."""

    frames: int = 0
    skipped_bytes: int = 0          # bytes before a sync flag, not part of any frame
    bad_version: int = 0            # sync flag followed by another protocol version
    bad_length_checksum: int = 0
    bad_checksum: int = 0
    oversize: int = 0               # length beyond max_payload: taken as a corrupted header
    truncated: int = 0              # frame started but its remaining bytes never came (see expire())
    last_bad_version: int = -1      # the last foreign protocol version byte seen, -1 if none

    @property
    def bad_frames(self):
        return self.bad_version + self.bad_length_checksum + self.bad_checksum + self.oversize + self.truncated

    def as_dict(self):
        return {"frames": self.frames, "bad_frames": self.bad_frames, "skipped_bytes": self.skipped_bytes,
                "bad_version": self.bad_version, "bad_length_checksum": self.bad_length_checksum,
                "bad_checksum": self.bad_checksum, "oversize": self.oversize, "truncated": self.truncated}


@dataclass
class FrameDecoder:
    """Incremental decoder: ``feed()`` bytes as they arrive, get complete frames back.

    On any error it drops only the first byte of the candidate frame and scans again from the next
    byte, so a good frame that follows (or hides inside) a corrupted one is still found.
    ``expire()`` is called by the owner when the line went quiet mid-frame: the partial frame can
    never complete and is dropped, and what followed its sync flag is scanned again.
    """

    max_payload: int = DEFAULT_MAX_PAYLOAD
    stats: DecoderStats = field(default_factory=DecoderStats)

    def __post_init__(self):
        self._buffer = bytearray()

    @property
    def pending(self):
        """Bytes held back as the start of a frame that is not complete yet."""
        return len(self._buffer)

    def feed(self, data):
        self._buffer += data
        return self._scan()

    def expire(self):
        """Give up on the incomplete frame at the head of the buffer; returns frames found behind it."""
        frames = []
        while self._buffer:
            self.stats.truncated += 1
            del self._buffer[:1]
            frames += self._scan()
        return frames

    def reset(self):
        """Forget buffered bytes (a new connection); counts them as truncated if a frame had begun."""
        if self._buffer:
            self.stats.truncated += 1
        self._buffer.clear()

    def _scan(self):
        frames = []
        buf = self._buffer
        stats = self.stats
        while buf:
            start = buf.find(SYNC_FLAG)
            if start < 0:
                stats.skipped_bytes += len(buf)
                buf.clear()
                break
            if start:
                stats.skipped_bytes += start
                del buf[:start]
            if len(buf) < 2:
                break
            version = buf[1]
            if version != PROTOCOL_VERSION:
                if version == SYNC_FLAG:  # a run of flags: the frame may begin at the next one
                    stats.skipped_bytes += 1
                else:
                    stats.bad_version += 1
                    stats.last_bad_version = version
                del buf[:1]
                continue
            if len(buf) < 5:
                break
            if (buf[2] + buf[3] + buf[4]) % 256 != 255:
                stats.bad_length_checksum += 1
                del buf[:1]
                continue
            length = buf[2] | (buf[3] << 8)
            if length > self.max_payload:
                stats.oversize += 1
                del buf[:1]
                continue
            end = HEADER_SIZE + length + 1
            if len(buf) < end:
                break
            if sum(buf[5:end]) % 256 != 255:  # topic id, payload and checksum byte sum to 255 mod 256
                stats.bad_checksum += 1
                del buf[:1]
                continue
            frames.append(Frame(buf[5] | (buf[6] << 8), bytes(buf[HEADER_SIZE:end - 1])))
            stats.frames += 1
            del buf[:end]
        return frames


REQUEST_TOPICS_FRAME = encode_frame(ID_PUBLISHER)
TX_STOP_FRAME = encode_frame(ID_TX_STOP)
