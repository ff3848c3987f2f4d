#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan` on an IMU stream's
accelerometer columns (docs/allan.md, "IMU streams" and "Kalibr's imu.yaml").

Cases:
  accel_terms   a file written here (seeded white noise of a known density
                per accel axis, in g): each axis's velocity random walk
                against the density, every user unit against a conversion
                by hand (g0 = 9.80665 m/s^2), the accel mean over the axes,
                the gyro mean over the gyro axes only, the text.
  figures       --plot: the gyro figure and FILE-accel.svg, a curve per axis.
  kalibr        --kalibr: every value of the imu.yaml, parsed back, equal to
                the JSON's terms of the worst axis (or the mean) converted
                by hand; an unresolved random walk is the curve's upper
                bound, said in a comment; --kalibr-rostopic, update_rate.
  random_walk   a 2 h record of libgyro's sensor model (make_recording
                --imu-stream, 50 Hz): each accel axis's noise density and
                bias random walk within 10 % of the model's settings, and
                the imu.yaml's accelerometer_random_walk from them.
  errors        --kalibr without accelerometer columns, bad --kalibr-axes
                and --kalibr-rostopic; --help.

Usage: check_imu_accel.py --exe PATH/gyro-report --make-recording PATH CASE
"""
import json
import math
import os
import random
import subprocess
import sys

import check_figures as cf
import reporttest as rt
from reporttest import check

MAKE = None  # make_recording (--make-recording)
G0 = 9.80665  # standard gravity, m/s^2
DEG = math.pi / 180.0
TAU0 = 0.005  # s
ROWS = 60_000  # 300 s
GYRO = {"gx_dps": 0.005, "gy_dps": 0.01, "gz_dps": 0.02}  # deg/s/sqrt(Hz)
ACCEL = {"ax_g": 1e-4, "ay_g": 2e-4, "az_g": 4e-4}  # g/sqrt(Hz)


def path(name):
    return os.path.join(rt.TMP, name)


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def write_imu(name, columns=(*GYRO, *ACCEL, "temp_c")):
    """An IMU stream as ImuLogWriter writes it: white noise of the densities above."""
    gen = {c: random.Random(71 + i) for i, c in enumerate(columns)}
    p = path(name)
    with open(p, "w") as f:
        f.write("# gyro-drift imu stream v1\n")
        f.write(f"# interval_us: {int(TAU0 * 1e6)}\n")
        f.write("# channels: " + ",".join(c.split("_")[0] for c in columns) + "\n")
        f.write("# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\n")
        f.write(",".join(["seq", "t_s", *columns]) + "\n")
        for k in range(ROWS):
            fields = [str(k), f"{k * TAU0:.6f}"]
            for c in columns:
                d = {**GYRO, **ACCEL}.get(c)
                if d is None:
                    v = 25.0
                else:
                    v = (1.0 if c == "az_g" else 0.0) + d / math.sqrt(TAU0) * gen[c].gauss(0.0, 1.0)
                fields.append(f"{v:.6f}")
            f.write(",".join(fields) + "\n")
    return p


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.0%} of {truth}")


def same(value, want, what, rel=1e-12):
    check(abs(value - want) <= rel * max(abs(want), 1e-300), f"{what}: {value}, expected {want}")


def allan_json(*args):
    return json.loads(run("allan", *args, "--json", "-", "-q").stdout)


def read_yaml(p):
    """The imu.yaml's keys: parsed here (key: value, '#' comments), and by
    PyYAML too when it is installed; both must agree."""
    with open(p) as f:
        text = f.read()
    mine = {}
    for line in text.splitlines():
        body = line.split("#", 1)[0].strip()
        if not body:
            continue
        check(": " in body, f"{p}: a line that is not 'key: value': {line!r}")
        key, value = (s.strip() for s in body.split(": ", 1))
        check(key not in mine, f"{p}: {key} twice")
        try:
            mine[key] = float(value)
        except ValueError:
            mine[key] = value
    try:
        import yaml  # noqa: PLC0415 (optional)
    except ImportError:
        return mine, text
    theirs = yaml.safe_load(text)
    check(theirs == mine, f"{p}: PyYAML reads {theirs}, this script {mine}")
    return mine, text


def term_bound(curve, unit, term):
    """The upper bound of an unresolved term from the JSON curve: min over
    tau of ci_high * sqrt(tau) (density) or ci_high * sqrt(3 / tau) (walk)."""
    out = math.inf
    for tau, adev, high in zip(curve["tau_s"], curve[f"adev_{unit}"], curve[f"ci_high_{unit}"]):
        h = high if high > 0 else adev
        out = min(out, h * (math.sqrt(tau) if term == "density" else math.sqrt(3.0 / tau)))
    return out


def axis_values(doc, axes, unit, n_key, k_key):
    """Each axis's (density, walk, walk is a bound) in its fitted unit."""
    out = {}
    for a in axes:
        c = doc["columns"][a]
        n = c["noise_terms"][n_key]
        check(c["fit"]["resolved"]["angle_random_walk"], f"{a}: the density is not resolved")
        if c["fit"]["resolved"]["rate_random_walk"]:
            out[a] = (n, c["noise_terms"][k_key], False)
        else:
            check(c["noise_terms"][k_key] == 0, f"{a}: an unresolved walk is not 0 in the JSON")
            out[a] = (n, term_bound(c["curve"], unit, "walk"), True)
    return out


