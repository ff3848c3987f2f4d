# Type stubs of gyrodrift (the extension gyrodrift._gyrodrift re-exported,
# and the helpers of __init__.py). The dict shapes are documented in each
# function's docstring and in docs/python.md.
import os
from typing import Any, Iterable, Mapping, Optional, Sequence, Union, overload

import numpy as np
import numpy.typing as npt

from ._errors import (DuplicateRun as DuplicateRun, Error as Error, InvalidArgument as InvalidArgument,
                      IoError as IoError, MissingMetadata as MissingMetadata, NotFound as NotFound,
                      ParseError as ParseError, ProtocolError as ProtocolError,
                      RankDeficient as RankDeficient, TooFewPoints as TooFewPoints)

_Path = Union[str, os.PathLike[str]]
_Array = npt.ArrayLike
_Dict = dict[str, Any]

__version__: str
libgyro_version: str

def read_log(path: _Path) -> _Dict:
    """metadata dict + t_s and yaw_deg float64 arrays of a run log; other_columns: {name: array}."""
def read_rate_stream(path: _Path) -> _Dict:
    """metadata dict + t_s and rate_dps float64 arrays (NaN: lost slot); interval_us or None."""
def read_recording(path: _Path, rate_columns: Sequence[str], time_column: str = ..., time_unit: str = ...,
                   rate_unit: str = ...) -> _Dict:
    """Another logger's CSV: t_s (s since the first stamp) and rate_dps {column: float64 array, deg/s}."""
def fit_line(t: _Array, y: _Array) -> _Dict:
    """intercept, slope, r2, points of y on t by least squares."""
def fit_run(path: _Path, target_deg: float = ...) -> _Dict:
    """The drift fit of one run log: samples, round, intercept, slope, r2, points, source, metadata, warnings."""
def aggregate(runs: Iterable[Mapping[str, Any]]) -> _Dict:
    """Runs grouped by N: the structure of gyro-report's JSON (conditions, reduction)."""
def summarize(values: _Array) -> _Dict:
    """count, mean, sample_sd, standard_error, min, max."""
def collect_logs(paths: Union[_Path, Sequence[_Path]], include_partial: bool = ...) -> list[str]:
    """The run logs under paths, sorted (directories searched for *.csv)."""
def campaign_report(paths: Union[_Path, Sequence[_Path]], target_deg: float = ...) -> _Dict:
    """fit_run of every log under paths, aggregated."""
def to_pandas(data: Mapping[str, Any]) -> Any:
    """A pandas DataFrame of read_log/read_rate_stream's arrays or allan's curve (needs pandas)."""

def allan(rate: _Array, tau0_s: float, *, taus: str = ..., max_m_fraction: float = ...,
          confidence: float = ..., noise: str = ..., threads: int = ..., overwrite: bool = ...) -> _Dict:
    """Overlapping Allan deviation of a rate series (deg/s): tau0_s, samples_used, split, notes, curve."""
def allan_phase(angle: _Array, tau0_s: float, *, taus: str = ..., max_m_fraction: float = ...,
                confidence: float = ..., noise: str = ..., threads: int = ...) -> _Dict:
    """Overlapping Allan deviation of an angle series (deg), in deg/s."""
def allan_timed(t_s: _Array, yaw_deg: _Array, *, taus: str = ..., max_m_fraction: float = ...,
                confidence: float = ..., noise: str = ..., gap_factor: float = ..., threads: int = ...) -> _Dict:
    """Allan deviation of a timestamped angle series (tau0 = the median step)."""
def noise_terms(curve: Mapping[str, Any], *, fit: Optional[Sequence[str]] = ..., tau_min_s: float = ...,
                tau_max_s: float = ..., use_edf: bool = ..., bandwidth_hz: float = ...,
                tau0_s: float = ..., leading_terms_only: bool = ...) -> _Dict:
    """IEEE 952 terms and a Gauss-Markov bias: noise_terms, noise_terms_labelled, fit (the names of gyro-report allan's JSON)."""
