// Bindings of the Allan deviation and the noise terms (gyro/allan.h,
// gyro/noise_terms.h, gyro/allan_noise_from_fit.h). The dict shapes are
// those of `gyro-report allan --json` (docs/allan.md): "curve", "split",
// "noise_terms", "fit"; allan()'s result also keeps "confidence" and
// "segment_points", which noise_from_fit() recomputes the EDFs from.
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"
#include "gyro/allan.h"
#include "gyro/allan_noise_from_fit.h"
#include "gyro/allan_option_names.h"
#include "gyro/noise_term_names.h"
#include "gyro/noise_terms.h"

namespace gyrodrift {
namespace {

gyro::AllanOptions allan_options(const std::string& taus, double max_m_fraction, double confidence,
                                 const std::string& noise, double gap_factor, unsigned threads) {
  gyro::AllanOptions opt;
  if (auto r = gyro::set_tau_spacing(taus, opt); !r) raise_invalid("taus: " + r.error().message);
  opt.max_m_fraction = max_m_fraction;
  opt.confidence = confidence;
  opt.gap_factor = gap_factor;
  opt.threads = threads;
  if (noise == "auto") {
    opt.auto_noise = true;
  } else {
    opt.auto_noise = false;
    const auto type = gyro::parse_power_law_noise(noise);
    if (!type) raise_invalid("noise: '" + noise + "' is not auto, " + gyro::power_law_noise_choices());
    opt.noise = *type;
  }
  return opt;
}

py::dict curve_dict(gyro::AllanCurve&& c) {
  const std::size_t n = c.points.size();
  std::vector<double> tau(n), adev(n), lo(n), hi(n), edf(n);
  std::vector<std::uint64_t> m(n), terms(n);
  py::list noise;
  for (std::size_t i = 0; i < n; ++i) {
    const gyro::AllanPoint& p = c.points[i];
    tau[i] = p.tau_s;
    m[i] = p.m;
    adev[i] = p.adev_dps;
    lo[i] = p.ci_low_dps;
    hi[i] = p.ci_high_dps;
    edf[i] = p.edf;
    terms[i] = p.terms;
    noise.append(py::str(std::string(gyro::power_law_noise_name(p.noise))));
  }
  py::dict curve;
  curve["tau_s"] = to_numpy(std::move(tau));
  curve["m"] = to_numpy(std::move(m));
  curve["adev_dps"] = to_numpy(std::move(adev));
  curve["ci_low_dps"] = to_numpy(std::move(lo));
  curve["ci_high_dps"] = to_numpy(std::move(hi));
  curve["edf"] = to_numpy(std::move(edf));
  curve["terms"] = to_numpy(std::move(terms));
  curve["noise"] = noise;
  py::dict split;
  split["split"] = c.split();
  split["segments"] = c.segments;
  split["time_gaps"] = c.time_gaps;
  split["non_finite"] = c.non_finite;
  split["short_segments"] = c.short_segments;
  py::list notes;
  for (const std::string& s : c.notes) notes.append(to_str(s));
  py::list segment_points;
  for (const std::size_t p : c.segment_points) segment_points.append(p);
  py::dict d;
  d["tau0_s"] = c.tau0_s;
  d["samples_used"] = c.samples_used;
  d["confidence"] = c.confidence;
  d["split"] = split;
  d["notes"] = notes;
  d["curve"] = curve;
  d["segment_points"] = segment_points;
  return d;
}

py::dict allan(py::object rate_obj, double tau0_s, const std::string& taus, double max_m_fraction,
               double confidence, const std::string& noise, unsigned threads, bool overwrite) {
  const gyro::AllanOptions opt = allan_options(taus, max_m_fraction, confidence, noise, 1.5, threads);
  DoubleArray rate(rate_obj, "rate");
  if (overwrite && rate.borrowed() && !rate.writable())
    raise_invalid("rate: overwrite=True needs a writable array (this one is read-only)");
  gyro::Result<gyro::AllanCurve> curve = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    // Without overwrite, libgyro reads the rate as it is (no work array of
    // its size), the caller's array or the one converted copy alike, so the
    // curve does not depend on how the values were passed. With overwrite,
    // the caller's buffer becomes the integral (the phase kernel, faster).
    if (overwrite) {
      curve = gyro::allan_from_rate_in_place(rate.mutable_span(), tau0_s, opt);
    } else {
      curve = gyro::allan_from_rate(rate.span(), tau0_s, opt);
    }
  }
  if (!curve) raise(curve.error());
  return curve_dict(std::move(*curve));
}

py::dict allan_phase(py::object angle_obj, double tau0_s, const std::string& taus, double max_m_fraction,
                     double confidence, const std::string& noise, unsigned threads) {
  const gyro::AllanOptions opt = allan_options(taus, max_m_fraction, confidence, noise, 1.5, threads);
  DoubleArray angle(angle_obj, "angle");
  gyro::Result<gyro::AllanCurve> curve = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    curve = gyro::allan_from_angle(angle.span(), tau0_s, opt);
  }
  if (!curve) raise(curve.error());
  return curve_dict(std::move(*curve));
}

