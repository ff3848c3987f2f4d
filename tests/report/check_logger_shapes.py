#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan` on recordings made from the
shared sensor model (libgyro's gyro/sensor_model.h) in the shapes other
loggers write.

tests/report/make_recording.cpp runs the model (seeded, white rate noise
only: bias instability and rate random walk set to 0) on its fine base step
and writes what a logger reading it at its own times would: regular, jitter
around a nominal rate, bursts with pauses (a PC program over USB), dropped
runs of reads, a clock that steps back once; comma, semicolon, tab or space;
deg/s, rad/s or LSB; s, ms, us or ns from an epoch; one or three columns.

The expected values come from two references computed here, neither from
libgyro:
- the closed form of the model's stated parameters: at DLPF_CFG 7 (3600 Hz,
  the default of the generator) one read is white noise of standard
  deviation sigma = N sqrt(2 B) (gyro/sensor_model.h), reads 1 ms or more
  apart are independent (the filter forgets in 0.07 ms), and an LSB count
  adds q^2 / 12. A bin mean of k reads then has variance sigma^2 / k, so the
  expected Allan variance at m bins is the sum of sigma^2 / k over the 2m
  bins of each window, over 2 m^2 per window, pooled over the windows; for
  reads taken as they come (k = 1) it is sigma^2 / m. The angle random walk
  is sigma sqrt(S mean(1/k)) (sigma sqrt(tau0) for reads). The curve is
  held to it within 3.5 standard errors of the estimate (EDF of white noise).
