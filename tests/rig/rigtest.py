"""Helpers for the gyro-rig process tests: start a rig, talk to it over its
pty with pyserial (Debian's python3-serial, an independent client), encode
commands and decode frames with our own small implementation of the wire
protocol (docs/protocol.md), independent of libgyro."""

import os
import re
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time

import serial

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from wirecrc import crc16, crc8  # noqa: E402

RIG = os.environ.get("GYRO_RIG", "gyro-rig")
FIRMWARE = os.environ.get("GYRO_FIRMWARE_ELF", "")

# --- the wire protocol, written from docs/protocol.md -----------------------------

HEADERS = {0xA5: 3, 0xA6: 14, 0xA7: 14, 0xA8: 16, 0xA9: 5, 0xAA: 7, 0xAB: 9, 0xAC: 19}
BAUD_DEFAULT = 115200
BAUD_FAST = 500000
BAUD_FALLBACK_S = 3.0


def temp_c(raw):
    """TEMP_OUT in deg C (the datasheet's formula)."""
    return raw / 340.0 + 36.53


def stream_command(interval_us):
    body = bytes([0x53]) + struct.pack("<H", interval_us)
    return body + bytes([crc8(body)])


def imu_stream_command(interval_us):
    body = bytes([0x4D]) + struct.pack("<H", interval_us)
    return body + bytes([crc8(body)])


def baud_command(baud):
    body = bytes([0x42]) + struct.pack("<I", baud)
    return body + bytes([crc8(body)])


def scan_frames(data):
    """The frames with a CRC found in `data` (a header, its length, its
    CRC-16 right), skipping a byte at a time elsewhere; paper frames are not
    looked for. Returns (frames, skipped bytes)."""
    frames, i, skipped = [], 0, 0
    while i < len(data):
        n = HEADERS.get(data[i])
        if n is not None and data[i] != 0xA5 and i + n <= len(data):
            f = data[i:i + n]
            if struct.unpack("<H", f[-2:])[0] == crc16(f[:-2]):
                frames.append(parse(f))
                i += n
                continue
        i += 1
        skipped += 1
    return frames, skipped


def calibrate_command(samples, interval_us):
    body = bytes([0x43]) + struct.pack("<HH", samples, interval_us)
    return body + bytes([crc8(body)])


def check_crc(frame):
    if len(frame) != HEADERS[frame[0]]:
        raise AssertionError("short frame %s" % frame.hex())
    if frame[0] != 0xA5 and struct.unpack("<H", frame[-2:])[0] != crc16(frame[:-2]):
        raise AssertionError("bad CRC in %s" % frame.hex())


def parse(frame):
    """A dict of the frame's fields (CRC checked)."""
    check_crc(frame)
    h = frame[0]
    if h == 0xA5:
        return {"kind": "paper", "yaw_deg": struct.unpack("<e", frame[1:3])[0]}
    if h == 0xA6:
        seq, t_us, yaw_udeg, flags = struct.unpack("<HIiB", frame[1:12])
        return {"kind": "extended", "seq": seq, "t_us": t_us, "yaw_deg": yaw_udeg / 1e6, "flags": flags}
    if h == 0xA7:
        ma, mi, pa, n, iv, fs, dl, who, flags = struct.unpack("<BBBHHBBBB", frame[1:12])
        return {"kind": "identity", "version": (ma, mi, pa), "samples": n, "interval_us": iv,
                "fs_sel": fs, "dlpf_cfg": dl, "who_am_i": who, "flags": flags}
    if h == 0xA8:
        status, n, iv, bias_sum, spread = struct.unpack("<BHHiI", frame[1:14])
        return {"kind": "calibration", "status": status, "samples": n, "interval_us": iv,
                "bias_sum": bias_sum, "spread_mlsb": spread}
    if h == 0xA9:
        return {"kind": "ack", "command": frame[1], "status": frame[2]}
    if h == 0xAA:
        seq, raw_z = struct.unpack("<Hh", frame[1:5])
        return {"kind": "rate", "seq": seq, "raw_z": raw_z}
    if h == 0xAB:
        cal, now, count, flags = struct.unpack("<hhBB", frame[1:7])
        return {"kind": "temperature", "cal_temp_raw": cal, "temp_raw": now, "calibrations": count,
                "flags": flags}
    if h == 0xAC:
        v = struct.unpack("<H7h", frame[1:17])
        return {"kind": "imu", "seq": v[0], "accel": v[1:4], "temp_raw": v[4], "gyro": v[5:8]}
    raise AssertionError("unknown header %02x" % h)


FLAG_CALIBRATING = 0x01
FLAG_SENSOR_FAULT = 0x02
FLAG_WATCHDOG_RESET = 0x20
STATUS_OK = 0
STATUS_SENSOR_FAULT = 6


