#!/usr/bin/python3
"""Process-level tests of gyro-report --predict: the noise model's predicted
slope overlaid on the main report (Fig. 8 and 9, the text summary, the JSON
key "prediction" and the HTML).

    check_prediction.py --exe build/.../gyro-report --fixtures tests/fixtures \
                        --examples examples/campaign CASE

The predicted numbers are checked against the separate `gyro-report predict
--json` run with the same N, rounds, readings and Monte Carlo runs (same
code path, same seed: equal to the last bit), and for sanity against the
closed form for white noise only (docs/design.md, "The closed form of the
drift"); the existing JSON keys must be unchanged by --predict. Figures:
the PNG decodes (check_figures.py's decoder), the SVG's <desc> names the "measured" and "predicted (...)"
series. Standard library only (Debian's /usr/bin/python3). Exit 0 when the
case passes, otherwise 1 with a message.
"""

import json
import math
import os
import random
import sys
import tempfile

import check_figures as cf  # the PNG decoder and SVG checks
import reporttest as rt
from reporttest import check

EXAMPLE_NS = [10, 50, 100, 500, 1000]
EXAMPLE_READINGS = 3000  # rows per log in examples/campaign
MC_RUNS = 1079           # --predict-runs default for 5 rounds: gyro::max_band_runs(5)


def predict_json(*extra):
    out, _ = rt.run_ok("predict", "--samples", ",".join(str(n) for n in EXAMPLE_NS), "--json", "-", *extra)
    return {p["samples"]: p for p in json.loads(out)["predictions"]}


def report_json(*extra):
    out, _ = rt.run_ok(rt.EXAMPLES, "-q", "--json", "-", *extra)
    return json.loads(out)


def check_matches(pred, ref, what):
    slopes = {s["samples"]: s for s in pred["slopes"]}
    check(sorted(slopes) == EXAMPLE_NS, f"{what}: predicted N {sorted(slopes)}, expected {EXAMPLE_NS}")
    for n in EXAMPLE_NS:
        for key in ("closed_form_mean_slope_dps", "monte_carlo_mean_slope_dps", "monte_carlo_expected_max_slope_dps"):
            a, b = slopes[n][key], ref[n][key]
            check(a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0),
                  f"{what}: N={n} {key} = {a}, gyro-report predict says {b}")


BAND_KEYS = ("closed_form_sd_slope_dps", "mean_band_low_slope_dps", "mean_band_high_slope_dps",
             "max_band_low_slope_dps", "max_band_high_slope_dps", "max_band_low_se_slope_dps",
             "max_band_high_se_slope_dps")


def check_bands(pred, ref, what):
    """The bands' edges in the report's JSON: present, around their lines, as
    documented (mean +- sd / sqrt(rounds)), and equal to predict's."""
    check(pred["max_band_probabilities"] == [0.1, 0.9], f"{what}: max_band_probabilities "
          f"{pred.get('max_band_probabilities')}")
    rounds = pred["rounds"]
    for s in pred["slopes"]:
        n = s["samples"]
        for key in BAND_KEYS:
            check(isinstance(s.get(key), float), f"{what}: N={n} {key} = {s.get(key)!r}, expected a number")
            check(math.isclose(s[key], ref[n][key], rel_tol=1e-12, abs_tol=0.0),
                  f"{what}: N={n} {key} = {s[key]}, gyro-report predict says {ref[n][key]}")
        check(s["mean_band_from"] == "closed_form" == ref[n]["mean_band_from"],
              f"{what}: N={n} mean_band_from {s['mean_band_from']!r}")
        mean, sd = s["closed_form_mean_slope_dps"], s["closed_form_sd_slope_dps"]
        se = sd / math.sqrt(rounds)
        check(s["mean_band_low_slope_dps"] < mean < s["mean_band_high_slope_dps"],
              f"{what}: N={n} mean {mean} outside its band")
        check(math.isclose(s["mean_band_low_slope_dps"], mean - se, rel_tol=1e-12) and
              math.isclose(s["mean_band_high_slope_dps"], mean + se, rel_tol=1e-12),
              f"{what}: N={n} mean band is not mean +- sd/sqrt({rounds})")
        # White noise with the bias error dominant: the slope is nearly a
        # half-normal variable, sd / mean = sqrt(pi/2 - 1) = 0.756.
        check(0.6 < sd / mean < 0.9, f"{what}: N={n} sd/mean = {sd / mean:.3f}, a half-normal has 0.756")
        width = s["max_band_high_slope_dps"] - s["max_band_low_slope_dps"]
        for edge in ("low", "high"):
            se = s[f"max_band_{edge}_se_slope_dps"]
            check(0 < se < 0.2 * width, f"{what}: N={n} the {edge} edge's standard error {se} vs width {width}")
        mx = s["monte_carlo_expected_max_slope_dps"]
        check(s["max_band_low_slope_dps"] < mx < s["max_band_high_slope_dps"],
              f"{what}: N={n} expected max {mx} outside its band "
              f"{s['max_band_low_slope_dps']}..{s['max_band_high_slope_dps']}")


