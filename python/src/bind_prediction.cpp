// Bindings of the drift prediction and the choice of N (gyro/prediction.h).
#include <pybind11/stl.h>

#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "gyro/predicted_table.h"
#include "gyro/prediction.h"

namespace gyrodrift {
namespace {

/// Noise terms from None (the datasheet's), noise_terms()'s result, or a
/// mapping with its SI names and the Gauss-Markov bias's two keys (a
/// missing name is 0; convert.h); then the gauss_markov_* keywords, when given (not
/// None), replace what the terms say.
gyro::NoiseTerms terms_from(py::handle obj, std::optional<double> gm_sd_dps = std::nullopt,
                            std::optional<double> gm_tau_s = std::nullopt) {
  gyro::NoiseTerms t =
      obj.is_none() ? gyro::datasheet_noise_terms() : noise_terms_from_mapping(obj, MissingTerm::zero);
  if (gm_sd_dps) t.gauss_markov.sd_dps = *gm_sd_dps;
  if (gm_tau_s) t.gauss_markov.tau_s = *gm_tau_s;
  return t;
}

gyro::DriftProtocol protocol_of(int samples, double sample_interval_s, int readings,
                                double reading_interval_s, int rounds, double dlpf_bandwidth_hz) {
  gyro::DriftProtocol p;
  p.samples = samples;
  p.sample_interval_s = sample_interval_s;
  p.readings = readings;
  p.reading_interval_s = reading_interval_s;
  p.rounds = rounds;
  p.dlpf_bandwidth_hz = dlpf_bandwidth_hz;
  return p;
}

std::string type_name(py::handle obj) { return py::str(py::type::handle_of(obj).attr("__name__")); }

/// One N from a Python int (or anything with __index__, e.g. numpy.int64;
/// not a bool, a float or a str). `what` names it in the error.
int n_from(py::handle obj, const std::string& what) {
  if (PyBool_Check(obj.ptr()) || PyFloat_Check(obj.ptr()) || !PyIndex_Check(obj.ptr()))
    raise_invalid(what + ": expected a whole N (an int), got " + type_name(obj));
  const long long v = PyNumber_AsSsize_t(obj.ptr(), nullptr);  // saturates instead of overflowing
  if (PyErr_Occurred()) {
    PyErr_Clear();
    raise_invalid(what + ": not a whole number");
  }
  if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    raise_invalid(what + ": " + std::to_string(v) + " is out of range");
  return static_cast<int>(v);
}

/// One N's columns: the keys of a row of `gyro-report predict --json`
/// (in its order), then what the closed form and the Monte Carlo add.
py::dict row_dict(const gyro::PredictedSlopes& r, const gyro::PredictedTable& t) {
  auto opt = [](const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); };
  py::dict d;
  d["samples"] = r.samples;
  d["closed_form_mean_slope_dps"] = r.closed_form_mean_dps;
  d["monte_carlo_mean_slope_dps"] = opt(r.mc_mean_dps);
  d["monte_carlo_expected_max_slope_dps"] = opt(r.mc_expected_max_dps);
  d["paper_average_slope_dps"] = opt(r.paper_average_dps);
  d["paper_max_slope_dps"] = opt(r.paper_max_dps);
  d["closed_form_sd_slope_dps"] = opt(r.closed_form_sd_dps);
  d["mean_band_low_slope_dps"] = opt(r.mean_band_low_dps);
  d["mean_band_high_slope_dps"] = opt(r.mean_band_high_dps);
  d["mean_band_from"] = r.mean_band_from == gyro::MeanBandFrom::none
                            ? py::object(py::none())
                            : py::object(py::str(std::string(gyro::mean_band_from_name(r.mean_band_from))));
  d["max_band_low_slope_dps"] = opt(r.max_band_low_dps);
  d["max_band_high_slope_dps"] = opt(r.max_band_high_dps);
  d["max_band_low_se_slope_dps"] = opt(r.max_band_low_se_dps);
  d["max_band_high_se_slope_dps"] = opt(r.max_band_high_se_dps);
  d["bias_error_sd_dps"] = r.bias_error_sd_dps;
  d["closed_form_approximate"] = r.approximate;
  d["monte_carlo_runs"] = t.mc_runs;
  d["max_band_edge_coverage_sd"] =
      t.mc_runs > 0 ? py::object(py::make_tuple(t.max_band_low_coverage_sd, t.max_band_high_coverage_sd))
                    : py::object(py::none());
  return d;
}

py::object predict(py::object terms, py::object samples, double sample_interval_s, int readings,
                   double reading_interval_s, int rounds, double dlpf_bandwidth_hz, bool with_sd,
                   std::optional<int> mc_runs, std::uint64_t seed, std::optional<double> gauss_markov_sd_dps,
                   std::optional<double> gauss_markov_tau_s) {
  const gyro::NoiseTerms t = terms_from(terms, gauss_markov_sd_dps, gauss_markov_tau_s);
  // One N gives its dict; a sequence of N the list of theirs.
  const bool text = py::isinstance<py::str>(samples) || py::isinstance<py::bytes>(samples);
  const bool iterable = py::isinstance<py::iterable>(samples);  // a numpy array has __index__ too
  const bool one = !text && !iterable && PyIndex_Check(samples.ptr());
  std::vector<int> ns;
  if (one) {
    ns.push_back(n_from(samples, "samples"));
  } else if (text || !iterable) {
    raise_invalid("samples: expected an int N or a sequence of them, got " + type_name(samples));
  } else {
    for (py::handle item : samples) ns.push_back(n_from(item, "samples[" + std::to_string(ns.size()) + "]"));
  }
  gyro::PredictionOptions o;
  o.protocol = protocol_of(1, sample_interval_s, readings, reading_interval_s, rounds, dlpf_bandwidth_hz);
  o.closed_form_sd = with_sd;
  o.mc_runs = mc_runs;
  o.seed = seed;
  gyro::Result<gyro::PredictedTable> r = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    r = gyro::predict_table(t, ns, o);
  }
  if (!r) raise(r.error());
  if (one) return row_dict(r->rows.front(), *r);
  py::list rows;
  for (const gyro::PredictedSlopes& row : r->rows) rows.append(row_dict(row, *r));
  return rows;
}