# ---------------------------------------------------------------- cases

def case_accel_terms():
    p = write_imu("imu.csv")
    doc = allan_json(p, "--fit", "arw")
    check(doc["accel_columns"] == list(ACCEL), f"accel_columns {doc.get('accel_columns')}")
    for a, n in ACCEL.items():
        c = doc["columns"][a]
        t = c["noise_terms"]
        got = t["velocity_random_walk_g_per_sqrt_hz"]
        near(got, n, 0.08, f"{a}: velocity random walk (g/sqrt(Hz))")
        # The conversions, by hand.
        same(t["velocity_random_walk_ug_per_sqrt_hz"], got * 1e6, f"{a}: ug/sqrt(Hz)")
        same(t["velocity_random_walk_m_per_s_per_sqrt_h"], got * G0 * 60.0, f"{a}: m/s/sqrt(h)")
        same(t["accelerometer_noise_density"], got * G0, f"{a}: accelerometer_noise_density")
        same(t["bias_instability_ug"], t["bias_instability_g"] * 1e6, f"{a}: ug")
        same(t["accel_random_walk_m_per_s3_per_sqrt_hz"], t["accel_random_walk_g_per_sqrt_s"] * G0,
             f"{a}: m/s^3/sqrt(Hz)")
        check("angle_random_walk_dps_per_sqrt_hz" not in t, f"{a}: gyro names on an accel column")
        check("adev_g" in c["curve"] and "adev_dps" not in c["curve"], f"{a}: the curve is not in g")
        for tau, adev in zip(c["curve"]["tau_s"], c["curve"]["adev_g"]):
            if tau <= 0.5:
                near(adev, n / math.sqrt(tau), 0.12, f"{a}: ADEV at tau {tau:.4g} s")
        check(c["fit"]["standard_error_units"]["angle_random_walk"] == "g/sqrt(Hz)",
              f"{a}: standard error unit {c['fit']['standard_error_units']}")
        units = {v["name"]: v["unit"] for v in c["noise_terms_labelled"]}
        check(units["velocity_random_walk_ug_per_sqrt_hz"] == "ug/sqrt(Hz)"
              and units["bias_instability_ug"] == "ug"
              and units["accelerometer_random_walk"] == "m/s^3/sqrt(Hz)", f"{a}: units {units}")
    # The means: accel over the accel axes, gyro over the gyro axes only.
    mean = doc["accel_mean_over_axes"]
    keys = list(doc["columns"]["ax_g"]["noise_terms"])
    check(list(mean) == keys, f"accel_mean_over_axes keys {list(mean)}")
    for k in keys:
        same(mean[k], sum(doc["columns"][a]["noise_terms"][k] for a in ACCEL) / 3, f"accel mean {k}")
    gmean = doc["mean_over_axes"]
    for k in doc["columns"]["gx_dps"]["noise_terms"]:
        same(gmean[k], sum(doc["columns"][a]["noise_terms"][k] for a in GYRO) / 3, f"gyro mean {k}")
    # The text.
    out = run("allan", p, "--fit", "arw").stdout
    for a, n in ACCEL.items():
        head = f"Allan deviation (overlapping) of {p}, column {a}\n"
        check(out.count(head) == 1, f"no table of {a}")
        block = out[out.index(head):]
        check(f"input: IMU stream, column {a} (g; time column t_s in s)" in block, f"{a}: input line")
        check("adev_g" in block.splitlines()[3], f"{a}: the table's head: {block.splitlines()[3]!r}")
        line = next(li for li in block.splitlines() if "velocity random walk N" in li and "ug/sqrt(Hz)" in li)
        got = float(line.split()[-2])
        same(got, doc["columns"][a]["noise_terms"]["velocity_random_walk_ug_per_sqrt_hz"], f"{a}: text ug",
             rel=1e-5)
        for words in ("m/s/sqrt(h)", "bias instability B", "acceleration random walk K", "m/s^3/sqrt(Hz)"):
            check(words in block, f"{a}: no {words!r} in its block")
        # Its standard errors in the column's own units, as the JSON's.
        se = next(li for li in block.splitlines() if li.startswith("fit: standard errors:"))
        check("N +- " in se and " g/sqrt(Hz)" in se and "deg" not in se, f"{a}: standard errors {se!r}")
    check("IEEE 952 accelerometer noise terms, mean over the axes (ax_g, ay_g, az_g):" in out, "no accel mean")
    check("IEEE 952 noise terms, mean over the axes (gx_dps, gy_dps, gz_dps):" in out, "no gyro mean")


