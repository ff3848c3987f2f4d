#!/usr/bin/python3
"""gyro-capture on the virtual rig behind simulated USB adapters
(gyro-rig --adapter, docs/rig.md "USB adapters"). Short runs: N = 10, one
round, 100 or 200 readings.

1. ftdi:16, the extended frame: most replies arrive after their 10 ms
   window. Whatever the capture does (it cuts the runs as out of step and
   gives up, or completes with many timeouts), it names the link as the
   cause, with the fix; and no late reply is ever taken for a later
   request: in every log and .partial, between any two rows the device
   clock moved as much as the PC's, give or take what the rig's own lag
   explains (its stats line's max_lag_rise_ms).
2. ftdi:16, the paper frame: the late replies are counted and the capture
   says why.
3. ftdi:1 and ch340, the paper's protocol: every reply arrives in its
   window, unless the rig fell behind the wall clock or the capture sent a
   request late (its schedule error) by more than a few ms: a loaded
   machine, not the adapter, then explains a lost reply (said in a note).
4. The 1 kHz rate stream through each adapter: complete, no lost slot
   (unless the rig fell further behind: the adapter model runs on the wall clock,
   so a rig catching up floods it).
Prints one line per case with the counters (the table in docs/capture.md).
"""
import glob
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, device_clock_deficits, finish, read_log, rig_args, summary_count

# A rig lag growing by up to this within 15 ms, or a request up to this late,
# leaves each reply in its 10 ms window (a reply takes 1-3 ms to arrive).
LAG_LIMIT_S = 0.005


def schedule_error_max_s(err):
    """The capture's worst |actual - planned| request time, s (its summary)."""
    for line in err.splitlines():
        if "schedule error" in line and " max " in line:
            return float(line.split(" max ")[1].split()[0]) / 1e6
    return None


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


def no_late_reply_taken(paths, what, lag_rise_s):
    """Between any two rows the device clock moved as much as the PC's, but
    for the rig's lag (a late reply taken for a later request would move it
    an interval less)."""
    for path in paths:
        _, header, rows, _ = read_log(path)
        for r0, dt, ddev in device_clock_deficits(rows, lag_rise_s):
            check(False, f"{what}: {os.path.basename(path)} at t_s {r0['t_s']}: the device clock moved "
                         f"{ddev:.4f} s, the PC's {dt:.4f} s (the rig's lag grew at most {lag_rise_s * 1e3:.1f} ms per 15 ms)")


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        # 1. ftdi:16, extended frame. (100 readings: most replies are late
        # through ftdi:16, so a short run already sees dozens of them.)
        rig = Rig(a.rig, tmp, "f16x", "--adapter", "ftdi:16")
        rc, err = capture(a.capture, tmp, rig, "f16x", "--readings", "100")
        rig.stop()
        logs = glob.glob(os.path.join(tmp, "out_f16x", "n10_r1.csv*"))
        rows = sum(len(read_log(p)[2]) for p in logs)
        rise = rig.lag_rise_s()
        check(rise is not None, "ftdi:16 extended: the rig's stats line says how much its lag grew")
        no_late_reply_taken(logs, "ftdi:16 extended", rise or 0.0)
        c = counts(err)
        print(f"ftdi:16 extended: rc {rc}, {rows} rows in {len(logs)} logs, {c}, rig's lag grew by up to "
              f"{(rise or 0.0) * 1e3:.1f} ms")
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
        rc, err = capture(a.capture, tmp, rig, "f16p", "--readings", "100", "--frame", "paper")
        rig.stop()
        c = counts(err)
        print(f"ftdi:16 paper: rc {rc}, {c}")
        check(c["stale replies"] > 0 and c["timeouts"] > 0, f"ftdi:16 paper: late replies counted: {c}")
        check("replies came after their window" in err, f"ftdi:16 paper: the capture says why: {err[-600:]}")

        # 3. ftdi:1 and ch340: the paper's protocol loses no reply.
        for adapter in ("ftdi:1", "ch340"):
            name = adapter.replace(":", "")
            rig = Rig(a.rig, tmp, name, "--adapter", adapter)
            rc, err = capture(a.capture, tmp, rig, name, "--readings", "200", "--frame", "paper")
            rig.stop()
            check(rc == 0, f"{adapter} paper: the run completes (rc {rc}): {err[-400:]}")
            if rc != 0:
                continue
            c = counts(err)
            rise, late = rig.lag_rise_s() or 0.0, schedule_error_max_s(err) or 0.0
            print(f"{adapter} paper: rc {rc}, {c}, rig's lag grew by up to {rise * 1e3:.1f} ms, requests late by "
                  f"up to {late * 1e3:.1f} ms")
            _, _, rows, _ = read_log(os.path.join(tmp, "out_" + name, "n10_r1.csv"))
            check(len(rows) == 200, f"{adapter}: 200 rows, got {len(rows)}")
            if rise > LAG_LIMIT_S or late > LAG_LIMIT_S:
                print(f"note: {adapter}: a loaded machine explains lost replies: not checked")
            else:
                check(c["timeouts"] == 0, f"{adapter} paper: no reply lost: {c}")

        # 4. The 1 kHz stream through each adapter.
        for adapter in ("ftdi:16", "ftdi:1", "ch340"):
            name = "s" + adapter.replace(":", "")
            rig = Rig(a.rig, tmp, name, "--adapter", adapter)
            rc, err = stream(a.capture, tmp, rig, name + ".csv")
            rig.stop()
            rise = rig.lag_rise_s() or 0.0
            summary = [x for x in err.splitlines() if " slots (" in x]
            print(f"{adapter} stream 1 kHz: rc {rc}, {summary[-1] if summary else err[-300:]}, rig's lag grew by up "
                  f"to {rise * 1e3:.1f} ms")
            check(rc == 0, f"{adapter} stream: complete (rc {rc}): {err[-400:]}")
            if rc != 0 or not summary:
                continue
            lost = int(summary[-1].split(" lost")[0].split()[-1])
            if rise > LAG_LIMIT_S:
                print(f"note: {adapter} stream: the rig fell further behind: lost slots not checked")
            else:
                check(lost == 0, f"{adapter} stream: no slot lost ({summary[-1]})")
    return finish("capture on simulated USB adapters")


if __name__ == "__main__":
    sys.exit(main())
