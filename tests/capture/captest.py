"""Shared helpers of gyro-capture's process tests (test_live_cli.py,
test_replay_cli.py, test_daemon.py, test_tui.py, test_rig_campaign.py,
test_stream_cli.py).

The scripts run as `/usr/bin/python3 tests/capture/X.py`, so this folder is
on sys.path and `import captest` finds this file. Each script records its
failed checks in FAILS (one list per process) and ends with finish().
"""
import argparse
import math
import os
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
FAILS = []


def check(cond, what):
    """Prints ok/FAIL for one check and records a failure in FAILS."""
    print(("ok: " if cond else "FAIL: ") + what)
    if not cond:
        FAILS.append(what)


def finish(name):
    """The script's exit code: 1 if any check failed, else 0 (says which)."""
    if FAILS:
        print(f"{len(FAILS)} check(s) failed")
        return 1
    print(f"{name}: all checks passed")
    return 0


def capture_arg():
    """The --capture PATH argument of the scripts that take only it."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", required=True)
    return ap.parse_args().capture


def rig_args():
    """--capture PATH --rig PATH [--report PATH]: the scripts that run the
    virtual rig (gyro-report, when given, reads what they capture)."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", required=True)
    ap.add_argument("--rig", required=True)
    ap.add_argument("--report", default="")
    return ap.parse_args()


def wait_for_path(path, tries=100, step_s=0.05):
    """Waits until path exists, at most tries * step_s seconds; True if it does."""
    for _ in range(tries):
        if os.path.exists(path):
            return True
        time.sleep(step_s)
    return os.path.exists(path)


def wait_for_file_text(path, timeout_s=10):
    """Waits up to timeout_s for path (an exit code a shell wrote) and returns
    its stripped text, or "none" if it never appeared."""
    end = time.time() + timeout_s
    while time.time() < end and not os.path.exists(path):
        time.sleep(0.1)
    if not os.path.exists(path):
        return "none"
    with open(path) as f:
        return f.read().strip()


def start_fake_device(link, ready, *args):
    """Starts fake_device.py behind a pty linked at `link` and waits (at most
    5 s) for its `ready` file; returns the Popen."""
    p = subprocess.Popen([sys.executable, os.path.join(HERE, "fake_device.py"), "--link", link, "--ready", ready,
                          *args])
    wait_for_path(ready)
    return p


def subsequence(got, sent, tol=5.1e-7):
    """True if every value of got is one of sent (within tol), in order."""
    j = 0
    for g in got:
        while j < len(sent) and abs(sent[j] - g) > tol:
            j += 1
        if j == len(sent):
            return False
        j += 1
    return True


def summary_line(err):
    """The last 'runs complete' summary line gyro-capture wrote to stderr."""
    return [line for line in err.splitlines() if "runs complete" in line][-1]


def summary_count(err, what):
    """The count before `what` (e.g. "resyncs") in the summary line."""
    return int(summary_line(err).split(" " + what)[0].split()[-1])


def read_log(path):
    """A capture file (run log or rate stream): (metadata, header, rows as
    dicts, complete), complete = the file ends with a line end (a last line
    without one is still returned, as the reader's warning case)."""
    meta, rows, header = {}, [], None
    with open(path, newline="") as f:
        text = f.read()
    complete = text.endswith("\n")
    lines = text.split("\n")
    if complete:
        lines = lines[:-1]
    for line in lines:
        if line.startswith("#"):
            k, _, v = line[1:].partition(":")
            meta[k.strip()] = v.strip()
        elif header is None:
            header = line.split(",")
        else:
            rows.append(dict(zip(header, line.split(","))))
    return meta, header, rows, complete


class Rig:
    """gyro-rig on a link in `tmp` with a control FIFO (`fault()` writes a
    command to it); `args` are more rig options (e.g. --speed 0)."""

    def __init__(self, rig, tmp, name, *args):
        self.link = os.path.join(tmp, name)
        self.ctl = os.path.join(tmp, name + ".ctl")
        self.err = open(os.path.join(tmp, name + ".log"), "w")
        self.p = subprocess.Popen([rig, "--link", self.link, "--control", self.ctl, *args], stdout=self.err,
                                  stderr=subprocess.STDOUT)
        for _ in range(200):
            if os.path.islink(self.link) and os.path.exists(self.ctl):
                break
            time.sleep(0.05)

    def fault(self, command):
        with open(self.ctl, "w") as f:
            f.write(command + "\n")

    def stop(self):
        self.p.terminate()
        self.p.wait(timeout=20)
        self.err.close()

    def lag_rise_s(self):
        """After stop(): the most the rig's simulated clock fell further
        behind the wall clock within 15 ms (its stats line's
        max_lag_rise_ms), s; None without one."""
        with open(self.err.name) as f:
            for line in f:
                if line.startswith("gyro-rig: stats ") and " max_lag_rise_ms=" in line:
                    return float(line.split(" max_lag_rise_ms=")[1].split()[0]) / 1e3
        return None


# The window of the rig's max_lag_rise_ms, s.
LAG_RISE_WINDOW_S = 0.015
# Across two rows, the device's clock (t_dev_s) may move less than the PC's
# (t_s, when each request went out) by what the rig's lag grew and this much
# more: the USB frame a request waits for, the firmware's loop, the rig's
# pacing step.
DEVICE_CLOCK_SLACK_S = 0.003


def device_clock_deficits(rows, lag_rise_s):
    """(r0, dt, ddev) for each pair of rows over which the device clock moved
    less than the PC's by more than the rig's growing lag explains (at most
    lag_rise_s per LAG_RISE_WINDOW_S): what a reply taken for a later
    request looks like (it moves a whole interval less)."""
    out = []
    for r0, r1 in zip(rows, rows[1:]):
        dt = float(r1["t_s"]) - float(r0["t_s"])
        ddev = float(r1["t_dev_s"]) - float(r0["t_dev_s"])
        windows = max(1, math.ceil(dt / LAG_RISE_WINDOW_S))
        if dt - ddev > windows * lag_rise_s + DEVICE_CLOCK_SLACK_S:
            out.append((r0, dt, ddev))
    return out


def wait_for_rows(path, n, timeout=20):
    """True once the log at `path` holds at least n rows (polled for at most
    `timeout` seconds), else False."""
    end = time.time() + timeout
    while time.time() < end:
        if os.path.exists(path):
            _, _, rows, _ = read_log(path)
            if len(rows) >= n:
                return True
        time.sleep(0.05)
    return False