def case_figures():
    p = write_imu("imu.csv")
    svg = path("allan.svg")
    proc = run("allan", p, "--fit", "arw", "--plot", svg)
    accel_svg = path("allan-accel.svg")
    check(f"wrote the figure {svg}" in proc.stderr and f"wrote the figure {accel_svg}" in proc.stderr,
          f"the figures are not named on stderr: {proc.stderr[-600:]}")
    cf.check_svg(svg, [f"{a} ADEV (68% CI)" for a in GYRO])
    title = cf.check_svg(accel_svg, [f"{a} ADEV (68% CI)" for a in ACCEL] + [f"{a} fit" for a in ACCEL])
    check("Accelerometer" in title, f"the accelerometer figure's title: {title!r}")
    with open(accel_svg) as f:
        body = f.read()
    check("(g)" in body and "gx_dps" not in body, "the accelerometer figure: a y axis in g, no gyro curve")
    # Accelerometer columns alone: their figure is FILE itself.
    only = path("only.svg")
    run("allan", p, "--rate-column", "ax_g,ay_g", "--fit", "arw", "--plot", only, "-q")
    cf.check_svg(only, ["ax_g ADEV (68% CI)", "ay_g ADEV (68% CI)"])
    check(not os.path.exists(path("only-accel.svg")), "a second figure without gyro columns")


def check_kalibr(doc, values, text, how, topic):
    gyro = axis_values(doc, GYRO, "dps", "angle_random_walk_dps_per_sqrt_hz", "rate_random_walk_dps_per_sqrt_s")
    accel = axis_values(doc, ACCEL, "g", "velocity_random_walk_g_per_sqrt_hz", "accel_random_walk_g_per_sqrt_s")
    pick = max if how == "worst" else (lambda xs: sum(xs) / len(xs))
    for key, axes, i, factor in (("gyroscope_noise_density", gyro, 0, DEG), ("gyroscope_random_walk", gyro, 1, DEG),
                                 ("accelerometer_noise_density", accel, 0, G0),
                                 ("accelerometer_random_walk", accel, 1, G0)):
        want = pick([v[i] for v in axes.values()]) * factor
        check(key in values, f"no {key} in the imu.yaml")
        same(values[key], want, f"imu.yaml {key} ({how})", rel=1e-9)
        check(values[key] > 0, f"{key} is {values[key]}: never a silent 0")
    # The densities equal the JSON's own Kalibr names (worst: the largest).
    if how == "worst":
        same(values["gyroscope_noise_density"],
             max(doc["columns"][a]["noise_terms"]["gyroscope_noise_density"] for a in GYRO), "JSON gyro", 1e-9)
        same(values["accelerometer_noise_density"],
             max(doc["columns"][a]["noise_terms"]["accelerometer_noise_density"] for a in ACCEL), "JSON accel",
             1e-9)
    same(values["update_rate"], 1.0 / TAU0, "update_rate", 1e-9)
    check(values["rostopic"] == topic, f"rostopic {values['rostopic']!r}, expected {topic}")
    check(set(values) == {"accelerometer_noise_density", "accelerometer_random_walk", "gyroscope_noise_density",
                          "gyroscope_random_walk", "update_rate", "rostopic"}, f"keys {sorted(values)}")
    check(("the worst axis" if how == "worst" else "the mean over the axes") in text, f"no {how} comment")
    check("NOT inflated" in text and "5 to 10" in text, "the inflation users apply is not documented")
    # A bound is said, per value.
    for key, axes, i in (("gyroscope_random_walk", gyro, 1), ("accelerometer_random_walk", accel, 1)):
        bounded = [a for a, v in axes.items() if v[2]]
        line = next(li for li in text.splitlines() if li.startswith(f"#   {key}: "))
        if bounded:
            said = line.split("not resolved by the fit on ", 1)[-1].split(",")
            check([w.strip().split()[0] for w in said][:len(bounded)] == bounded,
                  f"{key}: the bounds on {bounded} are not said: {line!r}")
        else:
            check("not resolved" not in line, f"{key}: a bound said where none is: {line!r}")


