"""predict (every column of gyro-report predict --json, per N),
sample_slopes, the maximum's band and recommend against gyro-report
predict / recommend (the same libgyro functions behind them)."""
import math

import numpy as np
import pytest

import gyrodrift

SAMPLES = [10, 100, 1000]


def test_predict_equals_gyro_report_predict(gyro_report):
    want = gyro_report("predict", "--samples", ",".join(map(str, SAMPLES)), "--mc-runs", "0", "--no-dlpf")
    for row in want["predictions"]:
        got = gyrodrift.predict(None, row["samples"], with_sd=True)
        assert got["closed_form_mean_slope_dps"] == row["closed_form_mean_slope_dps"]
        assert got["closed_form_sd_slope_dps"] == row["closed_form_sd_slope_dps"]
        assert got["closed_form_approximate"] is want["closed_form_approximate"]


def test_predict_with_fitted_terms_equals_gyro_report(gyro_report):
    # --arw/--bias-instability/--rrw in the units users quote -> the SI names.
    want = gyro_report("predict", "--samples", "100", "--mc-runs", "0", "--no-dlpf", "--arw", "0.4",
                       "--bias-instability", "20", "--rrw", "5")
    terms = {"angle_random_walk_dps_per_sqrt_hz": 0.4 / 60, "bias_instability_dps": 20 / 3600,
             "rate_random_walk_dps_per_sqrt_s": 5 / 3600**1.5}
    got = gyrodrift.predict(terms, 100)
    assert got["closed_form_mean_slope_dps"] == want["predictions"][0]["closed_form_mean_slope_dps"]
    assert got["closed_form_approximate"] is True


def test_the_monte_carlo_band_equals_gyro_report(gyro_report):
    want = gyro_report("predict", "--samples", "10", "--mc-runs", "300", "--no-dlpf", "--seed", "7")
    row = want["predictions"][0]
    slopes = gyrodrift.sample_slopes(None, 10, runs=300, seed=7)
    assert slopes.shape == (300,)
    assert slopes.mean() == pytest.approx(row["monte_carlo_mean_slope_dps"], rel=1e-12)
    assert gyrodrift.expected_max_of_rounds(slopes, 5) == row["monte_carlo_expected_max_slope_dps"]
    band = gyrodrift.max_of_rounds_band(slopes, 5)
    assert band["low_dps"] == row["max_band_low_slope_dps"]
    assert band["high_dps"] == row["max_band_high_slope_dps"]
    assert band["low_se_dps"] == row["max_band_low_se_slope_dps"]
    assert gyrodrift.max_band_runs(5) == 1079


def test_predict_datasheet_value_and_errors():
    assert math.isclose(gyrodrift.predict(samples=10)["closed_form_mean_slope_dps"], 0.0178, rel_tol=0.01)
    assert gyrodrift.predict(samples=10)["closed_form_sd_slope_dps"] is None
    noise = gyrodrift.noise_terms(gyrodrift.allan(np.random.default_rng(1).normal(0, 0.07, 50_000), 0.005))
    assert gyrodrift.predict(noise, 100)["closed_form_mean_slope_dps"] > 0
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.predict(samples=0)
    with pytest.raises(gyrodrift.InvalidArgument, match="none of"):
        gyrodrift.predict({"arw": 1.0}, 10)


# The columns of a row of `gyro-report predict --json`, all of which predict() gives per N.
ROW_KEYS = ("samples", "closed_form_mean_slope_dps", "monte_carlo_mean_slope_dps",
            "monte_carlo_expected_max_slope_dps", "paper_average_slope_dps", "paper_max_slope_dps",
            "closed_form_sd_slope_dps", "mean_band_low_slope_dps", "mean_band_high_slope_dps", "mean_band_from",
            "max_band_low_slope_dps", "max_band_high_slope_dps", "max_band_low_se_slope_dps",
            "max_band_high_se_slope_dps")


def assert_rows_equal(got, want):
    assert isinstance(got, list) and len(got) == len(want["predictions"])
    for g, w in zip(got, want["predictions"]):
        assert list(w) == list(ROW_KEYS), "gyro-report predict's row changed its keys"
        for k in ROW_KEYS:
            assert g[k] == w[k], (w["samples"], k, g[k], w[k])
        assert g["closed_form_approximate"] is want["closed_form_approximate"]
        assert g["monte_carlo_runs"] == want["monte_carlo_runs"]
        cov = want["max_band_edge_coverage_sd"]
        assert g["max_band_edge_coverage_sd"] == (None if cov is None else tuple(cov))


