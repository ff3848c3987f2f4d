#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan` on recordings of other loggers
(--time-column, --time-unit, --rate-column, --rate-unit; docs/allan.md,
"Recordings of other loggers").

Every file is generated here from a seeded generator of white rate noise of
known density N (deg/s/sqrt(Hz)), in the shapes other loggers write: another
delimiter (semicolon, tab, runs of blanks), a time column in ms, us or ns
(ns counted from a Unix epoch, ~1.7e18, more digits than a double holds),
rates in rad/s or in LSB, several rate columns. The same samples written as
a plain comma file in s and deg/s must give the same terms; the angle random
walk of each column must match the closed form of white rate noise, whose
Allan deviation at tau is N / sqrt(tau), computed here, not by libgyro. Bad
files must fail (exit 1) with a message naming file:line and what was
expected.

Usage: check_recordings.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import sys

import check_figures as cf  # the SVG checks
import reporttest as rt
from reporttest import check

TAU0 = 0.005  # s (200 Hz)
ROWS = 60_000  # 300 s
N_TRUE = 0.01  # deg/s/sqrt(Hz)
LSB_PER_DPS = 131.0


def path(name):
    return os.path.join(rt.TMP, name)


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def white(n, density, seed):
    """White rate noise of `density` deg/s/sqrt(Hz) sampled every TAU0 (deg/s)."""
    r = random.Random(seed)
    sigma = density / math.sqrt(TAU0)
    return [sigma * r.gauss(0.0, 1.0) for _ in range(n)]


def write(name, header, rows, delim=",", comments=("# written by another logger",)):
    """A file of `rows` (lists of field texts) under `header`."""
    p = path(name)
    with open(p, "w") as f:
        for c in comments:
            f.write(c + "\n")
        f.write(delim.join(header) + "\n")
        for row in rows:
            f.write(delim.join(row) + "\n")
    return p


def reference(rates):
    """The plain comma file in s and deg/s of the same samples."""
    return write("reference.csv", ["t", "gx"], ([f"{k * TAU0:.6f}", repr(v)] for k, v in enumerate(rates)))


def allan_json(*args):
    return json.loads(run("allan", *args, "--json", "-", "-q").stdout)


def arw(doc):
    return doc["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]


def same_terms(doc, ref, rel, what):
    for name, value in ref["noise_terms"].items():
        got = doc["noise_terms"][name]
        check(abs(got - value) <= rel * abs(value), f"{what}: {name} = {got}, the deg/s file gives {value}")
    check(len(doc["curve"]["tau_s"]) == len(ref["curve"]["tau_s"]), f"{what}: another number of taus")


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.0%} of {truth}")


def delimited(delim, name):
    rates = white(ROWS, N_TRUE, 11)
    ref = allan_json(reference(rates), "--time-column", "t", "--rate-column", "gx")
    near(arw(ref), N_TRUE, 0.10, "ARW of the reference file")
    sep = {"semicolon": ";", "tab": "\t", "whitespace": "   "}[delim]
    rows = ([f"{k * TAU0:.6f}", repr(v), "21.5"] for k, v in enumerate(rates))
    p = write(name, ["t", "gx", "temp"], rows, sep)
    if delim == "whitespace":  # leading blanks and a ragged alignment, as printf logs have
        with open(p) as f:
            lines = f.read().splitlines()
        with open(p, "w") as f:
            for i, line in enumerate(lines):  # the header row (line 1) has no tab: it would be the delimiter
                f.write(("  " if i % 2 else " ") + line.replace("   ", " \t " if i % 3 == 2 else "  ") + " \n")
    doc = allan_json(p, "--time-column", "t", "--rate-column", "gx")
    same_terms(doc, ref, 0.0, f"{delim} file")
    check(doc["curve"] == ref["curve"], f"{delim} file: another curve than the comma file")


# ---------------------------------------------------------------- cases

def case_semicolon():
    delimited("semicolon", "semicolon.csv")


def case_tab():
    delimited("tab", "tab.tsv")


def case_whitespace():
    delimited("whitespace", "blanks.txt")