def tinted_pixels(path, rgb, tol=3):
    """The fraction of (sampled) pixels of colour rgb, within tol per channel."""
    width, height, bpp, rows = cf.decode_png(path)
    r0, g0, b0 = rgb
    hits = total = 0
    for y in range(0, height, 2):
        row = rows[y]
        for i in range(0, width * bpp, 2 * bpp):
            total += 1
            if abs(row[i] - r0) <= tol and abs(row[i + 1] - g0) <= tol and abs(row[i + 2] - b0) <= tol:
                hits += 1
    return hits / total


# The band's fill: a quarter of the palette's second colour (Okabe-Ito
# vermilion, 213,94,0), the rest white.
BAND_RGB = (245, 215, 191)


def case_json_matches_predict():
    plain = report_json()
    with_pred = report_json("--predict")
    check("prediction" in with_pred, f"no 'prediction' key: {sorted(with_pred)}")
    extra = dict(with_pred)
    pred = extra.pop("prediction")
    check(extra == plain, "--predict changed the existing JSON keys")
    check(pred["model"] == "datasheet", f"model {pred['model']!r}, expected 'datasheet'")
    check(pred["rounds"] == 5 and pred["monte_carlo_runs"] == MC_RUNS and pred["seed"] == 1,
          f"rounds/runs/seed {pred['rounds']}/{pred['monte_carlo_runs']}/{pred['seed']}")
    # The runs follow from the band of the maximum: each edge's coverage
    # within 0.02 (1 sd), said in the JSON.
    check(pred["monte_carlo_runs_from"] == "automatic", f"runs from {pred['monte_carlo_runs_from']!r}")
    cov = pred["max_band_edge_coverage_sd"]
    check(len(cov) == 2 and all(0 < v <= 0.02 for v in cov), f"max_band_edge_coverage_sd {cov}")
    check(pred["readings"] == EXAMPLE_READINGS, f"readings {pred['readings']}, the logs have {EXAMPLE_READINGS}")
    ref = predict_json("--readings", str(EXAMPLE_READINGS), "--rounds", "5")
    check_matches(pred, ref, "report --predict")
    # White noise only, independent samples would give sd = N/sqrt(T) for the
    # bias error; the mean slope is sqrt(2/pi) of it, to within the DLPF's
    # correlation and the ARW term, so within a factor 2 (a sanity bound,
    # the exact value is predict's, compared above).
    slopes = {s["samples"]: s for s in pred["slopes"]}
    for n in EXAMPLE_NS:
        rough = math.sqrt(2 / math.pi) * 0.005 / math.sqrt(n * 0.005)
        got = slopes[n]["closed_form_mean_slope_dps"]
        check(rough / 2 < got < rough * 2, f"N={n}: predicted mean {got} far from the rough {rough}")
        mx = slopes[n]["monte_carlo_expected_max_slope_dps"]
        check(mx > slopes[n]["monte_carlo_mean_slope_dps"], f"N={n}: expected max {mx} not above the mean")
    check_bands(pred, ref, "report --predict")
    # A different seed and run count reach predict the same way.
    pred2 = report_json("--predict", "--seed", "7", "--predict-runs", "20")["prediction"]
    ref2 = predict_json("--readings", str(EXAMPLE_READINGS), "--mc-runs", "20", "--seed", "7")
    check_matches(pred2, ref2, "report --predict --seed 7 --predict-runs 20")
    check(pred2["monte_carlo_runs"] == 20 and pred2["monte_carlo_runs_from"] == "option" and
          pred2["max_band_edge_coverage_sd"][1] > 0.1,
          f"--predict-runs 20: runs {pred2['monte_carlo_runs']} from {pred2['monte_carlo_runs_from']!r}, "
          f"coverage sd {pred2['max_band_edge_coverage_sd']} (20 runs cannot resolve the 90 % edge)")


