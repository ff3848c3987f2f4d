"""allan, allan_phase, allan_timed, noise_terms and noise_from_fit: against the committed
allantools reference (tests/fixtures/allan), gyro-report allan's JSON, and
allantools itself where it is installed."""
import csv
import math

import numpy as np
import pytest

import gyrodrift
from conftest import FIXTURES, angle_series, rate_series

TAU0 = 0.005
N = 20000


def reference(case):
    with open(FIXTURES / "allan" / "adev_reference.csv") as f:
        return [r for r in csv.DictReader(f) if r["case"] == case]


@pytest.fixture(scope="module")
def rate():
    return rate_series(N, 42, 0.07, 2e-4)


@pytest.fixture(scope="module")
def angle():
    return angle_series(N, 7, 1e-3, 0.005 / math.sqrt(TAU0), TAU0)


def check_against(curve, rows):
    by_m = {int(m): i for i, m in enumerate(curve["curve"]["m"])}
    assert len(rows) > 50
    for r in rows:
        i = by_m[int(r["m"])]
        assert math.isclose(curve["curve"]["tau_s"][i], float(r["tau_s"]), rel_tol=1e-12)
        assert math.isclose(curve["curve"]["adev_dps"][i], float(r["adev"]), rel_tol=1e-9), r["m"]
        assert curve["curve"]["terms"][i] == int(r["terms"])
        assert math.isclose(curve["curve"]["edf"][i], float(r["edf_white_rate"]), rel_tol=1e-12)
        assert math.isclose(curve["curve"]["ci_low_dps"][i], float(r["ci_low"]), rel_tol=1e-8)
        assert math.isclose(curve["curve"]["ci_high_dps"][i], float(r["ci_high"]), rel_tol=1e-8)


def test_allan_of_a_rate_equals_the_allantools_reference(rate):
    c = gyrodrift.allan(rate, TAU0, noise="white_rate")
    assert c["tau0_s"] == TAU0 and c["samples_used"] == N and not c["split"]["split"]
    check_against(c, reference("rate"))


def test_allan_phase_of_an_angle_equals_the_allantools_reference(angle):
    check_against(gyrodrift.allan_phase(angle, TAU0, noise="white_rate"), reference("angle"))


def test_allan_reads_the_callers_array_and_leaves_it_alone(rate):
    x = rate.copy()
    a = gyrodrift.allan(x, TAU0)
    np.testing.assert_array_equal(x, rate)
    # Converted inputs (a strided view, float32 -> float64 exactly, a list) give the same curve.
    wide = np.stack([rate, rate], axis=1)
    b = gyrodrift.allan(wide[:, 1], TAU0)
    np.testing.assert_array_equal(a["curve"]["adev_dps"], b["curve"]["adev_dps"])
    c = gyrodrift.allan(list(rate), TAU0)
    np.testing.assert_array_equal(a["curve"]["adev_dps"], c["curve"]["adev_dps"])


def expect_same_curve_to_rounding(a, b):
    """The curve straight from the rate against the phase kernel's: the same
    taus, terms, noise types and EDF, the deviations to rounding."""
    for key in ("tau_s", "m", "edf", "terms"):
        np.testing.assert_array_equal(a["curve"][key], b["curve"][key], err_msg=key)
    assert a["curve"]["noise"] == b["curve"]["noise"]
    for key in ("adev_dps", "ci_low_dps", "ci_high_dps"):
        np.testing.assert_allclose(a["curve"][key], b["curve"][key], rtol=1e-9, atol=0, err_msg=key)


def test_allan_overwrite_integrates_in_the_callers_array(rate):
    x = rate.copy()
    a = gyrodrift.allan(rate, TAU0)
    b = gyrodrift.allan(x, TAU0, overwrite=True)
    expect_same_curve_to_rounding(a, b)
    assert not np.array_equal(x, rate), "overwrite=True should have used the array as its work space"
    ro = rate.copy()
    ro.setflags(write=False)
    with pytest.raises(gyrodrift.InvalidArgument, match="writable"):
        gyrodrift.allan(ro, TAU0, overwrite=True)


