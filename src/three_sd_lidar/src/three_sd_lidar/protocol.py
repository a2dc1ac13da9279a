"""The wire protocol between the 3sd scanner's Nano and the host (thesis listings 4.2 and 4.3).

The host asks, the Nano answers with what its ring buffer holds. Every multi-byte field is
little-endian. The firmware (``firmware/nano_lidar``) and the emulated Nano in rosshaun_sim speak
exactly this; the emulator imports this module.

Request (host -> Nano), 2 bytes::

    0xA5 0x52            sync, 'R' (read the buffer)

Response (Nano -> host), a 14-byte header and ``count`` entries of 6 bytes::

    off size field
    0   1    0x5A        sync
    1   1    0xA5        sync
    2   1    count       entries in this frame, 0..MAX_ENTRIES
    3   1    sweep       sweep number, wraps at 256; a new number starts a new sweep
    4   2    position    turret step index of the newest entry (0 = first ray of the sweep)
    6   2    max         step index of the last ray (MAX); position == max ends the sweep
    8   2    step_us     period of one turret step [us]
    10  2    age_ms      time since the newest entry was measured [ms], saturating at 65535
    12  2    crc         CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) of bytes 2..11 + payload
    14  6*n  entries     per step, oldest first: ir_mm, us_left_mm, us_right_mm (uint16;
                         0 = no reading); the last one was taken at ``position``

A frame whose count exceeds MAX_ENTRIES, whose positions would start before step 0, or whose
CRC does not match is dropped and counted; the decoder then searches for the next sync from the
byte after the bad frame's first sync byte, so it loses at most that frame.
"""
import binascii
import struct
from dataclasses import dataclass, field
from typing import List, Tuple

REQUEST = b"\xa5\x52"
SYNC = b"\x5a\xa5"
MAX_ENTRIES = 40
HEADER_SIZE = 14
ENTRY_SIZE = 6
MAX_FRAME_SIZE = HEADER_SIZE + MAX_ENTRIES * ENTRY_SIZE
UINT16_MAX = 0xFFFF

_HEADER = struct.Struct("<2sBBHHHHH")
_FIELDS = struct.Struct("<BBHHHH")  # the header bytes 2..11 the CRC covers
_ENTRY = struct.Struct("<HHH")


class ProtocolError(ValueError):
    """A frame cannot be encoded (a field out of its range)."""


@dataclass(frozen=True)
class Entry:
    """One turret step's readings in metres; 0.0 means the sensor gave no reading."""
    ir: float
    us_left: float
    us_right: float


@dataclass(frozen=True)
class Frame:
    """One response: the entries for steps ``position - len(entries) + 1 .. position``."""
    sweep: int
    position: int
    max_position: int
    step_us: int
    age_ms: int
    entries: Tuple[Entry, ...] = ()

    @property
    def first_position(self) -> int:
        return self.position - len(self.entries) + 1

    @property
    def ends_sweep(self) -> bool:
        return self.position == self.max_position and len(self.entries) > 0


def crc16(data: bytes) -> int:
    """CRC-16/CCITT-FALSE; the firmware computes it with avr-libc's ``_crc_xmodem_update``."""
    return binascii.crc_hqx(data, 0xFFFF)


def _to_mm(metres: float, name: str) -> int:
    mm = int(round(metres * 1000.0))
    if not 0 <= mm <= UINT16_MAX:
        raise ProtocolError(f"{name} {metres!r} m is outside 0..{UINT16_MAX / 1000.0} m")
    return mm


def encode_frame(frame: Frame) -> bytes:
    """The bytes the Nano sends for ``frame`` (ranges are rounded to whole millimetres)."""
    n = len(frame.entries)
    if n > MAX_ENTRIES:
        raise ProtocolError(f"{n} entries exceed MAX_ENTRIES={MAX_ENTRIES}")
    if not 0 <= frame.sweep <= 0xFF:
        raise ProtocolError(f"sweep {frame.sweep} is outside 0..255")
    for name in ("position", "max_position", "step_us", "age_ms"):
        value = getattr(frame, name)
        if not 0 <= value <= UINT16_MAX:
            raise ProtocolError(f"{name} {value} is outside 0..{UINT16_MAX}")
    if frame.first_position < 0:
        raise ProtocolError(f"{n} entries ending at position {frame.position} start before step 0")
    fields = _FIELDS.pack(n, frame.sweep, frame.position, frame.max_position, frame.step_us,
                          frame.age_ms)
    payload = b"".join(
        _ENTRY.pack(_to_mm(e.ir, "ir"), _to_mm(e.us_left, "us_left"), _to_mm(e.us_right, "us_right"))
        for e in frame.entries)
    return SYNC + fields + struct.pack("<H", crc16(fields + payload)) + payload


@dataclass
class DecoderStats:
    frames: int = 0          # frames decoded
    dropped: int = 0         # frames detected as corrupt (bad count, bad CRC, bad position)
    skipped_bytes: int = 0   # bytes discarded while searching for a sync
    resyncs: int = 0         # runs of discarded bytes (garbage, or a frame whose sync was hit)


@dataclass
class FrameDecoder:
    """Turns a byte stream into frames; call :meth:`feed` with whatever bytes arrived.

    Bytes of an incomplete frame are kept until the rest arrives, so reads may split frames
    anywhere.
    """
    stats: DecoderStats = field(default_factory=DecoderStats)
    _buffer: bytearray = field(default_factory=bytearray)

    def feed(self, data: bytes) -> List[Frame]:
        self._buffer += data
        frames = []
        while True:
            start = self._buffer.find(SYNC)
            if start < 0:
                # Keep a trailing first sync byte: its partner may be in the next read.
                keep = 1 if self._buffer[-1:] == SYNC[:1] else 0
                if len(self._buffer) > keep:
                    self.stats.skipped_bytes += len(self._buffer) - keep
                    self.stats.resyncs += 1
                del self._buffer[:len(self._buffer) - keep]
                return frames
            if start:
                self.stats.skipped_bytes += start
                self.stats.resyncs += 1
                del self._buffer[:start]
            if len(self._buffer) < HEADER_SIZE:
                return frames
            _, n, sweep, position, max_position, step_us, age_ms, crc = _HEADER.unpack_from(self._buffer)
            if n > MAX_ENTRIES or position - n + 1 < 0:
                self._drop()
                continue
            size = HEADER_SIZE + n * ENTRY_SIZE
            if len(self._buffer) < size:
                return frames
            payload = bytes(self._buffer[HEADER_SIZE:size])
            if crc16(bytes(self._buffer[2:12]) + payload) != crc:
                self._drop()
                continue
            del self._buffer[:size]
            entries = tuple(Entry(ir / 1000.0, left / 1000.0, right / 1000.0)
                            for ir, left, right in _ENTRY.iter_unpack(payload))
            frames.append(Frame(sweep, position, max_position, step_us, age_ms, entries))
            self.stats.frames += 1

    def _drop(self):
        """Discard the bad frame's first sync byte; the search resumes right after it."""
        self.stats.dropped += 1
        self.stats.skipped_bytes += 1
        del self._buffer[:1]

    def discard_incomplete(self) -> List[Frame]:
        """Give up on a frame whose rest never came (a truncated frame; call it when a read
        times out with :attr:`pending` bytes) and decode what follows it."""
        if len(self._buffer) < len(SYNC) or not self._buffer.startswith(SYNC):
            return self.feed(b"")
        self._drop()
        return self.feed(b"")

    @property
    def pending(self) -> int:
        """Bytes held back waiting for the rest of a frame."""
        return len(self._buffer)
