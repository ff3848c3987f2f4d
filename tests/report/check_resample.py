#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan --resample S`.

The recordings are generated here from a seeded still sensor (white rate
noise on a constant bias: every read an independent sample, as a gyro whose
bandwidth is above the read rate gives) read by a PC logger in bursts with
the statistics of a real PC logger's recording: 655 s, median step 2 ms, ~18 % of
the steps longer than 20 ms, ~4 % longer than 50 ms, pauses up to 0.5 s.
The expected values are computed here, independently of libgyro and in
plain Python (Debian's python3 has no numpy): the bins of the same file
(each the mean of the samples in [t0 + k S, t0 + (k+1) S), an empty bin a
gap), the overlapping Allan deviation of NIST SP 1065 eq. (11) pooled over
the segments the gaps leave, and the angle random walk an analyst reads off
the -1/2 slope.

Usage: check_resample.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import re
import sys

import reporttest as rt
from reporttest import check

SIGMA_DPS = 0.16  # one read's noise: 0.005 deg/s/sqrt(Hz) at 1 kHz
BIAS_DPS = 0.3
ROWS = 65_067     # that recording's row count: ~655 s at the logger's mean step


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:3000]}")
    return p


def path(name):
    return os.path.join(rt.TMP, name)


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.0%} of {truth}")


# ------------------------------------------------------------ recordings

def bursty_times(rows, seed):
    """A PC logger polling over USB: bursts of 3..6 reads 2 ms (+-0.1 ms)
    apart, then a pause: 18 % of the steps; 22 % of the pauses (4 % of all
    steps) are long, 50 ms plus an exponential tail of mean 37 ms capped at
    0.5 s (a few of exactly 0.5 s), the others 20-50 ms."""
    r = random.Random(seed)
    t, out = 0.0, [0.0]
    while len(out) < rows:
        for _ in range(r.randint(3, 6)):
            t += 0.002 + r.uniform(-1e-4, 1e-4)
            out.append(t)
        if r.random() < 0.04 / 0.18:
            t += 0.5 if r.random() < 0.003 else min(0.5, 0.05 + r.expovariate(1 / 0.037))
        else:
            t += r.uniform(0.02, 0.05)
        out.append(t)
    return out[:rows]


def still_rates(n, seed):
    """The still sensor: one independent read of white noise on the bias per timestamp."""
    r = random.Random(seed)
    return [BIAS_DPS + SIGMA_DPS * r.gauss(0.0, 1.0) for _ in range(n)]


def write_rate_csv(name, times, rates):
    """Another logger's CSV with the two columns allan reads (6-decimal times, as loggers write)."""
    p = path(name)
    with open(p, "w") as f:
        f.write("t_s,rate_dps\n")
        for t, y in zip(times, rates):
            f.write(f"{t:.6f},{'nan' if math.isnan(y) else repr(y)}\n")
    return p


def write_yaw_log(name, times, rates):
    """A run log (docs/formats.md) of the yaw integrated from the reads (each held until the next)."""
    p = path(name)
    x = 0.0
    with open(p, "w") as f:
        f.write("# gyro-drift log v1\n# samples: 1000\n# round: 1\nseq,t_s,yaw_deg\n")
        for k, t in enumerate(times):
            f.write(f"{k},{t:.6f},{x:.6f}\n")
            if k + 1 < len(times):
                x += rates[k] * (times[k + 1] - t)
    return p


def read_columns(p, col):
    """(t_s, value) as the file holds them."""
    ts, vs = [], []
    with open(p) as f:
        header = None
        for line in f:
            if line.startswith("#"):
                continue
            fields = line.strip().split(",")
            if header is None:
                header = fields
                continue
            ts.append(float(fields[header.index("t_s")]))
            vs.append(float(fields[header.index(col)]))
    return ts, vs