class Port:
    """A pyserial port with frame reading."""

    def __init__(self, path, timeout=2.0):
        self.s = serial.Serial(path, 115200, timeout=timeout)
        self.sent = 0
        self.received = 0

    def close(self):
        self.s.close()

    def set_baud(self, baud):
        """Switches this end of the line (pyserial sets the pty's termios)."""
        self.s.baudrate = baud

    def write(self, data):
        self.s.write(data)
        self.s.flush()
        self.sent += len(data)

    def read_exact(self, n, timeout=5.0):
        out = b""
        end = time.monotonic() + timeout
        while len(out) < n and time.monotonic() < end:
            out += self.s.read(n - len(out))
        self.received += len(out)
        return out

    def read_frame(self, timeout=5.0):
        h = self.read_exact(1, timeout)
        if not h:
            raise AssertionError("no reply within %.1f s" % timeout)
        if h[0] not in HEADERS:
            raise AssertionError("not a header: %02x" % h[0])
        rest = self.read_exact(HEADERS[h[0]] - 1, timeout)
        return parse(h + rest)

    def request(self, cmd, timeout=5.0):
        self.write(cmd)
        return self.read_frame(timeout)

    def wait_calibrated(self, timeout=30.0):
        """Polls 'X' until the calibrating flag is clear."""
        end = time.monotonic() + timeout
        while time.monotonic() < end:
            f = self.request(b"X")
            if not f["flags"] & FLAG_CALIBRATING:
                return f
            time.sleep(0.01)
        raise AssertionError("still calibrating after %.0f s" % timeout)


STATS_RE = re.compile(r"gyro-rig: stats (.*)$")


class Rig:
    """A gyro-rig process: started in __init__, stopped by stop() (SIGTERM),
    which parses its stats line into self.stats."""

    def __init__(self, *args, link=True, seed=1, truth=True, ready_timeout=20.0):
        self.dir = tempfile.TemporaryDirectory(prefix="gyro-rig-test-")
        self.link = os.path.join(self.dir.name, "tty") if link else None
        self.truth = os.path.join(self.dir.name, "truth.csv") if truth else None
        cmd = [RIG, "--seed", str(seed)]
        if FIRMWARE:
            cmd += ["--firmware", FIRMWARE]
        if self.link:
            cmd += ["--link", self.link]
        if self.truth:
            cmd += ["--truth", self.truth]
        cmd += list(args)
        self.cmd = cmd
        self.cpu_s = None
        self.lines = []
        self.stats = None
        self.proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()
        end = time.monotonic() + ready_timeout
        while not any(l.startswith("gyro-rig: ready") for l in list(self.lines)):
            if self.proc.poll() is not None or time.monotonic() > end:
                self._reader.join(2)
                raise AssertionError("gyro-rig did not start: %s\n%s" % (cmd, "\n".join(self.lines)))
            time.sleep(0.01)
        self.pty = next(l.split()[2] for l in self.lines if l.startswith("gyro-rig: pty "))

    def _read(self):
        for line in self.proc.stdout:
            line = line.rstrip("\n")
            self.lines.append(line)
            m = STATS_RE.match(line)
            if m:
                self.stats = {k: float(v) for k, v in (kv.split("=") for kv in m.group(1).split())}

    def path(self):
        return self.link or self.pty

    def open(self, timeout=2.0):
        return Port(self.path(), timeout)

    def wait(self, timeout=120.0):
        """Waits for the process to end by itself (--duration); returns its
        exit code. self.cpu_s is then the CPU time it used (user + system)."""
        end = time.monotonic() + timeout
        while self.proc.returncode is None:
            pid, status, usage = os.wait4(self.proc.pid, os.WNOHANG)
            if pid == self.proc.pid:
                self.proc.returncode = os.waitstatus_to_exitcode(status)
                self.cpu_s = usage.ru_utime + usage.ru_stime
                break
            self.run_queue_wait_s = max(self.run_queue_wait_s, self._run_queue_wait_s())
            if time.monotonic() > end:
                raise subprocess.TimeoutExpired(self.cmd, timeout)
            time.sleep(0.02)
        self._reader.join(5)
        self.proc.stdout.close()
        return self.proc.returncode

    def stop(self):
        if self.proc.returncode is None:
            self.run_queue_wait_s = max(self.run_queue_wait_s, self._run_queue_wait_s())
            self.proc.send_signal(signal.SIGTERM)
        rc = self.wait(30)
        return rc

    run_queue_wait_s = 0.0
    """Set by wait() and stop(): how long the rig's threads were ready to run
    but waited for a CPU (the kernel's schedstat, read up to 20 ms before the
    end), s: what a loaded machine took from a paced rig, as opposed to time
    the rig chose to sleep."""

    def _run_queue_wait_s(self):
        total = 0
        try:
            for task in os.listdir(f"/proc/{self.proc.pid}/task"):
                with open(f"/proc/{self.proc.pid}/task/{task}/schedstat") as f:
                    total += int(f.read().split()[1])
        except (OSError, ValueError, IndexError):
            pass  # gone already, or no schedstat: nothing explained
        return total / 1e9

    def truth_rows(self):
        rows = []
        with open(self.truth) as f:
            for line in f:
                if line.startswith("#") or line.startswith("t_s"):
                    continue
                t, idx, raw, meas, true_rate, bias, lsb = line.strip().split(",")
                rows.append((float(t), int(idx), int(raw), float(meas), float(true_rate), float(bias), float(lsb)))
        return rows

    def cleanup(self):
        if self.proc.returncode is None and self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        if not self.proc.stdout.closed:
            self._reader.join(5)
            self.proc.stdout.close()
        self.dir.cleanup()