LIGHT_REPORT = ("--predict-runs", "300")
LIGHT_PREDICT = ("--mc-runs", "300")


def case_rounds_and_models():
    # 300 runs on both sides: this case is about the noise models and the
    # rounds, not the run count (json_matches_predict checks the automatic
    # runs), and 300 keep its ASan run well inside the timeout.
    rounds = os.path.join(rt.FIX, "paper", "regression_rounds.csv")
    out, _ = rt.run_ok("--rounds", rounds, "--json", "-", "--predict", "--rig-model", "-q", *LIGHT_REPORT)
    pred = json.loads(out)["prediction"]
    check(pred["model"] == "rig model", f"model {pred['model']!r}")
    check(pred["readings"] == 4000, f"--rounds has no points: readings {pred['readings']}, expected 4000")
    ref = predict_json("--rig-model", *LIGHT_PREDICT)
    check_matches(pred, ref, "--rounds --predict --rig-model")
    check_bands(pred, ref, "--rounds --predict --rig-model")
    with tempfile.TemporaryDirectory() as tmp:
        allan = os.path.join(tmp, "allan.json")
        with open(allan, "w") as f:
            json.dump({"noise_terms": {"quantization_deg": 0, "angle_random_walk_dps_per_sqrt_hz": 0.01,
                                       "bias_instability_dps": 0, "rate_random_walk_dps_per_sqrt_s": 2e-4,
                                       "rate_ramp_dps2": 0}}, f)
        pred = report_json("--predict", "--allan-json", allan, *LIGHT_REPORT)["prediction"]
        check(pred["model"] == "Allan fit", f"model {pred['model']!r}")
        ref = predict_json("--allan-json", allan, "--readings", str(EXAMPLE_READINGS), *LIGHT_PREDICT)
        check_matches(pred, ref, "--predict --allan-json")
        check_bands(pred, ref, "--predict --allan-json")
        # A rate ramp leaves the closed form without a standard deviation:
        # the mean band then takes the Monte Carlo's, and says so.
        with open(allan, "w") as f:
            json.dump({"noise_terms": {"quantization_deg": 0, "angle_random_walk_dps_per_sqrt_hz": 0.005,
                                       "bias_instability_dps": 0, "rate_random_walk_dps_per_sqrt_s": 0,
                                       "rate_ramp_dps2": 1e-6}}, f)
        pred = report_json("--predict", "--allan-json", allan, *LIGHT_REPORT)["prediction"]
        ref = predict_json("--allan-json", allan, "--readings", str(EXAMPLE_READINGS), *LIGHT_PREDICT)
        for s in pred["slopes"]:
            n = s["samples"]
            check(s["mean_band_from"] == "monte_carlo" and s["closed_form_sd_slope_dps"] is None,
                  f"rate ramp: N={n} band from {s['mean_band_from']!r}, sd {s['closed_form_sd_slope_dps']!r}")
            half = s["mean_band_high_slope_dps"] - s["closed_form_mean_slope_dps"]
            check(half > 0 and math.isclose(s["mean_band_low_slope_dps"], s["closed_form_mean_slope_dps"] - half,
                                            rel_tol=1e-9),
                  f"rate ramp: N={n} band not symmetric about the mean")
            for key in BAND_KEYS[1:]:
                check(math.isclose(s[key], ref[n][key], rel_tol=1e-12), f"rate ramp: N={n} {key} differs from predict")


