"""read_log, read_rate_stream, fit_run, aggregate and campaign_report against
the C++ results on the committed fixtures and examples/campaign."""
import math

import numpy as np
import pytest

import gyrodrift
from conftest import EXAMPLES, FIXTURES, load_json, parse_csv_columns

REL = 1e-9


def close_tree(got, want, path="$", rel=REL):
    """Same keys and strings; numbers equal within `rel` (0: exactly)."""
    if isinstance(want, dict):
        assert set(got) == set(want), f"{path}: keys {sorted(got)} != {sorted(want)}"
        for k in want:
            close_tree(got[k], want[k], f"{path}.{k}", rel)
    elif isinstance(want, list):
        assert len(got) == len(want), f"{path}: {len(got)} items, expected {len(want)}"
        for i, (g, w) in enumerate(zip(got, want)):
            close_tree(g, w, f"{path}[{i}]", rel)
    elif want is None or isinstance(want, (str, bool)):
        assert got == want, f"{path}: {got!r} != {want!r}"
    elif isinstance(want, int) and not isinstance(want, bool):
        assert got == want and isinstance(got, int), f"{path}: {got!r} != {want!r}"
    elif rel == 0:
        assert got == want, f"{path}: {got!r} != {want!r} (exactly)"
    else:
        assert math.isclose(got, want, rel_tol=rel, abs_tol=1e-15), f"{path}: {got!r} != {want!r}"


def relative_sources(report, base):
    for c in report["conditions"]:
        for r in c["runs"]:
            r["source"] = str(__import__("pathlib").Path(r["source"]).relative_to(base))
    return report


def test_read_log_gives_every_row_and_the_metadata():
    path = FIXTURES / "campaign" / "n10" / "z_first.csv"
    log = gyrodrift.read_log(path)
    want = parse_csv_columns(path, ["t_s", "yaw_deg"])
    assert log["t_s"].dtype == np.float64 and log["t_s"].ndim == 1
    np.testing.assert_array_equal(log["t_s"], want["t_s"])
    np.testing.assert_array_equal(log["yaw_deg"], want["yaw_deg"])
    assert log["samples"] == 10 and log["round"] == 1
    assert list(log["metadata"]) == ["samples", "round"]
    assert log["metadata"]["samples"] == "10"
    assert log["columns"] == ["seq", "t_s", "yaw_deg"]
    assert list(log["other_columns"]) == ["seq"]
    np.testing.assert_array_equal(log["other_columns"]["seq"], parse_csv_columns(path, ["seq"])["seq"])
    assert log["warnings"] == []
    assert log["source"] == str(path)


def test_read_log_keeps_extra_metadata_in_order(tmp_path):
    p = tmp_path / "x.csv"
    p.write_text("# samples: 5\n# port: /dev/ttyUSB0\n# round: 2\n# interval_ms: 15\nt_s,yaw_deg,temp\n"
                 "0,0.5,20\n0.015,0.25,21\n")
    log = gyrodrift.read_log(str(p))
    assert list(log["metadata"].items()) == [("samples", "5"), ("port", "/dev/ttyUSB0"), ("round", "2"),
                                             ("interval_ms", "15")]
    assert log["columns"] == ["t_s", "yaw_deg", "temp"]
    np.testing.assert_array_equal(log["yaw_deg"], [0.5, 0.25])
    np.testing.assert_array_equal(log["other_columns"]["temp"], [20.0, 21.0])


def test_read_log_leaves_out_other_columns_that_are_not_numbers_with_a_warning(tmp_path):
    p = tmp_path / "x.csv"
    p.write_text("# samples: 5\n# round: 2\nt_s,yaw_deg,note\n0,0.5,ok\n0.015,0.25,late\n")
    log = gyrodrift.read_log(str(p))
    np.testing.assert_array_equal(log["yaw_deg"], [0.5, 0.25])
    assert log["other_columns"] == {}
    assert len(log["warnings"]) == 1 and "other columns not read" in log["warnings"][0]
    assert "x.csv:" in log["warnings"][0]


