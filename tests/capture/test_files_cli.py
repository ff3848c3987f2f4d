#!/usr/bin/python3
"""Process-level tests of gyro-capture's files (docs/capture.md "Files and
--resume"): one campaign per --out directory, whatever ports they use, and
--raw-out with --resume never truncating the earlier recording.

The holder is a live campaign on fake_device.py behind a pty; the refused
ones are a replay of a committed fixture and a live campaign on a second
port, both into the holder's --out.
"""
import argparse
import os
import signal
import subprocess
import sys
import tempfile

from captest import check, finish, read_log, start_fake_device, wait_for_rows

LOCK = ".gyro-capture.lock"


def run(capture, *args):
    p = subprocess.run([capture, *args], stdin=subprocess.DEVNULL, capture_output=True, text=True, timeout=60)
    return p.returncode, p.stderr


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def out_dir_lock(capture, fixtures, tmp):
    """Two campaigns in one --out: the second and third are refused naming the
    holder, never touch its lock file; the holder completes; a stale lock
    (holder gone, no flock) is taken over."""
    devices = []
    for name in ("ttyA", "ttyB"):
        link = os.path.join(tmp, name)
        devices.append((link, start_fake_device(link, link + ".ready")))
    out = os.path.join(tmp, "shared")
    holder = subprocess.Popen([capture, "--port", devices[0][0], "--out", out, "--lock-dir", tmp, "--progress-s",
                               "0", "--samples", "10", "--rounds", "1", "--readings", "300"],
                              stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    partial = os.path.join(out, "n10_r1.csv.partial")
    check(wait_for_rows(partial, 10), "the holder is polling")
    lock = os.path.join(out, LOCK)
    before = os.lstat(lock) if os.path.exists(lock) else None
    text = read_bytes(lock) if before else b""
    check(before is not None and text == f"{holder.pid} gyro-capture\n".encode(),
          f"the holder names itself in {LOCK}: {text!r}")
    # A replay into the same directory (no port at all).
    rc, err = run(capture, "--replay", f"{fixtures}/clean_paper.bin", "--out", out, "--samples", "10",
                  "--rounds", "1", "--readings", "100", "--frame", "paper")
    check(rc == 1 and f"in use by gyro-capture (pid {holder.pid}" in err,
          f"a replay into the holder's --out is refused naming pid {holder.pid} (rc {rc}): {err.strip()}")
    # A live campaign on another port, into the same directory.
    rc, err = run(capture, "--port", devices[1][0], "--out", out, "--lock-dir", tmp, "--progress-s", "0",
                  "--samples", "100", "--rounds", "1", "--readings", "20")
    check(rc == 1 and f"in use by gyro-capture (pid {holder.pid}" in err,
          f"a campaign on another port into the same --out is refused (rc {rc}): {err.strip()}")
    after = os.lstat(lock) if os.path.exists(lock) else None
    check(after is not None and before is not None and after.st_ino == before.st_ino
          and read_bytes(lock) == text, "the refused instances left the holder's lock file as it was")
    check(not os.path.exists(os.path.join(out, "n100_r1.csv.partial")), "the refused campaign wrote nothing")
    _, err = holder.communicate(timeout=60)
    check(holder.returncode == 0, f"the holder completes (rc {holder.returncode}): {err[-300:]}")
    meta, _, rows, complete = read_log(os.path.join(out, "n10_r1.csv"))
    check(complete and len(rows) == 300, f"the holder's log has every row ({len(rows)})")
    check(not os.path.exists(lock), "the holder removes its lock file at exit")
    for _, p in devices:
        p.send_signal(signal.SIGTERM)
        p.wait(timeout=10)

    # A stale lock: a holder gone without a trace but its file.
    stale = os.path.join(tmp, "stale")
    os.makedirs(stale)
    with open(os.path.join(stale, LOCK), "w") as f:
        f.write("99999999 gyro-capture\n")
    rc, err = run(capture, "--replay", f"{fixtures}/clean_paper.bin", "--out", stale, "--samples", "10,100",
                  "--rounds", "2", "--readings", "100", "--frame", "paper")
    check(rc == 0 and "99999999" in err and "stale" in err,
          f"a stale lock is taken over, and said so (rc {rc}): {err.strip()[-300:]}")
    check(not os.path.exists(os.path.join(stale, LOCK)), "the stale lock is gone after the campaign")


def raw_out_resume(capture, fixtures, tmp):
    """--raw-out with --resume: the earlier recording stays, byte for byte; the
    resumed campaign records into FILE.1, the next into FILE.2."""
    full = read_bytes(f"{fixtures}/clean_paper.bin")
    short = os.path.join(tmp, "short.bin")
    with open(short, "wb") as f:
        f.write(full[: len(full) // 2])
    out = os.path.join(tmp, "resumed")
    raw = os.path.join(tmp, "resumed.raw")
    common = ["--out", out, "--samples", "10,100", "--rounds", "2", "--readings", "100", "--frame", "paper",
              "--raw-out", raw]
    rc, err = run(capture, "--replay", short, *common)
    check(rc == 3, f"a recording cut in the middle: exit 3 (rc {rc}): {err.strip()[-200:]}")
    first = read_bytes(raw)
    check(len(first) > 0 and full.startswith(first), f"--raw-out holds the first attempt's bytes ({len(first)})")
    rc, err = run(capture, "--replay", f"{fixtures}/clean_paper.bin", *common, "--resume")
    check(rc in (0, 1, 3), f"the resumed campaign ran (rc {rc}): {err.strip()[-200:]}")
    check(read_bytes(raw) == first, "--resume kept the earlier recording byte for byte")
    second = read_bytes(raw + ".1") if os.path.exists(raw + ".1") else b""
    check(len(second) > 0 and full.startswith(second), f"the resumed attempt recorded into {raw}.1 ({len(second)})")
    check(f"{raw}.1" in err, f"and said where: {err.strip()[:300]}")
    rc, err = run(capture, "--replay", f"{fixtures}/clean_paper.bin", *common, "--resume")
    check(read_bytes(raw) == first and os.path.exists(raw + ".1") and read_bytes(raw + ".1") == second,
          "a second --resume keeps both earlier recordings")
    check(rc == 0 or os.path.exists(raw + ".2"), f"... and records into {raw}.2 when it has bytes to record")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--capture", required=True)
    ap.add_argument("--fixtures", required=True)
    a = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        out_dir_lock(a.capture, a.fixtures, tmp)
        raw_out_resume(a.capture, a.fixtures, tmp)
    return finish("capture files CLI")


if __name__ == "__main__":
    sys.exit(main())
