#!/usr/bin/python3
"""Process-level tests of gyro-report --predict: the noise model's predicted
slope overlaid on the main report (Fig. 8 and 9, the text summary, the JSON
key "prediction" and the HTML).

    check_prediction.py --exe build/.../gyro-report --fixtures tests/fixtures \
                        --examples examples/campaign CASE

The predicted numbers are checked against the separate `gyro-report predict
--json` run with the same N, rounds, readings and Monte Carlo runs (same
code path, same seed: equal to the last bit), and for sanity against the
DESIGN.md section 5 closed form for white noise only; the existing JSON keys
must be unchanged by --predict. Figures: the PNG decodes (check_figures.py's
decoder), the SVG's <desc> names the "measured" and "predicted (model ...)"
series. Standard library only (Debian's /usr/bin/python3). Exit 0 when the
case passes, otherwise 1 with a message.
"""

import argparse
import json
import math
import os
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import check_figures as cf  # noqa: E402  (the PNG decoder, SVG checks, run helpers)
from check_figures import Failure, check  # noqa: E402

EXAMPLE_NS = [10, 50, 100, 500, 1000]
EXAMPLE_READINGS = 3000  # rows per log in examples/campaign
MC_RUNS = 40             # --predict-runs default


def predict_json(*extra):
    out, _ = cf.run_ok("predict", "--samples", ",".join(str(n) for n in EXAMPLE_NS), "--json", "-", *extra)
    return {p["samples"]: p for p in json.loads(out)["predictions"]}


def report_json(*extra):
    out, _ = cf.run_ok(cf.EXAMPLES, "-q", "--json", "-", *extra)
    return json.loads(out)


def check_matches(pred, ref, what):
    slopes = {s["samples"]: s for s in pred["slopes"]}
    check(sorted(slopes) == EXAMPLE_NS, f"{what}: predicted N {sorted(slopes)}, expected {EXAMPLE_NS}")
    for n in EXAMPLE_NS:
        for key in ("closed_form_mean_slope_dps", "monte_carlo_mean_slope_dps", "monte_carlo_expected_max_slope_dps"):
            a, b = slopes[n][key], ref[n][key]
            check(a is not None and b is not None and math.isclose(a, b, rel_tol=1e-12, abs_tol=0.0),
                  f"{what}: N={n} {key} = {a}, gyro-report predict says {b}")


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
    check(pred["readings"] == EXAMPLE_READINGS, f"readings {pred['readings']}, the logs have {EXAMPLE_READINGS}")
    ref = predict_json("--readings", str(EXAMPLE_READINGS), "--rounds", "5", "--mc-runs", str(MC_RUNS))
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
    # A different seed and run count reach predict the same way.
    pred2 = report_json("--predict", "--seed", "7", "--predict-runs", "20")["prediction"]
    ref2 = predict_json("--readings", str(EXAMPLE_READINGS), "--mc-runs", "20", "--seed", "7")
    check_matches(pred2, ref2, "report --predict --seed 7 --predict-runs 20")


def case_rounds_and_models():
    rounds = os.path.join(cf.FIX, "paper", "regression_rounds.csv")
    out, _ = cf.run_ok("--rounds", rounds, "--json", "-", "--predict", "--rig-model", "-q")
    pred = json.loads(out)["prediction"]
    check(pred["model"] == "rig model", f"model {pred['model']!r}")
    check(pred["readings"] == 4000, f"--rounds has no points: readings {pred['readings']}, expected 4000")
    ref = predict_json("--rig-model", "--mc-runs", str(MC_RUNS))
    check_matches(pred, ref, "--rounds --predict --rig-model")
    with tempfile.TemporaryDirectory() as tmp:
        allan = os.path.join(tmp, "allan.json")
        with open(allan, "w") as f:
            json.dump({"noise_terms": {"angle_random_walk_dps_per_sqrt_hz": 0.01,
                                       "rate_random_walk_dps_per_sqrt_s": 2e-4}}, f)
        pred = report_json("--predict", "--allan-json", allan)["prediction"]
        check(pred["model"] == "Allan fit", f"model {pred['model']!r}")
        ref = predict_json("--allan-json", allan, "--readings", str(EXAMPLE_READINGS), "--mc-runs", str(MC_RUNS))
        check_matches(pred, ref, "--predict --allan-json")


