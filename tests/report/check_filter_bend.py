#!/usr/bin/python3
"""gyro-report allan on fast streams of a filtered sensor (docs/allan.md,
"The sensor's filter").

The recordings come from tests/report/make_recording.cpp: libgyro's sensor
model with its defaults (white 0.005 deg/s/sqrt(Hz), a Gauss-Markov bias of
sd 0.004 deg/s over 30 s, a rate random walk) behind the DLPF, read every
1 ms for 120 s. At DLPF_CFG 2 (98 Hz) the curve is flat below ~10 ms.

Cases:
  no_filter_info   another logger's file (no '# dlpf_' line): one warning
                   line naming the remedies (--fit-tau-min, --bandwidth-hz),
                   the terms marked unreliable in the text and the JSON
                   ("reliable": false, a reason); the noise column follows
                   those terms.
  bandwidth_option the same file with --bandwidth-hz 98: the fit takes every
                   tau, the white term with the filter's shape below
                   9.47/98 s, and says so; the angle random
                   walk within 5 % of the model's white level (0.005 times
                   the point-sampling factor sqrt(x coth x), x = 2 B tau0),
                   the bias instability not the filtered floor (within a
                   factor of 2 of the model's 0.004, or not resolved); no
                   warning. The
                   noise column (the EDF's assumption) is the fitted term
                   dominating each tau: white_rate below the bend, where the
                   curve is flat and its slope said flicker_rate, with white
                   rate's EDF; the text says where the column comes from.
  stream_header    the same samples as a rate stream whose header states
                   '# dlpf_cfg: 2' and '# dlpf_bandwidth_hz: 98' (what
                   gyro-capture stream writes): the same as --bandwidth-hz,
                   with default options; a header with only dlpf_cfg too.
  slow_filters     streams stating DLPF_CFG 3..6 (42 .. 5 Hz), 120 s at 1 ms,
                   two seeds each: the angle random walk within 5 %, the
                   bias instability within a factor of 2 of the model's or
                   not resolved; with
                   --resample (averaged bins, another shape below the
                   bend) the taus below it are left out.
  gauss_markov_bias half an hour behind DLPF_CFG 4 at 5 ms: the default fit
                   finds the model's Gauss-Markov bias (sd within 30 %, T
                   15-60 s), no flicker floor and no inflated K beside it,
                   in the JSON and the text; the IEEE terms alone
                   (--fit q,arw,bi,rrw,ramp) give a B under 0.7 times the
                   sd and a reduced chi^2 5 times the default's.
  imu_means        an IMU stream (gyro and accelerometer axes) at 1 ms behind
                   98 Hz: without filter information every axis's terms and
                   both means over the axes are marked (text: an
                   UNRELIABLE line naming the axes, "(unreliable)" labels;
                   JSON: "..._unreliable_on" lists), the accel axes' terms
                   too; with the header's filter lines none is.
  unfiltered_quiet a DLPF_CFG 7 recording read every 5 ms (independent
                   reads): reliable, no warning, all taus fitted.
  errors           a bad '# dlpf_bandwidth_hz' line fails at file:line
                   (exit 1); --bandwidth-hz 0 is a usage error (exit 2).
"""
import json
import math
import os
import subprocess
import sys

import reporttest as rt
from reporttest import check

MAKE = None  # make_recording (--make-recording)
N = 0.005  # the model's white rate noise, deg/s/sqrt(Hz)
B_MODEL = 0.004  # the model's bias instability, deg/s
COLUMNS = ["--time-column", "t", "--rate-column", "gz"]


def path(name):
    return os.path.join(rt.TMP, name)


def make(name, *args):
    p = path(name)
    proc = subprocess.run([MAKE, "--out", p, "--shape", "regular", "--columns", "gz", *args], capture_output=True,
                          text=True, timeout=120)
    check(proc.returncode == 0, f"make_recording {' '.join(args)}: exit {proc.returncode}: {proc.stderr}")
    return p


def fast_98hz():
    """120 s at 1 ms through the firmware's DLPF_CFG 2."""
    return make("fast.csv", "--rate", "1000", "--seconds", "120", "--dlpf", "2", "--seed", "3")


def white_level(bandwidth_hz, tau0_s):
    """The white level of the filter's output read every tau0: N sqrt(x coth x), x = 2 B tau0."""
    x = 2 * bandwidth_hz * tau0_s
    return N * math.sqrt(x / math.tanh(x))


