#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan` on an IMU stream file (what
`gyro-capture stream --channels gx,gy,gz,ax,ay,az,temp` writes; docs/allan.md,
"IMU streams"; docs/formats.md, "The IMU stream").

Every file is written here: seeded white rate noise of a known density N
(deg/s/sqrt(Hz)) per gyro axis, accelerometer columns (analysed beside the
gyro's, their terms checked in check_imu_accel.py), a
temp_c ramp and a few lost slots (nan rows). With no column options allan
must take every gyro column: a table, terms and curve per axis, each axis's
angle random walk and curve against the closed form of white rate noise
N / sqrt(tau) computed here (not by libgyro), each term's mean over the axes
(text and JSON "mean_over_axes") equal to the mean of the axes' terms, and
the die temperature over the record (first, last, min, max, mean, samples,
lost) equal to what this script computes from the rows it wrote.

Usage: check_imu_allan.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import sys

import check_figures as cf  # the SVG checks
import reporttest as rt
from reporttest import check

TAU0 = 0.005  # s (interval_us 5000)
ROWS = 60_000  # 300 s
DENSITIES = {"gx_dps": 0.005, "gy_dps": 0.01, "gz_dps": 0.02}  # deg/s/sqrt(Hz)
LOST = (1_000, 20_000, 45_001)  # rows written as nan (lost slots)
ALL = ("gx_dps", "gy_dps", "gz_dps", "ax_g", "ay_g", "az_g", "temp_c")


def path(name):
    return os.path.join(rt.TMP, name)


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def temp_at(k):
    """The die temperature of row k: a warm-up ramp, 25 C to about 28 C."""
    return 25.0 + 3.0 * k / ROWS


def write_imu(name, columns=ALL, magic="# gyro-drift imu stream v1", rows=ROWS):
    """An IMU stream file as ImuLogWriter writes it (6 decimals, nan rows)."""
    gen = {c: random.Random(31 + i) for i, c in enumerate(ALL)}
    p = path(name)
    with open(p, "w") as f:
        f.write(magic + "\n")
        f.write(f"# interval_us: {int(TAU0 * 1e6)}\n")
        f.write("# channels: " + ",".join(c.split("_")[0] for c in columns) + "\n")
        f.write("# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\n")
        f.write("# temp_lsb_per_c: 340\n# temp_offset_c: 36.53\n")
        f.write(",".join(["seq", "t_s", *columns]) + "\n")
        for k in range(rows):
            fields = [str(k), f"{k * TAU0:.6f}"]
            for c in columns:
                if c in DENSITIES:
                    v = DENSITIES[c] / math.sqrt(TAU0) * gen[c].gauss(0.0, 1.0)
                elif c == "temp_c":
                    v = temp_at(k)
                else:  # an accelerometer axis: 1 g on z, a little noise
                    v = (1.0 if c == "az_g" else 0.0) + 0.001 * gen[c].gauss(0.0, 1.0)
                fields.append("nan" if k in LOST else f"{v:.6f}")
            f.write(",".join(fields) + "\n")
    return p


def expected_temperature(rows=ROWS):
    """What the file's temp_c column holds, as written (6 decimals), lost rows skipped."""
    vals = [float(f"{temp_at(k):.6f}") for k in range(rows) if k not in LOST]
    return {"first_c": vals[0], "last_c": vals[-1], "min_c": min(vals), "max_c": max(vals),
            "mean_c": sum(vals) / len(vals), "samples": len(vals), "lost": rows - len(vals)}


def allan_json(*args):
    return json.loads(run("allan", *args, "--json", "-", "-q").stdout)


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.0%} of {truth}")


def check_temperature(t, what):
    check(t is not None, f"{what}: no temperature in the JSON")
    want = expected_temperature()
    check(t["column"] == "temp_c", f"{what}: temperature column {t['column']}")
    for key in ("samples", "lost"):
        check(t[key] == want[key], f"{what}: temperature {key} = {t[key]}, expected {want[key]}")
    for key in ("first_c", "last_c", "min_c", "max_c", "mean_c"):
        check(abs(t[key] - want[key]) <= 1e-9, f"{what}: temperature {key} = {t[key]}, expected {want[key]}")


def check_axis(c, name, n):
    near(c["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"], n, 0.08, f"{name}: ARW")
    for tau, adev in zip(c["curve"]["tau_s"], c["curve"]["adev_dps"]):
        if tau <= 0.5:  # where the EDF is large
            near(adev, n / math.sqrt(tau), 0.12, f"{name}: ADEV at tau {tau:.4g} s")
    check(c["samples_used"] == ROWS - len(LOST), f"{name}: {c['samples_used']} samples used")
    check(c["split"]["non_finite"] == len(LOST), f"{name}: {c['split']['non_finite']} NaN, expected {len(LOST)}")


