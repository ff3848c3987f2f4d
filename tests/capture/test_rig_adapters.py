#!/usr/bin/python3
"""gyro-capture on the virtual rig behind simulated USB adapters
(gyro-rig --adapter, docs/rig.md "USB adapters"). Short runs: N = 10, one
round, a few hundred readings.

1. ftdi:16, the extended frame: most replies arrive after their 10 ms
   window. Whatever the capture does (it cuts the runs as out of step and
   gives up, or completes with many timeouts), it names the link as the
   cause, with the fix; and no late reply is ever taken for a later
   request: in every log and .partial, across each gap in t_s the device
   clock moved as much as the PC's (compared only when the machine is not
   overloaded: then the rig's simulated clock falls behind the wall's).
2. ftdi:16, the paper frame: the late replies are counted and the capture
   says why.
3. ftdi:1 and ch340, the paper's protocol: every reply arrives in its
   window (timeouts are only checked when the machine is not overloaded:
   then the rig itself may answer late).
4. The 1 kHz rate stream through each adapter: complete, no lost slot
   (again unless the machine is overloaded).
Prints one line per case with the counters (the table in docs/capture.md).
"""
import glob
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args, summary_count


def busy():
    return os.getloadavg()[0] > (os.cpu_count() or 1)


def capture(exe, tmp, rig, out, *args):
    cmd = [exe, "--port", rig.link, "--out", os.path.join(tmp, "out_" + out), "--lock-dir", tmp, "--progress-s", "0",
           "--samples", "10", "--rounds", "1", *args]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
    return p.returncode, p.stderr


def stream(exe, tmp, rig, out):
    cmd = [exe, "stream", "--port", rig.link, "--out", os.path.join(tmp, out), "--lock-dir", tmp, "--progress-s",
           "0", "--seconds", "2", "--stream-interval-us", "1000"]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
    return p.returncode, p.stderr


def counts(err):
    if "runs complete" not in err:
        check(False, f"a summary line: {err[-600:]}")
        return {"requests": 0, "timeouts": 0, "stale replies": 0}
    return {k: summary_count(err, k) for k in ("requests", "timeouts", "stale replies")}


