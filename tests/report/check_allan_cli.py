#!/usr/bin/env python3
"""Process-level tests of `gyro-report allan`, `recommend` and `predict`.

Every input is generated here from a seeded generator with known noise
(white rate noise N and rate random walk K, integrated to the yaw a still
run log holds, or written as a raw t_s,rate_dps stream), and every expected
value is computed here independently of the program: the overlapping Allan
deviation by NIST SP 1065 eq. (11) as allantools' oadev defines it, and the
closed-form slope of docs/design.md, "The closed form of the drift".

Usage: check_allan_cli.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import re
import sys
import xml.etree.ElementTree as ET

import check_figures as cf  # the PNG decoder and SVG checks
import reporttest as rt
from reporttest import check


def run(*args, expect=0):
    """gyro-report with args, which must exit `expect`; returns rt.Ran."""
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def near(value, truth, rel, what):
    check(abs(value / truth - 1.0) <= rel, f"{what}: {value} is not within {rel:.0%} of {truth}")


def path(name):
    return os.path.join(rt.TMP, name)


def simulate(n, tau0, n_dps_rthz, k_dps_rts, seed):
    """Rates (deg/s) of white noise N and a rate random walk K, sampled every tau0."""
    r = random.Random(seed)
    sw, sk = n_dps_rthz / math.sqrt(tau0), k_dps_rts * math.sqrt(tau0)
    b = 0.0
    out = []
    for _ in range(n):
        out.append(sw * r.gauss(0.0, 1.0) + b)
        b += sk * r.gauss(0.0, 1.0)
    return out


def write_log(name, rates, tau0, gap_after=None, gap_s=10.0):
    """A run log (docs/formats.md, "The run log") of the integrated yaw; optionally a time gap."""
    p = path(name)
    x, t = 0.0, 0.0
    with open(p, "w") as f:
        f.write("# gyro-drift log v1\n# samples: 1000\n# round: 1\nseq,t_s,yaw_deg\n")
        for k, rate in enumerate(rates):
            if gap_after is not None and k == gap_after:
                t += gap_s
            f.write(f"{k},{t:.6f},{x:.6f}\n")
            x += rate * tau0
            t += tau0
    return p


def write_rate(name, rates, tau0, nan_at=None, interval_us=None):
    p = path(name)
    with open(p, "w") as f:
        f.write("# a raw rate stream\n")
        if interval_us is not None:
            f.write(f"# interval_us: {interval_us}\n")
        f.write("t_s,rate_dps,temp_c\n")
        for k, rate in enumerate(rates):
            v = "nan" if nan_at is not None and k == nan_at else repr(rate)
            f.write(f"{k * tau0:.6f},{v},25.0\n")
    return p


N_TRUE, K_TRUE, TAU0 = 0.005, 3e-3, 0.02  # deg/s/sqrt(Hz), deg/s/sqrt(s), s (T* = 2.9 s)
ROWS = 200_000  # 4000 s of stillness


def allan_json(*args):
    return json.loads(run("allan", *args, "--json", "-", "-q").stdout)


def term(doc, name):
    check(name in doc["noise_terms"], f"noise_terms has no {name}: {sorted(doc['noise_terms'])}")
    return doc["noise_terms"][name]


# ---------------------------------------------------------------- cases

def case_angle_log_terms():
    log = write_log("still.csv", simulate(ROWS, TAU0, N_TRUE, K_TRUE, 3), TAU0)
    doc = allan_json(log, "--fit", "arw,rrw")
    for name in ("angle_random_walk_deg_per_sqrt_h", "bias_instability_deg_per_h",
                 "rate_random_walk_deg_per_h_per_sqrt_h", "quantization_arcsec", "rate_ramp_deg_per_h2",
                 "gyroscope_noise_density", "gyroscope_random_walk"):
        term(doc, name)
    near(term(doc, "angle_random_walk_dps_per_sqrt_hz"), N_TRUE, 0.10, "ARW N")
    near(term(doc, "rate_random_walk_dps_per_sqrt_s"), K_TRUE, 0.10, "RRW K")
    # The user units are the documented conversions of the same numbers.
    near(term(doc, "angle_random_walk_deg_per_sqrt_h"), N_TRUE * 60, 0.10, "ARW in deg/sqrt(h)")
    near(term(doc, "rate_random_walk_deg_per_h_per_sqrt_h"), K_TRUE * 3600 ** 1.5, 0.10, "RRW in deg/h/sqrt(h)")
    near(term(doc, "gyroscope_noise_density"), math.radians(N_TRUE), 0.10, "Kalibr noise density")
    near(term(doc, "gyroscope_random_walk"), math.radians(K_TRUE), 0.10, "Kalibr random walk")
    check(term(doc, "bias_instability_deg_per_h") == 0, "B was not fitted, so it must be 0")
    labels = {v["name"]: v for v in doc["noise_terms_labelled"]}
    check(labels["bias_instability_deg_per_h"]["unit"] == "deg/h", "bias instability unit")
    check("random walk" not in labels["bias_instability_deg_per_h"]["label"].replace("not a random walk", ""),
          "bias instability labelled as a random walk")
    check(not doc["split"]["split"] and doc["split"]["segments"] == 1, "a clean log was split")
    near(doc["tau0_s"], TAU0, 1e-6, "tau0 from t_s")
    # All five terms free: N is still recovered, and the text labels every term.
    doc5 = allan_json(log)
    near(term(doc5, "angle_random_walk_dps_per_sqrt_hz"), N_TRUE, 0.10, "ARW N (five-term fit)")
    text = run("allan", log, "-q").stdout
    for needle in ("angle random walk", "bias instability", "rate random walk", "deg/sqrt(h)", "deg/h",
                   "deg/h/sqrt(h)", "Kalibr gyroscope_noise_density", "not a random walk"):
        check(needle in text, f"text output lacks '{needle}'")


def case_rate_stream_terms():
    rates = simulate(ROWS, TAU0, N_TRUE, K_TRUE, 11)
    p = write_rate("rate.csv", rates, TAU0, nan_at=ROWS // 3)
    proc = run("allan", p, "--fit", "arw,rrw", "--json", "-")
    doc = json.loads(proc.stdout)
    check(doc["input"] == "rate", "rate stream not recognised")
    near(term(doc, "angle_random_walk_dps_per_sqrt_hz"), N_TRUE, 0.10, "ARW N from rate")
    near(term(doc, "rate_random_walk_dps_per_sqrt_s"), K_TRUE, 0.10, "RRW K from rate")
    check(doc["split"]["non_finite"] == 1 and doc["split"]["segments"] == 2,
          f"NaN split: {doc['split']}")
    check("split into 2 segment(s)" in proc.stderr and "NaN" in proc.stderr, f"no split note: {proc.stderr}")
    check(doc["tau0_s"] != TAU0 and abs(doc["tau0_s"] - TAU0) < 1e-9,
          f"without interval_us, tau0 is the median step of the 6-decimal t_s ({doc['tau0_s']!r})")
    # gyro-capture stream's metadata: the device's interval is tau0 exactly,
    # when every file states the same one and the timestamps agree.
    a = write_rate("rate_a.csv", rates[:5000], TAU0, interval_us=20000)
    b = write_rate("rate_b.csv", rates[5000:10000], TAU0, interval_us=20000)
    check(allan_json(a, b)["tau0_s"] == TAU0, "tau0 from the files' interval_us")
    c = write_rate("rate_c.csv", rates[:5000], TAU0, interval_us=10000)
    check(allan_json(a, c)["tau0_s"] != TAU0 and abs(allan_json(a, c)["tau0_s"] - TAU0) < 1e-9,
          "files that disagree: the median step")
    d = write_rate("rate_d.csv", rates[:5000], TAU0, interval_us=5000)
    check(abs(allan_json(d)["tau0_s"] - TAU0) < 1e-9, "an interval_us the timestamps contradict is not taken")


def case_quantisation_terms():
    # White angle noise of sd Q on the yaw (6-decimal log, Q >> 1e-6) on top of
    # white rate noise N: sigma^2 = 3 Q^2 / tau^2 + N^2 / tau.
    q_true, tau0, rows = 2e-3, 0.005, 200_000
    r = random.Random(2)
    p = path("quant.csv")
    x = 0.0
    with open(p, "w") as f:
        f.write("# samples: 10\n# round: 1\nt_s,yaw_deg\n")
        for k in range(rows):
            f.write(f"{k * tau0:.6f},{x + q_true * r.gauss(0.0, 1.0):.6f}\n")
            x += N_TRUE / math.sqrt(tau0) * r.gauss(0.0, 1.0) * tau0
    # The EDF's noise type fixed (auto identification reads the noisy last
    # taus of this seed as white phase; see docs/allan.md).
    doc = allan_json(p, "--fit", "q,arw", "--edf-noise", "white_rate")
    near(term(doc, "quantization_deg"), q_true, 0.10, "quantisation Q")
    near(term(doc, "quantization_arcsec"), q_true * 3600, 0.10, "Q in arcsec")
    near(term(doc, "angle_random_walk_dps_per_sqrt_hz"), N_TRUE, 0.10, "ARW N beside Q")
    check(set(doc["curve"]["noise"]) == {"white_rate"}, f"--edf-noise not applied: {set(doc['curve']['noise'])}")
    check(term(doc, "rate_random_walk_dps_per_sqrt_s") == 0, "K was not fitted, so it must be 0")


def oadev_phase(x, tau0, m):
    """NIST SP 1065 eq. (11), allantools oadev on phase data."""
    n = len(x)
    s = sum((x[i + 2 * m] - 2 * x[i + m] + x[i]) ** 2 for i in range(n - 2 * m))
    return math.sqrt(s / (2 * (m * tau0) ** 2 * (n - 2 * m)))


def case_adev_definition():
    tau0 = 0.015
    rates = simulate(3000, tau0, N_TRUE, 1e-3, 5)
    log = write_log("small.csv", rates, tau0)
    # The yaw exactly as the log holds it (6 decimals).
    xs = []
    with open(log) as f:
        for line in f:
            if line[0].isdigit():
                xs.append(float(line.split(",")[2]))
    for taus in ("decade20", "octave"):
        doc = allan_json(log, "--taus", taus)
        c = doc["curve"]
        check(len(c["tau_s"]) >= 5, f"{taus}: only {len(c['tau_s'])} taus")
        for tau, m, adev, lo, hi, edf in zip(c["tau_s"], c["m"], c["adev_dps"], c["ci_low_dps"], c["ci_high_dps"],
                                             c["edf"]):
            near(tau, m * tau0, 1e-6, "tau = m tau0")
            near(adev, oadev_phase(xs, tau0, m), 1e-9, f"{taus}: adev at m={m}")
            check(0 < lo < adev < hi and edf > 0, f"interval at m={m}: {lo} {adev} {hi} edf {edf}")
            check(m <= (len(xs) - 1) // 4 + 1, f"m={m} beyond a quarter of the series")
        if taus == "octave":
            check(all(m & (m - 1) == 0 for m in c["m"]), f"octave taus not powers of 2: {c['m']}")
        else:
            decades = math.log10(c["m"][-1] / c["m"][0])
            check(len(c["m"]) >= 10 * decades, f"decade20 too sparse: {len(c['m'])} over {decades:.2f} decades")


def case_split_at_gap():
    rates = simulate(20_000, TAU0, N_TRUE, 1e-3, 7)
    log = write_log("gap.csv", rates, TAU0, gap_after=8000)
    proc = run("allan", log, "--json", "-")
    doc = json.loads(proc.stdout)
    check(doc["split"]["time_gaps"] == 1 and doc["split"]["segments"] == 2, f"gap split: {doc['split']}")
    check("split into 2 segment(s) at 1 time gap(s)" in proc.stderr, f"no gap note: {proc.stderr}")
    check(any("time gap" in n for n in doc["notes"]), "no note in the JSON")
    text = run("allan", log, "-q").stdout
    check("note: the series was split" in text, "the text output does not say it was split")
    # Two files pooled: a segment each, said so.
    log2 = write_log("still2.csv", simulate(20_000, TAU0, N_TRUE, 1e-3, 8), TAU0)
    doc2 = json.loads(run("allan", log2, log2, "--json", "-", "-q").stdout)
    check(doc2["split"]["file_boundaries"] == 1 and doc2["split"]["segments"] == 2 and
          doc2["split"]["non_finite"] == 0, f"pooled files: {doc2['split']}")
    # Pooling a file with itself: the same curve (sums and counts double).
    one = json.loads(run("allan", log2, "--json", "-", "-q").stdout)
    for a, b in zip(one["curve"]["adev_dps"], doc2["curve"]["adev_dps"]):
        near(b, a, 1e-9, "pooled copy")


def decades_within(lo, hi):
    """The powers of ten k with lo <= 10^k <= hi."""
    return list(range(math.ceil(math.log10(lo) - 1e-9), math.floor(math.log10(hi) + 1e-9) + 1))


def case_plot():
    log = write_log("plot.csv", simulate(20_000, TAU0, N_TRUE, 1e-3, 9), TAU0)
    magic = {"png": b"\x89PNG\r\n\x1a\n", "pdf": b"%PDF-", "svg": b"<?xml"}
    for ext, head in magic.items():
        out = path(f"allan.{ext}")
        run("allan", log, "--plot", out, "-q")
        with open(out, "rb") as f:
            data = f.read()
        check(data.startswith(head) and len(data) > 1000, f"{out}: not a {ext} figure ({len(data)} bytes)")
    # The PNG decodes: a white 1000 x 680 page with ink in several colours.
    cf.check_png(path("allan.png"))
    # Real log-log axes: labelled in natural units (no "log10" left), and the
    # decade ticks 10^k that the data span, on both axes (cairo draws glyphs
    # as paths, so the tick labels are read from the SVG's <desc>, which the
    # renderer writes from the labels it draws).
    cf.check_svg(path("allan.svg"), ["Allan deviation", "Averaging time tau (s)",
                                     "Allan deviation sigma(tau) (deg/s)", "ARW N", "ADEV (68% CI)"])
    root = ET.parse(path("allan.svg")).getroot()
    desc = root.find(cf.SVG_NS + "desc").text
    title = root.find(cf.SVG_NS + "title").text
    check("log10" not in desc and "log10" not in title, f"'log10' left in the figure's labels: {desc!r}")
    doc = allan_json(log)
    c = doc["curve"]
    ticks = {}
    for axis in ("x", "y"):
        m = re.search(axis + r" axis \(log\) ticks: ([^;]*)", desc)
        check(m is not None, f"no {axis} log ticks in the SVG's desc: {desc!r}")
        ticks[axis] = [int(t.strip()[3:]) for t in m.group(1).split(",")]
        check(all(t.strip().startswith("10^") for t in m.group(1).split(",")),
              f"{axis} ticks not 10^k: {m.group(1)}")
    want_x = decades_within(min(c["tau_s"]), max(c["tau_s"]))
    want_y = decades_within(min(c["adev_dps"]), max(c["adev_dps"]))
    check(len(want_x) >= 2 and set(want_x) <= set(ticks["x"]),
          f"x decades {want_x} of tau {min(c['tau_s'])}..{max(c['tau_s'])} not all ticked: {ticks['x']}")
    check(set(want_y) <= set(ticks["y"]) and len(ticks["y"]) >= 1,
          f"y decades {want_y} of the ADEV not all ticked: {ticks['y']}")
    # No tick far outside the data (at most one decade of margin each side).
    check(min(ticks["x"]) >= want_x[0] - 1 and max(ticks["x"]) <= want_x[-1] + 1,
          f"x ticks {ticks['x']} off the data")
    # The same input draws the same SVG, byte for byte.
    run("allan", log, "--plot", path("allan2.svg"), "-q")
    with open(path("allan.svg"), "rb") as f1, open(path("allan2.svg"), "rb") as f2:
        check(f1.read() == f2.read(), "the figure is not deterministic")


def case_errors():
    missing = path("no_such_log.csv")
    p = run("allan", missing, expect=1)
    check(missing in p.stderr, f"missing file not named: {p.stderr}")
    short = write_log("short.csv", [0.0, 0.0], TAU0)
    p = run("allan", short, expect=1)
    check(short in p.stderr and "not enough data" in p.stderr, f"short file: {p.stderr}")
    bad = path("bad_rate.csv")
    with open(bad, "w") as f:
        f.write("t_s,rate_dps\n0.0,0.1\n0.01,zz\n")
    p = run("allan", bad, expect=1)
    check(f"{bad}:3" in p.stderr, f"bad number not at file:line: {p.stderr}")
    log = write_log("kind.csv", simulate(100, TAU0, N_TRUE, 0.0, 1), TAU0)
    p = run("allan", log, bad, expect=1)
    check("one kind" in p.stderr, f"mixed kinds: {p.stderr}")
    p = run("recommend", "--max-wait-s", "1", "--allan-json", missing, expect=1)
    check(missing in p.stderr, f"recommend: missing JSON not named: {p.stderr}")
    notjson = path("not_allan.json")
    with open(notjson, "w") as f:
        f.write('{"conditions": []}\n')
    p = run("recommend", "--max-wait-s", "1", "--allan-json", notjson, expect=1)
    check(notjson in p.stderr, f"recommend: bad JSON not named: {p.stderr}")


TERM_KEYS = ("quantization_deg", "angle_random_walk_dps_per_sqrt_hz", "bias_instability_dps",
             "rate_random_walk_dps_per_sqrt_s", "rate_ramp_dps2")


def case_allan_json_keys():
    """--allan-json reads the noise terms as JSON: a missing key, a value
    that is not a non-negative number, or a file that is not JSON is refused
    (exit 1) with the file and the key named, never read as 0."""
    log = write_log("keys.csv", simulate(20000, TAU0, N_TRUE, K_TRUE, 5), TAU0)
    good = path("good_allan.json")
    run("allan", log, "--json", good, "-q")
    with open(good) as f:
        doc = json.load(f)
    check(set(TERM_KEYS) <= set(doc["noise_terms"]), f"allan --json noise_terms keys: {sorted(doc['noise_terms'])}")
    run("recommend", "--max-wait-s", "1", "--allan-json", good, "--mc-runs", "0")

    def refused(name, text, key, *why):
        bad = path(name)
        with open(bad, "w") as f:
            f.write(text)
        for cmd in (["recommend", "--max-wait-s", "1", "--mc-runs", "0"], ["predict", "--mc-runs", "0"]):
            p = run(*cmd, "--allan-json", bad, expect=1)
            check(bad in p.stderr and key in p.stderr, f"{cmd[0]} {name}: file or {key!r} not named: {p.stderr!r}")
            for w in why:
                check(w in p.stderr, f"{cmd[0]} {name}: {w!r} not said: {p.stderr!r}")

    for key in TERM_KEYS:
        d = json.loads(json.dumps(doc))
        del d["noise_terms"][key]
        refused(f"no_{key}.json", json.dumps(d), f"/noise_terms/{key}", "missing")
    d = json.loads(json.dumps(doc))
    d["noise_terms"]["bias_instability_dps"] = "0.001"
    refused("string_term.json", json.dumps(d), "/noise_terms/bias_instability_dps", "number")
    d["noise_terms"]["bias_instability_dps"] = None
    refused("null_term.json", json.dumps(d), "/noise_terms/bias_instability_dps", "number")
    d["noise_terms"]["bias_instability_dps"] = -1e-3
    refused("negative_term.json", json.dumps(d), "/noise_terms/bias_instability_dps", "negative")
    d = json.loads(json.dumps(doc))
    d["noise_terms"] = [1, 2, 3]
    refused("array_terms.json", json.dumps(d), "/noise_terms", "object")
    refused("truncated.json", json.dumps(doc)[:200], "not valid JSON")


def case_usage():
    log = write_log("u.csv", simulate(1000, TAU0, N_TRUE, 0.0, 1), TAU0)
    for args in (["allan"], ["allan", log, "--taus", "weekly"], ["allan", log, "--plot", "x.gif"],
                 ["allan", log, "--fit", "arw,foo"], ["allan", log, "--edf-noise", "pink"], ["allan", log, "--bogus"],
                 ["recommend"], ["recommend", "--max-wait-s", "-1"], ["recommend", "--max-wait-s", "1", "--intervals", "0,1"],
                 ["predict", "--samples", "ten"]):
        p = run(*args, expect=2)
        check(p.stderr.strip(), f"{args}: usage error without a message")


def white_k_slope(n_dps, k_dps, wait_s, readings=4000, dt=0.015):
    """The closed form of docs/design.md: mean slope of |yaw| (independent bias samples)."""
    ts = [(i + 1) * dt for i in range(readings)]
    mt = sum(ts) / readings
    stt = sum((t - mt) ** 2 for t in ts)
    s = 0.0
    for t in ts:
        var = n_dps ** 2 * t + (n_dps ** 2 / wait_s + k_dps ** 2 * wait_s / 3) * t ** 2 + k_dps ** 2 * t ** 3 / 3
        s += (t - mt) / stt * math.sqrt(2 / math.pi) * math.sqrt(var)
    return s


def recommend(*args):
    return json.loads(run("recommend", *args, "--json", "-").stdout)


def case_recommend_consistency():
    arw, rrw = 0.3, 20.0  # deg/sqrt(h), deg/h/sqrt(h)
    n_dps, k_dps = arw / 60, rrw / 3600 ** 1.5
    common = ["--arw", str(arw), "--rrw", str(rrw), "--no-dlpf", "--mc-runs", "0"]
    prev = None
    for wait in (0.05, 0.1, 0.2, 0.5, 1, 2, 5, 20):
        doc = recommend("--max-wait-s", str(wait), *common)
        r = doc["recommendation"]
        check(r["wait_s"] <= wait + 1e-9, f"wait {r['wait_s']} over the limit {wait}")
        near(r["best_wait_s"], math.sqrt(3) * n_dps / k_dps, 1e-9, "T* = sqrt(3) N/K")
        near(r["expected_slope_dps"], white_k_slope(n_dps, k_dps, r["wait_s"]), 1e-6, "closed-form slope")
        if prev is not None:
            check(r["expected_slope_dps"] <= prev * (1 + 1e-9), f"a longer wait ({wait} s) recommends a worse slope")
        check(r["floor_slope_dps"] <= r["expected_slope_dps"] * (1 + 1e-9), "floor above the answer")
        prev = r["expected_slope_dps"]
    # A target between two waits is reached, with the shortest wait that does.
    target = white_k_slope(n_dps, k_dps, 1.0) * 1.001
    r = recommend("--target-slope-dps", str(target), *common)["recommendation"]
    check(r["target_reached"] and r["expected_slope_dps"] <= target, f"target not reached: {r}")
    check(r["wait_s"] <= 1.0 + 1e-9, f"target reached with a longer wait than needed: {r['wait_s']}")
    # Unreachable target: says so, and gives the best within the wait.
    r = recommend("--target-slope-dps", "1e-6", "--max-wait-s", "1", *common)["recommendation"]
    check(not r["target_reached"], "an impossible target reported reached")
    # The DLPF in the model: below 1/(4B) a shorter interval stops helping.
    doc = recommend("--max-wait-s", "1", "--arw", str(arw), "--mc-runs", "0", "--intervals", "0.0005,0.001,0.002,0.005,0.01")
    knee = doc["dlpf"]["correlated_below_interval_s"]
    near(knee, 1 / (4 * 98.0), 1e-9, "1/(4B) at DLPF_CFG 2")
    rows = doc["same_wait"]["intervals"]
    by_dt = {row["sample_interval_s"]: row["expected_slope_dps"] for row in rows}
    gain_fast = by_dt[0.001] / by_dt[0.0005]   # both below the knee: little gain
    gain_slow = by_dt[0.01] / by_dt[0.005]     # both above: real gain
    check(gain_fast < 1.02 and gain_slow > 1.05, f"DLPF knee not visible: {by_dt}")
    text = run("recommend", "--max-wait-s", "1", "--mc-runs", "20").stdout
    for needle in ("recommended: N =", "expected maximum over 5 rounds", "T*", "below about"):
        check(needle in text, f"recommend text lacks '{needle}'")


def case_recommend_from_allan():
    log = write_log("rec.csv", simulate(ROWS, TAU0, N_TRUE, K_TRUE, 3), TAU0)
    aj = path("allan.json")
    run("allan", log, "--fit", "arw,rrw", "--json", aj, "-q")
    with open(aj) as f:
        terms = json.load(f)["noise_terms"]
    doc = recommend("--max-wait-s", "60", "--allan-json", aj, "--no-dlpf", "--mc-runs", "50")
    r = doc["recommendation"]
    n_fit, k_fit = terms["angle_random_walk_dps_per_sqrt_hz"], terms["rate_random_walk_dps_per_sqrt_s"]
    near(r["best_wait_s"], math.sqrt(3) * n_fit / k_fit, 1e-9, "T* from the fitted terms")
    # With a wait allowed well past T*, the answer waits about T* (the optimum).
    check(0.5 * r["best_wait_s"] <= r["wait_s"] <= 2 * r["best_wait_s"], f"wait {r['wait_s']} far from T*")
    mc = doc["monte_carlo"]
    check(mc["runs"] == 50 and mc["expected_max_slope_dps"] > mc["mean_slope_dps"] > 0, f"monte carlo: {mc}")


def case_predict():
    doc = json.loads(run("predict", "--no-dlpf", "--mc-runs", "0", "--json", "-").stdout)
    rows = doc["predictions"]
    check([r["samples"] for r in rows] == [10, 50, 100, 500, 1000], "predict N list")
    paper_avg = {10: 0.0198, 50: 0.0193, 100: 0.0072, 500: 0.0053, 1000: 0.0033}
    for r in rows:
        near(r["closed_form_mean_slope_dps"], white_k_slope(0.005, 0.0, r["samples"] * 0.005), 1e-6,
             f"white-noise slope at N={r['samples']}")
        check(r["paper_average_slope_dps"] == paper_avg[r["samples"]], "paper's average slope")
        check(r["monte_carlo_expected_max_slope_dps"] is None, "no Monte Carlo asked")
    # Monte Carlo on the shared sensor model beside the closed form (DLPF in both).
    doc = json.loads(run("predict", "--samples", "10,100", "--mc-runs", "100", "--json", "-").stdout)
    for r in doc["predictions"]:
        near(r["monte_carlo_mean_slope_dps"], r["closed_form_mean_slope_dps"], 0.25, f"MC vs closed form N={r['samples']}")
        check(r["monte_carlo_expected_max_slope_dps"] > r["monte_carlo_mean_slope_dps"], "E[max] <= mean")
    text = run("predict", "--mc-runs", "10").stdout
    check("paper_average" in text and "0.0755" in text, "predict text lacks the paper's values")


def case_help():
    for cmd in ("allan", "recommend", "predict"):
        p = run(cmd, "--help")
        check("Usage" in p.stdout or "usage" in p.stdout.lower(), f"{cmd} --help")
    p = run("allan", "--help")
    check("rate_dps" in p.stdout and "gyro-capture stream" in p.stdout and "interval_us" in p.stdout,
          "allan --help: rate format")
    p = run("--help")
    for cmd in ("gyro-report allan", "gyro-report recommend", "gyro-report predict"):
        check(cmd in p.stdout, f"main --help does not mention {cmd}")


# ------------------------------------------------- sampling (time steps)

def write_timed_rate(name, times, seed):
    """A rate stream with the given timestamps (6 decimals, as loggers write) and white rate noise."""
    r = random.Random(seed)
    p = path(name)
    with open(p, "w") as f:
        f.write("t_s,rate_dps\n")
        for t in times:
            f.write(f"{t:.6f},{r.gauss(0.0, 0.05)!r}\n")
    return p


def read_times(p):
    with open(p) as f:
        return [float(line.split(",")[0]) for line in f if line[0].isdigit()]


def bursty_times(rows, seed):
    """A PC logger reading over USB in bursts: 3..6 steps of 2 ms (+-0.1 ms), then a
    pause; the pauses are 18 % of the steps: most of 20-50 ms, 4 % of all steps
    of 50-500 ms (as a PC logger's recording)."""
    r = random.Random(seed)
    t, out = 0.0, [0.0]
    while len(out) < rows:
        for _ in range(r.randint(3, 6)):
            t += 0.002 + r.uniform(-1e-4, 1e-4)
            out.append(t)
        t += r.uniform(0.05, 0.5) if r.random() < 0.04 / 0.18 else r.uniform(0.02, 0.05)
        out.append(t)
    return out[:rows]


def step_stats(times, g):
    """Median (the upper one), share of steps outside [median/g, median*g], and the accepted steps."""
    steps = [b - a for a, b in zip(times, times[1:])]
    med = sorted(s for s in steps if s > 0)[len([s for s in steps if s > 0]) // 2]
    outside = [s for s in steps if not med / g <= s <= med * g]
    accepted = sorted(s for s in steps if med / g <= s <= med * g)
    return med, len(outside) / len(steps), accepted


def sampling_block_lines(stderr):
    lines = stderr.splitlines()
    heads = [i for i, l in enumerate(lines) if l.startswith("gyro-report allan: sampling of t_s in")]
    check(len(heads) == 1, f"not one sampling block on stderr: {stderr!r}")
    block = lines[heads[0]:heads[0] + 4]
    check(block[1].startswith("  steps: median") and block[2].startswith("  outside the gap window") and
          block[3].startswith("  segments:"), f"sampling block: {block}")
    return block


def case_sampling_regular():
    rates = simulate(20_000, TAU0, N_TRUE, K_TRUE, 21)
    p = write_rate("regular.csv", rates, TAU0)
    proc = run("allan", p, "--json", "-")
    doc = json.loads(proc.stdout)
    s = doc["sampling"]
    near(s["median_step_s"], TAU0, 1e-6, "sampling median step")
    near(s["p01_step_s"], TAU0, 1e-6, "1st percentile step")
    near(s["p99_step_s"], TAU0, 1e-6, "99th percentile step")
    check(s["timestamps"] == 20_000 and s["steps"] == 19_999, f"sampling counts: {s}")
    check(s["segments"] == 1 and s["longest_segment_samples"] == 20_000 and s["outside_share"] == 0 and
          s["non_increasing"] == 0, f"a regular stream is one segment: {s}")
    near(s["longest_segment_s"], 19_999 * TAU0, 1e-6, "longest segment in seconds")
    near(s["window_high_s"], TAU0 * 1.5, 1e-6, "gap window")
    check(s["gap_factor"] == 1.5, f"gap factor {s['gap_factor']}")
    block = sampling_block_lines(proc.stderr)
    check("median 0.02 s" in block[1] and "0.0 % of 19999 steps" in block[2] and
          "segments: 1, the longest 399.98 s (20000 samples)" in block[3], f"sampling block: {block}")
    # The block comes before any curve, and -q keeps stderr quiet.
    check("sampling of t_s" not in run("allan", p, "-q").stderr, "-q printed the sampling block")
    # A run log: the same statistics from its t_s, a file boundary a segment of its own.
    log = write_log("regular_log.csv", rates, TAU0, gap_after=10_000)
    s = allan_json(log, log)["sampling"]
    near(s["median_step_s"], TAU0, 1e-6, "run log median step")
    check(s["segments"] == 4 and s["non_finite_times"] == 0 and s["outside_window"] == 2 and
          s["longest_segment_samples"] == 10_000, f"run log sampling: {s}")
    # Jitter inside the window (+-30 %): passes, even with a wider --gap-factor.
    r = random.Random(4)
    times, t = [], 0.0
    for _ in range(20_000):
        times.append(t)
        t += TAU0 * (1 + r.uniform(-0.3, 0.3))
    j = write_timed_rate("jitter.csv", times, 5)
    for g in ("1.5", "3"):
        doc = allan_json(j, "--gap-factor", g)
        check(doc["sampling"]["segments"] == 1 and len(doc["curve"]["tau_s"]) > 10, f"jitter, G={g}: {doc['sampling']}")


def case_sampling_bursty_fails():
    p = write_timed_rate("bursty.csv", bursty_times(30_000, 17), 18)
    med, share, _ = step_stats(read_times(p), 1.5)
    check(abs(med - 0.002) < 2e-4 and 0.17 < share < 0.19, f"generator: median {med}, share {share}")
    for quiet in ([], ["-q"]):
        proc = run("allan", p, *quiet, expect=1)
        err = proc.stderr
        check(proc.stdout == "", f"a failed run printed a table: {proc.stdout[:500]}")
        block = sampling_block_lines(err)
        check(f"median {med:.6g} s" in block[1], f"block lacks the median {med:.6g}: {block}")
        check(f"{100 * share:.1f} % of 29999 steps" in block[2], f"block lacks the share {100 * share:.1f} %: {block}")
        reason = [l for l in err.splitlines() if l.startswith("gyro-report allan: reason:")]
        remedy = [l for l in err.splitlines() if l.startswith("gyro-report allan: remedy:")]
        check(len(reason) == 1 and len(remedy) == 1, f"one reason and one remedy line: {err}")
        check(f"{100 * share:.1f} % of the steps are outside the gap window" in reason[0] and "segments" in reason[0],
              f"reason: {reason[0]}")
        check("gyro-capture stream" in remedy[0] and "uniform grid" in remedy[0] and "'--resample " in remedy[0],
              f"remedy: {remedy[0]}")
        check("not enough data" in err and p in err, f"error line: {err}")
    check(run("allan", p, "--json", "-", expect=1).stdout == "", "a failed run wrote JSON")


def case_sampling_wide_gap_factor_refused():
    p = write_timed_rate("bursty_wide.csv", bursty_times(30_000, 17), 18)
    times = read_times(p)
    _, share, _ = step_stats(times, 1.5)
    _, _, accepted = step_stats(times, 1e6)
    p99 = accepted[int(0.99 * (len(accepted) - 1))]
    for extra in ([], ["--json", "-"], ["-q"]):
        proc = run("allan", p, "--gap-factor", "1e6", *extra, expect=1)
        check(proc.stdout == "", f"--gap-factor 1e6 printed a result: {proc.stdout[:500]}")
        err = proc.stderr
        sampling_block_lines(err)
        check("irregular time steps" in err and "whatever --gap-factor says" in err and f"{p99:.6g} s" in err,
              f"refusal does not say why (accepted 99th percentile {p99:.6g}): {err}")
        check(f"{100 * share:.1f} % of the steps are outside" in err and "gyro-capture stream" in err,
              f"refusal lacks the share at the sound window or the remedy: {err}")
    # Steps of 2.5 tau0 inside a --gap-factor 3 window, 5 % of them: refused too.
    r = random.Random(6)
    t, times = 0.0, []
    for _ in range(20_000):
        times.append(t)
        t += TAU0 * (2.5 if r.random() < 0.05 else 1.0)
    q = write_timed_rate("wide_steps.csv", times, 7)
    check("irregular time steps" in run("allan", q, "--gap-factor", "3", expect=1).stderr, "2.5 tau0 steps accepted")
    # --help states the rule.
    h = " ".join(run("allan", "--help").stdout.split())
    check("whatever --gap-factor says" in h and "[tau0/1.5, tau0*1.5]" in h and '"sampling"' in h,
          "allan --help does not state the sampling rule")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="allan_cli_"))