def allan_json(*args):
    out, err = rt.run_ok("allan", *args, "--json", "-")
    return json.loads(out), err


# Each IEEE 952 term's Allan variance at tau (docs/allan.md section 3) and
# the noise type it is (libgyro's gyro/allan_noise_from_fit.h).
TERMS = [("quantization_deg", lambda v, t: 3 * v * v / (t * t), "white_phase"),
         ("angle_random_walk_dps_per_sqrt_hz", lambda v, t: v * v / t, "white_rate"),
         ("bias_instability_dps", lambda v, t: 2 * math.log(2) / math.pi * v * v, "flicker_rate"),
         ("rate_random_walk_dps_per_sqrt_s", lambda v, t: v * v * t / 3, "random_walk_rate"),
         ("rate_ramp_dps2", lambda v, t: v * v * t * t / 2, "random_walk_rate")]


def dominant(doc, tau):
    """The noise type of the fitted term with the most variance at tau
    (clamped to the taus the fit used: outside them the nearest fitted
    tau's type holds), and whether it leads the next by more than 1e-6 (not
    a tie)."""
    tau = min(max(tau, doc["fit"]["tau_min_s"]), doc["fit"]["tau_max_s"])
    var = sorted(((f(doc["noise_terms"][k], tau), name) for k, f, name in TERMS), reverse=True)
    return var[0][1], var[0][0] > var[1][0] * (1 + 1e-6)


def white_rate_edf(n, m):
    """NIST SP 1065 Table 5's EDF of white rate noise, n phase points (libgyro's allan_edf)."""
    return (3 * (n - 1) / (2 * m) - 2 * (n - 2) / n) * (4 * m * m / (4 * m * m + 5))


def check_noise_from_fit(doc, what):
    """The JSON curve's noise column is the dominant fitted term at every tau."""
    c = doc["curve"]
    for tau, noise in zip(c["tau_s"], c["noise"]):
        want, clear = dominant(doc, tau)
        check(not clear or noise == want, f"{what}: noise at tau {tau} is {noise}, the fitted terms say {want}")


