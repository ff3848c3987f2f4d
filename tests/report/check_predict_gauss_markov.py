#!/usr/bin/env python3
"""Process-level tests of a fitted Gauss-Markov bias in `gyro-report predict
--allan-json` and `recommend --allan-json`.

The allan JSON's "noise_terms" object may carry gauss_markov_sd_dps and
gauss_markov_tau_s (what allan writes once it fits that bias); a file
without them (written before) still reads, with no such bias. The files are
written here by hand (one also from `gyro-report allan --json` of a
generated white-noise stream, its Gauss-Markov keys taken out), so the
expected numbers need no fit: a file stating the rig model's own terms and
bias must give `predict --rig-model`'s numbers to the last bit (the bias
enters the closed form and the Monte Carlo exactly, through the same code),
and a bias that decorrelates within the run must raise the slopes.

Usage: check_predict_gauss_markov.py --exe PATH/gyro-report CASE
"""
import json
import math
import os
import random
import sys

import reporttest as rt
from reporttest import check

# A short protocol keeps every run cheap (also under ASan): 400 readings, 300 runs.
LIGHT = ["--samples", "10,100", "--readings", "400", "--mc-runs", "300", "--seed", "4"]
TERMS = {"quantization_deg": 0, "angle_random_walk_dps_per_sqrt_hz": 0.005, "bias_instability_dps": 0,
         "rate_random_walk_dps_per_sqrt_s": 0, "rate_ramp_dps2": 0}
# Decorrelates in a third of the 6 s run, so that it shows in every row.
GM = {"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": 2.0}


def path(name):
    return os.path.join(rt.TMP, name)


def write_allan_json(name, terms):
    """An allan --json document with `terms` as its "noise_terms" (other keys as allan writes some)."""
    p = path(name)
    with open(p, "w") as f:
        json.dump({"source": "written by the test", "noise_terms": terms}, f)
    return p


def run(*args, expect=0):
    p = rt.run(*args)
    check(p.returncode == expect, f"{' '.join(args)}: exit {p.returncode}, expected {expect}\n"
          f"stdout: {p.stdout[:2000]}\nstderr: {p.stderr[:2000]}")
    return p


def predict(*args):
    return json.loads(run("predict", *args, "--json", "-").stdout)


def case_fitted_bias_enters_the_prediction():
    """The same terms with and without the Gauss-Markov keys: every band and
    mean is higher with them, the JSON states them, and the text names the
    bias as a fitted Gauss-Markov process (not the rig model's)."""
    with_gm = write_allan_json("gm.json", dict(TERMS, **GM))
    without = write_allan_json("plain.json", TERMS)
    # N = 100 and 1000 (waits of 0.5 and 5 s): the white noise's bias error no longer hides the bias.
    light = LIGHT[2:] + ["--samples", "100,1000"]
    a, b = predict("--allan-json", with_gm, *light), predict("--allan-json", without, *light)
    check(a["noise_terms"]["gauss_markov_sd_dps"] == 0.01 and a["noise_terms"]["gauss_markov_tau_s"] == 2.0,
          f"the fitted bias is not in predict's noise_terms: {a['noise_terms']}")
    check(b["noise_terms"]["gauss_markov_sd_dps"] == 0, f"no bias in the file, yet: {b['noise_terms']}")
    for ra, rb in zip(a["predictions"], b["predictions"]):
        n = ra["samples"]
        for key in ("closed_form_mean_slope_dps", "monte_carlo_mean_slope_dps", "mean_band_low_slope_dps",
                    "mean_band_high_slope_dps", "max_band_low_slope_dps", "max_band_high_slope_dps"):
            check(ra[key] > 1.2 * rb[key], f"N={n} {key}: {ra[key]} with the bias, {rb[key]} without")
    check(a["closed_form_approximate"] is False, "a Gauss-Markov bias made the closed form 'approximate'")
    text = run("predict", "--allan-json", with_gm, *light).stdout
    check("Gauss-Markov, sd 0.01 deg/s over 2 s (fitted to the Allan curve;" in text,
          f"predict text does not name the fitted Gauss-Markov bias:\n{text}")
    check("exact in the model" not in text, f"a fitted bias called the rig model's:\n{text}")
    plain = run("predict", "--allan-json", without, *light).stdout
    check("Gauss-Markov" not in plain and "bias instability B" in plain, f"no bias in the file, yet:\n{plain}")
    # recommend takes it too: a higher slope at the same wait.
    rec = [json.loads(run("recommend", "--max-wait-s", "1", "--readings", "400", "--mc-runs", "0",
                          "--allan-json", f, "--json", "-").stdout) for f in (with_gm, without)]
    check(rec[0]["recommendation"]["expected_slope_dps"] > 1.2 * rec[1]["recommendation"]["expected_slope_dps"],
          f"recommend ignores the bias: {rec[0]['recommendation']} vs {rec[1]['recommendation']}")
    check(rec[0]["noise_terms"]["gauss_markov_tau_s"] == 2.0, f"recommend's noise_terms: {rec[0]['noise_terms']}")
    rtext = run("recommend", "--max-wait-s", "1", "--readings", "400", "--mc-runs", "0", "--allan-json",
                with_gm).stdout
    check("Gauss-Markov, sd 0.01 deg/s over 2 s (fitted" in rtext, f"recommend text:\n{rtext}")


