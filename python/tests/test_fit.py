"""fit_line against numpy.polyfit, and its failures."""
import math

import numpy as np
import pytest

import gyrodrift


def polyfit_r2(t, y):
    slope, intercept = np.polyfit(t, y, 1)
    res = y - (intercept + slope * t)
    return slope, intercept, 1 - np.sum(res**2) / np.sum((y - y.mean())**2)


@pytest.mark.parametrize("n", [2, 3, 2047, 2048, 2049, 100_000])
def test_fit_line_equals_numpy_polyfit(n):
    rng = np.random.default_rng(n)
    t = np.sort(rng.uniform(0, 60, n))
    y = 0.02 + 0.013 * t + rng.normal(0, 0.01, n)
    fit = gyrodrift.fit_line(t, y)
    slope, intercept, r2 = polyfit_r2(t, y)
    assert math.isclose(fit["slope"], slope, rel_tol=1e-9)
    assert math.isclose(fit["intercept"], intercept, rel_tol=1e-9, abs_tol=1e-12)
    if n > 2:
        assert math.isclose(fit["r2"], r2, rel_tol=1e-9)
    assert fit["points"] == n


def test_fit_line_with_a_large_time_offset_stays_exact():
    # t from 1e9 s: polyfit on t - t0 is the well-conditioned reference.
    t = 1e9 + np.arange(10_000) * 0.015
    y = 3.0 + 0.002 * (t - 1e9) + np.sin(np.arange(10_000)) * 1e-3
    fit = gyrodrift.fit_line(t, y)
    slope, intercept, _ = polyfit_r2(t - 1e9, y)
    assert math.isclose(fit["slope"], slope, rel_tol=1e-8)
    assert math.isclose(fit["intercept"] + fit["slope"] * 1e9, intercept, rel_tol=1e-8)


def test_fit_line_takes_lists_float32_and_strided_views_converted_once():
    t = np.linspace(0, 1, 101)
    y = 2 * t + 1
    want = gyrodrift.fit_line(t, y)
    assert gyrodrift.fit_line(list(t), list(y)) == want
    wide = np.stack([t, y], axis=1)  # columns are strided views
    assert gyrodrift.fit_line(wide[:, 0], wide[:, 1]) == want
    f32 = gyrodrift.fit_line(t.astype(np.float32), y.astype(np.float32))
    assert math.isclose(f32["slope"], 2.0, rel_tol=1e-6)
    assert gyrodrift.fit_line(np.arange(5), np.arange(5) * 3)["slope"] == 3.0


def test_a_flat_line_has_r2_one():
    fit = gyrodrift.fit_line([0.0, 1.0, 2.0], [5.0, 5.0, 5.0])
    assert fit["slope"] == 0.0 and fit["r2"] == 1.0


def test_fit_line_failures_name_the_cause():
    with pytest.raises(gyrodrift.TooFewPoints) as e:
        gyrodrift.fit_line([1.0], [2.0])
    assert e.value.code == "too_few_points" and e.value.errc == 2
    with pytest.raises(gyrodrift.RankDeficient):
        gyrodrift.fit_line([1.0, 1.0, 1.0], [1.0, 2.0, 3.0])
    with pytest.raises(gyrodrift.InvalidArgument, match="NaN|finite"):
        gyrodrift.fit_line([0.0, 1.0, 2.0], [0.0, float("nan"), 1.0])
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.fit_line([0.0, 1.0, 2.0], [0.0, 1.0])