py::array_t<double> sample_slopes(py::object terms, int samples, int runs, std::uint64_t seed,
                                  double sample_interval_s, int readings, double reading_interval_s,
                                  double dlpf_bandwidth_hz, std::optional<double> gauss_markov_sd_dps,
                                  std::optional<double> gauss_markov_tau_s) {
  const gyro::NoiseTerms t = terms_from(terms, gauss_markov_sd_dps, gauss_markov_tau_s);
  const gyro::DriftProtocol p =
      protocol_of(samples, sample_interval_s, readings, reading_interval_s, 1, dlpf_bandwidth_hz);
  gyro::Result<std::vector<double>> r = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    r = gyro::sample_slopes(t, p, runs, seed);
  }
  if (!r) raise(r.error());
  return to_numpy(std::move(*r));
}

double expected_max_of_rounds(py::object slopes, int rounds) {
  DoubleArray s(slopes, "slopes");
  std::vector<double> v(s.span().begin(), s.span().end());
  auto r = gyro::expected_max_of_rounds(v, rounds);
  if (!r) raise(r.error());
  return *r;
}

py::dict max_of_rounds_band(py::object slopes, int rounds, double p_low, double p_high) {
  DoubleArray s(slopes, "slopes");
  std::vector<double> v(s.span().begin(), s.span().end());
  auto r = gyro::max_of_rounds_band(v, rounds, p_low, p_high);
  if (!r) raise(r.error());
  py::dict d;
  d["low_dps"] = r->low_dps;
  d["high_dps"] = r->high_dps;
  d["low_se_dps"] = r->low_se_dps;
  d["high_se_dps"] = r->high_se_dps;
  d["low_coverage_sd"] = r->low_coverage_sd;
  d["high_coverage_sd"] = r->high_coverage_sd;
  d["runs"] = r->runs;
  return d;
}