def case_kalibr():
    p = write_imu("imu.csv")
    y = path("imu.yaml")
    j = path("allan.json")
    proc = run("allan", p, "--json", j, "--kalibr", y)
    check(f"wrote Kalibr's {y}" in proc.stderr, f"no note of the imu.yaml: {proc.stderr[-400:]}")
    with open(j) as f:
        doc = json.load(f)
    values, text = read_yaml(y)
    check_kalibr(doc, values, text, "worst", "/imu0")
    # White noise only, 300 s: some random walk is usually not resolved.
    resolved = [doc["columns"][a]["fit"]["resolved"]["rate_random_walk"] for a in (*GYRO, *ACCEL)]
    if not all(resolved):
        check("UPPER BOUND" in text or "upper bound" in text, "an unresolved walk without a comment")
    y2 = path("mean.yaml")
    run("allan", p, "--kalibr", y2, "--kalibr-axes", "mean", "--kalibr-rostopic", "/cam0/imu", "-q")
    values, text = read_yaml(y2)
    check_kalibr(doc, values, text, "mean", "/cam0/imu")


def case_random_walk():
    p = path("model.csv")
    n, k = 4e-4, 1e-4  # g/sqrt(Hz), g/sqrt(s)
    proc = subprocess.run([MAKE, "--out", p, "--imu-stream", "--rate", "50", "--seconds", "7200", "--dlpf", "6",
                           "--accel-noise-density", str(n), "--accel-random-walk", str(k), "--seed", "4"],
                          capture_output=True, text=True, timeout=240)
    check(proc.returncode == 0, f"make_recording: {proc.stderr}")
    y = path("imu.yaml")
    # The model has white noise and a random walk: fit those two, above the
    # 5 Hz DLPF's time.
    doc = allan_json(p, "--fit", "arw,rrw", "--fit-tau-min", "1", "--kalibr", y)
    for a in ACCEL:
        t = doc["columns"][a]["noise_terms"]
        near(t["velocity_random_walk_g_per_sqrt_hz"], n, 0.10, f"{a}: noise density")
        near(t["accel_random_walk_g_per_sqrt_s"], k, 0.10, f"{a}: bias random walk")
    values, _ = read_yaml(y)
    want = max(doc["columns"][a]["noise_terms"]["accel_random_walk_g_per_sqrt_s"] for a in ACCEL) * G0
    same(values["accelerometer_random_walk"], want, "imu.yaml accelerometer_random_walk", 1e-9)
    near(values["accelerometer_random_walk"], k * G0, 0.10, "imu.yaml accelerometer_random_walk vs the model")
    near(values["accelerometer_noise_density"], n * G0, 0.10, "imu.yaml accelerometer_noise_density vs the model")
    same(values["update_rate"], 50.0, "update_rate")


def case_errors():
    gyro_only = write_imu("gyro.csv", columns=tuple(GYRO))
    y, j = path("x.yaml"), path("x.json")
    proc = run("allan", gyro_only, "--kalibr", y, "--json", j, expect=1)
    check("--kalibr" in proc.stderr and "accelerometer" in proc.stderr and "--channels gx,gy,gz,ax,ay,az" in
          proc.stderr, f"the refusal does not say what to do: {proc.stderr}")
    check(not os.path.exists(y) and not os.path.exists(j), "a refused --kalibr wrote files")
    p = write_imu("imu.csv")
    proc = run("allan", p, "--kalibr", y, "--kalibr-axes", "best", expect=2)
    check("--kalibr-axes" in proc.stderr, f"bad --kalibr-axes: {proc.stderr}")
    proc = run("allan", p, "--kalibr", y, "--kalibr-rostopic", "imu 0", expect=2)
    check("rostopic" in proc.stderr and not os.path.exists(y), f"bad --kalibr-rostopic: {proc.stderr}")
    h = " ".join(run("allan", "--help").stdout.split())
    for s in ("--kalibr FILE.yaml", "--kalibr-rostopic", "--kalibr-axes", "worst|mean", "not inflated",
              "m/s/sqrt(h)", "ug/sqrt(Hz)", "FILE-accel.EXT"):
        check(s in h, f"allan --help does not explain {s!r}")


if __name__ == "__main__":
    MAKE = rt.take_path_option("--make-recording", "check_imu_accel.py")
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="imu_accel_"))