def test_read_log_of_a_cut_log_keeps_other_columns_in_line():
    log = gyrodrift.read_log(FIXTURES / "truncated" / "run.csv")
    assert len(log["other_columns"]["seq"]) == len(log["t_s"]) == 499


def test_read_log_of_a_cut_log_warns_with_file_and_line():
    log = gyrodrift.read_log(FIXTURES / "truncated" / "run.csv")
    assert len(log["t_s"]) == 499
    assert len(log["warnings"]) == 1 and "run.csv:" in log["warnings"][0]
    assert "dropped" in log["warnings"][0]


def test_read_rate_stream_reads_lost_slots_as_nan(tmp_path):
    p = tmp_path / "still.csv"
    p.write_text("# gyro-drift rate stream v1\n# interval_us: 5000\n# sensitivity_lsb_per_dps: 131\n"
                 "seq,t_s,rate_dps,raw_lsb\n0,0.000000,1.129771,148\n1,0.005000,nan,nan\n"
                 "2,0.010000,-0.007634,-1\n")
    s = gyrodrift.read_rate_stream(p)
    np.testing.assert_array_equal(s["t_s"], [0.0, 0.005, 0.01])
    assert s["rate_dps"][0] == 1.129771 and math.isnan(s["rate_dps"][1]) and s["rate_dps"][2] == -0.007634
    assert s["interval_us"] == 5000.0
    assert s["metadata"]["sensitivity_lsb_per_dps"] == "131"


def test_read_rate_stream_of_another_logger_without_interval(tmp_path):
    p = tmp_path / "other.csv"
    p.write_text("# exported by some logger\nrate_dps,t_s\n0.5,0\n0.25,0.01\n")
    s = gyrodrift.read_rate_stream(p)
    assert s["interval_us"] is None
    np.testing.assert_array_equal(s["rate_dps"], [0.5, 0.25])


def test_fit_run_equals_numpy_polyfit_of_the_drift_error():
    path = EXAMPLES / "campaign" / "n10" / "round1.csv"
    fit = gyrodrift.fit_run(path)
    cols = parse_csv_columns(path, ["t_s", "yaw_deg"])
    slope, intercept = np.polyfit(cols["t_s"], np.abs(cols["yaw_deg"]), 1)
    assert math.isclose(fit["slope"], slope, rel_tol=1e-9)
    assert math.isclose(fit["intercept"], intercept, rel_tol=1e-9)
    e = np.abs(cols["yaw_deg"])
    res = e - (intercept + slope * cols["t_s"])
    r2 = 1 - np.sum(res**2) / np.sum((e - e.mean())**2)
    assert math.isclose(fit["r2"], r2, rel_tol=1e-9)
    assert fit["points"] == len(e) and fit["samples"] == 10 and fit["round"] == 1


def test_fit_run_with_a_target():
    path = EXAMPLES / "campaign" / "n10" / "round1.csv"
    cols = parse_csv_columns(path, ["t_s", "yaw_deg"])
    fit = gyrodrift.fit_run(path, target_deg=0.1)
    slope, intercept = np.polyfit(cols["t_s"], np.abs(cols["yaw_deg"] - 0.1), 1)
    assert math.isclose(fit["slope"], slope, rel_tol=1e-9)


def test_campaign_report_on_the_fixtures_is_the_expected_json():
    got = relative_sources(gyrodrift.campaign_report(FIXTURES / "campaign"), FIXTURES)
    close_tree(got, load_json("campaign.expected.json"))


def test_campaign_report_with_one_condition_has_no_reduction():
    got = relative_sources(gyrodrift.campaign_report([FIXTURES / "truncated"]), FIXTURES)
    close_tree(got, load_json("truncated.expected.json"))
    assert "reduction" not in got