def test_allan_is_the_same_for_any_thread_count(rate):
    a = gyrodrift.allan(rate, TAU0, threads=1)
    b = gyrodrift.allan(rate, TAU0, threads=3)
    np.testing.assert_array_equal(a["curve"]["adev_dps"], b["curve"]["adev_dps"])


def test_nan_splits_the_series_and_is_reported(rate):
    x = rate.copy()
    x[5000] = np.nan
    c = gyrodrift.allan(x, TAU0)
    assert c["split"] == {"split": True, "segments": 2, "time_gaps": 0, "non_finite": 1, "short_segments": 0}
    assert c["samples_used"] == N - 1 and c["notes"]


def test_taus_options():
    x = rate_series(4000, 3, 0.07, 0.0)
    assert list(gyrodrift.allan(x, TAU0, taus="octave")["curve"]["m"]) == [1, 2, 4, 8, 16, 32, 64, 128, 256, 512]
    assert len(gyrodrift.allan(x, TAU0, taus="decade5")["curve"]["m"]) < len(gyrodrift.allan(x, TAU0)["curve"]["m"])
    with pytest.raises(gyrodrift.InvalidArgument, match="decade20, decadeK, octave or all"):
        gyrodrift.allan(x, TAU0, taus="weekly")
    with pytest.raises(gyrodrift.InvalidArgument, match="not auto"):
        gyrodrift.allan(x, TAU0, noise="pink")
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.allan(x, -1.0)


def test_allan_timed_of_a_regular_log_equals_allan_phase(angle):
    t = np.arange(N) * TAU0
    a = gyrodrift.allan_timed(t, angle)
    b = gyrodrift.allan_phase(angle, TAU0)
    assert math.isclose(a["tau0_s"], TAU0, rel_tol=1e-12)
    np.testing.assert_allclose(a["curve"]["adev_dps"], b["curve"]["adev_dps"], rtol=1e-12)


def write_rate_stream(path, values, interval_us=5000, meta=()):
    with open(path, "w") as f:
        f.write(f"# gyro-drift rate stream v1\n# interval_us: {interval_us}\n# sensitivity_lsb_per_dps: 131\n")
        for k, v in meta:
            f.write(f"# {k}: {v}\n")
        f.write("seq,t_s,rate_dps,raw_lsb\n")
        for i, v in enumerate(values):
            f.write(f"{i},{i * interval_us / 1e6:.6f},{v:.6f},{round(v * 131)}\n")


def test_allan_and_noise_terms_equal_gyro_report_allan(tmp_path, gyro_report):
    path = tmp_path / "still.csv"
    write_rate_stream(path, rate_series(N, 11, 0.07, 2e-4))
    want = gyro_report("allan", path)
    s = gyrodrift.read_rate_stream(path)
    # gyro-report integrates its own buffer in place, as overwrite=True does:
    # exactly its numbers. Read as it is (the default), to rounding. Its
    # noise column (and so EDF and interval) is the fitted terms': allan()
    # then noise_terms() then noise_from_fit().
    read_as_is = gyrodrift.allan(s["rate_dps"], want["tau0_s"])
    expect_same_curve_to_rounding(gyrodrift.noise_from_fit(read_as_is, gyrodrift.noise_terms(read_as_is)), want)
    slope_typed = gyrodrift.allan(s["rate_dps"].copy(), want["tau0_s"], overwrite=True)
    terms = gyrodrift.noise_terms(slope_typed)
    got = gyrodrift.noise_from_fit(slope_typed, terms)
    for key in ("tau_s", "m", "adev_dps", "ci_low_dps", "ci_high_dps", "edf", "terms"):
        np.testing.assert_array_equal(got["curve"][key], want["curve"][key], err_msg=key)
    assert got["curve"]["noise"] == want["curve"]["noise"]
    assert terms["noise_terms"] == want["noise_terms"]
    assert terms["noise_terms_labelled"] == want["noise_terms_labelled"]
    # allan's fit report (the taus used, the sensor's filter, the unreliable
    # mark: apps/gyro-report/allan_fit_window.h) is the program's, not the
    # module's: the fit itself must be the same.
    report = {"tau_min_s", "tau_max_s", "taus_below_filter_bend", "filter", "reliable", "unreliable_reason"}
    assert set(want["fit"]) - set(terms["fit"]) == report
    assert terms["fit"] == {k: v for k, v in want["fit"].items() if k not in report}
    assert want["fit"]["reliable"] is True and want["fit"]["filter"] is None


