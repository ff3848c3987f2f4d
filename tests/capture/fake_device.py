#!/usr/bin/python3
"""A fake gyro-drift device behind a pty, for gyro-capture's process tests.

It creates a pseudo-terminal, links its slave side to --link PATH (as the
virtual rig's --link does) and answers the wire protocol of
libgyro/include/gyro/wire.h like the firmware:
  'R' -> A5 lo hi (yaw as binary16; NaN while calibrating)
  'X' -> extended frame (seq, t_us, yaw_udeg, flags, CRC-16)
  'I' -> identity frame
  'C' N u16 interval_us u16 crc8 -> ack, then a calibration frame after
         N * interval_us
The yaw grows by --rate-dps deg/s of wall time since the last calibration.
Faults: --silent-after K (stop answering polls after K of them),
--paper-only (the paper's firmware: only 'R'), --garbage-every K (a garbage
byte before every K-th reply). It writes every yaw it sent (poll replies) to
--sent FILE, one per line, when it exits (SIGTERM) or the peer closes.
"""
import argparse
import os
import select
import signal
import struct
import sys
import time
import tty

# The checksums: one definition, next to the rig tests' protocol client.
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "rig"))
from wirecrc import crc8, with_crc  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--link", required=True)
    ap.add_argument("--rate-dps", type=float, default=0.02)
    ap.add_argument("--silent-after", type=int, default=-1)
    ap.add_argument("--paper-only", action="store_true")
    ap.add_argument("--garbage-every", type=int, default=0)
    ap.add_argument("--sent", default="")
    ap.add_argument("--ready", default="", help="file created when the link exists")
    a = ap.parse_args()

    master, slave = os.openpty()
    tty.setraw(slave)
    slave_name = os.ttyname(slave)
    if os.path.lexists(a.link):
        os.unlink(a.link)
    os.symlink(slave_name, a.link)
    # Keep our slave fd open so the pty survives the client's close/reopen.
    sent = []
    state = {"cal_until": 0.0, "cal_n": 10, "cal_iv": 5000, "t0": time.monotonic(), "polls": 0, "seq": 0,
             "pending_cal": None, "replies": 0}
    running = [True]

    def stop(*_):
        running[0] = False

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    if a.ready:
        open(a.ready, "w").close()

    def yaw_now():
        return (time.monotonic() - state["t0"]) * a.rate_dps

    def half(x):
        return struct.unpack("<H", struct.pack("<e", x))[0]

    def take_poll(garbage):
        """Counts a poll: None when the device is silent by now, else what
        goes before the reply (the garbage byte on every garbage_every-th)."""
        state["polls"] += 1
        if 0 <= a.silent_after < state["polls"]:
            return None
        state["replies"] += 1
        return garbage if a.garbage_every and state["replies"] % a.garbage_every == 0 else b""

    buf = b""
    while running[0]:
        now = time.monotonic()
        timeout = 0.05
        if state["pending_cal"] is not None:
            timeout = max(0.0, min(timeout, state["cal_until"] - now))
        try:
            r, _, _ = select.select([master], [], [], timeout)
        except InterruptedError:
            continue
        now = time.monotonic()
        out = b""
        if state["pending_cal"] is not None and now >= state["cal_until"]:
            n, iv = state["pending_cal"]
            state["pending_cal"] = None
            state["t0"] = now
            # stillness 9 LSB: a still MPU6050 (gyro-capture rejects a moving one)
            out += with_crc(struct.pack("<BBHHiI", 0xA8, 0, n, iv, 150 * n, 9000))
        if r:
            try:
                data = os.read(master, 4096)
            except OSError:
                data = b""
            buf += data
        while buf:
            c = buf[0]
            calibrating = state["pending_cal"] is not None
            if c == 0x52:  # 'R'
                buf = buf[1:]
                before = take_poll(b"\xa5")
                if before is None:
                    continue
                out += before
                if calibrating:
                    out += struct.pack("<BH", 0xA5, 0x7E00)
                else:
                    h = half(yaw_now())
                    sent.append(struct.unpack("<e", struct.pack("<H", h))[0])
                    out += struct.pack("<BH", 0xA5, h)
            elif a.paper_only:
                buf = buf[1:]
            elif c == 0x58:  # 'X'
                buf = buf[1:]
                before = take_poll(b"\xa6")
                if before is None:
                    continue
                out += before
                flags = 0x01 if calibrating else 0
                udeg = 0 if calibrating else int(round(yaw_now() * 1e6))
                if not calibrating:
                    sent.append(udeg * 1e-6)
                t_us = int(now * 1e6) & 0xFFFFFFFF
                out += with_crc(struct.pack("<BHIiB", 0xA6, state["seq"] & 0xFFFF, t_us, udeg, flags))
                state["seq"] += 1
            elif c == 0x49:  # 'I'
                buf = buf[1:]
                out += with_crc(struct.pack("<BBBBHHBBBB", 0xA7, 0, 9, 0, state["cal_n"], state["cal_iv"], 0, 1,
                                            0x68, 0))
            elif c == 0x43:  # 'C'
                if len(buf) < 6:
                    break
                cmd, buf = buf[:6], buf[6:]
                if crc8(cmd[:5]) != cmd[5]:
                    out += with_crc(bytes([0xA9, 0x43, 2]))
                    continue
                n, iv = struct.unpack("<HH", cmd[1:5])
                if calibrating:
                    out += with_crc(bytes([0xA9, 0x43, 5]))
                    continue
                out += with_crc(bytes([0xA9, 0x43, 0]))
                state["cal_n"], state["cal_iv"] = n, iv
                state["pending_cal"] = (n, iv)
                state["cal_until"] = now + n * iv * 1e-6
            else:
                buf = buf[1:]
                out += with_crc(bytes([0xA9, c, 1]))
        if out:
            os.write(master, out)
    if a.sent:
        with open(a.sent, "w") as f:
            for v in sent:
                f.write(f"{v:.9f}\n")
    try:
        os.unlink(a.link)
    except OSError:
        pass
    return 0


if __name__ == "__main__":
    sys.exit(main())