def test_campaign_report_on_examples_is_gyro_report_json_exactly(gyro_report):
    want = gyro_report(EXAMPLES / "campaign")
    got = gyrodrift.campaign_report(EXAMPLES / "campaign")
    close_tree(got, want, rel=0)


def test_aggregate_of_fit_runs_is_gyro_report_json_exactly(gyro_report):
    logs = gyrodrift.collect_logs(FIXTURES / "campaign")
    got = gyrodrift.aggregate([gyrodrift.fit_run(p) for p in logs])
    want = gyro_report(FIXTURES / "campaign")
    for c in want["conditions"]:
        for r in c["runs"]:
            r["source"] = str(FIXTURES.parent / r["source"]) if not r["source"].startswith("/") else r["source"]
    close_tree(relative_sources(got, FIXTURES), relative_sources(want, FIXTURES), rel=0)


def test_campaign_report_with_a_moving_calibration_has_gyro_reports_stillness_keys(gyro_report):
    # tests/fixtures/stillness: N = 100 round 3 calibrated while the sensor moved.
    want = gyro_report(FIXTURES / "stillness")
    got = gyrodrift.campaign_report(FIXTURES / "stillness")
    assert "stillness" in want and want["stillness"]["flagged"] == [{"samples": 100, "round": 3}]
    close_tree(relative_sources(got, FIXTURES), relative_sources(want, FIXTURES), rel=0)
    moved = [r for c in got["conditions"] if c["samples"] == 100 for r in c["runs"] if r["round"] == 3][0]
    assert moved["moving_calibration"] and moved["stillness_ratio"] >= 3


def test_aggregate_takes_a_given_stillness_and_has_no_stillness_keys_without_one():
    runs = [{"samples": 20, "round": r, "intercept": 0.0, "slope": 0.001 * r, "r2": 0.9,
             "stillness_sd_dps": sd} for r, sd in enumerate([0.07, 0.08, 0.5, None], start=1)]
    got = gyrodrift.aggregate(runs)
    rows = got["conditions"][0]["runs"]
    assert [r["moving_calibration"] for r in rows] == [False, False, True, False]
    # Run 3 against the median of the others that have one: (0.07 + 0.08) / 2.
    assert math.isclose(rows[2]["stillness_ratio"], 0.5 / 0.075, rel_tol=1e-15)
    assert rows[3]["stillness_sd_dps"] is None and rows[3]["stillness_ratio"] is None
    assert got["stillness"]["flagged"] == [{"samples": 20, "round": 3}]
    assert got["stillness"]["ratio_threshold"] == 3 and got["stillness"]["min_samples"] == 10
    assert "3 x the median" in got["stillness"]["rule"]
    for r in runs:
        del r["stillness_sd_dps"]
    plain = gyrodrift.aggregate(runs)
    assert "stillness" not in plain and "moving_calibration" not in plain["conditions"][0]["runs"][0]
    with pytest.raises(gyrodrift.InvalidArgument, match="stillness_sd_dps must be a number"):
        gyrodrift.aggregate([dict(runs[0], stillness_sd_dps="still")])


def test_aggregate_of_given_coefficients_has_no_points_or_source():
    runs = [{"samples": 10, "round": r, "intercept": 0.01 * r, "slope": s, "r2": 0.99}
            for r, s in enumerate([0.0048, 0.0074, 0.0092, 0.0755, 0.0020], start=1)]
    runs += [{"samples": 1000, "round": 1, "intercept": 0.0, "slope": 0.00332, "r2": 0.9}]
    got = gyrodrift.aggregate(runs)
    c10 = got["conditions"][0]
    assert set(c10["runs"][0]) == {"round", "intercept", "slope", "r2"}
    assert math.isclose(c10["average"]["slope"], 0.01978, rel_tol=1e-12)
    se = np.std([0.0048, 0.0074, 0.0092, 0.0755, 0.0020], ddof=1) / math.sqrt(5)
    assert math.isclose(c10["standard_error"]["slope"], se, rel_tol=1e-12)
    assert c10["max_slope"] == 0.0755
    assert got["conditions"][1]["standard_error"] is None
    assert math.isclose(got["reduction"]["average_slope_percent"], (0.01978 - 0.00332) / 0.01978 * 100,
                        rel_tol=1e-12)


