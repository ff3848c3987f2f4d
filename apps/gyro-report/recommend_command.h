// gyro-report recommend and gyro-report predict: the N (and sample interval)
// to choose, and the drift slope the paper's protocol should measure, from
// the gyro's noise terms (gyro/prediction.h).
//
// The noise terms come from `--allan-json FILE` (what `gyro-report allan
// --json` wrote), or the datasheet (white noise 0.005 deg/s/sqrt(Hz) only),
// or the virtual rig's sensor model (`--rig-model`), with any of
// `--arw/--bias-instability/--rrw` (deg/sqrt(h), deg/h, deg/h/sqrt(h))
// overriding one term. The rows (closed-form mean, the seeded Monte Carlo's
// expected maximum over the rounds and its band, with as many runs as the
// band needs unless --mc-runs / --predict-runs say otherwise, and the
// paper's values) are libgyro's gyro::predict_table (gyro/predicted_table.h);
// the commands here parse the options, choose the noise terms and print.
//
// predict_for_report() is predict's computation for the main report's
// --predict overlay (Fig. 8 and 9, the summary, the JSON and the HTML).
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "gyro/noise_terms.h"
#include "gyro/predicted_table.h"
#include "gyro/result.h"
#include "gyro_apps/subcommand.h"

namespace gyro::report {

/// Adds `recommend` to `parent` as a subcommand with its options and
/// --help; run() runs the parsed subcommand and returns the exit code:
/// exit_code::ok, failed (bad input, the message on stderr) or usage.
apps::Subcommand add_recommend_command(CLI::App& parent);

/// Adds `predict` to `parent` as a subcommand: the predicted mean and
/// expected maximum slope for a list of N at 5 ms beside the paper's
/// measured values. Exit codes as recommend's.
apps::Subcommand add_predict_command(CLI::App& parent);

/// The prediction overlaid on the main report (`gyro-report --predict`):
/// where the noise comes from and how the Monte Carlo runs.
struct ReportPredictionOptions {
  std::string allan_json;  ///< noise terms from `gyro-report allan --json` (empty: not used)
  bool rig_model = false;  ///< the virtual rig's sensor model (else the datasheet)
  /// Terms fitted here, as allan_json would hold them (used when allan_json
  /// is empty and rig_model false); the source then says "fitted (fitted_from)".
  std::optional<NoiseTerms> fitted_terms;
  std::string fitted_from;  ///< what fitted_terms were fitted to (the recordings)
  int rounds = 5;           ///< rounds for the expected maximum (>= 1)
  /// Monte Carlo runs per N (unset: gyro::max_band_runs(rounds), enough for
  /// the band of the maximum; 0: no expected maximum and no band).
  std::optional<int> mc_runs;
  std::uint64_t seed = 1;                   ///< run r uses seed + r
  double sample_interval_s = 0.005;         ///< bias sample interval, s (the paper's 5 ms)
  int readings = 4000;                      ///< yaw readings per run (>= 2; the paper's 4000)
  double reading_interval_s = 0.015;        ///< their spacing, s (the paper's 15 ms)
  bool reading_interval_from_logs = false;  ///< reading_interval_s is the logs' interval_ms (for the output)
  std::string reading_interval_note;        ///< why it is not (empty when it is), for the output
};

/// The predicted slopes for the N of a report, as `gyro-report predict`
/// computes them (the same code path, so the numbers are identical for the
/// same options).
struct ReportPrediction {
  std::string model;              ///< short model name for legends: "datasheet", "rig model" or "Allan fit"
  std::string source;             ///< where the noise terms came from (a sentence)
  int rounds = 5;                 ///< rounds of the expected maximum
  int mc_runs = 0;                ///< Monte Carlo runs per N (0: none)
  bool mc_runs_automatic = true;  ///< mc_runs from gyro::max_band_runs (else the option)
  /// The sd of the probability that the maximum stays below each edge of its
  /// band, from the finite runs (gyro::max_band_edge_coverage_sd); 0 without.
  double max_band_low_coverage_sd = 0, max_band_high_coverage_sd = 0;
  std::uint64_t seed = 1;                   ///< the Monte Carlo seed
  double sample_interval_s = 0.005;         ///< s
  int readings = 4000;                      ///< yaw readings per run
  double reading_interval_s = 0.015;        ///< s
  bool reading_interval_from_logs = false;  ///< taken from the logs' interval_ms (else the paper's default)
  std::string reading_interval_note;        ///< why the logs' interval was not used (empty: it was)
  bool approximate = false;                 ///< the closed form was approximate (bias instability)
  double max_band_low_probability = 0.1;    ///< the quantile of the maximum's band's lower edge
  double max_band_high_probability = 0.9;   ///< and of its upper edge
  /// One N's prediction (gyro/predicted_table.h): the closed-form mean and
  /// sd, the Monte Carlo, the mean band (mean +- sd / sqrt(rounds)) and the
  /// maximum's band between its max_band_*_probability quantiles. The
  /// paper's columns are left out of the report's outputs.
  using Row = PredictedSlopes;
  std::vector<Row> rows;  ///< one per N asked, in that order
};

/// Predicts the slope for each N in `samples` (each >= 1). Fails with the
/// Allan JSON's read error, or invalid_argument from the prediction.
Result<ReportPrediction> predict_for_report(const ReportPredictionOptions& options,
                                            const std::vector<int>& samples);

/// The prediction as a JSON object: model, source,
/// rounds, monte_carlo_runs, monte_carlo_runs_from ("automatic" or
/// "option"), max_band_edge_coverage_sd ([low, high] or null), seed, sample_interval_s, readings,
/// reading_interval_s, reading_interval_from ("logs" or "paper_default"), reading_interval_note (null when
/// from the logs), closed_form_approximate, max_band_probabilities and "slopes":
/// [{samples, closed_form_mean_slope_dps, monte_carlo_mean_slope_dps,
/// monte_carlo_expected_max_slope_dps, closed_form_sd_slope_dps,
/// mean_band_low_slope_dps, mean_band_high_slope_dps, mean_band_from,
/// max_band_low_slope_dps, max_band_high_slope_dps, max_band_low_se_slope_dps,
/// max_band_high_se_slope_dps}] (null where there is
/// no MC or no sd).
nlohmann::ordered_json prediction_json(const ReportPrediction& p);

}  // namespace gyro::report