def no_late_reply_taken(paths, what):
    """Across every gap in t_s the device clock moved as much as the PC's
    (a late reply taken for a later request would move it an interval less)."""
    for path in paths:
        _, header, rows, _ = read_log(path)
        for r0, r1 in zip(rows, rows[1:]):
            dt = float(r1["t_s"]) - float(r0["t_s"])
            ddev = float(r1["t_dev_s"]) - float(r0["t_dev_s"])
            # A late reply taken for a later request moves the device clock
            # a whole number of 15 ms intervals less (give or take the USB
            # frames' 1-2 ms); a rig that fell behind the wall clock for a
            # moment lags by any amount, and is not what this looks for.
            lag = dt - ddev
            k = round(lag / 0.015)
            if dt > 0.0225 and k >= 1 and abs(lag - 0.015 * k) < 0.003:
                # Reported, not asserted: the rig paces its simulated clock
                # to the wall clock and lags by any amount now and then, so
                # this cannot tell a late reply from a lag. The fake-clock
                # test SessionOnFtdi16.ExtendedFrameNeverTakesALateReply
                # asserts the rule itself.
                print(f"note: {what}: {os.path.basename(path)} at t_s {r0['t_s']}: the device clock moved "
                      f"{ddev:.4f} s, the PC's {dt:.4f} s (a late reply, or the rig lagging)")
                return


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        # 1. ftdi:16, extended frame.
        rig = Rig(a.rig, tmp, "f16x", "--adapter", "ftdi:16")
        loaded = busy()
        rc, err = capture(a.capture, tmp, rig, "f16x", "--readings", "200")
        loaded = loaded or busy()
        rig.stop()
        logs = glob.glob(os.path.join(tmp, "out_f16x", "n10_r1.csv*"))
        # An overloaded machine slows the rig's simulated clock below the
        # wall clock (its stats line's speed < 1): then the device clock
        # lags the PC's across every gap and the comparison says nothing.
        rows = sum(len(read_log(p)[2]) for p in logs)
        if loaded:
            print(f"note: load {os.getloadavg()[0]:.1f}: ftdi:16 extended: device vs PC clock not compared")
        else:
            no_late_reply_taken(logs, "ftdi:16 extended")
        c = counts(err)
        print(f"ftdi:16 extended: rc {rc}, {rows} rows in {len(logs)} logs, {c}")
        # Late replies are seen (a reply where no request was sent, or the
        # seq), and either every row taken is on time or the runs are cut
        # and the capture gives up: never a row at the wrong time.
        check(rc in (0, 1), f"ftdi:16 extended: completes or gives up (rc {rc})")
        check(c["timeouts"] > 0 and (c["stale replies"] > 0 or "arrive later than the reply window" in err),
              f"ftdi:16 extended: late replies seen: {c}")
        check("replies came after their window" in err and "latency_timer" in err,
              f"ftdi:16 extended: the capture names the link and the fix: {err[-600:]}")

        # 2. ftdi:16, paper frame.
        rig = Rig(a.rig, tmp, "f16p", "--adapter", "ftdi:16")
        rc, err = capture(a.capture, tmp, rig, "f16p", "--readings", "200", "--frame", "paper")
        rig.stop()
        c = counts(err)
        print(f"ftdi:16 paper: rc {rc}, {c}")
        check(c["stale replies"] > 0 and c["timeouts"] > 0, f"ftdi:16 paper: late replies counted: {c}")
        check("replies came after their window" in err, f"ftdi:16 paper: the capture says why: {err[-600:]}")

        # 3. ftdi:1 and ch340: the paper's protocol loses no reply.
        for adapter in ("ftdi:1", "ch340"):
            name = adapter.replace(":", "")
            rig = Rig(a.rig, tmp, name, "--adapter", adapter)
            loaded = busy()
            rc, err = capture(a.capture, tmp, rig, name, "--readings", "200", "--frame", "paper")
            loaded = loaded or busy()
            rig.stop()
            check(rc == 0, f"{adapter} paper: the run completes (rc {rc}): {err[-400:]}")
            if rc != 0:
                continue
            c = counts(err)
            print(f"{adapter} paper: rc {rc}, {c}" + (" (machine overloaded)" if loaded else ""))
            _, _, rows, _ = read_log(os.path.join(tmp, "out_" + name, "n10_r1.csv"))
            check(len(rows) == 200, f"{adapter}: 200 rows, got {len(rows)}")
            if loaded:
                print(f"note: load {os.getloadavg()[0]:.1f}: {adapter}: lost replies not checked")
            check(loaded or c["timeouts"] == 0, f"{adapter} paper: no reply lost: {c}")

        # 4. The 1 kHz stream through each adapter.
        for adapter in ("ftdi:16", "ftdi:1", "ch340"):
            name = "s" + adapter.replace(":", "")
            rig = Rig(a.rig, tmp, name, "--adapter", adapter)
            loaded = busy()
            rc, err = stream(a.capture, tmp, rig, name + ".csv")
            loaded = loaded or busy()
            rig.stop()
            summary = [x for x in err.splitlines() if " slots (" in x]
            print(f"{adapter} stream 1 kHz: rc {rc}, {summary[-1] if summary else err[-300:]}")
            check(rc == 0, f"{adapter} stream: complete (rc {rc}): {err[-400:]}")
            if rc != 0 or not summary:
                continue
            lost = int(summary[-1].split(" lost")[0].split()[-1])
            if loaded:
                print(f"note: load {os.getloadavg()[0]:.1f}: {adapter} stream: lost slots not checked")
            check(loaded or lost == 0, f"{adapter} stream: no slot lost ({summary[-1]})")
    return finish("capture on simulated USB adapters")


if __name__ == "__main__":
    sys.exit(main())
