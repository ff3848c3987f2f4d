// The predicted table's rows (see gyro/predicted_table.h).
#include "gyro/predicted_table.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace gyro {
namespace {

constexpr std::array<PaperSlopes, 5> kPaper{{{10, 0.0198, 0.0755},
                                             {50, 0.0193, 0.0307},
                                             {100, 0.0072, 0.0196},
                                             {500, 0.0053, 0.0104},
                                             {1000, 0.0033, 0.0070}}};

/// What every row needs of the options before anything is computed.
Result<void> check_options(const PredictionOptions& o) {
  if (o.protocol.rounds < 1) {
    return make_error(Errc::invalid_argument,
                      fmt::format("prediction: rounds must be >= 1, got {}", o.protocol.rounds));
  }
  if (o.mc_runs && *o.mc_runs < 0) {
    return make_error(Errc::invalid_argument,
                      fmt::format("prediction: {} Monte Carlo runs; 0 (none) or more needed", *o.mc_runs));
  }
  return {};
}

}  // namespace

std::span<const PaperSlopes> paper_slopes() noexcept { return kPaper; }

std::optional<PaperSlopes> paper_slopes_for(int samples, double sample_interval_s) noexcept {
  if (!(std::fabs(sample_interval_s - kPaperSampleIntervalS) < 1e-12)) return std::nullopt;
  for (const PaperSlopes& r : kPaper) {
    if (r.samples == samples) return r;
  }
  return std::nullopt;
}

int prediction_runs(std::optional<int> mc_runs, int rounds) noexcept {
  if (mc_runs == 0) return 0;
  return std::max({mc_runs.value_or(max_band_runs(rounds)), rounds, 2});
}

Result<SlopeMonteCarlo> monte_carlo_slopes(const NoiseTerms& terms, const DriftProtocol& protocol, int runs,
                                           std::uint64_t seed) {
  if (runs < std::max(protocol.rounds, 2)) {
    return make_error(
        Errc::invalid_argument,
        fmt::format("Monte Carlo: {} runs; at least the rounds ({}) and 2 needed", runs, protocol.rounds));
  }
  auto slopes = sample_slopes(terms, protocol, runs, seed);
  if (!slopes) return std::move(slopes).error();
  SlopeMonteCarlo mc;
  // Summed in run order, so the numbers do not depend on anything but the seed.
  const double n = static_cast<double>(slopes->size());
  double sum = 0, ss = 0;
  for (double v : *slopes) sum += v;
  mc.distribution.mean_dps = sum / n;
  for (double v : *slopes) ss += (v - mc.distribution.mean_dps) * (v - mc.distribution.mean_dps);
  mc.distribution.sd_dps = std::sqrt(ss / (n - 1.0));
  mc.distribution.standard_error_dps = mc.distribution.sd_dps / std::sqrt(n);
  auto emax = expected_max_of_rounds(*slopes, protocol.rounds);
  if (!emax) return std::move(emax).error();
  mc.distribution.expected_max_dps = *emax;
  auto band = max_of_rounds_band(*slopes, protocol.rounds, kMaxBandLowProbability, kMaxBandHighProbability);
  if (!band) return std::move(band).error();
  mc.max_band = *band;
  mc.distribution.slopes_dps = std::move(*slopes);
  return mc;
}

std::string_view mean_band_from_name(MeanBandFrom from) noexcept {
  switch (from) {
    case MeanBandFrom::closed_form:
      return "closed_form";
    case MeanBandFrom::monte_carlo:
      return "monte_carlo";
    case MeanBandFrom::none:
      break;
  }
  return {};
}

Result<PredictedSlopes> predict_slopes(const NoiseTerms& terms, int samples,
                                       const PredictionOptions& options) {
  if (samples < 1)
    return make_error(Errc::invalid_argument, fmt::format("prediction: N = {} is not >= 1", samples));
  if (auto ok = check_options(options); !ok) return std::move(ok).error();
  DriftProtocol p = options.protocol;
  p.samples = samples;
  auto cf = predict_slope_closed_form(terms, p, options.closed_form_sd);
  if (!cf) return std::move(cf).error();
  std::optional<SlopeMonteCarlo> mc;
  if (const int runs = prediction_runs(options.mc_runs, p.rounds); runs > 0) {
    auto m = monte_carlo_slopes(terms, p, runs, options.seed);
    if (!m) return std::move(m).error();
    mc = std::move(*m);
  }
  PredictedSlopes r;
  r.samples = samples;
  r.closed_form_mean_dps = cf->mean_dps;
  r.closed_form_sd_dps = cf->sd_dps;
  r.bias_error_sd_dps = cf->bias_error_sd_dps;
  r.approximate = cf->approximate;
  if (mc) {
    r.mc_mean_dps = mc->distribution.mean_dps;
    r.mc_expected_max_dps = mc->distribution.expected_max_dps;
    r.max_band_low_dps = mc->max_band.low_dps;
    r.max_band_high_dps = mc->max_band.high_dps;
    r.max_band_low_se_dps = mc->max_band.low_se_dps;
    r.max_band_high_se_dps = mc->max_band.high_se_dps;
  }
  // The average of `rounds` runs: the mean +- one standard error.
  const std::optional<double> sd =
      cf->sd_dps ? cf->sd_dps : (mc ? std::optional<double>(mc->distribution.sd_dps) : std::nullopt);
  if (sd) {
    const double se = *sd / std::sqrt(static_cast<double>(p.rounds));
    r.mean_band_low_dps = cf->mean_dps - se;
    r.mean_band_high_dps = cf->mean_dps + se;
    r.mean_band_from = cf->sd_dps ? MeanBandFrom::closed_form : MeanBandFrom::monte_carlo;
  }
  if (const auto paper = paper_slopes_for(samples, p.sample_interval_s)) {
    r.paper_average_dps = paper->average_dps;
    r.paper_max_dps = paper->max_dps;
  }
  return r;
}

Result<PredictedTable> predict_table(const NoiseTerms& terms, const std::vector<int>& samples,
                                     const PredictionOptions& options) {
  if (auto ok = check_options(options); !ok) return std::move(ok).error();
  PredictedTable t;
  t.rounds = options.protocol.rounds;
  for (int n : samples) {
    auto row = predict_slopes(terms, n, options);
    if (!row) return std::move(row).error();
    t.approximate = t.approximate || row->approximate;
    t.rows.push_back(std::move(*row));
  }
  t.mc_runs = prediction_runs(options.mc_runs, t.rounds);
  t.mc_runs_automatic = !options.mc_runs;
  if (t.mc_runs > 0) {
    t.max_band_low_coverage_sd = max_band_edge_coverage_sd(t.rounds, kMaxBandLowProbability, t.mc_runs);
    t.max_band_high_coverage_sd = max_band_edge_coverage_sd(t.rounds, kMaxBandHighProbability, t.mc_runs);
  }
  return t;
}

}  // namespace gyro
