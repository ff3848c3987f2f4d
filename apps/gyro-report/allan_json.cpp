// gyro-report allan --json (see allan_json.h).
#include "allan_json.h"

#include <nlohmann/json.hpp>

#include "allan_fit_window.h"
#include "allan_sampling_text.h"
#include "allan_term_text.h"
#include "gyro/accel_noise_terms.h"
#include "gyro/allan_option_names.h"
#include "gyro/noise_term_names.h"
#include "json_output.h"

namespace gyro::report {

namespace {

nlohmann::ordered_json temperature_json(const TemperatureSummary& t) {
  using nlohmann::ordered_json;
  auto value = [&](double v) { return t.readings > 0 ? ordered_json(v) : ordered_json(nullptr); };
  return {{"column", t.column},
          {"first_c", value(t.first_c)},
          {"last_c", value(t.last_c)},
          {"min_c", value(t.min_c)},
          {"max_c", value(t.max_c)},
          {"mean_c", t.readings > 0 ? ordered_json(t.mean_c()) : ordered_json(nullptr)},
          {"samples", t.readings},
          {"lost", t.lost}};
}

/// The JSON members of one curve that come before "sampling": samples_used,
/// split, notes.
void add_column_head(const ColumnResult& r, nlohmann::ordered_json& o) {
  const SplitSummary& split = r.split;
  o["samples_used"] = r.curve.samples_used;
  o["split"] = {{"split", !split.notes.empty()},
                {"segments", split.segments},
                {"time_gaps", split.time_gaps},
                {"non_finite", split.non_finite},
                {"file_boundaries", split.file_boundaries},
                {"short_segments", split.short_segments}};
  o["notes"] = split.notes;
}

/// The JSON members of one curve after "confidence": curve, noise_terms,
/// noise_terms_labelled, fit.
void add_column_tail(const ColumnResult& r, nlohmann::ordered_json& o) {
  using nlohmann::ordered_json;
  const AllanCurve& c = r.curve;
  const NoiseFit& fit = r.fit;
  ordered_json curve;
  auto array = [&](const std::string& name, auto get) {
    ordered_json a = ordered_json::array();
    for (const AllanPoint& q : c.points) a.push_back(get(q));
    curve[name] = std::move(a);
  };
  const std::string unit = r.accel ? "g" : "dps";  // an accel column's curve is in g
  array("tau_s", [](const AllanPoint& q) { return q.tau_s; });
  array("m", [](const AllanPoint& q) { return q.m; });
  array("adev_" + unit, [](const AllanPoint& q) { return q.adev_dps; });
  array("ci_low_" + unit, [](const AllanPoint& q) { return q.ci_low_dps; });
  array("ci_high_" + unit, [](const AllanPoint& q) { return q.ci_high_dps; });
  array("edf", [](const AllanPoint& q) { return q.edf; });
  array("terms", [](const AllanPoint& q) { return q.terms; });
  array("noise", [](const AllanPoint& q) { return std::string(power_law_noise_name(q.noise)); });
  o["curve"] = std::move(curve);
  add_terms_json(fit, r.accel ? accel_term_table() : gyro_term_table(), o);
  ordered_json resolved = ordered_json::object();
  ordered_json not_leading = ordered_json::object();
  ordered_json standard_error = ordered_json::object();
  ordered_json units = ordered_json::object();
  for (std::size_t i = 0; i < kNoiseTermCount; ++i) {
    const auto term = static_cast<NoiseTerm>(i);
    const std::string key(noise_term_key(term));
    resolved[key] = static_cast<bool>(fit.resolved[i]);
    not_leading[key] = static_cast<bool>(fit.not_leading[i]);
    standard_error[key] = fit.standard_error[i];
    units[key] = r.accel ? accel_term_unit(term) : noise_term_unit(term);
  }
  o["fit"] = {{"resolved", std::move(resolved)},
              {"not_leading", std::move(not_leading)},
              {"standard_error", std::move(standard_error)},
              {"standard_error_units", std::move(units)},
              {"reduced_chi2", fit.reduced_chi2},
              {"points_used", fit.points_used},
              {"gauss_markov", gauss_markov_fit_json(fit)}};
  o["fit"].update(fit_report_json(r.report));
}

}  // namespace

std::string allan_json(const std::vector<std::string>& files, const PooledSeries& p,
                       const std::vector<ColumnResult>& results, const AllanOptions& opt,
                       std::string_view taus) {
  using nlohmann::ordered_json;
  ordered_json o;
  o["files"] = files;
  o["input"] = p.kind == StillInput::angle ? "angle" : "rate";
  o["tau0_s"] = results.front().curve.tau0_s;
  const bool one = results.size() == 1;
  if (one) add_column_head(results.front(), o);
  o["sampling"] = sampling_json(p.sampling);
  o["resample"] = p.resample ? resample_json(*p.resample) : ordered_json(nullptr);
  o["taus"] = std::string(taus);
  o["confidence"] = opt.confidence;
  // An IMU stream: the die temperature (null without a temp_c column).
  auto add_temperature = [&] {
    if (p.imu) o["temperature"] = p.temperature ? temperature_json(*p.temperature) : ordered_json(nullptr);
  };
  if (one) {
    add_column_tail(results.front(), o);
    add_temperature();
    return json_text(o);
  }
  ordered_json names = ordered_json::array();
  ordered_json columns = ordered_json::object();
  for (const ColumnResult& r : results) {
    names.push_back(r.name);
    ordered_json c;
    add_column_head(r, c);
    add_column_tail(r, c);
    columns[r.name] = std::move(c);
  }
  o["rate_columns"] = std::move(names);
  o["columns"] = std::move(columns);
  if (const auto gyro = gyro_axes(results); p.imu && !gyro.empty()) {
    o["mean_over_axes"] = mean_terms_json(gyro, gyro_term_table());
    o["mean_over_axes_unreliable_on"] = unreliable_axes_json(gyro);
  }
  if (const auto accel = accel_axes(results); !accel.empty()) {  // allan_imu.h
    ordered_json list = ordered_json::array();
    for (const AxisFit& a : accel) list.push_back(a.name);
    o["accel_columns"] = std::move(list);
    o["accel_mean_over_axes"] = mean_terms_json(accel, accel_term_table());
    o["accel_mean_over_axes_unreliable_on"] = unreliable_axes_json(accel);
  }
  add_temperature();
  return json_text(o);
}

}  // namespace gyro::report
