#!/usr/bin/env python3
"""`gyro-report replay-protocol` on a long stream of the rig's sensor model
against `gyro-report predict --rig-model`'s closed form.

make_recording (tests/report/make_recording.cpp) runs libgyro's sensor model
(gyro/sensor_model.h) with its defaults (white noise 0.005 deg/s/sqrt(Hz),
Gauss-Markov bias 0.004 deg/s over 30 s, rate random walk 5e-5) at the
firmware's DLPF_CFG 2, Z axis, read every 1 ms and written as int16 LSB at
131 LSB per deg/s: the 1 kHz stream the virtual rig records, an hour long
(seeded, so the same numbers every run). The paper's protocol is replayed on
it at N = 10, 100, 1000 (55-59 independent runs each), and on its first half.

Checks, per N:
- the runs are the windows that fit in the record (computed here);
- the replayed mean slope is within 2 SE of the closed form's mean (the
  issue's bound: at a fixed seed it either holds or not; over seeds it fails
  by chance about 5 % of the time per N);
- SE x sqrt(runs) estimates the sd of one run's slope, on the whole record
  and on its half, and equals the closed form's sd within 3.5 standard
  deviations of that estimate; and the half's SE over the whole's is
  sqrt(runs_whole / runs_half) within 3.5 standard deviations of the ratio.
  Both standard deviations come from the spread of a sample sd: for n
  independent runs of kurtosis k, Var(ln s) = (k - 1) / (4 n). The ratio
  shares the whole's first half: with n1 runs in the half, n2 in the rest,
  Var(ln(s_half / s_whole)) = (n2 / n)^2 (k - 1) (1/n1 + 1/n2) / 4. k is the
  whole's sample kurtosis, at least 3 (the slopes are near a folded normal,
  k = 3-4.5 over 440-944 runs in bench/replay_statistics.py). 3.5 standard
  deviations: a two-sided chance failure of 5e-4 per check, 0.3 % for the
  six. A SE that did not shrink as 1/sqrt(runs) (sd / runs, or sd alone) is
  off by a factor of 7 or more, far outside.

Usage: check_replay_model.py --exe PATH/gyro-report --make-recording PATH CASE
"""
import json
import math
import os
import statistics
import subprocess
import sys

import reporttest as rt
from reporttest import check

MAKE = None  # make_recording (--make-recording)
SECONDS = 3600
STEP_MS = 1
SAMPLES = (10, 100, 1000)
READINGS = 4000
INTERVAL_MS = 15
CAL_MS = 5
SEED = 1
SIGMAS = 3.5
READ = ("--time-column", "t", "--rate-column", "gz", "--rate-unit", "lsb:131")


def path(name):
    return os.path.join(rt.TMP, name)


def run(*args):
    p = rt.run(*args)
    check(p.returncode == 0, f"{' '.join(args)}: exit {p.returncode}\nstderr: {p.stderr[:2000]}")
    return p.stdout


def window_slots(n):
    return (n - 1) * (CAL_MS // STEP_MS) + 1 + (READINGS - 1) * (INTERVAL_MS // STEP_MS)


def record(name):
    p = path(name)
    proc = subprocess.run([MAKE, "--out", p, "--seconds", str(SECONDS), "--rate", str(1000 // STEP_MS),
                           "--dlpf", "2", "--columns", "gz", "--rate-unit", "lsb:131", "--seed", str(SEED)],
                          capture_output=True, text=True, timeout=rt.RUN_TIMEOUT_S)
    check(proc.returncode == 0, f"make_recording: exit {proc.returncode}: {proc.stderr}")
    return p


def first_rows(src, name, rows):
    """The comment, the header and the first `rows` rows of `src`."""
    p = path(name)
    with open(src) as f, open(p, "w") as out:
        for i, line in enumerate(f):
            if i >= rows + 2:
                break
            out.write(line)
    return p


def replay(p):
    """{N: slopes in run order, the report's average and SE}."""
    j = json.loads(run("replay-protocol", p, *READ, "--samples", ",".join(map(str, SAMPLES)),
                       "--readings", str(READINGS), "--interval-ms", str(INTERVAL_MS),
                       "--calibration-interval-ms", str(CAL_MS), "--json", "-", "-q"))
    return {c["samples"]: ([r["slope"] for r in c["runs"]], c["average"]["slope"], c["standard_error"]["slope"])
            for c in j["report"]["conditions"]}


def closed_form():
    """{N: (mean, sd)} of predict's closed form for the rig's model."""
    j = json.loads(run("predict", "--rig-model", "--dlpf-cfg", "2", "--samples", ",".join(map(str, SAMPLES)),
                       "--readings", str(READINGS), "--reading-interval-s", str(INTERVAL_MS / 1000),
                       "--mc-runs", "0", "--json", "-"))
    return {p["samples"]: (p["closed_form_mean_slope_dps"], p["closed_form_sd_slope_dps"]) for p in j["predictions"]}


def kurtosis(xs):
    m = statistics.fmean(xs)
    m2 = statistics.fmean([(x - m) ** 2 for x in xs])
    return statistics.fmean([(x - m) ** 4 for x in xs]) / (m2 * m2)


def case_model_defaults_mean_and_standard_error():
    slots = SECONDS * 1000 // STEP_MS
    whole_p = record("model_hour.csv")
    half_p = first_rows(whole_p, "model_half_hour.csv", slots // 2)
    cf = closed_form()
    whole, half = replay(whole_p), replay(half_p)
    for n in SAMPLES:
        (sw, mean, se), (sh, _, se_h) = whole[n], half[n]
        nw, nh = len(sw), len(sh)
        check(nw == slots // window_slots(n) and nh == (slots // 2) // window_slots(n),
              f"N = {n}: {nw} and {nh} runs, expected the windows that fit: "
              f"{slots // window_slots(n)} and {(slots // 2) // window_slots(n)}")
        check(sh == sw[:nh], f"N = {n}: the half record's runs are not the whole's first {nh}")
        cf_mean, cf_sd = cf[n]
        check(abs(mean - cf_mean) <= 2 * se,
              f"N = {n}: replayed mean {mean:.6g} +- {se:.3g} ({nw} runs) is not within 2 SE of the "
              f"closed form's {cf_mean:.6g}")
        k = max(3.0, kurtosis(sw))
        for label, s, runs in (("whole", se, nw), ("half", se_h, nh)):
            tol = SIGMAS * math.sqrt((k - 1) / (4 * runs))
            got = math.log(s * math.sqrt(runs) / cf_sd)
            check(abs(got) <= tol,
                  f"N = {n}, {label} record ({runs} runs): SE {s:.4g} x sqrt(runs) = {s * math.sqrt(runs):.4g} "
                  f"is exp({got:+.3f}) times the closed form's sd {cf_sd:.4g}, outside exp(+-{tol:.3f}) "
                  f"(kurtosis {k:.2f})")
        n2 = nw - nh
        tol = SIGMAS * math.sqrt((n2 / nw) ** 2 * (k - 1) * (1 / nh + 1 / n2) / 4)
        got = math.log(se_h / se) - 0.5 * math.log(nw / nh)
        check(abs(got) <= tol,
              f"N = {n}: SE half / whole = {se_h / se:.4g}, expected sqrt({nw}/{nh}) = {math.sqrt(nw / nh):.4g} "
              f"within exp(+-{tol:.3f}); off by exp({got:+.3f})")


if __name__ == "__main__":
    MAKE = rt.take_path_option("--make-recording", "check_replay_model.py")
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="replay_model_"))
