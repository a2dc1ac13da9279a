"""Frame codec against hand-written vectors, and property tests on garbage, truncation, bit flips."""
import json
import os
import random

import pytest
from hypothesis import given, settings, strategies as st

from rosshaun_hw_iface.rosserial import protocol
from rosshaun_hw_iface.rosserial.protocol import Frame, FrameDecoder, encode_frame

VECTORS = json.load(open(os.path.join(os.path.dirname(__file__), "..", "data", "rosserial_vectors.json")))["vectors"]
PROPERTY = settings(max_examples=200, derandomize=True, deadline=None)


@pytest.mark.parametrize("vector", VECTORS, ids=[v["name"] for v in VECTORS])
def test_encode_matches_vector(vector):
    assert encode_frame(vector["topic_id"], bytes.fromhex(vector["payload"])).hex() == vector["frame"]


@pytest.mark.parametrize("vector", VECTORS, ids=[v["name"] for v in VECTORS])
def test_decode_matches_vector_fed_byte_by_byte(vector):
    decoder = FrameDecoder()
    frames = []
    for byte in bytes.fromhex(vector["frame"]):
        frames += decoder.feed(bytes((byte,)))
    assert frames == [Frame(vector["topic_id"], bytes.fromhex(vector["payload"]))]
    assert decoder.stats.bad_frames == 0 and decoder.stats.skipped_bytes == 0 and decoder.pending == 0


def test_reserved_frames_are_rosserial_python_literals():
    assert protocol.REQUEST_TOPICS_FRAME == b"\xff\xfe\x00\x00\xff\x00\x00\xff"
    assert protocol.TX_STOP_FRAME == b"\xff\xfe\x00\x00\xff\x0b\x00\xf4"


def test_encode_rejects_out_of_range():
    with pytest.raises(protocol.FrameError, match="topic id"):
        encode_frame(70000, b"")
    with pytest.raises(protocol.FrameError, match="16-bit"):
        encode_frame(100, bytes(70000))


def test_each_error_kind_is_counted():
    good = encode_frame(100, b"abc")
    decoder = FrameDecoder(max_payload=16)
    stream = (b"\x01\x02"                              # noise: skipped
              + b"\xff\xfd" + good[2:]                  # groovy-era version byte
              + good[:4] + b"\x00" + good[5:]           # bad length checksum
              + good[:-1] + bytes(((good[-1] + 1) % 256,))  # bad checksum
              + encode_frame(100, bytes(17))            # longer than max_payload
              + good)
    frames = decoder.feed(stream)
    assert frames == [Frame(100, b"abc")]
    s = decoder.stats
    assert (s.bad_version, s.bad_length_checksum, s.bad_checksum, s.oversize) == (1, 1, 1, 1)
    assert s.last_bad_version == 0xFD
    assert s.skipped_bytes > 2  # the noise plus what was left of the dropped frames


def test_expire_drops_partial_frame_and_keeps_what_follows():
    decoder = FrameDecoder()
    partial = encode_frame(100, bytes(50))[:20]
    assert decoder.feed(partial) == []
    assert decoder.pending == 20
    assert decoder.expire() == []
    assert decoder.stats.truncated >= 1 and decoder.pending == 0
    assert decoder.feed(encode_frame(7, b"x")) == [Frame(7, b"x")]


frames_st = st.lists(st.tuples(st.integers(0, 0xFFFF), st.binary(max_size=64)), min_size=1, max_size=8)
noise_without_flag = st.binary(max_size=30).map(lambda b: b.replace(b"\xff", b"\x00"))


def decode_all(stream, chunk_sizes):
    decoder = FrameDecoder(max_payload=256)
    out, pos, i = [], 0, 0
    while pos < len(stream):
        size = chunk_sizes[i % len(chunk_sizes)]
        out += decoder.feed(stream[pos:pos + size])
        pos += size
        i += 1
    out += decoder.expire()
    return out, decoder