py::dict allan_timed(py::object t_obj, py::object angle_obj, const std::string& taus, double max_m_fraction,
                     double confidence, const std::string& noise, double gap_factor, unsigned threads) {
  const gyro::AllanOptions opt = allan_options(taus, max_m_fraction, confidence, noise, gap_factor, threads);
  DoubleArray t(t_obj, "t_s");
  DoubleArray angle(angle_obj, "yaw_deg");
  gyro::Result<gyro::AllanCurve> curve = gyro::make_error(gyro::Errc::invalid_argument, "");
  {
    py::gil_scoped_release unlocked;
    curve = gyro::allan_from_timed_angle(t.span(), angle.span(), opt);
  }
  if (!curve) raise(curve.error());
  return curve_dict(std::move(*curve));
}

py::dict noise_terms(py::object curve_obj, py::object fit_terms, double tau_min_s, double tau_max_s,
                     bool use_edf, double bandwidth_hz, double tau0_s, bool leading_terms_only) {
  // allan()'s whole result, or its "curve", or any mapping with tau_s and adev_dps (edf optional).
  py::object curve = py::reinterpret_borrow<py::object>(curve_obj);
  // The filter's shape of the white term needs the samples' period: given,
  // or allan()'s tau0_s.
  if (bandwidth_hz != 0.0 && tau0_s == 0.0 && py::hasattr(curve, "keys") && curve.contains("tau0_s"))
    tau0_s = py::cast<double>(curve["tau0_s"]);
  if (py::hasattr(curve, "keys") && curve.contains("curve")) curve = curve["curve"];
  if (!py::hasattr(curve, "keys") || !curve.contains("tau_s") || !curve.contains("adev_dps"))
    raise_invalid("curve: expected allan()'s result or a mapping with tau_s and adev_dps (and edf)");
  DoubleArray tau(curve["tau_s"], "curve['tau_s']");
  DoubleArray adev(curve["adev_dps"], "curve['adev_dps']");
  std::vector<double> no_edf;
  std::optional<DoubleArray> edf;
  if (curve.contains("edf") && !curve["edf"].is_none()) edf.emplace(curve["edf"], "curve['edf']");
  gyro::NoiseFitOptions opt;
  opt.tau_min_s = tau_min_s;
  opt.tau_max_s = tau_max_s;
  opt.use_edf = use_edf;
  opt.leading_terms_only = leading_terms_only;
  if (bandwidth_hz != 0.0) {
    opt.white_filter = {bandwidth_hz, tau0_s};
    if (!opt.white_filter.known())
      raise_invalid(
          "bandwidth_hz " + std::to_string(bandwidth_hz) + " with tau0_s " + std::to_string(tau0_s) +
          ": both must be > 0 (tau0_s: the samples' period, or allan()'s whole result that holds it)");
  }
  if (!fit_terms.is_none()) {
    opt.fit = {};
    for (py::handle h : fit_terms) {
      const std::string name = py::str(h);
      bool found = false;
      for (std::size_t i = 0; i < opt.fit.size(); ++i) {
        if (gyro::noise_term_key(static_cast<gyro::NoiseTerm>(i)) == name) {
          opt.fit[i] = true;
          found = true;
        }
      }
      if (!found)
        raise_invalid(
            "fit: '" + name +
            "' is not quantization, angle_random_walk, bias_instability, rate_random_walk, rate_ramp or "
            "gauss_markov");
    }
  }
  auto fit = gyro::fit_noise_terms(tau.span(), adev.span(),
                                   edf ? edf->span() : std::span<const double>(no_edf), opt);
  if (!fit) raise(fit.error());
  const auto described = gyro::describe(fit->terms);
  py::dict values;
  py::list labelled;
  for (const gyro::LabelledValue& v : described) {
    values[py::str(std::string(v.name))] = v.value;
    py::dict l;
    l["name"] = std::string(v.name);
    l["label"] = std::string(v.label);
    l["value"] = v.value;
    l["unit"] = std::string(v.unit);
    l["resolved"] = static_cast<bool>(fit->resolved[static_cast<std::size_t>(gyro::noise_term_of(v.name))]);
    labelled.append(l);
  }
  py::dict resolved, not_leading, se, se_units;
  for (std::size_t i = 0; i < gyro::kNoiseTermCount; ++i) {
    const auto term = static_cast<gyro::NoiseTerm>(i);
    const py::str key(std::string(gyro::noise_term_key(term)));
    resolved[key] = static_cast<bool>(fit->resolved[i]);
    not_leading[key] = static_cast<bool>(fit->not_leading[i]);
    se[key] = fit->standard_error[i];
    se_units[key] = std::string(gyro::noise_term_unit(term));
  }
  py::dict fd;
  fd["resolved"] = resolved;
  fd["not_leading"] = not_leading;
  fd["standard_error"] = se;
  fd["standard_error_units"] = se_units;
  fd["reduced_chi2"] = fit->reduced_chi2;
  fd["points_used"] = fit->points_used;
  py::dict gm;
  gm["left_out"] = fit->gauss_markov_left_out.empty() ? py::object(py::none())
                                                      : py::object(py::str(fit->gauss_markov_left_out));
  fd["gauss_markov"] = gm;
  py::dict d;
  d["noise_terms"] = values;
  d["noise_terms_labelled"] = labelled;
  d["fit"] = fd;
  return d;
}

