#!/usr/bin/python3
"""Process-level tests of gyro-capture on a real (pseudo) serial port.

The device is fake_device.py behind a pty (the same --link idea as the
virtual rig). Checks: a small campaign gives the right logs (values the
device sent, on the 15 ms schedule), the lock refuses a second process
naming the holder's pid, SIGTERM and SIGKILL mid-run leave valid .partial
files, a device that stops answering fails the run with a clear message, a
garbage byte on the line is resynced and counted, the port vanishing ends
the capture with an error, progress lines appear without a terminal.
"""
import os
import signal
import subprocess
import sys
import tempfile
import time

from captest import (capture_arg, check, finish, read_log, start_fake_device, subsequence, summary_line,
                     wait_for_rows)


class Device:
    def __init__(self, tmp, name, *args):
        self.link = os.path.join(tmp, name)
        self.sent = os.path.join(tmp, name + ".sent")
        self.p = start_fake_device(self.link, os.path.join(tmp, name + ".ready"), "--sent", self.sent, *args)

    def stop(self):
        if self.p.poll() is None:
            self.p.send_signal(signal.SIGTERM)
            self.p.wait(timeout=10)
        with open(self.sent) as f:
            return [float(x) for x in f.read().split()]


def capture(exe, tmp, link, out, *args, wait=True):
    cmd = [exe, "--port", link, "--out", os.path.join(tmp, out), "--lock-dir", tmp, "--progress-s", "0.5", *args]
    p = subprocess.Popen(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    if not wait:
        return p
    _, err = p.communicate(timeout=120)
    return p.returncode, err


def main():
    exe = capture_arg()
    with tempfile.TemporaryDirectory() as tmp:
        # 1. A small campaign, extended frames (our firmware offers them).
        dev = Device(tmp, "tty1")
        rc, err = capture(exe, tmp, dev.link, "c1", "--samples", "10,100", "--rounds", "1", "--readings", "150")
        sent = dev.stop()
        check(rc == 0, f"campaign completes (rc {rc})")
        got = []
        for n in (10, 100):
            path = os.path.join(tmp, "c1", f"n{n}_r1.csv")
            check(os.path.exists(path), f"{path} written")
            meta, header, rows, complete = read_log(path)
            check(complete and len(rows) == 150, f"n={n}: 150 complete rows, got {len(rows)}")
            check(meta.get("samples") == str(n) and meta.get("frame") == "extended", f"n={n}: metadata")
            check(meta.get("firmware") == "gyro-drift 0.9.0", f"n={n}: firmware identity")
            check(header == ["seq", "t_s", "yaw_deg", "t_dev_s"], f"n={n}: t_dev_s column")
            ts = [float(r["t_s"]) for r in rows]
            # Drift-free: each request within a few ms of a slot k * 15 ms,
            # never accumulating. (A shared 2-core machine may wake us late now
            # and then, and a reply lost to a slow device leaves its slot
            # empty: the median is the schedule, the last one shows there is no
            # drift.)
            def off_slot(t):
                return abs(t - 0.015 * round(t / 0.015))
            errs = sorted(off_slot(t) for t in ts)
            median, last = errs[len(errs) // 2], off_slot(ts[-1])
            busy = os.getloadavg()[0] > 1.5 * (os.cpu_count() or 1)
            if busy:
                print(f"note: machine overloaded (load {os.getloadavg()[0]:.1f}): schedule timing not checked")
            check(busy or (median < 0.001 and last < 0.005),
                  f"n={n}: t_s on the 15 ms schedule (median {median * 1e3:.3f} ms, last {last * 1e3:.3f} ms, "
                  f"worst {errs[-1] * 1e3:.2f} ms)")
            got += [float(r["yaw_deg"]) for r in rows]
        check(subsequence(got, sent) and len(got) == 300, "every logged yaw is one the device sent, in order")
        check("schedule error" in err and "p99" in err, "the summary gives the schedule error")
        check("readings" in err and "run 1/2" in err, "plain progress lines on stderr without a terminal")

        # 2. Paper frames, the paper's firmware (no identify, no recalibrate).
        dev = Device(tmp, "tty2", "--paper-only")
        rc, err = capture(exe, tmp, dev.link, "c2", "--samples", "10", "--rounds", "2", "--readings", "60",
                          "--paper-firmware", "--no-prompt")
        sent = dev.stop()
        check(rc == 0, f"paper firmware campaign completes (rc {rc}): {err[-300:]}")
        got = []
        for r in (1, 2):
            meta, header, rows, _ = read_log(os.path.join(tmp, "c2", f"n10_r{r}.csv"))
            check(len(rows) == 60 and header == ["seq", "t_s", "yaw_deg"], f"paper round {r}: 60 rows")
            check(meta.get("frame") == "paper", f"paper round {r}: frame paper")
            got += [float(x["yaw_deg"]) for x in rows]
        check(subsequence(got, sent), "paper values were sent")
        check("reset the board" in err, "the operator is asked to reset the board")

        # 3a. Refused instances never touch the holder's lock: a second and a
        # third capture (root here, as in CI) are refused, the lock file keeps
        # its inode, and the holder's campaign completes with every row.
        # (200 readings: 3 s, the two refused captures take well under 1 s.)
        dev = Device(tmp, "tty3a")
        holder = capture(exe, tmp, dev.link, "c3a", "--samples", "10", "--rounds", "1", "--readings", "200",
                         wait=False)
        lock = os.path.join(tmp, "LCK.." + os.path.realpath(dev.link)[5:].replace("/", "_"))
        check(wait_for_rows(os.path.join(tmp, "c3a", "n10_r1.csv.partial"), 10), "holder is polling")
        ino = os.stat(lock).st_ino
        for who in ("second", "third"):
            rc, err = capture(exe, tmp, dev.link, "c3a_" + who, "--samples", "10", "--rounds", "1", "--readings", "10")
            check(rc == 1 and f"in use by process {holder.pid}" in err, f"{who} capture refused: {err[-300:]}")
            check(os.path.exists(lock) and os.stat(lock).st_ino == ino,
                  f"the {who} refused capture left the holder's lock file as it was")
            check(not os.path.exists(os.path.join(tmp, "c3a_" + who, "n10_r1.csv.partial")),
                  f"the {who} refused capture wrote no run")
        _, err = holder.communicate(timeout=60)
        sent = dev.stop()
        check(holder.returncode == 0, f"the holder completes (rc {holder.returncode}): {err[-300:]}")
        _, _, rows, complete = read_log(os.path.join(tmp, "c3a", "n10_r1.csv"))
        check(complete and len(rows) == 200, f"the holder's run has every row ({len(rows)} of 200)")
        check(subsequence([float(r["yaw_deg"]) for r in rows], sent), "the holder's rows are the device's values")

        # 3b. The UUCP convention: a lock file with a live pid and no flock
        # (what minicom, cu and picocom write) is respected, naming the program.
        dev = Device(tmp, "tty3b")
        lock = os.path.join(tmp, "LCK.." + os.path.realpath(dev.link)[5:].replace("/", "_"))
        other = subprocess.Popen(["sleep", "30"])
        with open(lock, "w") as f:
            f.write(f"{other.pid:>10}\n")
        rc, err = capture(exe, tmp, dev.link, "c3u", "--samples", "10", "--rounds", "1", "--readings", "10")
        check(rc == 1 and f"in use by process {other.pid} (sleep)" in err,
              f"a pid-only lock of a live program is respected: {err[-300:]}")
        with open(lock) as f:
            check(f.read() == f"{other.pid:>10}\n", "the other program's lock file is left as it was")
        other.kill()
        other.wait()
        # Its owner gone, the lock is stale: taken over, saying so.
        rc, err = capture(exe, tmp, dev.link, "c3v", "--samples", "10", "--rounds", "1", "--readings", "10")
        check(rc == 0 and f"stale lock of process {other.pid}" in err, f"a dead owner's lock is taken over: {err[-300:]}")
        dev.stop()

        # 3. The lock: a second capture on the same port is refused with the pid.
        dev = Device(tmp, "tty3")
        first = capture(exe, tmp, dev.link, "c3", "--samples", "10", "--rounds", "1", "--readings", "4000",
                        wait=False)
        partial = os.path.join(tmp, "c3", "n10_r1.csv.partial")
        check(wait_for_rows(partial, 20), "first capture is polling")
        rc, err = capture(exe, tmp, dev.link, "c3b", "--samples", "10", "--rounds", "1", "--readings", "10")
        check(rc == 1 and f"in use by process {first.pid}" in err, f"second capture refused naming pid {first.pid}: {err}")
        # 4. SIGTERM mid-run: clean finish, exit 3, the .partial is valid.
        first.send_signal(signal.SIGTERM)
        _, err = first.communicate(timeout=10)
        check(first.returncode == 3, f"SIGTERM: exit 3 (campaign not complete), got {first.returncode}")
        meta, header, rows, complete = read_log(partial)
        check(complete and len(rows) >= 20 and meta.get("samples") == "10", f"SIGTERM: .partial valid ({len(rows)} rows)")
        check(not os.path.exists(os.path.join(tmp, "c3", "n10_r1.csv")), "SIGTERM: no final log for the cut run")
        check(not os.path.exists(os.path.join(tmp, "LCK.." + os.path.realpath(dev.link)[5:].replace("/", "_"))),
              "lock file removed on exit")
        # 5. SIGKILL mid-run: every line written so far is whole.
        kill = capture(exe, tmp, dev.link, "c4", "--samples", "10", "--rounds", "1", "--readings", "4000",
                       wait=False)
        partial = os.path.join(tmp, "c4", "n10_r1.csv.partial")
        check(wait_for_rows(partial, 30), "capture polling before SIGKILL")
        kill.kill()
        kill.wait(timeout=10)
        meta, header, rows, complete = read_log(partial)
        check(complete and len(rows) >= 30, f"SIGKILL: .partial has only whole lines ({len(rows)} rows)")
        check(all(len(r) == 4 for r in rows), "SIGKILL: every row has its 4 fields")
        # A new capture takes over the stale lock of the killed process.
        rc, err = capture(exe, tmp, dev.link, "c5", "--samples", "10", "--rounds", "1", "--readings", "20")
        check(rc == 0, f"the lock of a killed capture is not a lock (rc {rc}): {err[-200:]}")
        dev.stop()

        # 6. A device that stops answering: timeouts, then a clear failure.
        dev = Device(tmp, "tty6", "--silent-after", "40")
        rc, err = capture(exe, tmp, dev.link, "c6", "--samples", "10", "--rounds", "1", "--readings", "100",
                          "--max-timeouts", "10")
        dev.stop()
        check(rc == 1 and "stopped answering" in err, f"silent device: exit 1 with a clear message: {err[-300:]}")
        meta, header, rows, _ = read_log(os.path.join(tmp, "c6", "n10_r1.csv.partial"))
        # (40 polls answered; on a loaded machine the Python device may miss a
        # reply window now and then.)
        check(25 <= len(rows) <= 40, f"silent device: the readings before the silence kept, got {len(rows)}")

        # 7. Garbage on the line: resynced, counted, never a wrong value.
        # (Garbage every 7 replies: 100 readings see about 14 of it.)
        dev = Device(tmp, "tty7", "--garbage-every", "7")
        rc, err = capture(exe, tmp, dev.link, "c7", "--samples", "10", "--rounds", "1", "--readings", "100",
                          "--frame", "paper")
        sent = dev.stop()
        check(rc == 0, f"garbage: campaign completes (rc {rc})")
        _, _, rows, _ = read_log(os.path.join(tmp, "c7", "n10_r1.csv"))
        check(subsequence([float(r["yaw_deg"]) for r in rows], sent), "garbage: every logged value was sent")
        summary = summary_line(err)
        resyncs = int(summary.split(" resyncs")[0].split()[-1])
        check(resyncs > 0, f"garbage: resyncs counted ({summary})")

        # 8. The port disappears (the device process dies): an error, the .partial stays.
        dev = Device(tmp, "tty8")
        p = capture(exe, tmp, dev.link, "c8", "--samples", "10", "--rounds", "1", "--readings", "4000",
                    "--reconnect-s", "0", wait=False)
        partial = os.path.join(tmp, "c8", "n10_r1.csv.partial")
        check(wait_for_rows(partial, 20), "capture polling before the port vanishes")
        dev.p.kill()
        dev.p.wait()
        _, err = p.communicate(timeout=20)
        check(p.returncode == 1 and "port is gone" in err, f"port gone: exit 1 and a message: {err[-200:]}")
        _, _, rows, complete = read_log(partial)
        check(complete and len(rows) >= 20, "port gone: .partial valid")

        # 9. The port vanishes and comes back (a new pty behind the same link):
        # the capture reconnects and runs the cut run again, in a log of its own.
        # (Unplugged after 40 rows of 120.)
        dev = Device(tmp, "tty9")
        p = capture(exe, tmp, dev.link, "c9", "--samples", "10", "--rounds", "1", "--readings", "120",
                    "--reconnect-s", "20", wait=False)
        partial = os.path.join(tmp, "c9", "n10_r1.csv.partial")
        check(wait_for_rows(partial, 40), "capture polling before the unplug")
        dev.p.kill()
        dev.p.wait()
        # Unplugged, the port's name is gone too (as udev removes
        # /dev/ttyUSB0); a stale link would name whatever pty another test
        # opens next under the same number.
        os.unlink(dev.link)
        time.sleep(1.0)
        dev = Device(tmp, "tty9")
        _, err = p.communicate(timeout=60)
        dev.stop()
        check(p.returncode == 0 and "reconnected" in err, f"reconnect: the campaign completes (rc {p.returncode}): {err[-3000:]}")
        _, _, first, _ = read_log(os.path.join(tmp, "c9", "n10_r1.csv.partial.1"))
        meta, _, rows, complete = read_log(os.path.join(tmp, "c9", "n10_r1.csv"))
        check(len(first) >= 40, f"reconnect: the cut attempt kept aside ({len(first)} rows)")
        check(complete and len(rows) == 120 and float(rows[0]["t_s"]) == 0.0, "reconnect: the run done again whole")
    return finish("capture live CLI")


if __name__ == "__main__":
    sys.exit(main())
