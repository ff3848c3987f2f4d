// gyro/campaign.h: runs grouped into conditions, aggregated as the paper's
// Tables 3-7, and the reduction between the smallest and the largest N.
//
// A campaign is a set of runs, each with the N its bias estimate used
// (`samples`), its round number and its fitted drift line; build_campaign()
// checks them, groups them by N and aggregates each condition.
//
//   std::vector<gyro::RunFit> runs = ...;           // from logs or a rounds CSV
//   auto c = gyro::build_campaign(std::move(runs));
//   if (!c) return fail(c.error());
//   for (const gyro::Condition& cond : c->conditions) print(cond);
//   if (c->reduction) print(c->reduction->average_slope_percent);
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "gyro/fit.h"
#include "gyro/result.h"

namespace gyro {

/// One run's fitted drift line and where it came from.
struct RunFit {
  int samples = 0;                      ///< N used for the bias estimate (>= 1)
  int round = 0;                        ///< round number within its condition (>= 1)
  double intercept_deg = 0.0;           ///< drift error at t = 0, deg
  double slope_dps = 0.0;               ///< drift rate, deg/s
  double r2 = 0.0;                      ///< coefficient of determination
  std::optional<std::uint64_t> points;  ///< points fitted (absent for given coefficients)
  std::string source;                   ///< where it came from, for messages (a file, or file:line)

  /// A run from a fitted line: coefficients and points taken from `fit`.
  static RunFit from_fit(int samples, int round, const LinearFit& fit, std::string source);
};

/// Intercept (deg), slope (deg/s) and R^2 together: one row of a table.
struct Coefficients {
  double intercept_deg = 0.0;  ///< deg
  double slope_dps = 0.0;      ///< deg/s
  double r2 = 0.0;             ///< dimensionless
};

/// All runs with one N, aggregated.
struct Condition {
  int samples = 0;                              ///< N
  std::vector<RunFit> runs;                        ///< sorted by round
  Coefficients average;                         ///< mean over runs of each coefficient
  std::optional<Coefficients> standard_error;   ///< sample sd / sqrt(n) of each; absent with one run
  double max_slope_dps = 0.0;                   ///< the largest slope, deg/s
};

/// The change from the smallest N to the largest N.
struct Reduction {
  int from_samples = 0;              ///< the smallest N
  int to_samples = 0;                ///< the largest N
  double average_slope_percent = 0;  ///< (avg_from - avg_to) / avg_from * 100
  double max_slope_percent = 0;      ///< (max_from - max_to) / max_from * 100
};

/// Conditions sorted by N and the reduction between the extremes.
struct Campaign {
  std::vector<Condition> conditions;   ///< sorted by samples
  std::optional<Reduction> reduction;  ///< absent with a single condition
};

/// Checks every run, groups the runs into conditions by samples (sorted by
/// samples), sorts each condition's runs by round (never by file name), and
/// aggregates each condition (Condition) and the reduction from the smallest
/// to the largest N (Reduction). Fails with too_few_points (no runs),
/// invalid_argument (samples or round < 1, a non-finite coefficient, or a
/// reduction from an average or maximum slope of 0; the message names the
/// run's source), duplicate_run (two runs with the same samples and round;
/// the message names both sources).
[[nodiscard]] Result<Campaign> build_campaign(std::vector<RunFit> runs);

}  // namespace gyro
