"""Bad input raises the right gyrodrift.Error subclass with a clear message:
non-numeric and 2-D arrays, NaN, a missing file, malformed logs."""
import pickle

import numpy as np
import pytest

import gyrodrift
from conftest import FIXTURES, load_json


@pytest.mark.parametrize("func", [
    lambda a: gyrodrift.fit_line(a, a),
    lambda a: gyrodrift.allan(a, 0.005),
    lambda a: gyrodrift.allan_phase(a, 0.005),
    lambda a: gyrodrift.summarize(a),
])
def test_non_numeric_and_2d_arrays(func):
    with pytest.raises(gyrodrift.InvalidArgument, match="expected an array of numbers, got dtype <U"):
        func(np.array(["1.0", "2.0", "3.0"]))
    with pytest.raises(gyrodrift.InvalidArgument, match="array of numbers"):
        func([None, 1.0, 2.0])
    with pytest.raises(gyrodrift.InvalidArgument, match="array of numbers"):
        func(np.array([1 + 2j, 3.0]))
    with pytest.raises(gyrodrift.InvalidArgument, match=r"expected a 1-D array, got 2 dimensions of shape \(3, 2\)"):
        func(np.zeros((3, 2)))
    with pytest.raises(gyrodrift.InvalidArgument, match="1-D"):
        func(4.0)


def test_nan_in_a_fit_or_a_summary():
    with pytest.raises(gyrodrift.InvalidArgument, match="NaN"):
        gyrodrift.fit_line([0.0, 1.0, 2.0], [0.0, np.nan, 2.0])
    with pytest.raises(gyrodrift.InvalidArgument):
        gyrodrift.summarize([1.0, np.inf])
    with pytest.raises(gyrodrift.InvalidArgument, match="both must be > 0"):
        gyrodrift.noise_terms({"tau_s": [0.1, 1.0, 10.0], "adev_dps": [1.0, np.nan, 0.1]})


def test_a_missing_file(tmp_path):
    for f in (gyrodrift.read_log, gyrodrift.fit_run, gyrodrift.read_rate_stream):
        with pytest.raises(gyrodrift.IoError, match="nope.csv: cannot open") as e:
            f(tmp_path / "nope.csv")
        assert e.value.code == "io_error" and e.value.errc == 7
    with pytest.raises(gyrodrift.IoError, match="no such file"):
        gyrodrift.campaign_report(tmp_path / "nothing")
    with pytest.raises(gyrodrift.NotFound, match="no run log"):
        gyrodrift.campaign_report(tmp_path)


def test_malformed_logs_name_file_line_and_column():
    bad = load_json("bad.expected.json")
    for name, want in bad.items():
        with pytest.raises(gyrodrift.Error) as e:
            gyrodrift.fit_run(FIXTURES / "bad" / name)
        msg = str(e.value)
        assert want["fragment"] in msg, msg
        if want["line"] is not None:
            assert f"{name}:{want['line']}:" in msg
            assert isinstance(e.value, gyrodrift.ParseError)
        else:
            assert isinstance(e.value, gyrodrift.MissingMetadata)


def test_a_malformed_rate_stream(tmp_path):
    p = tmp_path / "r.csv"
    p.write_text("# interval_us: 5000\nt_s,rate_dps\n0,1.0\n0.005,abc\n")
    with pytest.raises(gyrodrift.ParseError, match=r"r.csv:4: .*rate_dps.*abc"):
        gyrodrift.read_rate_stream(p)
    p.write_text("t_s,yaw\n0,1\n")
    with pytest.raises(gyrodrift.MissingMetadata, match="rate_dps"):
        gyrodrift.read_rate_stream(p)


def test_two_runs_with_one_samples_and_round():
    with pytest.raises(gyrodrift.DuplicateRun, match="first.csv.*second.csv|second.csv.*first.csv"):
        gyrodrift.campaign_report(FIXTURES / "duplicate")
    with pytest.raises(gyrodrift.InvalidArgument, match=r"runs\[0\]: missing key 'slope'"):
        gyrodrift.aggregate([{"samples": 1, "round": 1, "intercept": 0, "r2": 1}])
    with pytest.raises(gyrodrift.TooFewPoints):
        gyrodrift.aggregate([])


def test_errors_are_one_family_and_pickle():
    with pytest.raises(gyrodrift.Error) as e:
        gyrodrift.read_log(FIXTURES / "bad" / "bad_number.csv")
    assert isinstance(e.value, ValueError)  # a ParseError is also a ValueError
    back = pickle.loads(pickle.dumps(e.value))  # Dask sends worker errors back pickled
    assert type(back) is gyrodrift.ParseError and back.message == e.value.message and back.errc == 4
