#!/usr/bin/python3
"""gyro-capture refuses a calibration made while the sensor moved, on the
virtual rig (the real firmware's stillness report from the shared MPU6050
model turning with --rotate).

1. The rig turns at 5 deg/s for half of every 0.5 s of its first 6 s of
   simulated time (so any 0.5 s calibration, N = 100 x 5 ms, sees the turn
   during half its samples: stillness sd about 2.5 deg/s, against about 0.07
   still) and is still after: the capture's calibrations during the turns
   are rejected and retried, each logged; the run's log has the first still
   calibration (stillness sd under the limit, a plausible bias), its
   calibration_rejections metadata counts the rejections, the summary line
   too.
2. The rig turns for the whole test: after --calibration-retries 2 the run
   fails (exit 1) saying the sensor never held still, and no final log is
   written.
Both are short (one run of 100 readings): about 20 s in all.
"""
import os
import subprocess
import sys
import tempfile

from captest import Rig, check, finish, read_log, rig_args, summary_count


def pulses(until_s):
    """--rotate options: 5 deg/s during [k/2, k/2 + 0.25) simulated s, k/2 < until_s."""
    args = []
    for k in range(int(2 * until_s)):
        args += ["--rotate", f"{k / 2}:{k / 2 + 0.25}:5"]
    return args


def capture(exe, tmp, rig, out, *args):
    cmd = [exe, "--port", rig.link, "--out", os.path.join(tmp, out), "--lock-dir", tmp, "--progress-s", "0",
           "--samples", "100", "--rounds", "1", "--readings", "100", "--max-timeouts", "400", *args]
    p = subprocess.run(cmd, stdin=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, timeout=120)
    return p.returncode, p.stderr


def main():
    a = rig_args()
    with tempfile.TemporaryDirectory() as tmp:
        # 1. Turning, then still: rejected, retried, the still one used.
        rig = Rig(a.rig, tmp, "rig1", *pulses(6))
        rc, err = capture(a.capture, tmp, rig, "runs", "--calibration-retries", "30")
        rig.stop()
        check(rc == 0, f"the run completes once the sensor is still (rc {rc}): {err[-800:]}")
        rejected = [line for line in err.splitlines() if "calibration rejected" in line]
        check(len(rejected) >= 1, f"calibrations during the turns are rejected: {len(rejected)} lines")
        path = os.path.join(tmp, "runs", "n100_r1.csv")
        if os.path.exists(path):
            meta, _, rows, _ = read_log(path)
            limit = float(meta.get("max_stillness_sd_dps", "nan"))
            sd = float(meta.get("stillness_sd_dps", "nan"))
            # The firmware's DLPF_CFG 2 (98 Hz): 4 x 0.005 x sqrt(196) deg/s.
            check(meta.get("dlpf_cfg") == "2" and abs(limit - 0.28) < 1e-9, f"the default limit: {limit}")
            check(sd < 0.15, f"the log's calibration is still: stillness sd {sd} deg/s")
            check(0.9 < float(meta["bias_dps"]) < 1.35, f"and its bias plausible: {meta['bias_dps']} deg/s")
            check(meta.get("calibration_rejections") == str(len(rejected)),
                  f"calibration_rejections {meta.get('calibration_rejections')} = {len(rejected)} rejection lines")
            check(len(rows) == 100, f"100 rows, got {len(rows)}")
            moving = [float(line.split("stillness sd ")[1].split()[0]) for line in rejected]
            # Inside the turns about 2.5 deg/s (half the samples at 5 deg/s); the
            # last one may overlap the end of the turns and see less.
            check(all(s > limit for s in moving) and sum(2.2 < s < 2.8 for s in moving) >= len(moving) - 1,
                  f"the rejected ones moved: {moving} deg/s")
        else:
            check(False, f"{path} exists")
        if rc == 0:
            check(summary_count(err, "calibrations rejected") == len(rejected), "the summary counts them")

        # 2. Never still: the run fails with a clear message, no final log.
        rig = Rig(a.rig, tmp, "rig2", *pulses(15))
        rc, err = capture(a.capture, tmp, rig, "moving", "--calibration-retries", "2")
        rig.stop()
        check(rc == 1, f"a sensor that never holds still fails the run (rc {rc})")
        check("never held still" in err and "--max-stillness-sd-dps" in err, f"and says so: {err[-600:]}")
        check(sum("calibration rejected" in line for line in err.splitlines()) == 2, "two retries, each logged")
        check(not os.path.exists(os.path.join(tmp, "moving", "n100_r1.csv")), "no final log")
    return finish("test_rig_stillness")


if __name__ == "__main__":
    sys.exit(main())
