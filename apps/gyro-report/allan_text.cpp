// gyro-report allan's text (see allan_text.h).
#include "allan_text.h"

#include <fmt/format.h>

#include "allan_fit_window.h"
#include "allan_sampling_text.h"
#include "allan_term_text.h"
#include "gyro/accel_noise_terms.h"
#include "gyro/allan_option_names.h"
#include "gyro/name_list.h"
#include "gyro/noise_term_names.h"
#include "gyro/recording_reader.h"
#include "gyro/text_escape.h"

namespace gyro::report {

std::string sampling_block(const std::vector<std::string>& files, std::string_view time_column,
                           const SamplingStats& s) {
  std::string o = fmt::format("gyro-report allan: sampling of {} in {}:\n", escape_control(time_column),
                              escape_control(name_list(files)));
  o += fmt::format(
      "  steps: median {:.6g} s, 1st percentile {:.6g} s, 99th percentile {:.6g} s; {} not increasing\n",
      s.median_step_s, s.p01_step_s, s.p99_step_s, s.non_increasing);
  o +=
      fmt::format("  outside the gap window [{:.6g}, {:.6g}] s (--gap-factor {:.6g}): {:.1f} % of {} steps\n",
                  s.window_low_s, s.window_high_s, s.gap_factor, 100.0 * s.outside_share, s.steps);
  o += fmt::format("  segments: {}, the longest {:.6g} s ({} samples)\n", s.segments, s.longest_segment_s,
                   s.longest_segment_samples);
  return o;
}

std::string column_text(const std::vector<std::string>& files, const PooledSeries& p, const ColumnResult& r,
                        double confidence) {
  const AllanCurve& c = r.curve;
  const SplitSummary& split = r.split;
  const NoiseFit& fit = r.fit;
  std::string out;
  const std::string_view used = p.resample ? "bins" : "samples";
  if (p.layout) {
    out += fmt::format("Allan deviation (overlapping) of {}, column {}\n", name_list(files), r.name);
    out += fmt::format(
        "input: {} {} ({}; time column {} in {}), tau0 = {:.6g} s, {} {} used, {} "
        "segment(s)\n",
        p.imu ? "IMU stream, column" : "rate column", r.name,
        r.accel ? "g" : rate_unit_name(p.layout->rate_unit), p.layout->time_column,
        time_unit_name(p.layout->time_unit), c.tau0_s, c.samples_used, used, c.segments);
  } else {
    out += fmt::format("Allan deviation (overlapping) of {}\n", name_list(files));
    out += fmt::format("input: {}, tau0 = {:.6g} s, {} {} used, {} segment(s)\n",
                       p.kind == StillInput::angle ? "yaw angle (run log)" : "rate stream", c.tau0_s,
                       c.samples_used, used, c.segments);
  }
  if (p.resample) out += resample_line(*p.resample) + "\n";
  for (const auto& n : split.notes) out += "note: " + n + "\n";
  out += fmt::format("\n{:>12} {:>10} {:>13} {:>13} {:>13} {:>10}  {}\n", "tau_s", "m",
                     r.accel ? "adev_g" : "adev_dps", fmt::format("ci_low({:.0f}%)", confidence * 100),
                     fmt::format("ci_high({:.0f}%)", confidence * 100), "edf", "noise (for the EDF)");
  for (const AllanPoint& pt : c.points) {
    out += fmt::format("{:>12.6g} {:>10} {:>13.6g} {:>13.6g} {:>13.6g} {:>10.4g}  {}\n", pt.tau_s, pt.m,
                       pt.adev_dps, pt.ci_low_dps, pt.ci_high_dps, pt.edf, power_law_noise_name(pt.noise));
  }
  // What the fit used and how well it holds, before the terms (their
  // block stays one line per term).
  out += "\n" + fit_window_text(r.report) + "\n" +
         standard_errors_text(fit, r.accel ? accel_term_unit : noise_term_unit) + "\n";
  if (r.noise_from_fit)
    out +=
        "fit: the noise column is the fitted term that dominates each tau (outside the fitted taus, the "
        "nearest one's)\n";
  if (!r.report.check.reliable) out += "UNRELIABLE: " + r.report.check.reason + "\n";
  out += fmt::format("IEEE 952 noise terms fitted to the curve ({} points, reduced chi^2 {:.3g}):\n",
                     fit.points_used, fit.reduced_chi2);
  return out +
         axis_terms_text(fit, r.report.check.reliable, r.accel ? accel_term_table() : gyro_term_table());
}

std::string temperature_text(const TemperatureSummary& t) {
  if (t.readings == 0) {
    return fmt::format("\ndie temperature ({}) over the record: no sample ({} lost)\n", t.column, t.lost);
  }
  return fmt::format(
      "\ndie temperature ({}) over the record: first {:.4f} C, last {:.4f} C, min {:.4f} C, max {:.4f} C, "
      "mean {:.4f} C ({} samples, {} lost skipped)\n",
      t.column, t.first_c, t.last_c, t.min_c, t.max_c, t.mean_c(), t.readings, t.lost);
}

std::string allan_text(const std::vector<std::string>& files, const PooledSeries& p,
                       const std::vector<ColumnResult>& results, double confidence) {
  std::string text;
  for (std::size_t k = 0; k < results.size(); ++k) {
    text += (k ? "\n" : "") + column_text(files, p, results[k], confidence);
  }
  if (const std::vector<AxisFit> gyro = gyro_axes(results); p.imu && gyro.size() > 1)
    text += mean_terms_text(gyro, "noise terms", gyro_term_table());
  if (const std::vector<AxisFit> accel = accel_axes(results); accel.size() > 1)
    text += mean_terms_text(accel, "accelerometer noise terms", accel_term_table());
  if (p.temperature) text += temperature_text(*p.temperature);
  return text;
}

}  // namespace gyro::report
