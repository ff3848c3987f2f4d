// rate_noise_fit.cpp: see rate_noise_fit.h.
#include "rate_noise_fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "gyro/allan.h"
#include "gyro/rate_series.h"
#include "gyro/resample.h"
#include "gyro/sampling.h"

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

Result<NoiseFit> fit_rate_noise(std::span<const RateRows> files, std::optional<double> resample_s,
                                const FitFilter& filter, std::string_view what) {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  const AllanOptions opt;  // allan's defaults: decade20, gap factor 1.5, one sigma, auto noise
  auto fail = [&](Errc code, const std::string& m) {
    return make_error(code, fmt::format("{}: {}", what, m));
  };
  if (files.empty()) return fail(Errc::invalid_argument, "no recording");
  // The files' timestamps and rates, one NaN between two files (it ends a
  // segment, as allan pools them).
  std::vector<double> all_t, values;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i > 0) all_t.push_back(kNaN);
    all_t.insert(all_t.end(), files[i].t_s.begin(), files[i].t_s.end());
  }
  if (resample_s) {
    for (std::size_t i = 0; i < files.size(); ++i) {
      if (i > 0) values.push_back(kNaN);
      values.insert(values.end(), files[i].rate_dps.begin(), files[i].rate_dps.end());
    }
    auto bins = resample_rate(all_t, values, *resample_s);
    if (!bins) return fail(bins.error().code, bins.error().message);
    return fit_curve(allan_from_rate_in_place(bins->value, *resample_s, opt), filter, BelowBend::left_out,
                     what);
  }
  const SamplingStats sampling = measure_sampling(all_t, opt.gap_factor);
  std::vector<std::optional<double>> intervals_us;
  for (const RateRows& f : files) intervals_us.push_back(f.interval_us);
  const double tau0_s = rate_tau0_s(sampling.median_step_s, intervals_us);
  if (!(tau0_s > 0.0))
    return fail(Errc::too_few_points, "not enough data: need at least 2 increasing timestamps");
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (i > 0) values.push_back(kNaN);
    (void)append_split_at_gaps(files[i].t_s, files[i].rate_dps, tau0_s, opt.gap_factor, values);
  }
  return fit_curve(allan_from_rate_in_place(values, tau0_s, opt), filter, BelowBend::shaped, what);
}

}  // namespace gyro::report