# ---------------------------------------------------------------- cases

def case_three_axes():
    p = write_imu("imu.csv")
    doc = allan_json(p, "--fit", "arw")
    axes = list(DENSITIES)
    accel = ["ax_g", "ay_g", "az_g"]
    check(doc.get("rate_columns") == axes + accel, f"rate_columns: {doc.get('rate_columns')}")
    check(list(doc["columns"]) == axes + accel, f"columns: {list(doc['columns'])}")
    check(doc.get("accel_columns") == accel, f"accel_columns: {doc.get('accel_columns')}")
    # tau0 is the stream's '# interval_us', exact (the 6-decimal timestamps'
    # median step is 1e-16 off).
    check(doc["tau0_s"] == TAU0, f"tau0 {doc['tau0_s']!r}, not the stated interval {TAU0}")
    for name, n in DENSITIES.items():
        check_axis(doc["columns"][name], name, n)
    # The mean over the axes: every key of noise_terms, the mean of the three.
    mean = doc.get("mean_over_axes")
    check(isinstance(mean, dict), f"no mean_over_axes object: {mean!r}")
    keys = list(doc["columns"]["gx_dps"]["noise_terms"])
    check(list(mean) == keys, f"mean_over_axes keys {list(mean)}, expected the noise_terms keys {keys}")
    for key in keys:
        want = sum(doc["columns"][a]["noise_terms"][key] for a in axes) / len(axes)
        check(abs(mean[key] - want) <= 1e-12 * max(1.0, abs(want)), f"mean {key} = {mean[key]}, expected {want}")
    near(mean["angle_random_walk_dps_per_sqrt_hz"], sum(DENSITIES.values()) / 3, 0.08, "mean ARW")
    check_temperature(doc.get("temperature"), "three axes")

    # The text: a table per axis, then the mean lines, then the temperature.
    proc = run("allan", p, "--fit", "arw")
    out = proc.stdout
    check("not analysed" not in proc.stderr, f"a note that something is not analysed: {proc.stderr[-1500:]}")
    arws = []
    for name, n in DENSITIES.items():
        head = f"Allan deviation (overlapping) of {p}, column {name}\n"
        check(out.count(head) == 1, f"no table headed by column {name}:\n{out[:3000]}")
        block = out[out.index(head):]
        check(f"input: IMU stream, column {name} (deg/s; time column t_s in s)" in block,
              f"{name}: the input line does not say IMU stream:\n{block[:400]}")
        line = next(li for li in block.splitlines() if li.strip().startswith("angle random walk N (white"))
        arws.append(float(line.split()[-2]))
        near(arws[-1], n, 0.08, f"{name}: ARW in the text")
    check(out.count("IEEE 952 noise terms fitted") == 6, "not six sets of terms (three gyro, three accel axes)")
    mean_head = "IEEE 952 noise terms, mean over the axes (gx_dps, gy_dps, gz_dps):\n"
    check(out.count(mean_head) == 1, f"no mean block:\n{out[-3000:]}")
    tail = out[out.index(mean_head):]
    check(out.index(mean_head) > out.rindex("IEEE 952 noise terms fitted"), "the mean is not after the tables")
    line = next(li for li in tail.splitlines() if li.strip().startswith("angle random walk N (white"))
    got = float(line.split()[-2])
    check(abs(got - sum(arws) / 3) <= 1e-5 * got, f"mean ARW line {got}, the mean of the axes' lines {sum(arws) / 3}")
    # describe()'s lines, each once in the mean block.
    per_axis = out[:out.index(mean_head)]
    first = per_axis[per_axis.index("IEEE 952 noise terms fitted"):].splitlines()[1:]
    labels = [li[:60].strip() for li in first if li.startswith("  ") and not li.startswith("  (")]
    labels = labels[:labels.index("in the units users quote:") + 1] if "in the units users quote:" in labels else labels
    for label in labels:
        check(label in tail, f"the mean block has no line {label!r}")
    t = expected_temperature()
    want = (f"die temperature (temp_c) over the record: first {t['first_c']:.4f} C, last {t['last_c']:.4f} C, "
            f"min {t['min_c']:.4f} C, max {t['max_c']:.4f} C, mean {t['mean_c']:.4f} C "
            f"({t['samples']} samples, {t['lost']} lost skipped)")
    check(want in tail, f"no temperature line {want!r}:\n{tail[-800:]}")

    # The gyro figure, a curve per gyro axis (the accelerometer's: check_imu_accel.py).
    svg = path("imu.svg")
    run("allan", p, "--fit", "arw", "--plot", svg, "-q")
    cf.check_svg(svg, [f"{a} ADEV (68% CI)" for a in axes] + [f"{a} fit" for a in axes])
    with open(svg) as f:
        check("ax_g" not in f.read(), "an accelerometer curve in the gyro figure")