def check_right_terms(doc, what, bandwidth_hz=98):
    fit = doc["fit"]
    check(fit["reliable"] is True and fit["unreliable_reason"] is None, f"{what}: marked unreliable: {fit}")
    check(fit["filter"] is not None and fit["filter"]["bandwidth_hz"] == bandwidth_hz,
          f"{what}: filter {fit['filter']}")
    bend = fit["filter"]["bend_tau_s"]
    check(abs(bend - 9.47 / bandwidth_hz) < 0.01 * bend, f"{what}: the bend {bend} s, not 9.47/{bandwidth_hz}")
    taus = doc["curve"]["tau_s"]
    check(fit["filter"]["below_bend"] == "filtered_white_shape" and fit["tau_min_s"] == taus[0] < bend,
          f"{what}: the fit starts at {fit['tau_min_s']} s ({fit['filter']['below_bend']}), the bend is {bend} s")
    below = sum(1 for t in taus if t < bend)
    check(fit["taus_below_filter_bend"] == below and fit["points_used"] == len(taus),
          f"{what}: {fit['taus_below_filter_bend']} taus below the bend ({below}), {fit['points_used']} used")
    n = doc["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
    want = white_level(bandwidth_hz, 0.001)
    check(abs(n / want - 1) < 0.05, f"{what}: ARW {n} not within 5 % of the model's {want}")
    b = doc["noise_terms"]["bias_instability_dps"]
    check(not fit["resolved"]["bias_instability"] or B_MODEL / 2 <= b <= 2 * B_MODEL,
          f"{what}: bias instability {b} not within a factor of 2 of the model's {B_MODEL}")
    for k in ("quantization", "angle_random_walk", "bias_instability", "rate_random_walk", "rate_ramp"):
        se = fit["standard_error"][k]
        check(fit["resolved"][k] == (se > 0), f"{what}: standard error of {k}: {se}")


def case_no_filter_info():
    p = fast_98hz()
    doc, err = allan_json(p, *COLUMNS)
    fit = doc["fit"]
    check(fit["reliable"] is False and "short-tau end" in (fit["unreliable_reason"] or ""),
          f"not marked unreliable: {fit}")
    check(fit["filter"] is None and fit["tau_min_s"] == doc["curve"]["tau_s"][0], f"a filter or window: {fit}")
    warnings = [li for li in err.splitlines() if "warning" in li and "unreliable" in li]
    check(len(warnings) == 1, f"not one warning line: {err}")
    check("--fit-tau-min" in warnings[0] and "--bandwidth-hz" in warnings[0], f"no remedy: {warnings[0]}")
    # The failure this guards against: a floor several times the model's.
    check(doc["noise_terms"]["bias_instability_dps"] > 2 * B_MODEL, "the filtered fit no longer shows the floor")
    out, err_q = rt.run_ok("allan", p, *COLUMNS, "-q")
    check("UNRELIABLE: the curve's short-tau end" in out, f"no mark in the text:\n{out}")
    lines = [li for li in out.splitlines() if "bias instability B" in li and "not resolved" not in li]
    check(lines and all(li.strip().startswith("(unreliable)") for li in lines), f"bias lines unmarked: {lines}")
    check("unreliable" in err_q, "-q hides the warning")
    check_noise_from_fit(doc, "no filter information")


def case_bandwidth_option():
    doc, err = allan_json(fast_98hz(), *COLUMNS, "--bandwidth-hz", "98")
    check_right_terms(doc, "--bandwidth-hz 98")
    check("unreliable" not in err, f"a warning: {err}")
    out, _ = rt.run_ok("allan", fast_98hz(), *COLUMNS, "--bandwidth-hz", "98", "-q")
    check("the 98 Hz low-pass (--bandwidth-hz) bends the curve below 0.0966 s: " in out
          and " tau(s) there fitted with the filter's shape of the white noise" in out, f"the window:\n{out}")
    check("fit: standard errors: " in out and "N +- " in out, f"no standard errors:\n{out}")
    # The noise column: the fitted model's, so the flat filtered taus below
    # the bend (outside the fit: the type at its first tau, where the angle
    # random walk dominates) are white rate noise, not the flicker their
    # slope suggests; nor white phase, though this fit resolves a small
    # quantisation term that would outgrow N below 16 ms.
    check_noise_from_fit(doc, "--bandwidth-hz 98")
    c = doc["curve"]
    bend = doc["fit"]["filter"]["bend_tau_s"]
    below = [(t, m, noise, edf) for t, m, noise, edf in zip(c["tau_s"], c["m"], c["noise"], c["edf"]) if t < bend]
    check(len(below) > 10 and dominant(doc, bend)[0] == "white_rate",
          f"the angle random walk does not dominate the model at the fit's start: {doc['noise_terms']}")
    n = doc["samples_used"] + 1  # one segment of rate samples: that many angle points
    for t, m, noise, edf in below:
        check(noise == "white_rate", f"tau {t} below the bend is {noise}, not white_rate")
        check(abs(edf / white_rate_edf(n, m) - 1) < 1e-9, f"tau {t}: EDF {edf}, white rate's {white_rate_edf(n, m)}")
    check("fit: the noise column is the fitted term that dominates each tau" in out, f"no source line:\n{out}")
    # --edf-noise TYPE keeps the type it names at every tau, and no source line.
    out, _ = rt.run_ok("allan", fast_98hz(), *COLUMNS, "--bandwidth-hz", "98", "-q", "--edf-noise", "flicker_rate")
    rows = [li.split() for li in out.splitlines() if li[:1] == " " and li.split()[:1] and li.split()[0][0].isdigit()]
    check(rows and all(r[-1] == "flicker_rate" for r in rows), f"--edf-noise flicker_rate not kept:\n{out}")
    check("the noise column is the fitted term" not in out, f"a source line with --edf-noise:\n{out}")


def as_rate_stream(src, dst, meta):
    """The rows of make_recording's file as gyro-capture's rate stream, with `meta` lines."""
    with open(src) as f:
        rows = [li.strip().split(",") for li in f if li[0].isdigit()]
    with open(dst, "w") as f:
        f.write("# gyro-drift rate stream v1\n# interval_us: 1000\n# sensitivity_lsb_per_dps: 131\n")
        for k, v in meta:
            f.write(f"# {k}: {v}\n")
        f.write("seq,t_s,rate_dps\n")
        for i, (t, r) in enumerate(rows):
            f.write(f"{i},{t},{r}\n")
    return dst


def case_stream_header():
    src = fast_98hz()
    p = as_rate_stream(src, path("still.csv"), [("port", "/dev/ttyUSB0"), ("dlpf_cfg", "2"),
                                                ("dlpf_bandwidth_hz", "98")])
    doc, err = allan_json(p)
    check_right_terms(doc, "stream header")
    check(doc["fit"]["filter"]["from"] == "the file header, dlpf_cfg 2", f"from: {doc['fit']['filter']}")
    check("unreliable" not in err, f"a warning: {err}")
    old = as_rate_stream(src, path("old.csv"), [("dlpf_cfg", "2")])
    doc, _ = allan_json(old)
    check_right_terms(doc, "dlpf_cfg only")


def case_slow_filters():
    bandwidth = {3: 42, 4: 20, 5: 10, 6: 5}
    # Seed 7 at DLPF_CFG 5 and 6: a least squares alone resolved a bias
    # instability of 0.0009 and 0.0003 deg/s, leading the model nowhere.
    for (cfg, bw), seed in ((c, s) for c in bandwidth.items() for s in (10 + c[0], 7)):
        src = make(f"slow{cfg}.csv", "--rate", "1000", "--seconds", "120", "--dlpf", str(cfg), "--seed", str(seed))
        p = as_rate_stream(src, path(f"slow{cfg}_stream.csv"), [("dlpf_cfg", str(cfg)), ("dlpf_bandwidth_hz", str(bw))])
        doc, err = allan_json(p)
        check_right_terms(doc, f"DLPF_CFG {cfg}, seed {seed}", bandwidth_hz=bw)
        check("unreliable" not in err, f"DLPF_CFG {cfg}, seed {seed}: a warning: {err}")
    # Averaged bins are not the point-sampled series the shape is exact for:
    # the taus below the bend are left out there.
    doc, _ = allan_json(path("slow3_stream.csv"), "--resample", "0.002")
    fit = doc["fit"]
    check(fit["filter"]["below_bend"] == "left_out" and fit["tau_min_s"] >= fit["filter"]["bend_tau_s"],
          f"--resample: {fit}")


def case_gauss_markov_bias():
    # Half an hour behind DLPF_CFG 4 (20 Hz), read every 5 ms: the IEEE
    # terms alone read the bias's bump as a B of about half its sd (and, in
    # other records, a K many times the model's); the default fit reads it
    # as the Gauss-Markov bias it is.
    src = make("gm.csv", "--rate", "200", "--seconds", "1800", "--dlpf", "4", "--seed", "21")
    p = as_rate_stream(src, path("gm_stream.csv"), [("dlpf_cfg", "4"), ("dlpf_bandwidth_hz", "20")])
    doc, err = allan_json(p)
    fit, terms = doc["fit"], doc["noise_terms"]
    check(fit["resolved"]["gauss_markov"] and fit["gauss_markov"]["left_out"] is None, f"not resolved: {fit}")
    sd, t = terms["gauss_markov_sd_dps"], terms["gauss_markov_tau_s"]
    check(abs(sd / B_MODEL - 1) <= 0.3, f"Gauss-Markov sd {sd}, the model's {B_MODEL}")
    check(15 <= t <= 60, f"Gauss-Markov T {t} s, the model's 30 s")
    check(not fit["resolved"]["bias_instability"], f"a flicker floor beside the bias: {terms}")
    check(not fit["resolved"]["rate_random_walk"] or terms["rate_random_walk_dps_per_sqrt_s"] <= 1e-4,
          f"K {terms['rate_random_walk_dps_per_sqrt_s']}, the model's 5e-5")
    check(abs(terms["angle_random_walk_dps_per_sqrt_hz"] / white_level(20, 0.005) - 1) <= 0.05,
          f"N {terms['angle_random_walk_dps_per_sqrt_hz']}")
    check("unreliable" not in err, f"a warning: {err}")
    ieee, _ = allan_json(p, "--fit", "q,arw,bi,rrw,ramp")
    b, chi2 = ieee["noise_terms"]["bias_instability_dps"], ieee["fit"]["reduced_chi2"]
    check(b <= 0.7 * B_MODEL and chi2 >= 5 * fit["reduced_chi2"],
          f"the IEEE terms alone: B {b}, reduced chi^2 {chi2} (the default's {fit['reduced_chi2']})")
    text, _ = rt.run_ok("allan", p)
    line = next((x for x in text.splitlines() if "Gauss-Markov bias correlation time" in x), "")
    check(line.rstrip().endswith(" s") and "not resolved" not in line, f"text: {line!r}")


def case_imu_means():
    p = path("imu.csv")
    proc = subprocess.run([MAKE, "--out", p, "--imu-stream", "--rate", "1000", "--seconds", "20", "--dlpf", "2",
                           "--seed", "3"], capture_output=True, text=True, timeout=120)
    check(proc.returncode == 0, f"make_recording --imu-stream: {proc.stderr}")
    gyro, accel = ["gx_dps", "gy_dps", "gz_dps"], ["ax_g", "ay_g", "az_g"]

    def blocks(out):
        """The lines of the two mean blocks and of the accel axes' term blocks."""
        mean, axes, where = [], [], None
        for li in out.splitlines():
            if "mean over the axes" in li:
                where = mean
            elif li.startswith("IEEE 952 noise terms fitted") or li.startswith("die temperature"):
                where = None
            elif li.startswith("IEEE 952 accelerometer noise terms fitted"):
                where = axes
            if where is not None:
                where.append(li)
        return mean, axes

    doc, _ = allan_json(p)
    check(doc["mean_over_axes_unreliable_on"] == gyro and doc["accel_mean_over_axes_unreliable_on"] == accel,
          f"unreliable axes: {doc.get('mean_over_axes_unreliable_on')}, {doc.get('accel_mean_over_axes_unreliable_on')}")
    out, _ = rt.run_ok("allan", p, "-q")
    mean, _ = blocks(out)
    check(f"UNRELIABLE: the terms of {', '.join(gyro)} are unreliable" in out
          and f"UNRELIABLE: the terms of {', '.join(accel)} are unreliable" in out, f"no UNRELIABLE line:\n{out}")
    valued = [li for li in mean if li.startswith("  ") and "not resolved on any axis" not in li
              and "in the units" not in li and "(bias instability is" not in li]
    check(valued and all(li.strip().startswith("(unreliable)") for li in valued), f"mean lines unmarked: {valued}")
    accel_terms = [li for li in out.splitlines() if li.startswith("  velocity random walk N")
                   or li.startswith("  (unreliable) velocity random walk N")]
    check(accel_terms and all("(unreliable)" in li for li in accel_terms), f"accel terms unmarked: {accel_terms}")
    # The same stream stating its filter: reliable, no mark.
    with open(p) as f:
        lines = f.readlines()
    stated = path("imu_stated.csv")
    with open(stated, "w") as f:
        f.writelines(lines[:2] + ["# dlpf_cfg: 2\n", "# dlpf_bandwidth_hz: 98\n"] + lines[2:])
    doc, err = allan_json(stated)
    check(doc["mean_over_axes_unreliable_on"] == [] and doc["accel_mean_over_axes_unreliable_on"] == [],
          f"stated filter: unreliable axes {doc['mean_over_axes_unreliable_on']}")
    out, _ = rt.run_ok("allan", stated, "-q")
    check("UNRELIABLE" not in out and "(unreliable)" not in out, f"marks with the filter stated:\n{out}")


def case_unfiltered_quiet():
    p = make("slow.csv", "--rate", "200", "--seconds", "300", "--dlpf", "7", "--seed", "4")
    doc, err = allan_json(p, *COLUMNS)
    check(doc["fit"]["reliable"] is True, f"independent reads marked unreliable: {doc['fit']}")
    check("unreliable" not in err, f"a warning: {err}")
    check(doc["fit"]["tau_min_s"] == doc["curve"]["tau_s"][0], "taus left out without a filter")


def case_errors():
    src = make("short.csv", "--rate", "1000", "--seconds", "5", "--dlpf", "2", "--seed", "5")
    p = as_rate_stream(src, path("bad.csv"), [("dlpf_bandwidth_hz", "fast")])
    rc, _, err = rt.run("allan", p)
    check(rc == 1 and "bad.csv:4: dlpf_bandwidth_hz 'fast'" in err, f"rc {rc}: {err}")
    p = as_rate_stream(src, path("badcfg.csv"), [("dlpf_cfg", "9")])
    rc, _, err = rt.run("allan", p)
    check(rc == 1 and "badcfg.csv:4: dlpf_cfg '9' is not an integer 0..7" in err, f"rc {rc}: {err}")
    rc, _, err = rt.run("allan", src, *COLUMNS, "--bandwidth-hz", "0")
    check(rc == 2 and "--bandwidth-hz" in err, f"rc {rc}: {err}")
    rc, out, _ = rt.run("allan", "--help")
    check(rc == 0 and "--bandwidth-hz" in out, "--help has no --bandwidth-hz")


if __name__ == "__main__":
    MAKE = rt.take_path_option("--make-recording", "check_filter_bend.py")
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="filter_bend_"))
