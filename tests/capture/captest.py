"""Shared helpers of gyro-capture's process tests (test_live_cli.py,
test_replay_cli.py, test_daemon.py, test_tui.py, test_rig_campaign.py).

The scripts run as `/usr/bin/python3 tests/capture/X.py`, so this folder is
on sys.path and `import captest` finds this file. Each script records its
failed checks in FAILS (one list per process) and ends with finish().
"""
import argparse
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