def case_text_summary():
    out, _ = rt.run_ok(rt.EXAMPLES, "-q", "--predict")
    check("Prediction (datasheet" in out, "no prediction table on stdout")
    ref = predict_json("--readings", str(EXAMPLE_READINGS))
    plain = report_json()
    measured = {c["samples"]: c for c in plain["conditions"]}
    lines = out[out.index("Prediction ("):].splitlines()
    check(lines[1].split() == ["N", "measured_average", "predicted_mean", "mean_band", "measured_max",
                               "predicted_max_of_5", "max_band_10_90"], f"prediction table header {lines[1]!r}")
    rows = {}
    for line in lines[2:]:
        parts = line.split()
        if len(parts) == 7 and parts[0].isdigit():
            rows[int(parts[0])] = parts[1:]
    check(sorted(rows) == EXAMPLE_NS, f"prediction table rows for N {sorted(rows)}")
    for n, (avg, mean, mband, mx, pmax, xband) in rows.items():
        avg, mean, mx, pmax = float(avg), float(mean), float(mx), float(pmax)
        check(abs(avg - measured[n]["average"]["slope"]) <= 5e-5, f"N={n}: measured average {avg}")
        check(abs(mx - measured[n]["max_slope"]) <= 5e-5, f"N={n}: measured max {mx}")
        check(abs(mean - ref[n]["closed_form_mean_slope_dps"]) <= 5e-5, f"N={n}: predicted mean {mean}")
        check(abs(pmax - ref[n]["monte_carlo_expected_max_slope_dps"]) <= 5e-5, f"N={n}: predicted max {pmax}")
        for text, lo_key, hi_key in ((mband, "mean_band_low_slope_dps", "mean_band_high_slope_dps"),
                                     (xband, "max_band_low_slope_dps", "max_band_high_slope_dps")):
            lo, hi = (float(v) for v in text.split(".."))
            check(abs(lo - ref[n][lo_key]) <= 5e-5 and abs(hi - ref[n][hi_key]) <= 5e-5,
                  f"N={n}: band {text}, predict says {ref[n][lo_key]}..{ref[n][hi_key]}")
    check(f"Monte Carlo, {MC_RUNS} runs (enough for that band)" in out and "holds the maximum with 80 %" in out,
          "the summary does not say how many runs and what the band holds")
    check("max_band edges' Monte Carlo standard errors (deg/s): N=10 " in out, "no edge standard errors")
    plain_out, _ = rt.run_ok(rt.EXAMPLES, "-q")
    check("Prediction" not in plain_out, "the prediction is printed without --predict")


def case_figures_and_html():
    with tempfile.TemporaryDirectory() as tmp:
        figs = os.path.join(tmp, "fig")
        page = os.path.join(tmp, "report.html")
        rt.run_ok(rt.EXAMPLES, "-q", "--predict", "--plots", figs, "--plot-format", "png,svg", "--html", page)
        legends = {"average_slope": "predicted (datasheet): mean +- 1 SE of 5 rounds",
                   "max_slope": "predicted (datasheet): max of 5, 10-90 % band"}
        for stem, legend in legends.items():
            cf.check_png(os.path.join(figs, stem + ".png"))
            cf.check_svg(os.path.join(figs, stem + ".svg"), ["measured", legend])
            # The band is drawn: a shaded area of its tint (a few per cent of the page).
            shaded = tinted_pixels(os.path.join(figs, stem + ".png"), BAND_RGB)
            check(shaded > 0.02, f"{stem}.png: only {shaded:.2%} of the page in the band's tint {BAND_RGB}")
        cf.check_svg(os.path.join(figs, "yaw_n10.svg"), ["Round 1"])
        with open(page, encoding="utf-8") as f:
            text = f.read()
        cf.check_self_contained(text, page)
        check('<table id="prediction">' in text, "no prediction table in the HTML")
        check(text.count("predicted (datasheet)") >= 2, "the inline SVGs do not name the prediction")
        ref = predict_json("--readings", str(EXAMPLE_READINGS))
        for n in EXAMPLE_NS:
            cell = f"{ref[n]['closed_form_mean_slope_dps']:.4f}"
            check(f"<tr><td>{n}</td>" in text and cell in text, f"HTML: N={n} predicted mean {cell} missing")
        # Without --predict the figures carry no prediction.
        plain = os.path.join(tmp, "plain")
        rt.run_ok(rt.EXAMPLES, "-q", "--plots", plain, "--plot-format", "svg")
        with open(os.path.join(plain, "average_slope.svg"), encoding="utf-8") as f:
            check("predicted" not in f.read(), "prediction drawn without --predict")
        rt.run_ok(rt.EXAMPLES, "-q", "--plots", plain, "--plot-format", "png")
        shaded = tinted_pixels(os.path.join(plain, "average_slope.png"), BAND_RGB)
        check(shaded < 0.001, f"a band's tint covers {shaded:.2%} of the page without --predict")
        for n in EXAMPLE_NS:
            cell = f"{ref[n]['mean_band_low_slope_dps']:.4f} &ndash; {ref[n]['mean_band_high_slope_dps']:.4f}"
            check(cell in text, f"HTML: N={n} mean band {cell} missing")