def noise_from_fit(result: Mapping[str, Any], terms: Mapping[str, Any], *, tau_min_s: float = ...,
                   tau_max_s: float = ...) -> _Dict:
    """allan()'s result with each point's noise type, EDF and interval from the fitted terms' dominant one."""

@overload
def predict(terms: Optional[Mapping[str, Any]] = ..., samples: int = ..., *, sample_interval_s: float = ...,
            readings: int = ..., reading_interval_s: float = ..., rounds: int = ...,
            dlpf_bandwidth_hz: float = ..., with_sd: bool = ..., mc_runs: Optional[int] = ..., seed: int = ...,
            gauss_markov_sd_dps: Optional[float] = ..., gauss_markov_tau_s: Optional[float] = ...) -> _Dict:
    """gyro-report predict's row for N = samples: closed form, Monte Carlo, bands, the paper's values."""
@overload
def predict(terms: Optional[Mapping[str, Any]], samples: Iterable[int], *, sample_interval_s: float = ...,
            readings: int = ..., reading_interval_s: float = ..., rounds: int = ...,
            dlpf_bandwidth_hz: float = ..., with_sd: bool = ..., mc_runs: Optional[int] = ..., seed: int = ...,
            gauss_markov_sd_dps: Optional[float] = ..., gauss_markov_tau_s: Optional[float] = ...) -> list[_Dict]:
    """gyro-report predict's rows, one dict per N in samples (in order)."""
@overload
def predict(*, samples: Iterable[int], sample_interval_s: float = ..., readings: int = ...,
            reading_interval_s: float = ..., rounds: int = ..., dlpf_bandwidth_hz: float = ..., with_sd: bool = ...,
            mc_runs: Optional[int] = ..., seed: int = ..., gauss_markov_sd_dps: Optional[float] = ...,
            gauss_markov_tau_s: Optional[float] = ...) -> list[_Dict]:
    """The same with the datasheet's terms."""
def sample_slopes(terms: Optional[Mapping[str, Any]] = ..., samples: int = ..., *, runs: int = ...,
                  seed: int = ..., sample_interval_s: float = ..., readings: int = ...,
                  reading_interval_s: float = ..., dlpf_bandwidth_hz: float = ...,
                  gauss_markov_sd_dps: Optional[float] = ...,
                  gauss_markov_tau_s: Optional[float] = ...) -> npt.NDArray[np.float64]:
    """Draws of one run's slope from the closed form's Gaussian model (seeded)."""
def expected_max_of_rounds(slopes: _Array, rounds: int) -> float:
    """E[max of rounds draws without replacement] from slopes."""
def max_of_rounds_band(slopes: _Array, rounds: int, p_low: float = ..., p_high: float = ...) -> _Dict:
    """The band of the maximum over rounds runs, with its standard errors."""
def max_band_runs(rounds: int, p_low: float = ..., p_high: float = ..., coverage_sd: float = ...) -> int:
    """Runs a band of the maximum over rounds runs needs."""
def recommend(terms: Optional[Mapping[str, Any]] = ..., *, max_wait_s: Optional[float] = ...,
              target_slope_dps: Optional[float] = ..., sample_intervals_s: Sequence[float] = ...,
              max_samples: int = ..., readings: int = ..., reading_interval_s: float = ...,
              dlpf_bandwidth_hz: float = ..., gauss_markov_sd_dps: Optional[float] = ...,
              gauss_markov_tau_s: Optional[float] = ...) -> _Dict:
    """The N and sample interval to choose for a wait or a target slope."""

def decode(data: Union[bytes, bytearray, memoryview]) -> list[_Dict]:
    """Frames of a recorded byte stream: kind, offset, size and the fields."""

class Decoder:
    """The streaming frame decoder."""
    def __init__(self) -> None: ...
    def feed(self, data: Union[bytes, bytearray, memoryview]) -> list[_Dict]: ...
    def end_of_burst(self) -> list[_Dict]: ...
    def finish(self) -> list[_Dict]: ...
    @property
    def stats(self) -> _Dict: ...
    @property
    def buffered(self) -> int: ...
