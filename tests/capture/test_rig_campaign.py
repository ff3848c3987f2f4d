#!/usr/bin/python3
"""gyro-capture against the virtual rig (the real firmware in simavr).

1. A small campaign (N = 10, 100, 1000; 2 rounds; 100 readings): six logs
   with 100 rows and their metadata (the die temperatures of each run too), the firmware's N changed between runs
   (its calibration report says so), and gyro-report reads them.
2. Faults through the rig's control FIFO during a run: garbage bytes
   (resynced and counted, the run completes), a stall (timeouts counted,
   the run completes), a disconnect (the capture reconnects and does the
   cut run again in a log of its own).
3. A late reply (the rig's `delay 0.02`: one reply held back 20 ms, so it
   arrives in the next request's window together with that request's own
   reply): with the extended frame it is a stale reply by its seq, counted,
   and no row holds a value at the wrong time (across the gap its timeout
   leaves, the device clock advances as much as the PC's); with the paper
   frame the window takes the later of the two frames. The run goes on.
4. An I2C fault (the rig's `sda-low 5`: the sensor holds SDA low): the
   capture reports the sensor fault, cuts the run and does it again; the
   firmware's `C` clocks the bus free and re-initialises the sensor, and the
   campaign completes.

Each fault is injected once the run's .partial holds enough rows (not after
a fixed sleep), so it lands inside the run however slow the machine is, and
the runs are only as long as that needs.
"""
import json
import os
import subprocess
import sys
import tempfile
import threading

from captest import Rig, check, device_clock_deficits, finish, read_log, rig_args, summary_count, wait_for_rows


def capture(exe, tmp, rig, out, *args):
    cmd = [exe, "--port", rig.link, "--out", os.path.join(tmp, out), "--lock-dir", tmp, "--progress-s", "2", *args]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=300)
    return p.returncode, p.stderr