def write_campaign(folder, interval_ms, ns=(10, 100), rounds=2, rows=400, seed=5):
    """Run logs (docs/formats.md, "The run log") of a still gyro read every
    interval_ms (None: no interval_ms line; a dict N -> value sets it per N): white-noise
    yaw, seeded. Returns the folder."""
    r = random.Random(seed)
    for n in ns:
        ms = interval_ms.get(n) if isinstance(interval_ms, dict) else interval_ms
        for k in range(1, rounds + 1):
            os.makedirs(os.path.join(folder, f"n{n}"), exist_ok=True)
            with open(os.path.join(folder, f"n{n}", f"round{k}.csv"), "w") as f:
                f.write(f"# gyro-drift log v1\n# samples: {n}\n# round: {k}\n")
                if ms is not None:
                    f.write(f"# interval_ms: {ms}\n")
                f.write("seq,t_s,yaw_deg\n")
                bias, yaw = r.gauss(0.0, 0.02), 0.0
                dt = (ms if isinstance(ms, (int, float)) else 15) / 1000.0
                for i in range(rows):
                    f.write(f"{i},{i * dt:.6f},{yaw:.6f}\n")
                    yaw += bias * dt + r.gauss(0.0, 0.005 * math.sqrt(dt))
    return folder


def prediction_of(folder, *extra):
    rc, out, err = rt.run(folder, "--json", "-", "--predict", *extra)
    check(rc == 0, f"gyro-report {folder} --predict: exit {rc}; stderr:\n{err}")
    return json.loads(out)["prediction"], err


def case_reading_interval():
    with tempfile.TemporaryDirectory() as tmp:
        # Every log at 10 ms: the prediction is for 10 ms readings, as many
        # as the logs have, and equals predict's for those options.
        ten = write_campaign(os.path.join(tmp, "ten"), 10)
        pred, err = prediction_of(ten)
        check(pred["reading_interval_s"] == 0.01 and pred["reading_interval_from"] == "logs" and
              pred["reading_interval_note"] is None,
              f"10 ms logs: reading interval {pred['reading_interval_s']} from {pred['reading_interval_from']!r}, "
              f"note {pred['reading_interval_note']!r}")
        check(pred["readings"] == 400, f"readings {pred['readings']}, the logs have 400")
        check("interval" not in err, f"a note about the interval although the logs agree: {err!r}")
        out, _ = rt.run_ok("predict", "--samples", "10,100", "--rounds", "2", "--readings", "400",
                           "--reading-interval-s", "0.01", "--json", "-")
        ref = {p["samples"]: p for p in json.loads(out)["predictions"]}
        at15, _ = rt.run_ok("predict", "--samples", "10,100", "--rounds", "2", "--readings", "400",
                            "--json", "-")
        ref15 = {p["samples"]: p for p in json.loads(at15)["predictions"]}
        for s in pred["slopes"]:
            n = s["samples"]
            for key in ("closed_form_mean_slope_dps", "monte_carlo_expected_max_slope_dps", *BAND_KEYS):
                check(math.isclose(s[key], ref[n][key], rel_tol=1e-12),
                      f"10 ms: N={n} {key} = {s[key]}, predict --reading-interval-s 0.01 says {ref[n][key]}")
            check(not math.isclose(s["closed_form_mean_slope_dps"], ref15[n]["closed_form_mean_slope_dps"],
                                   rel_tol=1e-9), f"N={n}: the 10 ms prediction equals the 15 ms one")
        text, _ = rt.run_ok(ten, "--predict", "-q")
        check("400 readings 10 ms apart (the logs' interval_ms)" in text, "stdout does not say 10 ms from the logs")
        page = os.path.join(tmp, "report.html")
        rt.run_ok(ten, "--predict", "-q", "--html", page)
        with open(page, encoding="utf-8") as f:
            html_text = f.read()
        check(any(f"10 ms apart (the logs{q} interval_ms)" in html_text for q in ("'", "&#39;", "&apos;")),
              "the HTML does not say the interval came from the logs")
        # Fallbacks to the paper's 15 ms, each with a note saying why.
        cases = {
            "missing": ({10: 10, 100: None}, "no interval_ms"),
            "disagree": ({10: 10, 100: 15}, "disagree on interval_ms"),
            "fraction": (12.5, "not a whole number"),
            "garbage": ("fast", "not a number of milliseconds"),
        }
        for name, (ms, why) in cases.items():
            folder = write_campaign(os.path.join(tmp, name), ms)
            pred, err = prediction_of(folder)
            check(pred["reading_interval_s"] == 0.015 and pred["reading_interval_from"] == "paper_default",
                  f"{name}: reading interval {pred['reading_interval_s']} from {pred['reading_interval_from']!r}")
            check(why in pred["reading_interval_note"] and "15 ms" in pred["reading_interval_note"],
                  f"{name}: note {pred['reading_interval_note']!r} does not say '{why}' and 15 ms")
            check(why in err, f"{name}: no note on stderr: {err!r}")
            text, _ = rt.run_ok(folder, "--predict", "-q")
            check("15 ms apart (the paper's interval; " in text, f"{name}: stdout does not say the paper's 15 ms")
        rounds = os.path.join(rt.FIX, "paper", "regression_rounds.csv")
        out, _ = rt.run_ok("--rounds", rounds, "--json", "-", "--predict", "-q")
        pred = json.loads(out)["prediction"]
        check(pred["reading_interval_from"] == "paper_default" and "--rounds" in pred["reading_interval_note"],
              f"--rounds: {pred['reading_interval_from']!r}, {pred['reading_interval_note']!r}")