def case_rig_terms_in_a_file_give_the_rig_model():
    """A file stating the rig model's terms and Gauss-Markov bias (as
    predict --rig-model --json gives them, shortest round trip) predicts
    exactly what --rig-model does: the bias enters exactly."""
    rig = predict("--rig-model", *LIGHT)
    nt = rig["noise_terms"]
    check(nt["gauss_markov_sd_dps"] > 0, f"the rig model has no Gauss-Markov bias: {nt}")
    terms = dict(TERMS, angle_random_walk_dps_per_sqrt_hz=nt["angle_random_walk_dps_per_sqrt_hz"],
                 rate_random_walk_dps_per_sqrt_s=nt["rate_random_walk_dps_per_sqrt_s"],
                 bias_instability_dps=nt["bias_instability_dps"],
                 gauss_markov_sd_dps=nt["gauss_markov_sd_dps"], gauss_markov_tau_s=nt["gauss_markov_tau_s"])
    got = predict("--allan-json", write_allan_json("rig.json", terms), *LIGHT)
    check(got["predictions"] == rig["predictions"],
          f"the rig's terms from a file predict otherwise:\n{got['predictions']}\n{rig['predictions']}")
    # --bias-instability replaces the file's process by the B given, as it does the rig model's.
    over = predict("--allan-json", write_allan_json("rig2.json", terms), "--bias-instability", "10", *LIGHT)
    check(over["noise_terms"]["gauss_markov_sd_dps"] == 0 and over["closed_form_approximate"] is True,
          f"--bias-instability kept the file's Gauss-Markov bias: {over['noise_terms']}")


def case_old_file_without_the_keys():
    """An allan --json file without the Gauss-Markov keys (as allan wrote
    before it fitted that bias) still reads: no such bias, the same numbers
    as the terms given on the command line."""
    r = random.Random(8)
    tau0, n_dps = 0.005, 0.005
    stream = path("still.csv")
    with open(stream, "w") as f:
        f.write("t_s,rate_dps\n")
        for k in range(20_000):
            f.write(f"{k * tau0:.6f},{n_dps / math.sqrt(tau0) * r.gauss(0.0, 1.0)!r}\n")
    fitted = path("fitted.json")
    run("allan", stream, "--json", fitted, "-q")
    with open(fitted) as f:
        doc = json.load(f)
    for key in GM:
        doc["noise_terms"].pop(key, None)
    old = path("old_allan.json")
    with open(old, "w") as f:
        json.dump(doc, f)
    got = predict("--allan-json", old, *LIGHT)
    check(got["noise_terms"]["gauss_markov_sd_dps"] == 0 and got["noise_terms"]["gauss_markov_tau_s"] == 0,
          f"an old file read with a Gauss-Markov bias: {got['noise_terms']}")
    check(all(p["closed_form_mean_slope_dps"] > 0 for p in got["predictions"]), f"{got['predictions']}")
    # The same five terms by hand, no keys: the same rows.
    hand = write_allan_json("hand.json", {k: doc["noise_terms"][k] for k in TERMS})
    check(predict("--allan-json", hand, *LIGHT)["predictions"] == got["predictions"], "old file: other numbers")
    text = run("predict", "--allan-json", old, *LIGHT).stdout
    check("Gauss-Markov" not in text, f"an old file's text names a Gauss-Markov bias:\n{text}")
    run("recommend", "--max-wait-s", "1", "--mc-runs", "0", "--allan-json", old)


def case_bad_gauss_markov_key_is_refused():
    """A Gauss-Markov key that is negative, null, not a number, or an sd
    without a correlation time: exit 1, the file and the key named, for both
    commands; never read as no bias."""
    bad = [({"gauss_markov_sd_dps": -0.01, "gauss_markov_tau_s": 2.0}, "gauss_markov_sd_dps", "non-negative"),
           ({"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": -2.0}, "gauss_markov_tau_s", "non-negative"),
           ({"gauss_markov_sd_dps": None, "gauss_markov_tau_s": 2.0}, "gauss_markov_sd_dps", "null"),
           ({"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": "2"}, "gauss_markov_tau_s", "not a number"),
           ({"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": 0}, "gauss_markov_tau_s", "correlation time"),
           ({"gauss_markov_sd_dps": 0.01}, "gauss_markov_tau_s", "missing")]
    for i, (gm, key, why) in enumerate(bad):
        f = write_allan_json(f"bad{i}.json", dict(TERMS, **gm))
        for cmd in (["predict", "--mc-runs", "0"], ["recommend", "--max-wait-s", "1", "--mc-runs", "0"]):
            p = run(*cmd, "--allan-json", f, expect=1)
            check(f in p.stderr and f"/noise_terms/{key}" in p.stderr and why in p.stderr,
                  f"{cmd[0]} {gm}: the file, /noise_terms/{key} or {why!r} not said: {p.stderr!r}")
            check(not p.stdout.strip(), f"{cmd[0]} {gm}: printed a prediction anyway: {p.stdout[:300]}")


def case_help():
    for cmd in ("predict", "recommend"):
        h = " ".join(run(cmd, "--help").stdout.split())
        check("gauss_markov_sd_dps and gauss_markov_tau_s" in h, f"{cmd} --help does not say the keys")


if __name__ == "__main__":
    sys.exit(rt.main(__doc__, globals(), timeout_s=300, tmp_prefix="predict_gm_"))
