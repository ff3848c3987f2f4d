"""gyrodrift: libgyro for Python (numpy arrays in and out).

The project's exact drift fits, Allan deviation, IEEE 952 noise terms,
drift prediction and frame decoding, from a notebook::

    import gyrodrift
    report = gyrodrift.campaign_report(["examples/campaign"])
    for c in report["conditions"]:
        print(c["samples"], c["average"]["slope"], c["standard_error"]["slope"], c["max_slope"])

Every failure raises a subclass of gyrodrift.Error carrying the libgyro
error code and its message (file:line for a bad log). Many logs on a Dask
cluster: gyrodrift.dask. docs/python.md has the whole story.
"""
import os
from pathlib import Path

from ._errors import (DuplicateRun, Error, InvalidArgument, IoError, MissingMetadata, NotFound,
                      ParseError, ProtocolError, RankDeficient, TooFewPoints)
from ._gyrodrift import (Decoder, aggregate, allan, allan_phase, allan_timed, decode,
                         expected_max_of_rounds, fit_line, fit_run, libgyro_version, max_band_runs,
                         max_of_rounds_band, noise_from_fit, noise_terms, predict, read_log, read_rate_stream,
                         read_recording, recommend, sample_slopes, summarize)

__version__ = libgyro_version

__all__ = [
    "Error", "InvalidArgument", "TooFewPoints", "RankDeficient", "ParseError", "MissingMetadata",
    "DuplicateRun", "IoError", "ProtocolError", "NotFound",
    "read_log", "read_rate_stream", "read_recording", "fit_line", "fit_run", "aggregate", "summarize",
    "collect_logs", "campaign_report", "allan", "allan_phase", "allan_timed", "noise_terms", "noise_from_fit",
    "predict", "sample_slopes", "expected_max_of_rounds", "max_of_rounds_band", "max_band_runs",
    "recommend", "decode", "Decoder", "to_pandas",
]


def collect_logs(paths, include_partial=False):
    """The run logs under ``paths`` (a path or a list of them), as gyro-report
    finds them: a file as given, a directory searched recursively for
    ``*.csv`` (``*.partial``, a run cut short, only with include_partial);
    sorted, so that the order never depends on the file system.

    Raises IoError for a path that does not exist, NotFound when no log is
    found at all.
    """
    if isinstance(paths, (str, os.PathLike)):
        paths = [paths]
    logs = []
    for p in paths:
        p = Path(p)
        if p.is_dir():
            for f in p.rglob("*"):
                if f.is_file() and (f.suffix == ".csv" or (include_partial and f.name.endswith(".partial"))):
                    logs.append(str(f))
        elif p.exists():
            logs.append(str(p))
        else:
            raise IoError(7, f"{p}: no such file or directory")
    if not logs:
        raise NotFound(9, f"no run log (*.csv) under {', '.join(str(p) for p in paths)}")
    return sorted(logs)


def campaign_report(paths, target_deg=0.0):
    """Fits every run log under ``paths`` (collect_logs) and aggregates them:
    the structure of gyro-report's JSON report (docs/formats.md; see
    aggregate()), each run's ``source`` the path it was read from."""
    return aggregate(fit_run(p, target_deg) for p in collect_logs(paths))


def to_pandas(data):
    """A pandas DataFrame of read_log()'s or read_rate_stream()'s arrays
    (t_s and yaw_deg, or t_s and rate_dps), with the metadata in ``.attrs``;
    or of allan()'s curve. Needs pandas (not required by gyrodrift)."""
    try:
        import pandas as pd
    except ImportError as e:
        raise ImportError("gyrodrift.to_pandas needs pandas (pip install pandas, "
                          "or apt-get install python3-pandas)") from e
    if "curve" in data:
        return pd.DataFrame(dict(data["curve"]))
    columns = {k: data[k] for k in ("t_s", "yaw_deg", "rate_dps") if k in data}
    df = pd.DataFrame(columns)
    df.attrs["metadata"] = dict(data.get("metadata", {}))
    df.attrs["source"] = data.get("source")
    return df