def case_text_summary():
    out, _ = cf.run_ok(cf.EXAMPLES, "-q", "--predict")
    check("Prediction (model datasheet" in out, "no prediction table on stdout")
    ref = predict_json("--readings", str(EXAMPLE_READINGS), "--mc-runs", str(MC_RUNS))
    plain = report_json()
    measured = {c["samples"]: c for c in plain["conditions"]}
    lines = out[out.index("Prediction (model"):].splitlines()
    rows = {}
    for line in lines[2:]:
        parts = line.split()
        if len(parts) == 5 and parts[0].isdigit():
            rows[int(parts[0])] = [float(v) for v in parts[1:]]
    check(sorted(rows) == EXAMPLE_NS, f"prediction table rows for N {sorted(rows)}")
    for n, (avg, mean, mx, pmax) in rows.items():
        check(abs(avg - measured[n]["average"]["slope"]) <= 5e-5, f"N={n}: measured average {avg}")
        check(abs(mx - measured[n]["max_slope"]) <= 5e-5, f"N={n}: measured max {mx}")
        check(abs(mean - ref[n]["closed_form_mean_slope_dps"]) <= 5e-5, f"N={n}: predicted mean {mean}")
        check(abs(pmax - ref[n]["monte_carlo_expected_max_slope_dps"]) <= 5e-5, f"N={n}: predicted max {pmax}")
    plain_out, _ = cf.run_ok(cf.EXAMPLES, "-q")
    check("Prediction" not in plain_out, "the prediction is printed without --predict")


def case_figures_and_html():
    with tempfile.TemporaryDirectory() as tmp:
        figs = os.path.join(tmp, "fig")
        page = os.path.join(tmp, "report.html")
        cf.run_ok(cf.EXAMPLES, "-q", "--predict", "--plots", figs, "--plot-format", "png,svg", "--html", page)
        for stem in ("average_slope", "max_slope"):
            cf.check_png(os.path.join(figs, stem + ".png"))
            cf.check_svg(os.path.join(figs, stem + ".svg"), ["measured", "predicted (model datasheet)"])
        cf.check_svg(os.path.join(figs, "yaw_n10.svg"), ["Round 1"])
        with open(page, encoding="utf-8") as f:
            text = f.read()
        cf.check_self_contained(text, page)
        check('<table id="prediction">' in text, "no prediction table in the HTML")
        check(text.count("predicted (model datasheet)") >= 2, "the inline SVGs do not name the prediction")
        ref = predict_json("--readings", str(EXAMPLE_READINGS), "--mc-runs", str(MC_RUNS))
        for n in EXAMPLE_NS:
            cell = f"{ref[n]['closed_form_mean_slope_dps']:.4f}"
            check(f"<tr><td>{n}</td>" in text and cell in text, f"HTML: N={n} predicted mean {cell} missing")
        # Without --predict the figures carry no prediction.
        plain = os.path.join(tmp, "plain")
        cf.run_ok(cf.EXAMPLES, "-q", "--plots", plain, "--plot-format", "svg")
        with open(os.path.join(plain, "average_slope.svg"), encoding="utf-8") as f:
            check("predicted" not in f.read(), "prediction drawn without --predict")


def case_errors():
    for args in (["--allan-json", "x.json"], ["--rig-model"], ["--predict-runs", "5"], ["--seed", "3"]):
        rc, _, err = cf.run(cf.EXAMPLES, *args)
        check(rc == 2 and "--predict" in err, f"{args} without --predict: exit {rc}, stderr {err!r}")
    rc, out, err = cf.run(cf.EXAMPLES, "-q", "--predict", "--allan-json", "/nonexistent/allan.json")
    check(rc == 1 and "allan.json" in err and out == "", f"missing Allan JSON: exit {rc}, stderr {err!r}")
    rc, _, err = cf.run(cf.EXAMPLES, "--predict", "--predict-runs", "0")
    check(rc == 2, f"--predict-runs 0: exit {rc}, expected 2")


def main():
    cases = {k[5:]: v for k, v in globals().items() if k.startswith("case_")}
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--exe", required=True)
    ap.add_argument("--fixtures", required=True)
    ap.add_argument("--examples", required=True, help="examples/campaign (5 N x 5 rounds, 3000 rows a log)")
    ap.add_argument("case", choices=sorted(cases))
    a = ap.parse_args()
    cf.EXE, cf.FIX, cf.EXAMPLES = os.path.abspath(a.exe), os.path.abspath(a.fixtures), os.path.abspath(a.examples)
    try:
        cases[a.case]()
    except Failure as e:
        print(f"FAIL {a.case}: {e}", file=sys.stderr)
        return 1
    print(f"ok {a.case}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