def timed(unit):
    """The same samples with the time in `unit`; the terms and tau0 of the s file."""
    rates = white(ROWS, N_TRUE, 12)
    ref = allan_json(reference(rates), "--time-column", "t", "--rate-column", "gx")
    if unit == "ms":
        stamps = [f"{k * 5}" for k in range(ROWS)]  # integer ms
    elif unit == "us":
        stamps = [f"{123_456_789 + k * 5000}.0" for k in range(ROWS)]  # from a device's boot
    else:  # ns from the Unix epoch: 1.7e18, 19 digits, 256 ns apart as doubles
        stamps = [f"{1_700_000_000_123_456_789 + k * 5_000_000}" for k in range(ROWS)]
    p = write(f"time_{unit}.csv", ["stamp", "gx"], ([s, repr(v)] for s, v in zip(stamps, rates)))
    doc = allan_json(p, "--time-column", "stamp", "--time-unit", unit, "--rate-column", "gx")
    s = doc["sampling"]
    # The steps are 5 ms exactly: read as a double, 1.7e18 ns would give
    # steps of 4999936 and 5000192 ns (the 1st and 99th percentiles apart).
    for key in ("median_step_s", "p01_step_s", "p99_step_s"):
        check(abs(s[key] / TAU0 - 1) < 1e-9, f"{unit}: {key} = {s[key]!r}, expected {TAU0} (exact steps)")
    check(abs(doc["tau0_s"] / TAU0 - 1) < 1e-9, f"{unit}: tau0 {doc['tau0_s']}")
    same_terms(doc, ref, 1e-6, f"time in {unit}")
    near(arw(doc), N_TRUE, 0.10, f"ARW (time in {unit})")


def case_time_ms():
    timed("ms")


def case_time_us():
    timed("us")


def case_time_ns_unix_epoch():
    timed("ns")


def lsb_counts(seed):
    """Integer counts of white noise at LSB_PER_DPS, and the same in deg/s."""
    counts = [round(v * LSB_PER_DPS) for v in white(ROWS, N_TRUE, seed)]
    return counts, [c / LSB_PER_DPS for c in counts]


def case_rad_per_s():
    _, dps = lsb_counts(13)
    ref = allan_json(reference(dps), "--time-column", "t", "--rate-column", "gx")
    p = write("rad.csv", ["t", "wz"], ([f"{k * TAU0:.6f}", repr(math.radians(v))] for k, v in enumerate(dps)))
    doc = allan_json(p, "--time-column", "t", "--rate-column", "wz", "--rate-unit", "rad/s")
    same_terms(doc, ref, 1e-9, "rad/s file")
    near(arw(doc), N_TRUE, 0.10, "ARW (rad/s)")
    # Read as deg/s, the same file is 180/pi times smaller: the unit is used.
    raw = allan_json(p, "--time-column", "t", "--rate-column", "wz")
    near(arw(raw) * 180 / math.pi, arw(ref), 1e-6, "rad/s read as deg/s")


def case_lsb_131():
    counts, dps = lsb_counts(14)
    ref = allan_json(reference(dps), "--time-column", "t", "--rate-column", "gx")
    p = write("lsb.csv", ["t", "raw"], ([f"{k * TAU0:.6f}", str(c)] for k, c in enumerate(counts)))
    doc = allan_json(p, "--time-column", "t", "--rate-column", "raw", "--rate-unit", "lsb:131")
    same_terms(doc, ref, 1e-12, "lsb:131 file")
    near(arw(doc), N_TRUE, 0.10, "ARW (lsb:131)")
    bad = run("allan", p, "--rate-column", "raw", "--rate-unit", "lsb:0", expect=2)
    check("lsb:SCALE" in bad.stderr, f"lsb:0 refused without saying what is accepted: {bad.stderr}")


def case_three_columns():
    densities = {"gx": 0.005, "gy": 0.01, "gz": 0.02}
    cols = {name: white(ROWS, n, 20 + i) for i, (name, n) in enumerate(densities.items())}
    rows = ([f"{k * 5}", f"{cols['gx'][k]!r}", "0", f"{cols['gy'][k]!r}", f"{cols['gz'][k]!r}"]
            for k in range(ROWS))
    p = write("imu.csv", ["time_ms", "gx", "ax", "gy", "gz"], rows)
    args = (p, "--time-column", "time_ms", "--time-unit", "ms", "--rate-column", "gx,gy,gz", "--fit", "arw")
    doc = allan_json(*args)
    check(doc["rate_columns"] == ["gx", "gy", "gz"], f"rate_columns: {doc.get('rate_columns')}")
    check(sorted(doc["columns"]) == ["gx", "gy", "gz"], f"columns: {sorted(doc['columns'])}")
    for key in ("files", "input", "tau0_s", "sampling", "taus", "confidence"):
        check(key in doc, f"no shared {key} at the top of the JSON")
    for name, n in densities.items():
        c = doc["columns"][name]
        near(c["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"], n, 0.08, f"{name}: ARW")
        # The curve itself against N / sqrt(tau) where the EDF is large.
        for tau, adev in zip(c["curve"]["tau_s"], c["curve"]["adev_dps"]):
            if tau <= 0.5:
                near(adev, n / math.sqrt(tau), 0.12, f"{name}: ADEV at tau {tau:.4g} s")
        check(c["samples_used"] == ROWS, f"{name}: {c['samples_used']} samples used")
    # The text: a table and a set of terms per column, headed by its name.
    out = run("allan", *args, "-q").stdout
    for name, n in densities.items():
        head = f"Allan deviation (overlapping) of {p}, column {name}\n"
        check(out.count(head) == 1, f"no table headed by column {name}:\n{out[:3000]}")
        block = out[out.index(head):]
        line = next(li for li in block.splitlines() if li.strip().startswith("angle random walk N (white"))
        near(float(line.split()[-2]), n, 0.08, f"{name}: ARW in the text")
    check(out.count("IEEE 952 noise terms fitted") == 3, "not three sets of terms")
    # One figure with a curve per column.
    svg = path("imu.svg")
    run("allan", *args, "--plot", svg, "-q")
    cf.check_svg(svg, ["gx ADEV (68% CI)", "gy ADEV (68% CI)", "gz ADEV (68% CI)", "gx fit", "gz fit"])


