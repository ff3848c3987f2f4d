// allan_fit_window.h: gyro-report allan's fit window against the sensor's
// low-pass filter, and what the fit report says about it.
//
// The filter comes from the files' `# dlpf_bandwidth_hz:` / `# dlpf_cfg:`
// lines (gyro/stream_filter.h) or from --bandwidth-hz. On rates read every
// tau0 the fit then gives the white term the filter's shape
// (NoiseFitOptions::white_filter) over every tau; on averaged bins or an
// angle, whose shape below the bend differs, it starts where the filter no
// longer bends the curve (gyro/filter_bend.h). Without a filter,
// check_short_tau_end() judges the fit, and the report marks terms it
// cannot trust (docs/allan.md, "The sensor's filter").
//
//   auto filter = fit_filter(files, *args);
//   fit_opt = fit_options_for_filter(*filter, curve->tau0_s, BelowBend::shaped, fit_opt);
//   FitReport rep = fit_report(curve, fit, fit_opt, *filter);
//   if (!rep.check.reliable) warn(unreliable_warning(rep));
#pragma once

#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/allan.h"
#include "gyro/filter_bend.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace CLI {
class App;
}  // namespace CLI

namespace gyro::report {

/// allan's options about the filter.
struct FilterArgs {
  std::optional<double> bandwidth_hz;  ///< --bandwidth-hz, as given (> 0)
};

/// Adds --bandwidth-hz to `app`, writing into `*args`.
void add_filter_options(CLI::App& app, const std::shared_ptr<FilterArgs>& args);

/// The filter the fit window accounts for.
struct FitFilter {
  std::optional<double> bandwidth_hz;  ///< unset: nothing says what it was
  std::string from;                ///< where it came from ("--bandwidth-hz", "the file header (dlpf_cfg 2)")
  double bend_tau_s = 0;           ///< filter_bend_tau_s(bandwidth), 0 when unset
  std::vector<std::string> notes;  ///< files that state another filter, or none
};

/// The filter of `files` (the lowest bandwidth any states: the widest bend)
/// unless --bandwidth-hz gives one. Fails with the file:line of a malformed
/// `# dlpf_...` line, or a file that cannot be read.
Result<FitFilter> fit_filter(std::span<const std::string> files, const FilterArgs& args);

/// How a fit treats the taus below the filter's bend.
enum class BelowBend {
  /// The white term takes the filter's shape there (rates read every tau0,
  /// the shape sampled_filtered_white_avar_shape() is exact for).
  shaped,
  /// They are left out (averaged bins, angles: another shape there).
  left_out,
};

/// `base` with the filter applied: for `shaped`, white_filter set to the
/// bandwidth and `tau0_s`; for `left_out`, tau_min_s raised to the bend.
/// `base` unchanged without a bandwidth.
NoiseFitOptions fit_options_for_filter(const FitFilter& filter, double tau0_s, BelowBend below,
                                       NoiseFitOptions base) noexcept;

/// What the fit report states beside the terms.
struct FitReport {
  FitFilter filter;
  FitCheck check;
  double tau_first_s = 0, tau_last_s = 0;  ///< the taus the fit used (0 with none)
  std::size_t points = 0;
  double reduced_chi2 = 0;
  std::size_t taus_below_bend = 0;  ///< curve points below the filter's bend
  /// The white term's filter in the fit (known(): the taus below the bend
  /// fitted with its shape, not left out).
  WhiteNoiseFilter white_filter;
  double tau0_s = 0;                ///< the curve's sample period
  /// With a filter: the white level of its output read every tau0 over the
  /// sensor's density (point_sampled_white_factor); 1 without.
  double white_level_factor = 1;
};

/// The report of `fit` over `curve`, fitted with `options`.
FitReport fit_report(const AllanCurve& curve, const NoiseFit& fit, const NoiseFitOptions& options,
                     const FitFilter& filter);

/// One line (no newline): the taus used, the reduced chi^2, the filter.
std::string fit_window_text(const FitReport& r);

/// The one-line warning for unreliable terms, with the remedy (no newline,
/// no program prefix).
std::string unreliable_warning(const FitReport& r);

/// The value column of one term's line (no newline): "7.5e-05 deg/s" when
/// resolved, else "not resolved (0 UNIT: ...)" saying why (at the bound 0,
/// or, NoiseFit::not_leading, leading the model at no tau known well
/// enough, the text naming the default lead_min_edf, or the Gauss-Markov
/// bias's NoiseFit::gauss_markov_left_out).
std::string term_value_text(const NoiseFit& fit, NoiseTerm term, double value, std::string_view unit);

/// One line (no newline): each resolved term's standard error in the
/// column's units, `unit` (noise_term_unit for a gyro, accel_term_unit for
/// an accelerometer): "standard errors: N +- 7.5e-05 deg/s/sqrt(Hz), ...".
std::string standard_errors_text(const NoiseFit& fit, std::string_view (*unit)(NoiseTerm));

/// The JSON's "fit"."gauss_markov": left_out (NoiseFit::gauss_markov_left_out,
/// or null).
nlohmann::ordered_json gauss_markov_fit_json(const NoiseFit& fit);

/// The members added to the JSON's "fit": tau_min_s, tau_max_s,
/// taus_below_filter_bend, filter (null or bandwidth_hz, bend_tau_s,
/// white_level_factor, below_bend: "filtered_white_shape" or "left_out", from),
/// reliable, unreliable_reason (null when reliable).
nlohmann::ordered_json fit_report_json(const FitReport& r);

}  // namespace gyro::report
