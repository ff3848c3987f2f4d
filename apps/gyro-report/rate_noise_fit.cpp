// rate_noise_fit.cpp: see rate_noise_fit.h.
#include "rate_noise_fit.h"

#include <fmt/format.h>

#include <vector>

#include "gyro/allan.h"
#include "gyro/resample.h"

namespace gyro::report {

namespace {

/// The terms of `curve` as allan fits them (every term, `filter` taken as
/// `below` says), or why not.
Result<NoiseFit> fit_curve(Result<AllanCurve> curve, const FitFilter& filter, BelowBend below,
                           std::string_view what) {
  auto fail = [&](Errc code, const std::string& m) {
    return make_error(code, fmt::format("{}: {}", what, m));
  };
  if (!curve) return fail(curve.error().code, "not enough data for the noise fit: " + curve.error().message);
  if (curve->points.empty())
    return fail(
        Errc::too_few_points,
        fmt::format("not enough data for the noise fit: no tau fits in the longest segment ({} samples "
                    "used)",
                    curve->samples_used));
  const NoiseFitOptions fit_opt = fit_options_for_filter(filter, curve->tau0_s, below, {});
  auto fit = fit_noise_terms(curve->points, fit_opt);
  if (!fit)
    return fail(fit.error().code, fmt::format("not enough data to fit the noise terms ({} taus): {}",
                                              curve->points.size(), fit.error().message));
  return fit;
}

}  // namespace

Result<NoiseFit> fit_rate_noise(std::span<const RateRecording> files, std::optional<double> resample_s,
                                const FitFilter& filter, std::string_view what) {
  const AllanOptions opt;  // allan's defaults: decade20, gap factor 1.5, one sigma, auto noise
  StillSeriesOptions pool_opt;
  pool_opt.gap_factor = opt.gap_factor;
  pool_opt.keep_rate_times = resample_s.has_value();
  auto series = pool_rate_recordings(files, pool_opt, what);
  if (!series) return std::move(series).error();
  std::vector<double>& rate = series->values[0];
  if (resample_s) {
    auto bins = resample_rate(series->t_s, rate, *resample_s);
    if (!bins) return make_error(bins.error().code, fmt::format("{}: {}", what, bins.error().message));
    return fit_curve(allan_from_rate_in_place(bins->value, *resample_s, opt), filter, BelowBend::left_out,
                     what);
  }
  return fit_curve(allan_from_rate_in_place(rate, series->rate_tau0_s, opt), filter, BelowBend::shaped, what);
}

}  // namespace gyro::report