py::dict recommend(py::object terms, std::optional<double> max_wait_s, std::optional<double> target_slope_dps,
                   std::vector<double> sample_intervals_s, int max_samples, int readings,
                   double reading_interval_s, double dlpf_bandwidth_hz,
                   std::optional<double> gauss_markov_sd_dps, std::optional<double> gauss_markov_tau_s) {
  gyro::RecommendRequest req;
  req.max_wait_s = max_wait_s;
  req.target_slope_dps = target_slope_dps;
  req.sample_intervals_s = std::move(sample_intervals_s);
  req.max_samples = max_samples;
  req.protocol.readings = readings;
  req.protocol.reading_interval_s = reading_interval_s;
  req.protocol.dlpf_bandwidth_hz = dlpf_bandwidth_hz;
  const gyro::NoiseTerms t = terms_from(terms, gauss_markov_sd_dps, gauss_markov_tau_s);
  gyro::Result<gyro::Recommendation> r = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    r = gyro::recommend_protocol(t, req);
  }
  if (!r) raise(r.error());
  py::dict d;
  d["samples"] = r->samples;
  d["sample_interval_s"] = r->sample_interval_s;
  d["wait_s"] = r->wait_s;
  d["expected_slope_dps"] = r->expected_slope_dps;
  d["target_reached"] = r->target_reached;
  d["best_wait_s"] = r->best_wait_s;
  d["floor_slope_dps"] = r->floor_slope_dps;
  d["approximate"] = r->approximate;
  return d;
}

}  // namespace