def test_predict_table_equals_gyro_report_predict_json(gyro_report):
    # Every column, the Monte Carlo ones included, on the same options: exactly equal.
    want = gyro_report("predict", "--samples", "10,20,100", "--mc-runs", "200", "--seed", "3", "--rounds", "4",
                       "--readings", "800", "--no-dlpf")
    got = gyrodrift.predict(None, [10, 20, 100], readings=800, rounds=4, with_sd=True, mc_runs=200, seed=3)
    assert_rows_equal(got, want)
    assert got[0]["paper_average_slope_dps"] == 0.0198 and got[1]["paper_average_slope_dps"] is None
    assert all(r["mean_band_from"] == "closed_form" for r in got)


def test_predict_rig_model_with_the_dlpf_and_automatic_runs_equals_gyro_report(gyro_report):
    # gyro-report's defaults: DLPF_CFG 2 and as many runs as the band needs;
    # the rig model's Gauss-Markov bias read from its JSON's noise_terms.
    bandwidth = gyro_report("recommend", "--max-wait-s", "1", "--mc-runs", "0")["dlpf"]["bandwidth_hz"]
    want = gyro_report("predict", "--rig-model", "--samples", "10,50,200", "--readings", "400", "--rounds", "3",
                       "--interval-s", "0.002")
    terms = want["noise_terms"]
    assert terms["gauss_markov_sd_dps"] > 0 and terms["gauss_markov_tau_s"] > 0
    options = dict(sample_interval_s=0.002, readings=400, rounds=3, with_sd=True, mc_runs=None,
                   dlpf_bandwidth_hz=bandwidth)
    got = gyrodrift.predict(want, [10, 50, 200], **options)
    assert want["monte_carlo_runs"] == gyrodrift.max_band_runs(3) and want["monte_carlo_runs_from"] == "automatic"
    assert_rows_equal(got, want)
    assert all(r["paper_average_slope_dps"] is None for r in got)  # not the paper's 5 ms
    # The keywords given as the JSON has them change nothing; given 0 they take the bias out.
    assert gyrodrift.predict(want, [10, 50, 200], gauss_markov_sd_dps=terms["gauss_markov_sd_dps"],
                             gauss_markov_tau_s=terms["gauss_markov_tau_s"], **options) == got
    without = gyrodrift.predict(want, [10, 50, 200], gauss_markov_sd_dps=0.0, **options)
    assert all(w["closed_form_mean_slope_dps"] < g["closed_form_mean_slope_dps"] for w, g in zip(without, got))


def test_a_gauss_markov_bias_in_the_terms_dict():
    # The keys noise_terms()'s "noise_terms" dict (and allan --json) carry:
    # the same numbers as the keywords, for predict, sample_slopes and recommend.
    base = {"angle_random_walk_dps_per_sqrt_hz": 0.005}
    gm = dict(base, gauss_markov_sd_dps=0.01, gauss_markov_tau_s=2.0)
    kw = dict(gauss_markov_sd_dps=0.01, gauss_markov_tau_s=2.0)
    row = gyrodrift.predict(gm, 100, readings=400, with_sd=True, mc_runs=50)
    assert row == gyrodrift.predict(base, 100, readings=400, with_sd=True, mc_runs=50, **kw)
    plain = gyrodrift.predict(base, 100, readings=400, with_sd=True, mc_runs=50)
    assert row["closed_form_mean_slope_dps"] > 1.2 * plain["closed_form_mean_slope_dps"]
    assert row["closed_form_approximate"] is False  # exact, unlike a bias instability B
    assert np.array_equal(gyrodrift.sample_slopes(gm, 100, runs=20, readings=400),
                          gyrodrift.sample_slopes(base, 100, runs=20, readings=400, **kw))
    assert gyrodrift.recommend(gm, max_wait_s=2, readings=400) == \
        gyrodrift.recommend(base, max_wait_s=2, readings=400, **kw)
    # Inside a noise_terms() result, and alone (the other terms 0).
    assert gyrodrift.predict({"noise_terms": gm}, 100, readings=400) == gyrodrift.predict(gm, 100, readings=400)
    only = gyrodrift.predict({"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": 2.0}, 100, readings=400)
    assert only["closed_form_mean_slope_dps"] > 0