def test_summarize_equals_numpy():
    x = np.array([0.0048, 0.0074, 0.0092, 0.0755, 0.0020])
    s = gyrodrift.summarize(x)
    assert s["count"] == 5 and math.isclose(s["mean"], x.mean(), rel_tol=1e-15)
    assert math.isclose(s["sample_sd"], x.std(ddof=1), rel_tol=1e-14)
    assert s["min"] == x.min() and s["max"] == x.max()
    assert gyrodrift.summarize([3.0])["standard_error"] is None


def test_collect_logs_skips_partial_runs_unless_asked():
    logs = gyrodrift.collect_logs(FIXTURES / "campaign")
    assert not any(p.endswith(".partial") for p in logs) and logs == sorted(logs)
    assert any(p.endswith(".partial") for p in gyrodrift.collect_logs(FIXTURES / "campaign", include_partial=True))


def test_to_pandas_when_pandas_is_installed():
    pd = pytest.importorskip("pandas", reason="pandas is not installed (optional): to_pandas not checked")
    log = gyrodrift.read_log(FIXTURES / "campaign" / "n10" / "z_first.csv")
    df = gyrodrift.to_pandas(log)
    assert list(df.columns) == ["t_s", "yaw_deg"] and len(df) == len(log["t_s"])
    assert df.attrs["metadata"]["samples"] == "10"
    assert isinstance(df, pd.DataFrame)


def test_read_recording_reads_another_loggers_columns_in_their_units(tmp_path):
    p = tmp_path / "phone.csv"
    # Semicolons, a Unix time in ns (more digits than a double holds), rad/s.
    p.write_text("# exported by some app\nstamp;gx;gy\n"
                 "1700000000000000000;0.1;nan\n1700000000005000000;-0.2;0.3\n1700000000010000001;0;1\n")
    r = gyrodrift.read_recording(p, ["gx", "gy"], time_column="stamp", time_unit="ns", rate_unit="rad/s")
    assert r["columns"] == ["stamp", "gx", "gy"]
    assert r["t_s"].tolist() == [0.0, 0.005, 0.010000001]  # exact steps: the epoch subtracted first
    deg = 180.0 / math.pi
    np.testing.assert_allclose(r["rate_dps"]["gx"], [0.1 * deg, -0.2 * deg, 0.0], rtol=1e-15)
    assert math.isnan(r["rate_dps"]["gy"][0]) and r["rate_dps"]["gy"][2] == pytest.approx(deg, rel=1e-15)
    counts = gyrodrift.read_recording(p, ["gy"], time_column="stamp", time_unit="ns", rate_unit="lsb:131")
    assert counts["rate_dps"]["gy"][1] == pytest.approx(0.3 / 131, rel=1e-15)


def test_read_recording_errors_name_the_columns_and_the_line(tmp_path):
    p = tmp_path / "log.csv"
    p.write_text("t,gx\n0,1\n0.01,2\n0.005,3\n")
    with pytest.raises(gyrodrift.MissingMetadata) as e:
        gyrodrift.read_recording(p, ["gz"], time_column="t")
    assert "log.csv:1" in str(e.value) and "'gz'" in str(e.value) and "t, gx" in str(e.value)
    with pytest.raises(gyrodrift.ParseError) as e:
        gyrodrift.read_recording(p, ["gx"], time_column="t")
    assert "log.csv:4" in str(e.value) and "backwards" in str(e.value)
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.read_recording(p, ["gx"], time_column="t", rate_unit="furlongs")
