// gyro-report allan --plot (see allan_plot.h).
#include "allan_plot.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <limits>
#include <string_view>
#include <utility>

#include "allan_imu.h"
#include "gyro/noise_terms.h"

namespace gyro::report {

namespace {

/// The data points (with their confidence intervals as bars) and the fitted
/// model of one curve (its white term shaped by `white` when the fit was).
std::pair<Series, Series> curve_series(const AllanCurve& c, const NoiseFit& fit,
                                       const WhiteNoiseFilter& white) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Series data, model;
  data.markers = true;
  data.line = false;
  for (const AllanPoint& p : c.points) {
    if (!(p.adev_dps > 0.0) || !(p.tau_s > 0.0)) continue;
    data.x.push_back(p.tau_s);
    data.y.push_back(p.adev_dps);
    const bool ci = p.ci_low_dps > 0.0 && p.ci_high_dps > 0.0;
    data.y_low.push_back(ci ? p.ci_low_dps : kNaN);
    data.y_high.push_back(ci ? p.ci_high_dps : kNaN);
    const double m = noise_model_adev(fit.terms, p.tau_s, white);
    if (m > 0.0) {
      model.x.push_back(p.tau_s);
      model.y.push_back(m);
    }
  }
  return {std::move(data), std::move(model)};
}

}  // namespace

/// The log-log figure: the curve with its confidence intervals as bars, the
/// fitted model and each resolved term alone, on log axes (decades 10^k).
/// Several rate columns: each column's curve and fitted model in a colour
/// of its own, named by the column (the terms alone would crowd it).
Plot allan_plot(const std::vector<ColumnResult>& results, double confidence) {
  Plot plot;
  plot.title = "Allan deviation (overlapping) and the fitted IEEE 952 terms";
  plot.x_label = "Averaging time tau (s)";
  plot.y_label = "Allan deviation sigma(tau) (deg/s)";
  plot.log_x = true;
  plot.log_y = true;
  if (results.size() > 1) {
    for (std::size_t k = 0; k < results.size(); ++k) {
      auto [data, model] = curve_series(results[k].curve, results[k].fit, results[k].report.white_filter);
      data.label = fmt::format("{} ADEV ({:.0f}% CI)", results[k].name, confidence * 100);
      model.label = fmt::format("{} fit", results[k].name);
      data.colour = model.colour = static_cast<int>(k);
      plot.series.push_back(std::move(data));
      if (!model.x.empty()) plot.series.push_back(std::move(model));
    }
    return plot;
  }
  const AllanCurve& c = results.front().curve;
  const NoiseFit& fit = results.front().fit;
  auto [data, model] = curve_series(c, fit, results.front().report.white_filter);
  data.label = fmt::format("ADEV ({:.0f}% CI)", confidence * 100);
  model.label = "fit";
  plot.series.push_back(std::move(data));
  if (!model.x.empty()) plot.series.push_back(std::move(model));
  // Short legend names (the legend box is narrow); the caption and docs spell them out.
  constexpr std::array<std::string_view, kNoiseTermCount> kNames{"Q",     "ARW N",  "BI B",
                                                                 "RRW K", "ramp R", "GM bias"};
  // Term lines are clipped to a decade below the data so the axis stays on the data.
  double lowest = std::numeric_limits<double>::infinity();
  for (const AllanPoint& p : c.points) {
    if (p.adev_dps > 0.0) lowest = std::min(lowest, p.adev_dps);
  }
  for (std::size_t k = 0; k < kNoiseTermCount; ++k) {
    if (!fit.resolved[k]) continue;
    Series s;
    s.label = std::string(kNames[k]);
    for (const AllanPoint& p : c.points) {
      const double v = noise_term_adev(fit.terms, static_cast<NoiseTerm>(k), p.tau_s);
      if (v > 0.1 * lowest && p.tau_s > 0.0) {
        s.x.push_back(p.tau_s);
        s.y.push_back(v);
      }
    }
    if (!s.x.empty()) plot.series.push_back(std::move(s));
  }
  return plot;
}

std::vector<std::pair<std::string, Plot>> allan_figures(const std::vector<ColumnResult>& results,
                                                        const std::string& plot_path, double confidence) {
  std::vector<ColumnResult> gyro_columns, accel_columns;
  for (const ColumnResult& r : results) (r.accel ? accel_columns : gyro_columns).push_back(r);
  std::vector<std::pair<std::string, Plot>> figures;
  if (!gyro_columns.empty()) figures.emplace_back(plot_path, allan_plot(gyro_columns, confidence));
  if (!accel_columns.empty()) {
    Plot p = allan_plot(accel_columns, confidence);
    make_accel_figure(p);
    figures.emplace_back(gyro_columns.empty() ? plot_path : accel_plot_path(plot_path), std::move(p));
  }
  return figures;
}

Result<PlotFormat> plot_format_of_path(const std::string& path) {
  const auto dot = path.rfind('.');
  if (dot != std::string::npos) {
    if (const auto f = plot_format_named(std::string_view(path).substr(dot + 1))) return *f;
  }
  return make_error(Errc::invalid_argument,
                    fmt::format("--plot {}: the file name must end in .png, .svg or .pdf", path));
}

}  // namespace gyro::report
