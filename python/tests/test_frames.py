"""decode and Decoder on frames encoded here from docs/protocol.md's layout
(an encoder independent of libgyro's), with garbage and any chunking."""
import struct
import sys
from pathlib import Path

import numpy as np
import pytest

import gyrodrift

# The checksums written from docs/protocol.md, shared with the rig tests.
sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "tests" / "rig"))
from wirecrc import crc16, with_crc  # noqa: E402


def paper(yaw):
    return b"\xa5" + struct.pack("<e", yaw)


def extended(seq, t_us, yaw_udeg, flags=0):
    return with_crc(b"\xa6" + struct.pack("<HIiB", seq, t_us, yaw_udeg, flags))


def rate(seq, raw_z):
    return with_crc(b"\xaa" + struct.pack("<Hh", seq, raw_z))


def identity():
    return with_crc(b"\xa7" + struct.pack("<BBBHHBBBB", 1, 2, 3, 100, 5000, 0, 2, 0x68, 0))


def imu(seq):
    return with_crc(b"\xac" + struct.pack("<H7h", seq, 1, -2, 16384, -500, 10, 20, -30))


def test_crc_check_value():
    assert crc16(b"123456789") == 0x29B1


def test_decode_every_kind_with_its_fields_and_offsets():
    stream = paper(1.5) + extended(7, 123456, -2500000, 1) + identity() + rate(3, -148) + imu(9) + paper(-0.25)
    frames = gyrodrift.decode(stream)
    assert [f["kind"] for f in frames] == ["paper", "extended", "identity", "rate", "imu", "paper"]
    assert frames[0] == {"kind": "paper", "offset": 0, "size": 3, "yaw_binary16": 0x3E00, "yaw_deg": 1.5}
    e = frames[1]
    assert (e["seq"], e["t_us"], e["yaw_udeg"], e["flags"], e["yaw_deg"], e["offset"]) == \
        (7, 123456, -2500000, 1, -2.5, 3)
    i = frames[2]
    assert (i["fw_major"], i["fw_minor"], i["fw_patch"], i["samples"], i["interval_us"], i["who_am_i"]) == \
        (1, 2, 3, 100, 5000, 0x68)
    assert frames[3]["raw_z"] == -148 and frames[3]["seq"] == 3 and frames[3]["size"] == 7
    assert frames[4]["accel"] == [1, -2, 16384] and frames[4]["temp_raw"] == -500 and frames[4]["gyro"] == [10, 20, -30]
    assert frames[5]["yaw_deg"] == -0.25
    offsets = np.cumsum([0] + [f["size"] for f in frames[:-1]])
    assert [f["offset"] for f in frames] == list(offsets)


def test_garbage_and_a_bad_crc_are_skipped_and_counted():
    bad = bytearray(rate(2, 100))
    bad[3] ^= 0xFF
    stream = b"\x00\x13\x37" + rate(1, 5) + bytes(bad) + rate(3, 7)
    d = gyrodrift.Decoder()
    frames = d.feed(stream) + d.finish()
    assert [(f["seq"], f["raw_z"]) for f in frames] == [(1, 5), (3, 7)]
    s = d.stats
    assert s["frames"]["rate"] == 2 and s["crc_failures"] >= 1 and s["bytes_fed"] == len(stream)
    assert s["bytes_fed"] == s["bytes_in_frames"] + s["bytes_skipped"] + d.buffered


def test_any_chunking_gives_the_same_frames():
    rng = np.random.default_rng(3)
    stream = b"".join(rate(k, int(v)) for k, v in enumerate(rng.integers(-3000, 3000, 200)))
    whole = gyrodrift.decode(stream)
    assert len(whole) == 200
    d = gyrodrift.Decoder()
    frames = []
    for i in range(0, len(stream), 5):
        frames += d.feed(memoryview(stream)[i:i + 5])
    frames += d.finish()
    assert frames == whole
    assert gyrodrift.decode(bytearray(stream)) == whole


def test_decode_refuses_text():
    with pytest.raises(gyrodrift.InvalidArgument, match="bytes"):
        gyrodrift.decode("a5003c")
    with pytest.raises(gyrodrift.InvalidArgument, match="bytes-like"):
        gyrodrift.decode(3.5)
    with pytest.raises(gyrodrift.InvalidArgument, match="int"):
        gyrodrift.decode(5)