/// allan()'s result with its curve's noise types, EDFs and intervals from
/// the fitted terms (gyro::set_noise_from_fit); a new dict, the input kept.
py::dict noise_from_fit(py::dict result, py::object terms_obj, double tau_min_s, double tau_max_s) {
  if (!result.contains("curve") || !result.contains("segment_points") || !result.contains("confidence"))
    raise_invalid("result: expected allan()'s result (with curve, segment_points and confidence)");
  py::object curve_in = result["curve"];
  // A missing Gauss-Markov key reads as 0: a fit from before that term has
  // none; a bias with its sd alone is refused by set_noise_from_fit.
  const gyro::NoiseTerms t = noise_terms_from_mapping(terms_obj, MissingTerm::error);
  DoubleArray tau(curve_in["tau_s"], "curve['tau_s']");
  DoubleArray m(curve_in["m"], "curve['m']");
  DoubleArray adev(curve_in["adev_dps"], "curve['adev_dps']");
  if (m.span().size() != tau.span().size() || adev.span().size() != tau.span().size())
    raise_invalid("curve: tau_s, m and adev_dps differ in length");
  gyro::AllanCurve c;
  c.confidence = py::cast<double>(result["confidence"]);
  for (py::handle h : result["segment_points"]) c.segment_points.push_back(py::cast<std::size_t>(h));
  for (std::size_t i = 0; i < tau.span().size(); ++i) {
    const double mi = m.span()[i];
    if (!(mi >= 1.0 && mi <= 9.0e15 && mi == std::floor(mi)))
      raise_invalid("curve['m']: " + std::to_string(mi) + " at index " + std::to_string(i) +
                    " is not a whole averaging factor >= 1");
    gyro::AllanPoint p;
    p.tau_s = tau.span()[i];
    p.m = static_cast<std::uint64_t>(mi);
    p.adev_dps = adev.span()[i];
    c.points.push_back(p);
  }
  gyro::NoiseFitOptions window;
  window.tau_min_s = tau_min_s;
  window.tau_max_s = tau_max_s;
  if (auto r = gyro::set_noise_from_fit(c, t, window); !r) raise(r.error());
  const std::size_t n = c.points.size();
  std::vector<double> lo(n), hi(n), edf(n);
  py::list noise;
  for (std::size_t i = 0; i < n; ++i) {
    lo[i] = c.points[i].ci_low_dps;
    hi[i] = c.points[i].ci_high_dps;
    edf[i] = c.points[i].edf;
    noise.append(py::str(std::string(gyro::power_law_noise_name(c.points[i].noise))));
  }
  py::dict curve;
  for (auto item : py::reinterpret_borrow<py::dict>(curve_in)) curve[item.first] = item.second;
  curve["ci_low_dps"] = to_numpy(std::move(lo));
  curve["ci_high_dps"] = to_numpy(std::move(hi));
  curve["edf"] = to_numpy(std::move(edf));
  curve["noise"] = noise;
  py::dict d;
  for (auto item : result) d[item.first] = item.second;
  d["curve"] = curve;
  return d;
}