@pytest.mark.parametrize("terms, match", [
    ({"angle_random_walk_dps_per_sqrt_hz": 0.005, "gauss_markov_sd_dps": 0.01}, "Gauss-Markov"),
    ({"gauss_markov_sd_dps": 0.01, "gauss_markov_tau_s": -1.0}, "Gauss-Markov"),
    ({"gauss_markov_sd_dps": -0.01, "gauss_markov_tau_s": 2.0}, "Gauss-Markov"),
    ({"gauss_markov_sd_dps": float("nan"), "gauss_markov_tau_s": 2.0}, "Gauss-Markov"),
    ({"gauss_markov_sd_dps": "0.01", "gauss_markov_tau_s": 2.0}, r"terms\['gauss_markov_sd_dps'\]: not a number"),
])
def test_a_bad_gauss_markov_bias_raises_invalid_argument(terms, match):
    for call in (lambda: gyrodrift.predict(terms, 10, readings=50),
                 lambda: gyrodrift.sample_slopes(terms, 10, runs=5, readings=50),
                 lambda: gyrodrift.recommend(terms, max_wait_s=1, readings=50)):
        with pytest.raises(gyrodrift.InvalidArgument, match=match):
            call()
    with pytest.raises(gyrodrift.InvalidArgument, match="Gauss-Markov"):
        gyrodrift.predict(None, 10, readings=50, gauss_markov_sd_dps=0.01)  # the keyword alone, no tau


def test_predict_bands_paper_columns_and_seed():
    rows = gyrodrift.predict(None, [10, 11, 50, 100, 500, 1000, 2000], readings=400, rounds=3, with_sd=True)
    paper = {10: (0.0198, 0.0755), 50: (0.0193, 0.0307), 100: (0.0072, 0.0196), 500: (0.0053, 0.0104),
             1000: (0.0033, 0.0070)}
    for r in rows:
        want = paper.get(r["samples"], (None, None))
        assert (r["paper_average_slope_dps"], r["paper_max_slope_dps"]) == want, r["samples"]
        se = r["closed_form_sd_slope_dps"] / math.sqrt(3)
        assert r["mean_band_low_slope_dps"] == pytest.approx(r["closed_form_mean_slope_dps"] - se, rel=1e-14)
        assert r["mean_band_high_slope_dps"] == pytest.approx(r["closed_form_mean_slope_dps"] + se, rel=1e-14)
        assert r["monte_carlo_mean_slope_dps"] is None and r["monte_carlo_runs"] == 0
    # Without the closed form's sd the band takes the Monte Carlo's; the draws are the seed's.
    a = gyrodrift.predict(None, 10, readings=400, mc_runs=100, seed=5)
    assert a["mean_band_from"] == "monte_carlo"
    slopes = gyrodrift.sample_slopes(None, 10, runs=100, seed=5, readings=400)
    se = slopes.std(ddof=1) / math.sqrt(5)
    assert a["mean_band_low_slope_dps"] == pytest.approx(a["closed_form_mean_slope_dps"] - se, rel=1e-12)
    assert a["monte_carlo_expected_max_slope_dps"] == gyrodrift.expected_max_of_rounds(slopes, 5)
    assert gyrodrift.predict(None, 10, readings=400, mc_runs=100, seed=5) == a
    assert gyrodrift.predict(None, 10, readings=400, mc_runs=100, seed=6)["monte_carlo_mean_slope_dps"] != \
        a["monte_carlo_mean_slope_dps"]


@pytest.mark.parametrize("kwargs, match", [
    ({"samples": [10, 0]}, "N = 0"),
    ({"samples": 10, "mc_runs": -1}, "Monte Carlo runs"),
    ({"samples": 10, "rounds": 0}, "rounds"),
    ({"samples": "10"}, "samples: expected an int N or a sequence"),
    ({"samples": [10, 2.5]}, r"samples\[1\]: expected a whole N"),
    ({"samples": 10, "readings": 1}, "readings"),
])
def test_predict_bad_arguments_raise_invalid_argument(kwargs, match):
    with pytest.raises(gyrodrift.InvalidArgument, match=match) as e:
        gyrodrift.predict(None, **kwargs)
    assert isinstance(e.value, gyrodrift.Error) and e.value.code == "invalid_argument"


def test_recommend_equals_gyro_report_recommend(gyro_report):
    want = gyro_report("recommend", "--max-wait-s", "1", "--mc-runs", "0", "--no-dlpf")["recommendation"]
    got = gyrodrift.recommend(max_wait_s=1)
    for k in ("samples", "sample_interval_s", "wait_s", "expected_slope_dps", "target_reached",
              "floor_slope_dps", "approximate"):
        assert got[k] == want[k], k
    assert want["best_wait_s"] is None and got["best_wait_s"] == math.inf  # JSON has no infinity
    t = gyrodrift.recommend(target_slope_dps=0.005)
    assert t["target_reached"] and t["expected_slope_dps"] <= 0.005
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.recommend()