def step_shares(times):
    steps = sorted(b - a for a, b in zip(times, times[1:]))
    n = len(steps)
    return steps[n // 2], sum(s > 0.02 for s in steps) / n, sum(s > 0.05 for s in steps) / n, steps[-1]


# ------------------------------------------------------- the reference

def ref_rate_bins(ts, ys, s):
    """Bin means on the grid from the first timestamp (None = empty bin), counts."""
    t0 = ts[0]
    nbins = int(math.floor((ts[-1] - t0) / s + 1e-9)) + 1
    sums, counts = [0.0] * nbins, [0] * nbins
    for t, y in zip(ts, ys):
        if math.isnan(y):
            continue
        k = int(math.floor((t - t0) / s + 1e-9))
        sums[k] += y
        counts[k] += 1
    while counts and counts[-1] == 0:  # the grid ends with the last counted bin
        counts.pop()
        sums.pop()
    return [sums[k] / counts[k] if counts[k] else None for k in range(len(counts))], counts


def ref_angle_grid(ts, xs, s):
    """The angle at t0 + k S by linear interpolation inside a step of at most S (None = gap)."""
    t0, out, j = ts[0], [], 0
    k = 0
    while t0 + k * s <= ts[-1] + 1e-9 * s:
        g = t0 + k * s
        while j + 1 < len(ts) and ts[j + 1] <= g:
            j += 1
        if abs(ts[j] - g) <= 1e-9 * s:
            out.append(xs[j])
        elif j + 1 < len(ts) and ts[j + 1] - ts[j] <= s * (1 + 1e-9):
            out.append(xs[j] + (xs[j + 1] - xs[j]) * (g - ts[j]) / (ts[j + 1] - ts[j]))
        else:
            out.append(None)
        k += 1
    return out


def segments(values):
    seg, cur = [], []
    for v in values:
        if v is None:
            if cur:
                seg.append(cur)
            cur = []
        else:
            cur.append(v)
    if cur:
        seg.append(cur)
    return seg


def phase_of_rate(seg, tau0):
    x = [0.0]
    for y in seg:
        x.append(x[-1] + y * tau0)
    return x


def pooled_oadev(phases, tau0, m):
    """NIST SP 1065 eq. (11) pooled over segments: sums of squares and counts add."""
    ss, terms = 0.0, 0
    for x in phases:
        n = len(x)
        for i in range(n - 2 * m):
            ss += (x[i + 2 * m] - 2 * x[i + m] + x[i]) ** 2
        terms += max(0, n - 2 * m)
    return math.sqrt(ss / (2 * (m * tau0) ** 2 * terms)) if terms else None, terms


def analyst_arw(curve_tau, curve_adev, weights):
    """N from the -1/2 slope: sigma^2 tau averaged with each tau's independent windows as weight."""
    num = sum(w * a * a * t for t, a, w in zip(curve_tau, curve_adev, weights))
    return math.sqrt(num / sum(weights))


def allan_json(*args):
    return json.loads(run("allan", *args, "--json", "-", "-q").stdout)


def check_against_reference(doc, phases, s, what):
    c = doc["curve"]
    check(len(c["tau_s"]) >= 20, f"{what}: only {len(c['tau_s'])} taus")
    taus, adevs, weights = [], [], []
    for tau, m, adev in zip(c["tau_s"], c["m"], c["adev_dps"]):
        ref, terms = pooled_oadev(phases, s, m)
        check(ref is not None, f"{what}: tau {tau}: the reference has no term")
        near(tau, m * s, 1e-9, f"{what}: tau = m S")
        near(adev, ref, 0.05, f"{what}: ADEV at tau {tau} s (m {m})")
        taus.append(tau)
        adevs.append(ref)
        weights.append(terms / m)
    return analyst_arw(taus, adevs, weights)


# ---------------------------------------------------------------- cases

def make_issue_recording(name="pc_logger.csv", seed=11):
    times = bursty_times(ROWS, seed)
    return write_rate_csv(name, times, still_rates(len(times), seed + 1))


def remedy_bin(stderr):
    remedy = [l for l in stderr.splitlines() if l.startswith("gyro-report allan: remedy:")]
    check(len(remedy) == 1, f"not one remedy line: {stderr}")
    m = re.search(r"'--resample ([0-9.eE+-]+)'", remedy[0])
    check(m is not None, f"the remedy does not say what to type ('--resample S'): {remedy[0]}")
    return float(m.group(1)), remedy[0]


def case_bursty_fails_naming_resample():
    p = make_issue_recording()
    ts, _ = read_columns(p, "rate_dps")
    med, over20, over50, longest = step_shares(ts)
    check(abs(med - 0.002) < 2e-4 and 0.16 < over20 < 0.20 and 0.03 < over50 < 0.05 and 0.45 < longest <= 0.5 + 1e-6
          and 640 < ts[-1] < 670, f"generator: median {med}, >20 ms {over20}, >50 ms {over50}, longest {longest}, "
          f"{ts[-1]} s")
    steps = sorted(b - a for a, b in zip(ts, ts[1:]))
    p99 = steps[int(0.99 * (len(steps) - 1))]
    for extra in ([], ["-q"], ["--json", "-"]):
        proc = run("allan", p, *extra, expect=1)
        check(proc.stdout == "", f"a refused run printed a result: {proc.stdout[:300]}")
        reason = [l for l in proc.stderr.splitlines() if l.startswith("gyro-report allan: reason:")]
        check(len(reason) == 1 and "outside the gap window" in reason[0], f"reason: {proc.stderr}")
        s, remedy = remedy_bin(proc.stderr)
        # The suggestion: the first 1-2-5 value at least 1.5 times the 99th percentile step.
        check(1.5 * p99 <= s <= 1.5 * 2.5 * p99 and f"{p99:.6g} s" in remedy, f"suggested S {s} for a 99th percentile "
              f"step of {p99}: {remedy}")
        check("gyro-capture stream" in remedy, f"remedy: {remedy}")
    # The refusal of a wide --gap-factor names it too.
    proc = run("allan", p, "--gap-factor", "1e6", expect=1)
    check("irregular time steps" in proc.stderr and "'--resample " in proc.stderr, proc.stderr)


def case_bursty_resampled_matches_reference():
    """Done when: the command the remedy gives yields the curve and the ARW of the same bins by hand."""
    p = make_issue_recording()
    s, _ = remedy_bin(run("allan", p, expect=1).stderr)
    proc = run("allan", p, "--resample", f"{s:g}", "--json", "-")
    doc = json.loads(proc.stdout)
    ts, ys = read_columns(p, "rate_dps")
    bins, counts = ref_rate_bins(ts, ys, s)
    r = doc["resample"]
    nonempty = [c for c in counts if c]
    check(r["bin_s"] == s and r["bins"] == len(counts) and r["empty_bins"] == len(counts) - len(nonempty),
          f"resample block {r}: expected {len(counts)} bins, {len(counts) - len(nonempty)} empty")
    near(r["mean_samples_per_bin"], sum(nonempty) / len(nonempty), 1e-12, "mean samples per bin")
    factor = math.sqrt(sum(1 / c for c in nonempty) / len(nonempty) * sum(nonempty) / len(nonempty))
    near(r["white_noise_factor"], factor, 1e-12, "white-noise factor sqrt(mean(1/k) mean(k))")
    check(doc["tau0_s"] == s, f"tau0 {doc['tau0_s']} is not S = {s}")
    check(abs(doc["sampling"]["median_step_s"] - 0.002) < 2e-4, f"the sampling block is not the raw steps: "
          f"{doc['sampling']}")
    check(doc["split"]["segments"] == len(segments(bins)), f"segments {doc['split']} vs the reference's "
          f"{len(segments(bins))}")
    phases = [phase_of_rate(seg, s) for seg in segments(bins)]
    n_ref = check_against_reference(doc, phases, s, "bursty")
    n = doc["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
    near(n, n_ref, 0.05, "ARW N (the program's fit vs the analyst's -1/2 line on the same bins)")
    # stderr: the raw steps' block, then the bins; stdout (text): the bins.
    text = run("allan", p, "--resample", f"{s:g}")
    check("sampling of t_s" in text.stderr and "steps: median 0.002" in text.stderr, text.stderr)
    line = f"resampled to bins of {s:g} s (tau0): {len(counts)} bins, {len(counts) - len(nonempty)} empty"
    check(line in text.stdout and line in text.stderr and "samples per bin" in text.stdout,
          f"no '{line}' in the output: {text.stdout[:600]}")


def case_fixture_pair():
    """The same sensor read regularly and in bursts: after --resample the same ARW (10 %) above the bin length."""
    burst_t = bursty_times(ROWS, 23)
    mean_step = burst_t[-1] / (len(burst_t) - 1)
    regular_t = [k * mean_step for k in range(len(burst_t))]  # the same reads per second, evenly
    reads = still_rates(len(burst_t), 24)  # the sensor's reads, the same for both loggers
    bursty = write_rate_csv("pair_bursty.csv", burst_t, reads)
    regular = write_rate_csv("pair_regular.csv", regular_t, reads)
    s = 0.5  # at the longest pause: no bin is empty
    arw, factor = {}, {}
    for name, p in (("bursty", bursty), ("regular", regular)):
        doc = allan_json(p, "--resample", str(s), "--fit", "arw", "--fit-tau-min", str(2 * s))
        check(doc["resample"]["empty_bins"] == 0 and doc["split"]["segments"] == 1, f"{name}: {doc['resample']}")
        arw[name] = doc["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
        factor[name] = doc["resample"]["white_noise_factor"]
        # The regular logger's N is one read's noise times sqrt(its step).
        if name == "regular":
            near(arw[name], SIGMA_DPS * math.sqrt(mean_step), 0.10, "regular: N = sigma sqrt(step)")
    near(arw["bursty"], arw["regular"], 0.10, "ARW of the bursty recording vs the regular one")
    # What the difference is made of: the bursty bins' spread of counts.
    near(arw["bursty"] / arw["regular"], factor["bursty"] / factor["regular"], 0.05,
         "ARW ratio vs the white-noise factors' ratio")


def case_angle_log_resampled():
    """A run log's yaw recorded in bursts: interpolated at the grid times, never across a pause longer than S."""
    times = bursty_times(ROWS, 31)
    p = write_yaw_log("bursty_log.csv", times, still_rates(len(times), 32))
    run("allan", p, expect=1)
    s = 0.2
    doc = allan_json(p, "--resample", str(s))
    check(doc["input"] == "angle" and doc["tau0_s"] == s, f"input {doc['input']}, tau0 {doc['tau0_s']}")
    ts, xs = read_columns(p, "yaw_deg")
    grid = ref_angle_grid(ts, xs, s)
    empty = sum(v is None for v in grid)
    r = doc["resample"]
    check(r["bins"] == len(grid) and r["empty_bins"] == empty and empty > 0 and r["white_noise_factor"] is None,
          f"resample {r}: the reference has {len(grid)} grid times, {empty} gaps")
    check_against_reference(doc, [seg for seg in segments(grid) if len(seg) >= 3], s, "yaw log")
    # Two files: each its own grid, a file boundary between them.
    doc2 = allan_json(p, p, "--resample", str(s))
    check(doc2["resample"]["grids"] == 2 and doc2["resample"]["bins"] == 2 * len(grid) and
          doc2["split"]["file_boundaries"] == 1, f"two files: {doc2['resample']} {doc2['split']}")


def case_nan_samples_not_counted():
    times = [k * 0.01 for k in range(30_000)]
    rates = still_rates(len(times), 41)
    for k in range(1000, 1100):  # a run of lost slots: 1 s, two empty bins of 0.25 s at least
        rates[k] = float("nan")
    p = write_rate_csv("lost.csv", times, rates)
    doc = allan_json(p, "--resample", "0.25")
    r = doc["resample"]
    check(r["dropped"] == 100 and r["empty_bins"] >= 3 and r["gaps"] == 1 and doc["split"]["segments"] == 2,
          f"lost slots: {r} {doc['split']}")
    ts, ys = read_columns(p, "rate_dps")
    bins, counts = ref_rate_bins(ts, ys, 0.25)
    check(r["empty_bins"] == sum(c == 0 for c in counts), f"{r} vs {counts.count(0)} empty")


def case_bad_bin_lengths():
    p = write_rate_csv("small.csv", [k * 0.01 for k in range(5000)], still_rates(5000, 51))
    for bad in ("0", "-0.5", "nan", "inf", "-inf", "abc", ""):
        proc = run("allan", p, "--resample", bad, expect=2)
        check("--resample" in proc.stderr and proc.stdout == "", f"--resample {bad!r}: {proc.stderr!r}")
    proc = run("allan", p, "--resample", "0", expect=2)
    check("positive, finite" in proc.stderr, f"--resample 0 does not say what S must be: {proc.stderr!r}")
    # Positive but absurdly small: bad input (too many bins), exit 1, the file named.
    proc = run("allan", p, "--resample", "1e-300", expect=1)
    check(p in proc.stderr and "longer bin length" in proc.stderr, proc.stderr)
    # Not longer than the regular steps (0.01 s here): a warning that says what to try.
    proc = rt.run("allan", p, "--resample", "0.005")
    check("warning: bins of 0.005 s are not longer than the 99th percentile step" in proc.stderr and
          "try --resample 0.02" in proc.stderr, f"--resample 0.005 on 10 ms steps: {proc.stderr}")
    check("warning" not in run("allan", p, "--resample", "0.02").stderr, "a warning for bins of 2 steps")
    # Longer than the recording: one bin, not enough data, and what to do.
    proc = run("allan", p, "--resample", "100", expect=1)
    check("not enough data" in proc.stderr and "remedy: longer bins" not in proc.stderr and
          "record for longer" in proc.stderr, proc.stderr)


def case_help():
    h = " ".join(run("allan", "--help").stdout.split())
    for needle in ("--resample S", "uniform grid", "empty bin", "tau0 = S", '"resample"', "boxcar",
                   "positive, finite"):
        check(needle in h, f"allan --help lacks {needle!r}")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="resample_"))
