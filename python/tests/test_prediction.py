"""predict, sample_slopes, the maximum's band and recommend against
gyro-report predict / recommend (the same libgyro functions behind them)."""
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
