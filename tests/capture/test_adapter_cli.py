#!/usr/bin/python3
"""gyro-capture's USB adapter report, on a pty with a fake device and a fake
sysfs tree (GYRO_CAPTURE_SYSFS_ROOT) that says which adapter the pty is.

1. An FT232R whose latency timer stays at 16 ms (a pty takes no low
   latency): the capture stops before the first run, exit 1, with the fix
   (the udev rule, a wider --reply-timeout-ms and its cost), and writes no
   log.
2. The same FT232R at 1 ms: the campaign runs; the logs' metadata and the
   start-up lines name the adapter and its latency.
"""
import os
import signal
import subprocess
import sys
import tempfile

from captest import capture_arg, check, finish, read_log, start_fake_device


def fake_sysfs(root, tty, vid, pid, latency_ms):
    """class/tty/<tty>/device -> a usb-serial port under a USB device."""
    usb = os.path.join(root, "devices", "pci0000:00", "usb1", "1-1")
    port = os.path.join(usb, "1-1:1.0", "ttyUSB0")
    os.makedirs(port, exist_ok=True)
    for name, text in (("idVendor", vid), ("idProduct", pid)):
        with open(os.path.join(usb, name), "w") as f:
            f.write(text + "\n")
    if latency_ms is not None:
        with open(os.path.join(port, "latency_timer"), "w") as f:
            f.write(f"{latency_ms}\n")
    cls = os.path.join(root, "class", "tty", tty)
    os.makedirs(cls, exist_ok=True)
    os.symlink(port, os.path.join(cls, "device"))


def run(cmd, sysfs):
    env = dict(os.environ, GYRO_CAPTURE_SYSFS_ROOT=sysfs)
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120, env=env)
    return p.returncode, p.stderr


def main():
    exe = capture_arg()
    with tempfile.TemporaryDirectory() as tmp:
        link = os.path.join(tmp, "tty")
        dev = start_fake_device(link, os.path.join(tmp, "tty.ready"), "--sent", os.path.join(tmp, "sent"))
        tty = os.path.basename(os.path.realpath(link))  # /dev/pts/N -> "N"
        common = ["--port", link, "--lock-dir", tmp, "--progress-s", "0", "--samples", "10", "--rounds", "1",
                  "--readings", "30"]

        # 1. 16 ms, not lowerable: stopped before the first run, with the fix.
        slow = os.path.join(tmp, "sys16")
        fake_sysfs(slow, tty, "0403", "6001", 16)
        out1 = os.path.join(tmp, "c16")
        rc, err = run([exe, *common, "--out", out1], slow)
        check(rc == 1, f"latency 16 ms > 10 ms window: exit 1 (rc {rc}): {err[-400:]}")
        check("FT232R (0403:6001), latency timer 16 ms, low latency not available" in err,
              f"the adapter and its latency are reported: {err[:400]}")
        check('ATTR{device/latency_timer}="1"' in err, "the message gives the udev rule")
        check("--reply-timeout-ms 17" in err and "--interval-ms 19" in err,
              "the message says what a wide enough window would take")
        check("identif" not in err.lower() and "run 1/" not in err, "stopped before talking to the device")
        check(not os.path.exists(out1) or not os.listdir(out1), "no log written")

        # 2. 1 ms: the campaign runs and the logs say which adapter.
        fast = os.path.join(tmp, "sys1")
        fake_sysfs(fast, tty, "0403", "6001", 1)
        out2 = os.path.join(tmp, "c1")
        rc, err = run([exe, *common, "--out", out2], fast)
        check(rc == 0, f"latency 1 ms: the campaign completes (rc {rc}): {err[-400:]}")
        check("latency timer 1 ms" in err, "the start-up lines give the latency")
        path = os.path.join(out2, "n10_r1.csv")
        if os.path.exists(path):
            meta, _, rows, _ = read_log(path)
            check(len(rows) == 30, f"30 rows, got {len(rows)}")
            check(meta.get("adapter") == "FT232R" and meta.get("usb_id") == "0403:6001"
                  and meta.get("latency_timer_ms") == "1", f"adapter metadata: {meta}")
        else:
            check(False, f"{path} written")

        dev.send_signal(signal.SIGTERM)
        dev.wait(timeout=10)
    return finish("test_adapter_cli")


if __name__ == "__main__":
    sys.exit(main())