def case_rate_column_picks():
    p = write_imu("imu.csv")
    one = allan_json(p, "--rate-column", "gy_dps", "--fit", "arw")
    check("columns" not in one and "mean_over_axes" not in one, "one column: not the one-curve layout")
    near(one["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"], DENSITIES["gy_dps"], 0.08, "gy_dps alone: ARW")
    check_temperature(one.get("temperature"), "--rate-column gy_dps")
    two = allan_json(p, "--rate-column", "gz_dps,gx_dps", "--fit", "arw")
    check(two["rate_columns"] == ["gz_dps", "gx_dps"], f"rate_columns {two['rate_columns']}")
    key = "angle_random_walk_dps_per_sqrt_hz"
    want = (two["columns"]["gz_dps"]["noise_terms"][key] + two["columns"]["gx_dps"]["noise_terms"][key]) / 2
    check(abs(two["mean_over_axes"][key] - want) <= 1e-12, f"two axes: mean {two['mean_over_axes'][key]} != {want}")
    # The same axis alone or among the three: the same terms.
    three = allan_json(p, "--fit", "arw")
    check(three["columns"]["gy_dps"]["noise_terms"] == one["noise_terms"], "gy_dps: other terms among three")


def case_no_temperature():
    p = write_imu("gyro_only.csv", columns=("gx_dps", "gy_dps", "gz_dps"))
    doc = allan_json(p, "--fit", "arw")
    check("temperature" in doc and doc["temperature"] is None, f"temperature {doc.get('temperature')!r}, expected null")
    check(len(doc["columns"]) == 3, "not three axes")
    out = run("allan", p, "--fit", "arw").stdout
    check("die temperature" not in out, "a temperature line without a temp_c column")
    # A rate stream of ours keeps its layout: no temperature, no mean.
    rate = path("rate.csv")
    r = random.Random(5)
    with open(rate, "w") as f:
        f.write("# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n")
        for k in range(ROWS):
            f.write(f"{k},{k * TAU0:.6f},{0.01 / math.sqrt(TAU0) * r.gauss(0, 1):.6f},0\n")
    doc = allan_json(rate, "--fit", "arw")
    for key in ("temperature", "mean_over_axes", "columns"):
        check(key not in doc, f"a rate stream's JSON has {key}")


def case_errors():
    def fails(p, says, *args):
        proc = run("allan", p, *args, expect=1)
        check(proc.stdout == "", f"a result on stdout: {proc.stdout[:300]}")
        for s in says:
            check(s.replace("FILE", p) in proc.stderr, f"{s!r} not in the message: {proc.stderr}")
    v2 = write_imu("v2.csv", magic="# gyro-drift imu stream v2", rows=10)
    fails(v2, ["FILE:1: unsupported imu stream version '# gyro-drift imu stream v2'",
               "this reader reads '# gyro-drift imu stream v1'"])
    accel = write_imu("accel_only.csv", columns=("ax_g", "ay_g", "az_g", "temp_c"), rows=100)
    fails(accel, ["FILE: an IMU stream without a gyro column", "its columns: seq, t_s, ax_g, ay_g, az_g, temp_c",
                  "--channels gx,gy,gz"])
    bad = write_imu("bad_interval.csv", rows=100)
    with open(bad) as f:
        text = f.read().replace(f"# interval_us: {int(TAU0 * 1e6)}", "# interval_us: fast")
    with open(bad, "w") as f:
        f.write(text)
    fails(bad, ["FILE: interval_us 'fast' is not a positive integer of microseconds"])
    imu = write_imu("imu_short.csv", rows=100)
    rate = path("rate_short.csv")
    with open(rate, "w") as f:
        f.write("# gyro-drift rate stream v1\nseq,t_s,rate_dps\n0,0,0\n1,0.005,0\n")
    proc = run("allan", imu, rate, expect=1)
    want = f"{rate} is a rate stream but {imu} is an IMU stream: give files of one kind"
    check(want in proc.stderr, f"{want!r} not in {proc.stderr}")
    h = " ".join(run("allan", "--help").stdout.split())
    for s in ("an IMU stream", "# gyro-drift imu stream v1", "mean over the", "die temperature"):
        check(s in h, f"allan --help does not explain {s!r}")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="imu_allan_"))