constexpr const char* kAllanOptionsDoc = R"(
Options (keywords): ``taus`` "decade20" (20 log-spaced taus per decade;
"decadeK" for K), "octave" or "all"; ``max_m_fraction`` (largest m as a
fraction of the longest segment, in (0, 0.5], default 0.25);
``confidence`` of the intervals (default one sigma, 0.6827); ``noise``
"auto" (the EDF's noise type identified from the curve's local slope;
noise_from_fit() retypes it from the fitted terms) or one of
white_phase, flicker_phase, white_rate, flicker_rate, random_walk_rate;
``threads`` (0: one per hardware thread; the curve is the same, bit for
bit, for any count). The GIL is released while it computes.

Returns the dict of ``gyro-report allan --json`` (docs/allan.md):
``tau0_s``, ``samples_used``, ``confidence``, ``segment_points`` (the
angle points of each segment used, which noise_from_fit() recomputes
the EDFs from), ``split`` (split, segments, time_gaps,
non_finite, short_segments), ``notes`` and ``curve``: numpy arrays
``tau_s``, ``m``, ``adev_dps``, ``ci_low_dps``, ``ci_high_dps``, ``edf``,
``terms`` and the list ``noise`` (the noise type each EDF assumed).

NaN and infinite values are not errors: each ends a segment, the
segments are pooled, and ``split`` says so.)";

}  // namespace