def filtered_series(n, seed, bandwidth_hz, tau0_s, density):
    """White rate noise of `density` through a first-order low-pass of
    equivalent noise bandwidth B, read every tau0 (an AR(1) series)."""
    r = math.exp(-4 * bandwidth_hz * tau0_s)
    sd = density * math.sqrt(2 * bandwidth_hz)
    e = np.random.default_rng(seed).standard_normal(n) * sd * math.sqrt(1 - r * r)
    x = np.empty(n)
    x[0] = sd * np.random.default_rng(seed + 1).standard_normal()
    for i in range(1, n):
        x[i] = r * x[i - 1] + e[i]
    return x


def test_noise_terms_with_the_filter_equal_gyro_report_allan_on_a_stream_stating_it(tmp_path, gyro_report):
    # 60 s at 1 ms behind a 20 Hz filter: the stream's header states it.
    path = tmp_path / "filtered.csv"
    write_rate_stream(path, filtered_series(60_000, 3, 20.0, 0.001, 0.005), interval_us=1000,
                      meta=[("dlpf_cfg", "4"), ("dlpf_bandwidth_hz", "20")])
    want = gyro_report("allan", path)
    assert want["fit"]["filter"]["below_bend"] == "filtered_white_shape"
    s = gyrodrift.read_rate_stream(path)
    got = gyrodrift.noise_terms(gyrodrift.allan(s["rate_dps"].copy(), 0.001, overwrite=True), bandwidth_hz=20.0)
    assert got["noise_terms"] == want["noise_terms"]
    # The white level of the samples (x coth x at x = 2 B tau0 = 0.04: 1.0003).
    n = got["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
    assert math.isclose(n, 0.005, rel_tol=0.05)
    plain = gyrodrift.noise_terms(gyrodrift.allan(s["rate_dps"], 0.001))
    assert plain["noise_terms"] != got["noise_terms"]
    with pytest.raises(gyrodrift.InvalidArgument, match="bandwidth_hz"):
        gyrodrift.noise_terms({"tau_s": [1.0, 2.0], "adev_dps": [1.0, 0.7]}, bandwidth_hz=20.0)


def test_noise_from_fit_types_each_tau_by_the_dominant_term_with_allans_edf(rate):
    # Setup: the white-plus-walk series cut by a NaN into two segments, its
    # slope-typed curve, and terms whose angle random walk dominates up to
    # 2.1 s and rate random walk beyond (tau clamped to a window 0.05 .. 8 s).
    x = rate.copy()
    x[7000] = np.nan
    c = gyrodrift.allan(x, TAU0, confidence=0.9)
    assert c["confidence"] == 0.9 and len(c["segment_points"]) == 2 and sum(c["segment_points"]) == N + 1
    terms = {"quantization_deg": 0.0, "angle_random_walk_dps_per_sqrt_hz": 0.005, "bias_instability_dps": 0.0,
             "rate_random_walk_dps_per_sqrt_s": 0.005 * math.sqrt(3) / 2.1, "rate_ramp_dps2": 0.0}
    before = {k: (v.copy() if hasattr(v, "copy") else v) for k, v in c["curve"].items()}
    # Act.
    got = gyrodrift.noise_from_fit(c, {"noise_terms": terms}, tau_min_s=0.05, tau_max_s=8)
    # Check: white_rate up to the crossing at sqrt(3) N / K = 2.1 s, random walk
    # above; each EDF and interval that of allan() with that type fixed; the
    # input untouched.
    fixed = {t: gyrodrift.allan(x, TAU0, confidence=0.9, noise=t)["curve"] for t in ("white_rate", "random_walk_rate")}
    for i, tau in enumerate(got["curve"]["tau_s"]):
        want = "white_rate" if min(max(tau, 0.05), 8) < 2.1 else "random_walk_rate"
        assert got["curve"]["noise"][i] == want, tau
        for key in ("edf", "ci_low_dps", "ci_high_dps"):
            assert got["curve"][key][i] == fixed[want][key][i], (key, tau)
    assert "random_walk_rate" in got["curve"]["noise"] and got["curve"]["tau_s"][-1] > 8
    np.testing.assert_array_equal(c["curve"]["edf"], before["edf"])
    assert c["curve"]["noise"] == before["noise"]
    with pytest.raises(gyrodrift.InvalidArgument, match="segment_points"):
        gyrodrift.noise_from_fit(c["curve"], terms)
    with pytest.raises(gyrodrift.InvalidArgument, match="rate_ramp_dps2"):
        gyrodrift.noise_from_fit(c, {k: v for k, v in terms.items() if k != "rate_ramp_dps2"})
    with pytest.raises(gyrodrift.InvalidArgument, match="every noise term is 0"):
        gyrodrift.noise_from_fit(c, dict.fromkeys(terms, 0.0))
    bad_m = {**c, "curve": {**c["curve"], "m": c["curve"]["m"] * 0.5}}
    with pytest.raises(gyrodrift.InvalidArgument, match="averaging factor"):
        gyrodrift.noise_from_fit(bad_m, terms)


def test_noise_from_fit_reads_the_terms_as_predict_does(rate):
    # One reader for both (convert.h): a value that is not a number is named;
    # a Gauss-Markov key missing is 0, so its sd alone is a bias with no
    # correlation time and raises, never a bias silently dropped.
    c = gyrodrift.allan(rate, TAU0)
    terms = {"quantization_deg": 0.0, "angle_random_walk_dps_per_sqrt_hz": 0.005, "bias_instability_dps": 0.0,
             "rate_random_walk_dps_per_sqrt_s": 0.005 * math.sqrt(3) / 2.1, "rate_ramp_dps2": 0.0}
    plain = gyrodrift.noise_from_fit(c, terms)
    assert gyrodrift.noise_from_fit(c, {**terms, "gauss_markov_tau_s": 30.0})["curve"]["noise"] == \
        plain["curve"]["noise"]
    with pytest.raises(gyrodrift.InvalidArgument, match="Gauss-Markov"):
        gyrodrift.noise_from_fit(c, {**terms, "gauss_markov_sd_dps": 0.004})
    assert gyrodrift.noise_from_fit(c, {**terms, "gauss_markov_sd_dps": 0.004, "gauss_markov_tau_s": 30.0})
    for key in ("bias_instability_dps", "gauss_markov_tau_s"):
        with pytest.raises(gyrodrift.InvalidArgument, match=rf"terms\['{key}'\]: not a number"):
            gyrodrift.noise_from_fit(c, {**terms, "gauss_markov_sd_dps": 0.004, key: "fast"})
    with pytest.raises(gyrodrift.InvalidArgument, match="mapping"):
        gyrodrift.noise_from_fit(c, [0.1, 0.2])


def test_noise_terms_find_the_white_noise_they_were_given():
    # White rate noise of sd 0.07 deg/s per 5 ms sample: N = 0.07 * sqrt(0.005).
    x = rate_series(100_000, 5, 0.07, 0.0)
    t = gyrodrift.noise_terms(gyrodrift.allan(x, TAU0), fit=["quantization", "angle_random_walk",
                                                           "bias_instability"])
    n = t["noise_terms"]["angle_random_walk_dps_per_sqrt_hz"]
    assert math.isclose(n, 0.07 * math.sqrt(TAU0), rel_tol=0.05)
    assert t["noise_terms"]["angle_random_walk_deg_per_sqrt_h"] == n * 60
    assert t["fit"]["resolved"]["angle_random_walk"] is True
    assert t["noise_terms"]["rate_random_walk_dps_per_sqrt_s"] == 0.0
    with pytest.raises(gyrodrift.InvalidArgument, match="not quantization"):
        gyrodrift.noise_terms(gyrodrift.allan(x, TAU0), fit=["flicker"])
    with pytest.raises(gyrodrift.InvalidArgument, match="tau_s and adev_dps"):
        gyrodrift.noise_terms({"foo": 1})


def test_against_allantools_where_it_is_installed(rate):
    try:
        import allantools
    except ImportError:
        pytest.skip("allantools is not installed (not in Debian; pip install allantools to run this "
                    "cross-check); the committed reference tests/fixtures/allan/adev_reference.csv was checked instead")
    c = gyrodrift.allan(rate, TAU0)
    taus, adev, _, ns = allantools.oadev(rate, rate=1 / TAU0, data_type="freq", taus=c["curve"]["tau_s"])
    np.testing.assert_allclose(taus, c["curve"]["tau_s"], rtol=1e-12)
    np.testing.assert_allclose(c["curve"]["adev_dps"], adev, rtol=1e-9)
    np.testing.assert_array_equal(c["curve"]["terms"], ns)
    pt, padev, _, _ = allantools.oadev(np.cumsum(rate) * TAU0, rate=1 / TAU0, data_type="phase",
                                       taus=c["curve"]["tau_s"])
    p = gyrodrift.allan_phase(np.cumsum(rate) * TAU0, TAU0)
    np.testing.assert_allclose(p["curve"]["adev_dps"], padev[:len(p["curve"]["adev_dps"])], rtol=1e-9)


def test_noise_terms_drop_a_term_that_leads_nowhere_unless_told_not_to():
    # White noise and a floor that would lead only above 0.78 s, fitted
    # up to 0.1 s: the floor leads at no tau there.
    tau = np.logspace(-3, -1, 21)
    b = 0.0085
    curve = {"tau_s": tau, "adev_dps": np.sqrt(0.005**2 / tau + 2 * math.log(2) / math.pi * b * b)}
    fit = ["angle_random_walk", "bias_instability"]
    got = gyrodrift.noise_terms(curve, fit=fit)
    assert got["fit"]["not_leading"]["bias_instability"] is True
    assert got["fit"]["resolved"]["bias_instability"] is False
    assert got["noise_terms"]["bias_instability_dps"] == 0
    kept = gyrodrift.noise_terms(curve, fit=fit, leading_terms_only=False)
    assert kept["fit"]["not_leading"]["bias_instability"] is False
    assert kept["noise_terms"]["bias_instability_dps"] == pytest.approx(b, rel=1e-6)


def test_noise_terms_fit_a_gauss_markov_bump_as_one():
    # The exact curve of white noise and a Gauss-Markov bias (sd 0.004 deg/s
    # over 30 s; docs/allan.md, section 3), 1e-2 .. 1e4 s.
    tau = np.logspace(-2, 4, 121)
    x = tau / 30.0
    gm = 2 * 0.004**2 * 30.0 / tau * (1 - (3 - 4 * np.exp(-x) + np.exp(-2 * x)) / (2 * x))
    curve = {"tau_s": tau, "adev_dps": np.sqrt(0.005**2 / tau + gm)}
    t = gyrodrift.noise_terms(curve)
    assert t["fit"]["resolved"]["gauss_markov"] and t["fit"]["gauss_markov"]["left_out"] is None
    assert t["noise_terms"]["gauss_markov_sd_dps"] == pytest.approx(0.004, rel=0.01)
    assert t["noise_terms"]["gauss_markov_tau_s"] == pytest.approx(30.0, rel=0.02)
    assert not t["fit"]["resolved"]["bias_instability"]
    ieee = gyrodrift.noise_terms(curve, fit=["quantization", "angle_random_walk", "bias_instability",
                                             "rate_random_walk", "rate_ramp"])
    assert not ieee["fit"]["resolved"]["gauss_markov"]
    assert ieee["noise_terms"]["bias_instability_dps"] < 0.7 * 0.004
