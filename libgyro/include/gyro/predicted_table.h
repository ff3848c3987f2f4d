// gyro/predicted_table.h: the rows of `gyro-report predict` (and of the
// report's --predict overlay, and of gyrodrift.predict): for each N, the
// drift slope the paper's protocol should measure, the bands where the
// average and the maximum over the rounds are expected, and what the paper
// measured. Each row puts together the pieces of gyro/prediction.h.
//
//   gyro::PredictionOptions o;                 // the paper's protocol, 1079 runs, seed 1
//   o.protocol.dlpf_bandwidth_hz = gyro::dlpf_bandwidth_hz(2);
//   auto t = gyro::predict_table(gyro::datasheet_noise_terms(), {10, 100}, o);
//   if (!t) return t.error();
//   double m = t->rows[0].closed_form_mean_dps;     // deg/s, N = 10
//   double paper = *t->rows[0].paper_average_dps;   // 0.0198, the paper's Table 3
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "gyro/noise_terms.h"
#include "gyro/prediction.h"
#include "gyro/result.h"

namespace gyro {

/// What the paper measured for one N: the average and the maximum drift
/// slope of its 5 rounds, deg/s, with bias samples 5 ms apart.
struct PaperSlopes {
  int samples = 0;         ///< N
  double average_dps = 0;  ///< average slope of the 5 rounds, deg/s
  double max_dps = 0;      ///< largest slope of the 5 rounds, deg/s
};

/// The paper's sample interval, s (its measured slopes are at this one only).
inline constexpr double kPaperSampleIntervalS = 0.005;

/// The paper's Tables 3-7, N ascending (10, 50, 100, 500, 1000). Static storage.
std::span<const PaperSlopes> paper_slopes() noexcept;

/// The paper's row for `samples` when it measured that N at
/// `sample_interval_s` (kPaperSampleIntervalS within 1e-12 s); else none.
std::optional<PaperSlopes> paper_slopes_for(int samples, double sample_interval_s) noexcept;

/// The quantiles of the maximum over the rounds that bound its band.
inline constexpr double kMaxBandLowProbability = 0.1;
inline constexpr double kMaxBandHighProbability = 0.9;

/// How the rows are predicted.
struct PredictionOptions {
  /// Sample interval, readings, reading interval, rounds and DLPF of every
  /// row (its `samples` is ignored: each row has its own N).
  DriftProtocol protocol;
  /// The closed form's sd of one run's slope (O(readings^2) per row); without
  /// it the mean band takes the Monte Carlo's sd, or is absent.
  bool closed_form_sd = true;
  /// Monte Carlo runs per row: unset = as many as the band of the maximum
  /// needs (max_band_runs(rounds)); 0 = no Monte Carlo; else this many
  /// (but never fewer than the rounds and 2). Negative: invalid_argument.
  std::optional<int> mc_runs;
  std::uint64_t seed = 1;  ///< run r of every row uses seed + r
};

/// The runs a row's Monte Carlo takes for `mc_runs` and `rounds` (as
/// PredictionOptions::mc_runs says): 0 when mc_runs is 0, else
/// max(mc_runs or max_band_runs(rounds), rounds, 2). For rounds >= 1.
int prediction_runs(std::optional<int> mc_runs, int rounds) noexcept;

/// A Monte Carlo of one run's slope: the draws summarised, and the band of
/// the maximum over protocol.rounds runs.
struct SlopeMonteCarlo {
  SlopeDistribution distribution;  ///< mean, sd (n - 1), standard error, expected maximum and the draws
  MaxBand max_band;                ///< between kMaxBand{Low,High}Probability
};

/// `runs` draws of sample_slopes(terms, protocol, runs, seed) (its
/// Gauss-Markov bias terms.gauss_markov included), summarised. Fails with
/// invalid_argument (as sample_slopes, or runs below max(protocol.rounds, 2)).
Result<SlopeMonteCarlo> monte_carlo_slopes(const NoiseTerms& terms, const DriftProtocol& protocol, int runs,
                                           std::uint64_t seed);

/// Where a row's mean band takes its sd from.
enum class MeanBandFrom {
  none,         ///< no band: no closed-form sd and no Monte Carlo
  closed_form,  ///< the closed form's sd
  monte_carlo,  ///< the Monte Carlo's (no closed-form sd: a rate ramp, or not asked)
};

/// "closed_form" or "monte_carlo" (the JSON's names); empty for none.
std::string_view mean_band_from_name(MeanBandFrom from) noexcept;

/// One N's predicted slopes, deg/s. An optional is absent when what it
/// comes from is: the Monte Carlo (mc_runs 0), the sd (see mean_band_from),
/// the paper's measurement (another N or interval).
struct PredictedSlopes {
  int samples = 0;                            ///< N
  double closed_form_mean_dps = 0;            ///< closed-form mean slope
  std::optional<double> closed_form_sd_dps;   ///< closed-form sd of one run's slope
  double bias_error_sd_dps = 0;               ///< sd of the bias estimate's error (the closed form's)
  bool approximate = false;                   ///< the closed form was approximate (bias instability)
  std::optional<double> mc_mean_dps;          ///< Monte Carlo mean slope
  std::optional<double> mc_expected_max_dps;  ///< Monte Carlo E[max over rounds]
  /// The average of `rounds` runs: mean -+ sd / sqrt(rounds), the closed
  /// form's mean and the sd mean_band_from names.
  std::optional<double> mean_band_low_dps;
  std::optional<double> mean_band_high_dps;
  MeanBandFrom mean_band_from = MeanBandFrom::none;
  std::optional<double> max_band_low_dps;      ///< max over rounds: its kMaxBandLowProbability quantile
  std::optional<double> max_band_high_dps;     ///< and its kMaxBandHighProbability quantile
  std::optional<double> max_band_low_se_dps;   ///< Monte Carlo standard error of the low edge
  std::optional<double> max_band_high_se_dps;  ///< and of the high edge
  std::optional<double> paper_average_dps;     ///< the paper's measured average (paper_slopes_for)
  std::optional<double> paper_max_dps;         ///< and its measured maximum
};

/// The predicted slopes for N = `samples` under `terms` (their Gauss-Markov
/// bias terms.gauss_markov included) and `options`: the closed-form mean and
/// sd of one run's slope; a seeded Monte Carlo of the closed form's own model
/// (sample_slopes) for the mean and the expected maximum over `rounds` runs;
/// the band where the average of `rounds` runs is expected (mean +- sd /
/// sqrt(rounds)); the band that holds the maximum over `rounds` runs with
/// 80 % probability (its 10 % and 90 % quantiles, each edge with its Monte
/// Carlo standard error); and the paper's measured average and maximum slope
/// (Tables 3-7) when N and the sample interval are the paper's. Fails with
/// invalid_argument: samples < 1, rounds < 1, mc_runs < 0, or the closed
/// form's or the Monte Carlo's own domain (terms, terms.gauss_markov, protocol).
Result<PredictedSlopes> predict_slopes(const NoiseTerms& terms, int samples,
                                       const PredictionOptions& options);

/// predict_slopes for several N, and what the rows share.
struct PredictedTable {
  int rounds = 5;                 ///< of the expected maximum and the bands
  int mc_runs = 0;                ///< Monte Carlo runs per row (prediction_runs; 0: none)
  bool mc_runs_automatic = true;  ///< mc_runs from max_band_runs (options.mc_runs unset)
  /// max_band_edge_coverage_sd of each band edge for mc_runs (0 without a Monte Carlo).
  double max_band_low_coverage_sd = 0, max_band_high_coverage_sd = 0;
  bool approximate = false;           ///< some row's closed form was approximate
  std::vector<PredictedSlopes> rows;  ///< one per N asked, in that order
};

/// The rows for every N in `samples` (in order; none is an empty table),
/// each with the same Monte Carlo runs, and how accurate the band's edges
/// are (PredictedTable::max_band_low_coverage_sd, max_band_high_coverage_sd).
/// Fails with invalid_argument for rounds < 1 or mc_runs < 0 (even with no
/// N), else with the first failing row's error (as predict_slopes; its
/// message names the N when it is the N that is wrong).
Result<PredictedTable> predict_table(const NoiseTerms& terms, const std::vector<int>& samples,
                                     const PredictionOptions& options);

}  // namespace gyro