@PROPERTY
@given(frames_st, st.lists(noise_without_flag, min_size=9, max_size=9), st.lists(st.integers(1, 40), min_size=1))
def test_noise_between_frames_is_skipped_and_counted(frames, noise, chunks):
    stream = noise[0] + b"".join(encode_frame(t, p) + noise[i + 1] for i, (t, p) in enumerate(frames))
    decoded, decoder = decode_all(stream, chunks)
    assert decoded == [Frame(t, p) for t, p in frames]
    assert decoder.stats.skipped_bytes == sum(len(n) for n in noise[:len(frames) + 1])
    assert decoder.stats.bad_frames == 0


@PROPERTY
@given(st.binary(max_size=2000), st.lists(st.integers(1, 64), min_size=1))
def test_random_garbage_never_raises_and_ends_clean(garbage, chunks):
    decoded, decoder = decode_all(garbage, chunks)
    for frame in decoded:  # anything accepted is a well-formed frame that re-encodes to bytes of the input
        assert encode_frame(frame.topic_id, frame.payload) in garbage
    assert decoder.pending == 0


def check_damaged_stream(frames, encoded, victim, decoded):
    """The frames before the damaged one come through exactly; anything that comes through after it
    is an original frame or a frame made up by a checksum collision that starts inside the damaged
    bytes (rosserial's 8-bit checksums let about one resync in 256 pass; nothing can be done about
    that on the wire, so it is bounded statistically in test_damage_loses_few_intact_frames)."""
    originals = [Frame(t, p) for t, p in frames]
    assert decoded[:victim] == originals[:victim]
    stream = b"".join(encoded)
    damage_start = sum(len(e) for e in encoded[:victim])
    damage_end = damage_start + len(encoded[victim])
    later = originals[victim + 1:]
    for frame in decoded[victim:]:
        if frame in later:
            later = later[later.index(frame) + 1:]
            continue
        raw = encode_frame(frame.topic_id, frame.payload)
        starts = [i for i in range(len(stream)) if stream.startswith(raw, i)]
        assert any(damage_start <= i < damage_end for i in starts), frame


def truncate(encoded, victim, cut):
    encoded[victim] = encoded[victim][:cut]


def flip(encoded, victim, bit):
    damaged = bytearray(encoded[victim])
    damaged[bit // 8] ^= 1 << (bit % 8)
    encoded[victim] = bytes(damaged)


@PROPERTY
@given(frames_st, st.data())
def test_truncated_frame_is_dropped_and_the_others_survive(frames, data):
    victim = data.draw(st.integers(0, len(frames) - 1))
    encoded = [encode_frame(t, p) for t, p in frames]
    truncate(encoded, victim, data.draw(st.integers(1, len(encoded[victim]) - 1)))
    decoded, decoder = decode_all(b"".join(encoded), [data.draw(st.integers(1, 50))])
    check_damaged_stream(frames, encoded, victim, decoded)
    assert decoder.stats.bad_frames + decoder.stats.skipped_bytes >= 1


@PROPERTY
@given(frames_st, st.data())
def test_bit_flip_drops_that_frame_and_the_others_survive(frames, data):
    victim = data.draw(st.integers(0, len(frames) - 1))
    encoded = [encode_frame(t, p) for t, p in frames]
    flip(encoded, victim, data.draw(st.integers(0, 8 * len(encoded[victim]) - 1)))
    decoded, decoder = decode_all(b"".join(encoded), [data.draw(st.integers(1, 50))])
    check_damaged_stream(frames, encoded, victim, decoded)
    assert decoder.stats.bad_frames + decoder.stats.skipped_bytes >= 1


def test_damage_loses_few_intact_frames():
    """Seeded: over many damaged streams, the intact frames lost to checksum collisions stay rare."""
    rng = random.Random(5)
    intact = lost = 0
    for case in range(3000):
        frames = [(rng.randrange(100, 200), rng.randbytes(rng.randrange(0, 40))) for _ in range(6)]
        encoded = [encode_frame(t, p) for t, p in frames]
        if case % 2:
            truncate(encoded, 2, rng.randrange(1, len(encoded[2])))
        else:
            flip(encoded, 2, rng.randrange(8 * len(encoded[2])))
        decoded, _ = decode_all(b"".join(encoded), [rng.randrange(1, 64)])
        expected = [Frame(t, p) for i, (t, p) in enumerate(frames) if i != 2]
        intact += len(expected)
        lost += sum(1 for f in expected if f not in decoded)
    assert lost / intact < 0.01