def case_errors():
    for args in (["--allan-json", "x.json"], ["--rig-model"], ["--predict-runs", "5"], ["--seed", "3"]):
        rc, _, err = rt.run(rt.EXAMPLES, *args)
        check(rc == 2 and "--predict" in err, f"{args} without --predict: exit {rc}, stderr {err!r}")
    rc, out, err = rt.run(rt.EXAMPLES, "-q", "--predict", "--allan-json", "/nonexistent/allan.json")
    check(rc == 1 and "allan.json" in err and out == "", f"missing Allan JSON: exit {rc}, stderr {err!r}")
    # A noise term missing from the Allan JSON is refused with its key named, not read as 0.
    with tempfile.TemporaryDirectory() as tmp:
        allan = os.path.join(tmp, "allan.json")
        with open(allan, "w") as f:
            json.dump({"noise_terms": {"quantization_deg": 0, "angle_random_walk_dps_per_sqrt_hz": 0.01,
                                       "rate_random_walk_dps_per_sqrt_s": 2e-4, "rate_ramp_dps2": 0}}, f)
        rc, out, err = rt.run(rt.EXAMPLES, "-q", "--predict", "--allan-json", allan)
        check(rc == 1 and allan in err and "/noise_terms/bias_instability_dps" in err and out == "",
              f"Allan JSON without bias_instability_dps: exit {rc}, stderr {err!r}")
    rc, _, err = rt.run(rt.EXAMPLES, "--predict", "--predict-runs", "0")
    check(rc == 2, f"--predict-runs 0: exit {rc}, expected 2")


def case_recommend_band():
    """recommend's band of the maximum: as many runs as its rounds need
    (gyro::max_band_runs: 4279 for 20), said in the JSON and the text, the
    expected maximum inside, each edge's accuracy stated; --mc-runs
    overrides and the coarser accuracy is said."""
    out, _ = rt.run_ok("recommend", "--max-wait-s", "0.5", "--rounds", "20", "--readings", "400", "--json", "-")
    mc = json.loads(out)["monte_carlo"]
    check(mc["runs"] == 4279 and mc["runs_from"] == "automatic", f"recommend runs {mc['runs']} from {mc['runs_from']!r}")
    check(mc["max_band_low_slope_dps"] < mc["expected_max_slope_dps"] < mc["max_band_high_slope_dps"],
          f"recommend: expected max {mc['expected_max_slope_dps']} outside its band")
    check(all(0 < v <= 0.02 for v in mc["max_band_edge_coverage_sd"]), f"coverage sd {mc['max_band_edge_coverage_sd']}")
    width = mc["max_band_high_slope_dps"] - mc["max_band_low_slope_dps"]
    check(0 < mc["max_band_high_se_slope_dps"] < 0.2 * width, f"upper edge se {mc['max_band_high_se_slope_dps']}")
    text, _ = rt.run_ok("recommend", "--max-wait-s", "0.5", "--rounds", "20", "--readings", "400", "--mc-runs", "40")
    check("Monte Carlo (40 runs, --mc-runs)" in text and "falls in" in text, f"recommend text: {text!r}")
    check("coverage +- " in text, "recommend does not say the band's accuracy")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), folders=("fixtures", "examples")))
