"""The wire protocol's two checksums, written from docs/protocol.md
(independent of libgyro): CRC-8 (poly 0x07, init 0) on the calibrate
command, CRC-16/CCITT-FALSE (poly 0x1021, init 0xFFFF) on every frame but
the paper's. One definition for the rig tests (rigtest.py), the capture
tests' fake device (tests/capture/fake_device.py) and the Python module's
frame tests (python/tests/test_frames.py)."""
import struct


def crc8(data):
    crc = 0
    for b in data:
        crc ^= b
        for _ in range(8):
            crc = ((crc << 1) ^ 0x07) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc


def crc16(data):
    crc = 0xFFFF
    for b in data:
        crc ^= b << 8
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1021) & 0xFFFF if crc & 0x8000 else (crc << 1) & 0xFFFF
    return crc


def with_crc(body):
    """body followed by its CRC-16, little-endian, as every framed reply ends."""
    return body + struct.pack("<H", crc16(body))