void bind_prediction(py::module_& m) {
  using py::arg;
  m.def("predict", &predict, arg("terms") = py::none(), arg("samples") = 100, py::kw_only(),
        arg("sample_interval_s") = 0.005, arg("readings") = 4000, arg("reading_interval_s") = 0.015,
        arg("rounds") = 5, arg("dlpf_bandwidth_hz") = 0.0, arg("with_sd") = false, arg("mc_runs") = 0,
        arg("seed") = 1, arg("gauss_markov_sd_dps") = py::none(), arg("gauss_markov_tau_s") = py::none(),
        R"(The drift slope the paper's protocol should measure: gyro-report predict's rows.

``terms``: None (the datasheet's white noise, 0.005 deg/s/sqrt(Hz)),
noise_terms()'s result, or a mapping with its SI names (a missing one is
0), a Gauss-Markov bias among them as ``gauss_markov_sd_dps`` (deg/s) and
``gauss_markov_tau_s`` (its correlation time, s), the keys of allan --json
and predict --json (so predict --json's whole document works too).
``samples`` is N (an int: one dict) or a sequence of N (a list of
dicts, in that order). The protocol keywords default to the paper's Table 2
(bias samples 5 ms apart, 4000 readings 15 ms apart, 5 rounds, no DLPF).
``with_sd`` also computes the closed form's standard deviation of one
run's slope (O(readings^2)). ``mc_runs``: 0 (the default) no Monte Carlo;
None as many runs as the band of the maximum over ``rounds`` needs
(max_band_runs(rounds), what gyro-report predict takes by default); else
that many (but never fewer than the rounds and 2); run r of every N
uses ``seed`` + r. The keywords ``gauss_markov_sd_dps`` and
``gauss_markov_tau_s``, when given (not None), replace the terms' own
values of the Gauss-Markov bias (e.g. 0.0 to take it out).

Each dict has the keys of a row of ``gyro-report predict --json``:
``samples``, ``closed_form_mean_slope_dps``, ``monte_carlo_mean_slope_dps``,
``monte_carlo_expected_max_slope_dps``, ``paper_average_slope_dps`` and
``paper_max_slope_dps`` (the paper's Tables 3-7, only for its N 10, 50,
100, 500, 1000 at 5 ms), ``closed_form_sd_slope_dps``, the band of the
average of ``rounds`` runs ``mean_band_low_slope_dps`` /
``mean_band_high_slope_dps`` (mean -+ sd / sqrt(rounds)) with
``mean_band_from`` ("closed_form" or "monte_carlo": whose sd),
the band of the maximum over ``rounds`` runs ``max_band_low_slope_dps`` /
``max_band_high_slope_dps`` (its 10 % and 90 % quantiles) and their Monte
Carlo standard errors ``max_band_low_se_slope_dps`` /
``max_band_high_se_slope_dps``; None where there is no such number (no
Monte Carlo, no sd, not the paper's N). Then ``bias_error_sd_dps``,
``closed_form_approximate`` (True with bias instability B > 0),
``monte_carlo_runs`` (0: none) and ``max_band_edge_coverage_sd`` ((low,
high), the sd of each edge's 10 % / 90 % coverage, or None). The same
numbers as gyro-report predict --json on the same options (it has
with_sd=True; --dlpf-cfg sets dlpf_bandwidth_hz, --no-dlpf is 0).

Raises InvalidArgument (an N < 1 or not an int, rounds < 1, mc_runs < 0,
protocol out of its domain, negative or non-finite terms, a Gauss-Markov
sd > 0 without a correlation time > 0).)");
  m.def("sample_slopes", &sample_slopes, arg("terms") = py::none(), arg("samples") = 100, py::kw_only(),
        arg("runs") = 1079, arg("seed") = 1, arg("sample_interval_s") = 0.005, arg("readings") = 4000,
        arg("reading_interval_s") = 0.015, arg("dlpf_bandwidth_hz") = 0.0,
        arg("gauss_markov_sd_dps") = py::none(), arg("gauss_markov_tau_s") = py::none(),
        R"(Draws of one run's slope (deg/s) from the closed form's Gaussian model:
a float64 array of ``runs`` values, run r from the generator seeded seed + r
(reproducible everywhere). What gyro-report predict's Monte Carlo uses.
``terms`` and the gauss_markov keywords as in predict().

Raises InvalidArgument.)");
  m.def("expected_max_of_rounds", &expected_max_of_rounds, arg("slopes"), arg("rounds"),
        R"(E[max of ``rounds`` draws without replacement] from the runs ``slopes``, deg/s.

Raises InvalidArgument (rounds < 1, fewer finite slopes than rounds).)");
  m.def("max_of_rounds_band", &max_of_rounds_band, arg("slopes"), arg("rounds"), arg("p_low") = 0.1,
        arg("p_high") = 0.9,
        R"(The band of the maximum over ``rounds`` runs from simulated ``slopes``:
``low_dps``/``high_dps`` (its p_low/p_high quantiles), their Monte Carlo
standard errors, coverage sd and ``runs``.

Raises InvalidArgument.)");
  m.def("max_band_runs", &gyro::max_band_runs, arg("rounds"), arg("p_low") = 0.1, arg("p_high") = 0.9,
        arg("coverage_sd") = 0.02, "The runs a band of the maximum over ``rounds`` runs needs (1079 for 5).");
  m.def("recommend", &recommend, arg("terms") = py::none(), py::kw_only(), arg("max_wait_s") = py::none(),
        arg("target_slope_dps") = py::none(),
        arg("sample_intervals_s") = std::vector<double>{0.001, 0.002, 0.005, 0.010},
        arg("max_samples") = 100000, arg("readings") = 4000, arg("reading_interval_s") = 0.015,
        arg("dlpf_bandwidth_hz") = 0.0, arg("gauss_markov_sd_dps") = py::none(),
        arg("gauss_markov_tau_s") = py::none(),
        R"(The N and the sample interval to choose (libgyro's recommend_protocol).

With only ``max_wait_s``: the smallest expected slope within the wait; with
``target_slope_dps``: the shortest wait that reaches it (within max_wait_s
if given). ``terms`` and the gauss_markov keywords as in predict(). Returns ``samples``,
``sample_interval_s``, ``wait_s``, ``expected_slope_dps``,
``target_reached``, ``best_wait_s`` (sqrt(3) N / K; inf when K = 0),
``floor_slope_dps`` and ``approximate``.

Raises InvalidArgument (neither max_wait_s nor target_slope_dps, bad values).)");
}

}  // namespace gyrodrift
