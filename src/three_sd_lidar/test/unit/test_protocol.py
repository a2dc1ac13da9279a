"""The Nano <-> host wire protocol: round trips, and corruption that only ever costs counted frames."""
import pytest
from hypothesis import given, settings, strategies as st

from three_sd_lidar.protocol import (
    ENTRY_SIZE, HEADER_SIZE, MAX_ENTRIES, REQUEST, Entry, Frame, FrameDecoder, ProtocolError,
    crc16, encode_frame)

millimetres = st.integers(0, 0xFFFF).map(lambda mm: mm / 1000.0)
entries = st.builds(Entry, millimetres, millimetres, millimetres)


@st.composite
def frames(draw):
    items = tuple(draw(st.lists(entries, max_size=MAX_ENTRIES)))
    position = draw(st.integers(max(len(items) - 1, 0), 0xFFFF))
    return Frame(sweep=draw(st.integers(0, 255)), position=position,
                 max_position=draw(st.integers(0, 0xFFFF)), step_us=draw(st.integers(0, 0xFFFF)),
                 age_ms=draw(st.integers(0, 0xFFFF)), entries=items)


def feed_in_chunks(decoder, data, cuts):
    out = []
    last = 0
    for cut in sorted(c % (len(data) + 1) for c in cuts) + [len(data)]:
        out += decoder.feed(data[last:cut])
        last = cut
    return out


def test_crc_is_ccitt_false():
    # The standard check value of CRC-16/CCITT-FALSE, which avr-libc's _crc_xmodem_update
    # produces from init 0xFFFF.
    assert crc16(b"123456789") == 0x29B1


def test_frame_layout():
    data = encode_frame(Frame(7, 3, 469, 4264, 12, (Entry(1.234, 0.0, 0.5),)))
    assert data[:2] == b"\x5a\xa5" and len(data) == HEADER_SIZE + ENTRY_SIZE
    assert data[2] == 1 and data[3] == 7
    assert data[HEADER_SIZE:] == (1234).to_bytes(2, "little") + b"\x00\x00" + (500).to_bytes(2, "little")
    assert REQUEST == b"\xa5\x52"


@pytest.mark.parametrize("frame", [
    Frame(0, 100, 469, 4264, 0, (Entry(70.0, 0, 0),)),        # range beyond 65.535 m
    Frame(256, 100, 469, 4264, 0, ()),                        # sweep number beyond a byte
    Frame(0, 1, 469, 4264, 0, (Entry(1, 1, 1),) * 3),         # entries would start before step 0
    Frame(0, 100, 469, 4264, 0, (Entry(1, 1, 1),) * (MAX_ENTRIES + 1)),
])
def test_unencodable_frames_are_rejected(frame):
    with pytest.raises(ProtocolError):
        encode_frame(frame)


@settings(max_examples=200, deadline=None, derandomize=True)
@given(st.lists(frames(), max_size=6), st.lists(st.integers(0, 10_000), max_size=8))
def test_round_trip_with_arbitrary_read_boundaries(sent, cuts):
    decoder = FrameDecoder()
    data = b"".join(encode_frame(f) for f in sent)
    assert feed_in_chunks(decoder, data, cuts) == sent
    assert decoder.stats.dropped == 0 and decoder.stats.skipped_bytes == 0
    assert decoder.pending == 0


@st.composite
def corruptions(draw, size):
    """(kind, offset, payload): overwrite bytes, delete a run, or insert garbage."""
    kind = draw(st.sampled_from(["overwrite", "delete", "insert"]))
    offset = draw(st.integers(0, max(size - 1, 0)))
    garbage = draw(st.binary(min_size=1, max_size=20))
    return kind, offset, garbage


def apply(data, corruption):
    kind, offset, garbage = corruption
    if kind == "overwrite":
        end = min(len(data), offset + len(garbage))
        mangled = bytes(g ^ 0xFF if g == d else g for g, d in zip(garbage, data[offset:end]))
        return data[:offset] + mangled + data[end:], (offset, end)
    if kind == "delete":
        end = min(len(data), offset + len(garbage))
        return data[:offset] + data[end:], (offset, max(end, offset + 1))
    return data[:offset] + garbage + data[offset:], (offset, offset + 1)


def is_subsequence(part, whole):
    it = iter(whole)
    return all(any(p == w for w in it) for p in part)


@settings(max_examples=400, deadline=None, derandomize=True)
@given(st.lists(frames(), min_size=1, max_size=5), st.data())
def test_corruption_costs_only_the_touched_frames_and_is_counted(sent, data):
    encoded = [encode_frame(f) for f in sent]
    stream = b"".join(encoded)
    corruption = data.draw(corruptions(len(stream)))
    mangled, (lo, hi) = apply(stream, corruption)
    # A new good frame after the damage, as the next answer of the Nano would be.
    tail = Frame(9, 5, 469, 4264, 3, (Entry(1.0, 0.5, 0.25),))
    decoder = FrameDecoder()
    got = decoder.feed(mangled + encode_frame(tail))
    got += decoder.discard_incomplete()

    # Never a wrong frame: what comes out is an ordered subset of what went in.
    assert is_subsequence(got, sent + [tail])
    # Frames whose bytes the corruption did not touch all arrive.
    start = 0
    touched, removed = set(), set()
    for index, chunk in enumerate(encoded):
        if start < hi and lo < start + len(chunk):
            touched.add(index)
        if corruption[0] == "delete" and lo <= start and start + len(chunk) <= hi:
            removed.add(index)  # cut out whole: the stream is valid, only positions show the gap
        start += len(chunk)
    untouched = [f for i, f in enumerate(sent) if i not in touched]
    assert is_subsequence(untouched + [tail], got)
    # Any other loss shows in the counters (which frames are gone the driver sees from the gap
    # in turret positions: a run of garbage can swallow several short frames at once).
    if got != [f for i, f in enumerate(sent) if i not in removed] + [tail]:
        assert decoder.stats.dropped + decoder.stats.resyncs > 0


def test_truncated_frame_is_dropped_and_the_next_one_kept():
    first = Frame(1, 39, 469, 4264, 0, tuple(Entry(2.0 + i / 1000, 0, 0) for i in range(MAX_ENTRIES)))
    second = Frame(1, 45, 469, 4264, 0, tuple(Entry(3.0, 0.4, 0) for _ in range(6)))
    decoder = FrameDecoder()
    got = decoder.feed(encode_frame(first)[:100] + encode_frame(second))
    # The truncated frame claims more bytes than have come: wait, then give up on timeout.
    assert got == [] and decoder.pending > 0
    assert decoder.discard_incomplete() == [second]
    assert decoder.stats.dropped == 1 and decoder.pending == 0


def test_flipped_payload_bit_is_a_counted_drop():
    good = Frame(2, 10, 469, 4264, 1, (Entry(1.5, 0.3, 0.2),) * 4)
    data = bytearray(encode_frame(good))
    data[HEADER_SIZE + 3] ^= 0x10
    decoder = FrameDecoder()
    assert decoder.feed(bytes(data) + encode_frame(good)) == [good]
    assert decoder.stats.dropped == 1 and decoder.stats.frames == 1