def partial_of(tmp, out):
    """The .partial of the one run (N = 10, round 1) of the campaign in out."""
    return os.path.join(tmp, out, "n10_r1.csv.partial")


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        # 1. The small campaign. (100 readings: 1.5 s per run; what is checked
        # is each run's log, metadata and calibration, not its length. The
        # bias comes from the calibration's N samples, not the readings.)
        rig = Rig(a.rig, tmp, "rig1")
        rc, err = capture(a.capture, tmp, rig, "runs", "--samples", "10,100,1000", "--rounds", "2",
                          "--readings", "100")
        rig.stop()
        check(rc == 0, f"campaign on the rig completes (rc {rc}): {err[-500:]}")
        biases = {}
        for n in (10, 100, 1000):
            for r in (1, 2):
                path = os.path.join(tmp, "runs", f"n{n}_r{r}.csv")
                if not os.path.exists(path):
                    check(False, f"{path} exists")
                    continue
                meta, header, rows, _ = read_log(path)
                check(len(rows) == 100, f"N={n} r={r}: 100 rows, got {len(rows)}")
                check(meta.get("samples") == str(n) and meta.get("round") == str(r), f"N={n} r={r}: samples/round")
                check(meta.get("device_samples") == str(n), f"N={n} r={r}: the firmware calibrated with N={n}")
                check(meta.get("firmware", "").startswith("gyro-drift "), f"N={n} r={r}: firmware identity")
                check(header[-1] == "t_dev_s", f"N={n} r={r}: t_dev_s column")
                biases[(n, r)] = float(meta["bias_dps"])
                # The die temperature at the run's calibration and after its
                # last reading (the 'T' after the run): the rig's default die
                # sits at the ambient 25.3 C.
                temps = [meta.get("temp_c_start", ""), meta.get("temp_c_end", "")]
                check(all(t.replace(".", "", 1).lstrip("-").isdigit() and abs(float(t) - 25.3) < 3 for t in temps),
                      f"N={n} r={r}: temp_c_start and temp_c_end near 25.3 C ({temps})")
                t_dev = [float(x["t_dev_s"]) for x in rows]
                check(all(b > a_ for a_, b in zip(t_dev, t_dev[1:])), f"N={n} r={r}: device time increases")
        # The rig's default Z bias is about +1.12 deg/s; larger N, a tighter estimate.
        check(all(0.9 < b < 1.35 for b in biases.values()), f"bias estimates plausible: {biases}")
        if a.report:
            p = subprocess.run([a.report, os.path.join(tmp, "runs"), "--json", "-", "-q"], capture_output=True,
                               text=True, timeout=60)
            check(p.returncode == 0, f"gyro-report reads the logs (rc {p.returncode}): {p.stderr[-300:]}")
            if p.returncode == 0:
                rep = json.loads(p.stdout)
                conds = rep["conditions"]
                check([c["samples"] for c in conds] == [10, 100, 1000], "report: three conditions")
                check(all(len(c["runs"]) == 2 and all(r["points"] == 100 for r in c["runs"]) for c in conds),
                      "report: two runs of 100 points each")

        # 2. Faults during a run: garbage after 40 rows, a stall after 80, a
        # disconnect after 130 of 300 (the cut attempt then has more than
        # 130 rows, the run done again all 300).
        rig = Rig(a.rig, tmp, "rig2")

        def inject():
            for rows, fault in ((40, "garbage 40"), (80, "stall 0.3"), (130, "disconnect 1")):
                if not wait_for_rows(partial_of(tmp, "faults"), rows, timeout=60):
                    return  # the run never got there: the checks below say what went wrong
                rig.fault(fault)

        t = threading.Thread(target=inject)
        t.start()
        rc, err = capture(a.capture, tmp, rig, "faults", "--samples", "10", "--rounds", "1", "--readings", "300",
                          "--reconnect-s", "15")
        t.join()
        rig.stop()
        check(rc == 0, f"faults: the campaign still completes (rc {rc}): {err[-600:]}")
        # (Garbage inside a reply window is resynced; between windows it is
        # stale input, flushed: both are counted.)
        check(summary_count(err, "resyncs") + summary_count(err, "stale bytes") > 0,
              "faults: garbage resynced or flushed, and counted")
        check(summary_count(err, "timeouts") > 0, "faults: the stall's missing replies counted as timeouts")
        check("reconnected" in err, "faults: reconnected after the disconnect")
        meta, _, rows, _ = read_log(os.path.join(tmp, "faults", "n10_r1.csv"))
        check(len(rows) == 300 and float(rows[0]["t_s"]) == 0.0, "faults: the run done again whole after the gap")
        aside = os.path.join(tmp, "faults", "n10_r1.csv.partial.1")
        check(os.path.exists(aside), "faults: the cut attempt kept aside as .partial.1")

        # 3. A late reply, after 60 rows of 200.
        for frame in ("extended", "paper"):
            rig = Rig(a.rig, tmp, "rig3" + frame)
            out = "late_" + frame

            def late():
                if wait_for_rows(partial_of(tmp, out), 60, timeout=60):
                    rig.fault("delay 0.02")

            t = threading.Thread(target=late)
            t.start()
            rc, err = capture(a.capture, tmp, rig, out, "--samples", "10", "--rounds", "1", "--readings", "200",
                              "--frame", frame)
            t.join()
            rig.stop()
            check(rc == 0, f"late {frame}: the run completes (rc {rc}): {err[-400:]}")
            if rc != 0:
                continue
            stale, timeouts = summary_count(err, "stale replies"), summary_count(err, "timeouts")
            stale_bytes = summary_count(err, "stale bytes")
            # The delayed reply times out and then arrives as a stale reply (in
            # the next window) or as stale bytes (flushed before the next
            # request, when that request went out late); a loaded machine may
            # add late replies of its own, each a timeout too.
            check((stale >= 1 or stale_bytes >= 3) and stale <= timeouts and (timeouts > 1 or stale == 1),
                  f"late {frame}: the late reply counted as stale ({stale} stale, {stale_bytes} stale bytes, "
                  f"{timeouts} timeouts)")
            _, header, rows, _ = read_log(os.path.join(tmp, out, "n10_r1.csv"))
            check(len(rows) == 200, f"late {frame}: 200 rows, got {len(rows)}")
            if frame != "extended":
                continue
            # A late reply taken for the next request would show as a gap of two
            # intervals in t_s over which the device clock moved only one. A
            # rig falling further behind the wall clock (a loaded 2-core
            # machine) also makes the device clock move less, by at most what
            # its lag grew, which its stats line reports.
            rise = rig.lag_rise_s() or 0.0
            for r0, dt, ddev in device_clock_deficits(rows, rise):
                check(False, f"late extended: at t_s {r0['t_s']} the device clock moved {ddev:.4f} s, the PC's "
                             f"{dt:.4f} s (the rig's lag grew at most {rise * 1e3:.1f} ms per 15 ms)")
            gaps = sum(1 for r0, r1 in zip(rows, rows[1:]) if float(r1["t_s"]) - float(r0["t_s"]) > 0.0225)
            check(gaps >= 1, "late extended: the delayed reply left a gap in t_s")

        # 4. A sensor holding SDA low during a run, after 60 rows of 200.
        rig = Rig(a.rig, tmp, "rig4")

        def hold_sda():
            if wait_for_rows(partial_of(tmp, "i2c"), 60, timeout=60):
                rig.fault("sda-low 5")

        t = threading.Thread(target=hold_sda)
        t.start()
        rc, err = capture(a.capture, tmp, rig, "i2c", "--samples", "10", "--rounds", "1", "--readings", "200")
        t.join()
        rig.stop()
        check(rc == 0, f"sda-low: the campaign goes on and completes (rc {rc}): {err[-600:]}")
        check("sensor fault" in err, f"sda-low: the capture reports the sensor fault ({err[-400:]})")
        with open(os.path.join(tmp, "rig4.log")) as f:
            rig_out = f.read()
        check("gyro-rig: SDA released after 5 SCL clocks" in rig_out, "sda-low: the firmware clocked the bus free")
        _, _, rows, _ = read_log(os.path.join(tmp, "i2c", "n10_r1.csv"))
        check(len(rows) == 200, f"sda-low: the run done again whole, 200 rows, got {len(rows)}")
        check(os.path.exists(os.path.join(tmp, "i2c", "n10_r1.csv.partial.1")),
              "sda-low: the cut attempt kept aside as .partial.1")
    return finish("capture on the rig")


if __name__ == "__main__":
    sys.exit(main())