void bind_allan(py::module_& m) {
  using py::arg;
  const std::string allan_doc =
      std::string(R"(Overlapping Allan deviation of a rate series (deg/s) sampled every tau0_s s.

The overlapping estimator of NIST SP 1065 (allantools' oadev on the rate
integrated as its frequency2phase does), taken straight from the rate's
m-sample window sums; the result is in deg/s, with chi-squared confidence
intervals and EDFs.

Memory: a C-contiguous float64 array is read where it is, and nothing of
its size is allocated (libgyro keeps one checkpoint per 128 samples). Any
other input (a list, float32, a strided view) is converted once to a new
float64 array, read the same way. With ``overwrite=True`` (a writable
array) the rate is integrated to angle in the array itself and the phase
kernel is used instead: ~1.3-1.5x faster, its content afterwards
unspecified; the two curves agree to ~1e-12 relative, not bit for bit.

Raises InvalidArgument (tau0_s not > 0, bad options, not numbers, not
1-D), TooFewPoints (no stretch of 2 finite samples).)") +
      kAllanOptionsDoc;
  m.def("allan", &allan, arg("rate"), arg("tau0_s"), py::kw_only(), arg("taus") = "decade20",
        arg("max_m_fraction") = 0.25, arg("confidence") = 0.6826894921370859, arg("noise") = "auto",
        arg("threads") = 0u, arg("overwrite") = false, allan_doc.c_str());
  const std::string phase_doc =
      std::string(R"(Overlapping Allan deviation of an angle series (deg) sampled every tau0_s s.

The same estimator as allan() on phase data (e.g. a still yaw log); the
result is in deg/s. A C-contiguous float64 array is read in place (no copy
and no working array); any other input is converted once.

Raises InvalidArgument, TooFewPoints (no stretch of 3 finite points).)") +
      kAllanOptionsDoc;
  m.def("allan_phase", &allan_phase, arg("angle"), arg("tau0_s"), py::kw_only(), arg("taus") = "decade20",
        arg("max_m_fraction") = 0.25, arg("confidence") = 0.6826894921370859, arg("noise") = "auto",
        arg("threads") = 0u, phase_doc.c_str());
  const std::string timed_doc =
      std::string(R"(Allan deviation of a timestamped angle series (t_s increasing, yaw_deg).

tau0 is the median step; a step outside [tau0/gap_factor, tau0*gap_factor]
(default 1.5), a non-increasing or non-finite time, or a non-finite angle
ends a segment. E.g. ``log = read_log(p); allan_timed(log["t_s"], log["yaw_deg"])``.

Raises InvalidArgument (lengths differ, bad options), TooFewPoints.)") +
      kAllanOptionsDoc;
  m.def("allan_timed", &allan_timed, arg("t_s"), arg("yaw_deg"), py::kw_only(), arg("taus") = "decade20",
        arg("max_m_fraction") = 0.25, arg("confidence") = 0.6826894921370859, arg("noise") = "auto",
        arg("gap_factor") = 1.5, arg("threads") = 0u, timed_doc.c_str());
  m.def("noise_terms", &noise_terms, arg("curve"), py::kw_only(), arg("fit") = py::none(),
        arg("tau_min_s") = 0.0, arg("tau_max_s") = std::numeric_limits<double>::infinity(),
        arg("use_edf") = true, arg("bandwidth_hz") = 0.0, arg("tau0_s") = 0.0,
        arg("leading_terms_only") = true,
        R"(The IEEE Std 952 noise terms fitted to an Allan curve.

``curve`` is allan()'s result (or its "curve", or a mapping with tau_s,
adev_dps and optionally edf). Keywords: ``fit``, the terms to fit (default
all six: quantization, angle_random_walk, bias_instability,
rate_random_walk, rate_ramp and gauss_markov, a Gauss-Markov bias whose
correlation time is scanned over the curve, docs/allan.md); ``tau_min_s``/``tau_max_s``, the tau window;
``use_edf``, weight each point by its EDF; ``bandwidth_hz``, the sensor's
first-order low-pass (e.g. 98 for an MPU6050 at DLPF_CFG 2), which gives
the white term the shape of the filtered series read every ``tau0_s``
(default: allan()'s tau0_s, when ``curve`` is its whole result), as
``gyro-report allan`` does for a stream that states its filter
(docs/allan.md, "The sensor's filter"); 0, no filter;
``leading_terms_only``, drop a term that leads the model at no fitted tau
with 20 degrees of freedom or more, and refit (False: keep every term above
0).

Returns the dict of ``gyro-report allan --json``: ``noise_terms`` (the
same names: quantization_deg, angle_random_walk_dps_per_sqrt_hz,
bias_instability_dps, rate_random_walk_dps_per_sqrt_s, rate_ramp_dps2,
angle_random_walk_deg_per_sqrt_h, bias_instability_deg_per_h,
rate_random_walk_deg_per_h_per_sqrt_h, quantization_arcsec,
rate_ramp_deg_per_h2, gauss_markov_sd_dps, gauss_markov_tau_s,
gauss_markov_sd_deg_per_h, gyroscope_noise_density, gyroscope_random_walk),
``noise_terms_labelled`` (name, label, value, unit, resolved) and ``fit``
(resolved, not_leading, standard_error, standard_error_units, reduced_chi2,
points_used, gauss_markov: {left_out: why the Gauss-Markov bias was left
out, or None}). A term the data cannot resolve is 0 with resolved False;
not_leading True says it was dropped: it leads the model at no fitted tau
known well enough (the fit is then redone without it).

Raises TooFewPoints, InvalidArgument (a tau or deviation not > 0, no term
selected), RankDeficient (the points cannot separate the terms).)");
  m.def("noise_from_fit", &noise_from_fit, arg("result"), arg("terms"), py::kw_only(), arg("tau_min_s") = 0.0,
        arg("tau_max_s") = std::numeric_limits<double>::infinity(),
        R"(allan()'s result with each point's noise type from the fitted terms.

What ``gyro-report allan`` does after its fit (docs/allan.md, "The noise
column"): each point takes the type of the term that contributes most to
the fitted model's Allan variance at its tau (quantization white_phase,
angle random walk white_rate, bias instability flicker_rate, rate random
walk and rate ramp random_walk_rate), tau clamped to the taus the fit used
(``tau_min_s``, ``tau_max_s``: give the ones given to noise_terms()), and
its ``edf``, ``ci_low_dps`` and ``ci_high_dps`` are recomputed as allan()
computes them. ``terms`` is noise_terms()'s result or its "noise_terms":
the five IEEE terms are required; a missing Gauss-Markov key is 0 (a fit
from before that term), and its sd without a correlation time raises.
Returns a new dict (``result`` is not changed); the terms are not refitted.

    curve = allan(rate, 0.001)
    curve = noise_from_fit(curve, noise_terms(curve, tau_min_s=0.1), tau_min_s=0.1)

Raises InvalidArgument (not allan()'s result, a term missing, not a number,
negative or every term 0, no tau in the window).)");
}

}  // namespace gyrodrift
