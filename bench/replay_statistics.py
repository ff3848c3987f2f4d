#!/usr/bin/env python3
"""The replayed slope statistics on many hours of the rig's sensor model,
against `gyro-report predict --rig-model`'s closed form: the longer version
of the test report.replay_model.* (tests/report/check_replay_model.py).

Each hour is one make_recording file (the model's defaults, DLPF_CFG 2,
1 kHz, Z axis, int16 LSB at 131 LSB per deg/s; seed FIRST_SEED + h), replayed
with the paper's protocol at --overlap none and half. Per N and overlap it
prints the runs pooled over the hours, the mean slope against the closed
form's (z = difference / SE of the pooled mean), SE x sqrt(runs) over the
closed form's sd (pooled, and the mean over the hours of one hour's value),
the spread of one hour's value, the slopes' kurtosis and the lag-1
correlation of neighbouring runs inside an hour.

    python3 bench/replay_statistics.py --gyro-report build/dev/apps/gyro-report/gyro-report \\
        --make-recording build/dev/tests/report/report_make_recording --hours 8

An hour takes ~10 s of one core (the recording, then two replays).
"""
import argparse
import json
import math
import os
import statistics as st
import subprocess
import tempfile

SAMPLES = "10,50,100,500,1000"
READ = ["--time-column", "t", "--rate-column", "gz", "--rate-unit", "lsb:131"]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--gyro-report", required=True)
    ap.add_argument("--make-recording", required=True)
    ap.add_argument("--hours", type=int, default=8)
    ap.add_argument("--first-seed", type=int, default=21)
    a = ap.parse_args()
    cf = json.loads(subprocess.run([a.gyro_report, "predict", "--rig-model", "--samples", SAMPLES, "--mc-runs", "0",
                                    "--json", "-"], capture_output=True, text=True, check=True).stdout)
    cf = {p["samples"]: (p["closed_form_mean_slope_dps"], p["closed_form_sd_slope_dps"]) for p in cf["predictions"]}
    runs = {"none": {}, "half": {}}  # overlap -> N -> [slopes of each hour]
    with tempfile.TemporaryDirectory(prefix="replay_statistics_") as d:
        for h in range(a.hours):
            p = os.path.join(d, "hour.csv")
            subprocess.run([a.make_recording, "--out", p, "--seconds", "3600", "--rate", "1000", "--dlpf", "2",
                            "--columns", "gz", "--rate-unit", "lsb:131", "--seed", str(a.first_seed + h)],
                           check=True, capture_output=True)
            for overlap in runs:
                j = json.loads(subprocess.run([a.gyro_report, "replay-protocol", p, *READ, "--samples", SAMPLES,
                                               "--overlap", overlap, "--json", "-"],
                                              capture_output=True, text=True, check=True).stdout)
                for c in j["report"]["conditions"]:
                    runs[overlap].setdefault(c["samples"], []).append([r["slope"] for r in c["runs"]])
    print(f"{a.hours} hours, seeds {a.first_seed}..{a.first_seed + a.hours - 1}")
    print("overlap     N  runs  mean_dps  closed_form      z  sd/cf  hour_sd/cf  spread  kurtosis  lag1")
    for overlap, per_n in runs.items():
        for n, hours in sorted(per_n.items()):
            s = [x for hour in hours for x in hour]
            m, sd = st.fmean(s), st.stdev(s)
            hour_ratio = [st.stdev(hr) / cf[n][1] for hr in hours]
            k = st.fmean([(x - m) ** 4 for x in s]) / st.fmean([(x - m) ** 2 for x in s]) ** 2
            pairs = [(hr[i] - m) * (hr[i + 1] - m) for hr in hours for i in range(len(hr) - 1)]
            lag1 = st.fmean(pairs) / st.pvariance(s)
            spread = st.stdev(hour_ratio) if len(hours) > 1 else float("nan")
            z = (m - cf[n][0]) / (sd / math.sqrt(len(s)))
            print(f"{overlap:7} {n:5d} {len(s):5d}  {m:.5f}  {cf[n][0]:.5f}  {z:+5.2f}  {sd / cf[n][1]:.3f}"
                  f"  {st.fmean(hour_ratio):10.3f}  {spread:6.3f}  {k:8.2f}  {lag1:+.3f}")


if __name__ == "__main__":
    main()