def error_case(name, text, args, expect_in):
    p = path(name)
    with open(p, "w") as f:
        f.write(text)
    proc = run("allan", p, *args, expect=1)
    check(proc.stdout == "", f"{name}: a result on stdout: {proc.stdout[:300]}")
    for s in expect_in:
        s = s.replace("FILE", p)
        check(s in proc.stderr, f"{name}: {s!r} not in the message: {proc.stderr}")


def case_missing_column():
    error_case("missing.csv", "# phone app\ntime;gx;gy\n0;1;2\n",
               ["--time-column", "time", "--rate-column", "gx,gz"],
               ["FILE:2:", "no column 'gz'", "its columns: time, gx, gy"])
    error_case("missing_time.csv", "t,gx\n0,1\n", ["--rate-column", "gx"],
               ["FILE:1:", "no column 't_s'", "its columns: t, gx"])


def case_backwards_clock():
    rows = "".join(f"{1000 + 5 * k},{0.01 * (k % 3)}\n" for k in range(40))
    rows += "1150,0.1\n" + "".join(f"{1200 + 5 * k},0\n" for k in range(5))
    error_case("backwards.csv", "# c\ntime_ms,gz\n" + rows, ["--time-column", "time_ms", "--time-unit", "ms",
                                                            "--rate-column", "gz"],
               ["FILE:43: the clock steps backwards", "from line 42", "sort the rows by time"])


def case_non_numeric():
    error_case("bad_number.csv", "t\tgx\tgy\n0\t1\t2\n0.005\t1\tn/a\n",
               ["--time-column", "t", "--rate-column", "gx,gy"],
               ["FILE:3: column gy: expected a rate in deg/s", "'n/a'"])
    error_case("bad_time.csv", "t gx\n0 1\n12:00:01 1\n", ["--time-column", "t", "--rate-column", "gx"],
               ["FILE:3: column t: expected a time in s", "'12:00:01'"])


def case_wrong_field_count():
    error_case("short_row.csv", "t;gx;gy\n0;1;2\n0.005;1\n", ["--time-column", "t", "--rate-column", "gx"],
               ["FILE:3: expected 3 fields (t, gx, gy), got 2"])


def case_options():
    p = write("opts.csv", ["t", "gx"], ([f"{k * TAU0:.6f}", "0"] for k in range(100)))
    for args, says in ((["--time-unit", "min"], "expected s, ms, us or ns"),
                       (["--rate-unit", "dps"], "lsb:SCALE"),
                       (["--rate-column", "gx,,gy"], "empty column name"),
                       (["--rate-column", "gx,gx"], "given twice"),
                       (["--time-column", "gx", "--rate-column", "gx"], "is the time column")):
        proc = run("allan", p, *args, expect=2)
        check(says in proc.stderr, f"{args}: {says!r} not in {proc.stderr}")
    # A file of neither of our formats, without the options: say what to type.
    proc = run("allan", p, expect=1)
    check("--time-column" in proc.stderr and "--rate-column" in proc.stderr,
          f"a foreign file without the options does not say what to type: {proc.stderr}")
    h = " ".join(run("allan", "--help").stdout.split())
    for s in ("--time-column NAME", "--time-unit s|ms|us|ns", "--rate-column NAME[,NAME...]",
              "--rate-unit deg/s|rad/s|lsb:SCALE", "LSB per deg/s", "semicolon", '"columns"'):
        check(s in h, f"allan --help does not explain {s!r}")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="recordings_"))