- a plain-Python ADEV of the file read back (NIST SP 1065 eq. (11) over the
  same bins or segments, check_resample.py's reference), which must agree
  closely: the same numbers, summed another way.

Usage: check_logger_shapes.py --exe PATH/gyro-report --make-recording PATH CASE
"""
import decimal
import json
import math
import os
import subprocess
import sys

import check_resample as cr
import reporttest as rt
from reporttest import check

MAKE = None  # make_recording (--make-recording)
N = 0.005  # the model's white rate noise, deg/s/sqrt(Hz) (its default)
B_DLPF7 = 3600.0  # the DLPF bandwidth at DLPF_CFG 7, Hz (gyro/sensor_model.h)
SIGMA = N * math.sqrt(2 * B_DLPF7)  # one read, deg/s
WHITE_ONLY = ["--noise-density", str(N), "--bias-instability", "0", "--rate-random-walk", "0"]
DELIMS = {",": ",", ";": ";", "tab": "\t", "space": " "}


def path(name):
    return os.path.join(rt.TMP, name)


def make(name, *args):
    """Runs make_recording; returns (path, its summary line)."""
    p = path(name)
    proc = subprocess.run([MAKE, "--out", p, *WHITE_ONLY, *args], capture_output=True, text=True, timeout=120)
    check(proc.returncode == 0, f"make_recording {' '.join(args)}: exit {proc.returncode}: {proc.stderr}")
    return p, proc.stdout


def read_back(p, delimiter=",", time_unit="s", rate_unit="deg/s", time_column="t"):
    """(seconds since the first row, {column: deg/s}, line numbers), parsed here: Decimal times
    (a Unix time in ns has more digits than a double), the units converted by hand."""
    sep = DELIMS[delimiter]
    unit_s = {"s": 1, "ms": decimal.Decimal("1e-3"), "us": decimal.Decimal("1e-6"),
              "ns": decimal.Decimal("1e-9")}[time_unit]
    if rate_unit == "rad/s":
        to_dps = 180.0 / math.pi
    elif rate_unit.startswith("lsb:"):
        to_dps = 1.0 / float(rate_unit[4:])
    else:
        to_dps = 1.0
    header, t0, ts, lines = None, None, [], []
    cols = {}
    with open(p) as f:
        for lineno, line in enumerate(f, 1):
            if line.startswith("#"):
                continue
            fields = line.rstrip("\n").split(sep)
            if header is None:
                header = fields
                cols = {name: [] for name in header if name != time_column}
                continue
            t = decimal.Decimal(fields[header.index(time_column)])
            t0 = t if t0 is None else t0
            ts.append(float((t - t0) * unit_s))
            lines.append(lineno)
            for name in cols:
                cols[name].append(float(fields[header.index(name)]) * to_dps)
    return ts, cols, lines


def allan_json(*args, expect=0):
    proc = rt.run("allan", *args, "--json", "-", "-q")
    check(proc.returncode == expect, f"allan {' '.join(args)}: exit {proc.returncode}, expected {expect}\n"
          f"stderr: {proc.stderr[:3000]}")
    return json.loads(proc.stdout)


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.1%} of {truth}")


def split_reads(ts, ys, gap_factor=1.5):
    """Reads taken as they come: tau0 the median step, a step outside [tau0/f, tau0 f] splits."""
    steps = sorted(b - a for a, b in zip(ts, ts[1:]))
    tau0 = steps[len(steps) // 2]
    segs, cur = [], [ys[0]]
    for k in range(1, len(ts)):
        step = ts[k] - ts[k - 1]
        if tau0 / gap_factor <= step <= tau0 * gap_factor:
            cur.append(ys[k])
        else:
            segs.append(cur)
            cur = [ys[k]]
    segs.append(cur)
    return tau0, segs


def closed_form_avar(counts_segs, m, sigma2):
    """E[AVAR(m)] of bin means of independent reads (variance sigma2 / k), pooled over segments;
    and the number of windows."""
    total, terms = 0.0, 0
    for counts in counts_segs:
        inv = [sigma2 / k for k in counts]
        # window i covers bins i .. i+2m-1; a running sum over the 2m bins
        if len(inv) < 2 * m:
            continue
        # n bins are n + 1 phase points: n - 2m + 1 windows, as the plain-Python reference counts them
        run = sum(inv[:2 * m])
        for i in range(len(inv) - 2 * m + 1):
            total += run
            if i + 2 * m < len(inv):
                run += inv[i + 2 * m] - inv[i]
        terms += len(inv) - 2 * m + 1
    return (total / (2 * m * m * terms) if terms else None), terms


def check_curve(what, curve, tau0, value_segs, counts_segs, sigma2):
    """Every point against the plain-Python ADEV of the same series (0.1 %) and, where the estimate
    has 50 or more degrees of freedom, against the closed form (3.5 standard errors)."""
    phases = [cr.phase_of_rate(seg, tau0) for seg in value_segs]
    checked = 0
    for tau, m, adev in zip(curve["tau_s"], curve["m"], curve["adev_dps"]):
        near(tau, m * tau0, 1e-9, f"{what}: tau = m tau0")
        ref, _ = cr.pooled_oadev(phases, tau0, m)
        near(adev, ref, 1e-3, f"{what}: ADEV at tau {tau:.4g} s against the plain-Python ADEV of the file")
        avar, terms = closed_form_avar(counts_segs, m, sigma2)
        edf = 1.5 * terms / m  # white noise, overlapping estimator, many windows (NIST SP 1065 Table 5)
        if avar is not None and edf >= 50:
            near(adev, math.sqrt(avar), 3.5 / math.sqrt(2 * edf), f"{what}: ADEV at tau {tau:.4g} s against "
                 f"the closed form of the model's noise (EDF {edf:.0f})")
            checked += 1
    check(checked >= 8, f"{what}: only {checked} points with enough degrees of freedom")


def arw(doc):
    return doc["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]


def reads_case(what, p, read_opts, allan_opts, sigma2=SIGMA ** 2, segments=1):
    """A recording taken as it comes (no --resample): the curve and N against both references."""
    ts, cols, _ = read_back(p, **read_opts)
    doc = allan_json(p, *allan_opts, "--fit", "arw")
    tau0, segs = split_reads(ts, next(iter(cols.values())))
    check(len(segs) == segments and doc["split"]["segments"] == segments,
          f"{what}: {doc['split']['segments']} segments, the reference {len(segs)}, expected {segments}")
    near(doc["tau0_s"], tau0, 1e-6, f"{what}: tau0 (the median step)")
    for name, ys in cols.items():
        d = doc["columns"][name] if "columns" in doc else doc
        _, segs = split_reads(ts, ys)
        check_curve(f"{what} {name}", d["curve"], tau0, segs, [[1] * len(s) for s in segs], sigma2)
        near(arw(d), math.sqrt(sigma2 * tau0), 0.05, f"{what} {name}: N against sigma sqrt(tau0)")
    return doc


def resampled_case(what, p, read_opts, allan_opts, sigma2=SIGMA ** 2, fit=("--fit", "arw")):
    """An irregular recording: refused without --resample, then binned with the S the remedy gives."""
    proc = rt.run("allan", p, *allan_opts)
    check(proc.returncode == 1 and proc.stdout == "", f"{what}: not refused without --resample: "
          f"exit {proc.returncode}\n{proc.stderr[:2000]}")
    s, _ = cr.remedy_bin(proc.stderr)
    doc = allan_json(p, *allan_opts, "--resample", f"{s:g}", *fit)
    check(doc["tau0_s"] == s, f"{what}: tau0 {doc['tau0_s']} is not S = {s}")
    ts, cols, _ = read_back(p, **read_opts)
    for name, ys in cols.items():
        d = doc["columns"][name] if "columns" in doc else doc
        bins, counts = cr.ref_rate_bins(ts, ys, s)
        value_segs = cr.segments(bins)
        counts_segs = cr.segments([c if c else None for c in counts])
        check(d["split"]["segments"] == len(value_segs), f"{what} {name}: {d['split']} vs {len(value_segs)} segments")
        check_curve(f"{what} {name}", d["curve"], s, value_segs, counts_segs, sigma2)
        nonempty = [c for c in counts if c]
        near(arw(d), math.sqrt(sigma2 * s * sum(1 / c for c in nonempty) / len(nonempty)), 0.05,
             f"{what} {name}: N against sigma sqrt(S mean(1/k)) (the closed form on the bins' counts)")
    return doc, s


# ---------------------------------------------------------------- cases

def case_regular():
    p, _ = make("regular.csv", "--shape", "regular", "--seconds", "300", "--seed", "3")
    reads_case("regular", p, {}, ["--time-column", "t", "--rate-column", "gx"])


def case_jitter_accepted():
    """Steps of 5 ms +- 20 %: all inside the gap window, so allan takes them as they come (tau0 the
    median step) and the curve is right, since the reads are independent whenever they fall."""
    p, _ = make("jitter.csv", "--shape", "jitter", "--jitter", "0.2", "--seconds", "300", "--seed", "4")
    doc = reads_case("jitter", p, {}, ["--time-column", "t", "--rate-column", "gx"])
    s = doc["sampling"]
    check(s["outside_window"] == 0 and 0.0040 <= s["p01_step_s"] < 0.0041 and 0.0059 < s["p99_step_s"] <= 0.0060,
          f"jitter: the sampling block {s}")


def case_jitter_wide_warns():
    """Steps of 5 ms +- 60 %: the accepted ones keep tau right, but steps across the window's edges cut
    the record into thousands of short segments. The curve is computed (it is right where it goes), and
    a warning says that it stops short, with the --resample remedy; the jitter of +- 20 % has none."""
    p, _ = make("wide.csv", "--shape", "jitter", "--jitter", "0.6", "--seconds", "120", "--seed", "6")
    proc = rt.run("allan", p, "--time-column", "t", "--rate-column", "gx", "--fit", "arw")
    check(proc.returncode == 0, f"wide jitter: exit {proc.returncode}\n{proc.stderr[:2000]}")
    warn = [l for l in proc.stderr.splitlines() if "irregular time steps cut the series short" in l]
    check(len(warn) == 1 and "segments" in warn[0], f"wide jitter: no warning\n{proc.stderr[:3000]}")
    check("remedy: bin the data to a uniform grid with '--resample" in proc.stderr,
          f"wide jitter: no --resample remedy\n{proc.stderr[:3000]}")
    p, _ = make("narrow.csv", "--shape", "jitter", "--jitter", "0.2", "--seconds", "120", "--seed", "6")
    proc = rt.run("allan", p, "--time-column", "t", "--rate-column", "gx", "--fit", "arw")
    check(proc.returncode == 0 and "cut the series short" not in proc.stderr,
          f"narrow jitter: exit {proc.returncode}, a warning it should not have\n{proc.stderr[:3000]}")


def case_bursts_resampled():
    """A PC logger (655 s of bursts and pauses) with the remedy's S and the default fit."""
    p, _ = make("bursts.csv", "--shape", "bursts", "--seconds", "655", "--seed", "5")
    ts, _, _ = read_back(p)
    med, over20, over50, longest = cr.step_shares(ts)
    check(abs(med - 0.002) < 2e-4 and 0.16 < over20 < 0.20 and 0.03 < over50 < 0.05 and longest <= 0.5 + 1e-6,
          f"generator: median {med}, >20 ms {over20}, >50 ms {over50}, longest {longest}")
    doc, s = resampled_case("bursts", p, {}, ["--time-column", "t", "--rate-column", "gx"], fit=())
    check(doc["resample"]["empty_bins"] > 0, f"bursts: no empty bin at S = {s}: {doc['resample']}")


def case_drops_split():
    """Three runs of 40 reads lost: four segments, the curve pooled over them still right."""
    p, _ = make("drops.csv", "--shape", "drops", "--drops", "3", "--drop-length", "40", "--seconds", "300",
                "--seed", "6")
    doc = reads_case("drops", p, {}, ["--time-column", "t", "--rate-column", "gx"], segments=4)
    check(doc["split"]["time_gaps"] == 3 and doc["samples_used"] == 60_000 - 120,
          f"drops: {doc['split']}, {doc['samples_used']} samples used")


def case_backstep_names_line():
    p, summary = make("backstep.csv", "--shape", "backstep", "--seconds", "20", "--time-unit", "ms",
                      "--epoch", "1700000000000", "--seed", "7")
    ts, _, lines = read_back(p, time_unit="ms")
    back = [lines[k] for k in range(1, len(ts)) if ts[k] < ts[k - 1]]
    check(len(back) == 1 and f"backstep at line {back[0]}" in summary, f"the file steps back at {back}: {summary}")
    for extra in ([], ["--resample", "0.1"]):
        proc = rt.run("allan", p, "--time-column", "t", "--time-unit", "ms", "--rate-column", "gx", *extra)
        check(proc.returncode == 1 and proc.stdout == "", f"backstep {extra}: exit {proc.returncode}")
        for needle in (f"{p}:{back[0]}: the clock steps backwards", f"from line {back[0] - 1}",
                       "sort the rows by time"):
            check(needle in proc.stderr, f"backstep {extra}: {needle!r} not in {proc.stderr}")


def case_rad_per_s_semicolon():
    opts = {"delimiter": ";", "rate_unit": "rad/s"}
    p, _ = make("rad.csv", "--shape", "regular", "--seconds", "300", "--delimiter", ";", "--rate-unit", "rad/s",
                "--epoch", "1700000000", "--seed", "8")
    with open(p) as f:
        check(next(l for l in f if not l.startswith("#")) == "t;gx\n", "rad.csv: not a semicolon header")
    reads_case("rad/s", p, opts, ["--time-column", "t", "--rate-column", "gx", "--rate-unit", "rad/s"])


def case_lsb_tab_ns_epoch():
    """Counts at 131 LSB per deg/s (the rounding's q^2/12 in the closed form), tab, ns from a Unix epoch."""
    opts = {"delimiter": "tab", "rate_unit": "lsb:131", "time_unit": "ns", "time_column": "stamp"}
    p, _ = make("lsb.tsv", "--shape", "jitter", "--jitter", "0.1", "--seconds", "300", "--delimiter", "tab",
                "--rate-unit", "lsb:131", "--time-unit", "ns", "--epoch", "1700000000123456789",
                "--time-column", "stamp", "--seed", "9")
    with open(p) as f:
        row = [l for l in f if not l.startswith("#")][1].rstrip("\n").split("\t")
    check(row[0].startswith("17000000") and len(row[0]) == 19 and row[1].lstrip("-").isdigit(), f"lsb.tsv: {row}")
    q = 1 / 131
    reads_case("lsb:131", p, opts, ["--time-column", "stamp", "--time-unit", "ns", "--rate-column", "gx",
                                    "--rate-unit", "lsb:131"], sigma2=SIGMA ** 2 + q * q / 12)


def case_space_ms():
    """Blank-separated, ms from a device's boot, in bursts: resampled."""
    opts = {"delimiter": "space", "time_unit": "ms"}
    p, _ = make("space.txt", "--shape", "bursts", "--seconds", "400", "--delimiter", "space", "--time-unit", "ms",
                "--epoch", "86400000", "--seed", "10")
    resampled_case("space/ms", p, opts, ["--time-column", "t", "--time-unit", "ms", "--rate-column", "gx"])


def case_three_columns_bursts():
    """Three rate columns in bursts with --resample: one grid, three curves, each N right."""
    p, _ = make("imu.csv", "--shape", "bursts", "--seconds", "655", "--columns", "gx,gy,gz", "--seed", "12")
    doc, _ = resampled_case("three columns", p, {}, ["--time-column", "t", "--rate-column", "gx,gy,gz"])
    check(doc["rate_columns"] == ["gx", "gy", "gz"] and sorted(doc["columns"]) == ["gx", "gy", "gz"],
          f"columns: {doc.get('rate_columns')}")
    curves = [tuple(doc["columns"][c]["curve"]["adev_dps"]) for c in ("gx", "gy", "gz")]
    check(len(set(curves)) == 3, "three columns gave equal curves: not three axes")


if __name__ == "__main__":
    MAKE = rt.take_path_option("--make-recording", "check_logger_shapes.py")
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="shapes_"))
