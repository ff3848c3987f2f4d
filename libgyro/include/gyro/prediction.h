// gyro/prediction.h: what drift slope the paper's protocol should measure,
// given the gyro's noise, and which N (and sample interval) to choose.
//
// Two answers: the closed form (predict_slope_closed_form; bias instability
// only approximately) and the Monte Carlo (predict_slope_monte_carlo:
// gyro::SensorModel run through the protocol as the firmware does it, for
// the maximum over rounds). How each is computed, and which parts are exact:
// docs/design.md, "How the prediction computes it".
//
//   gyro::NoiseTerms datasheet;                      // or a fit
//   datasheet.angle_random_walk_dps_rthz = 0.005;
//   gyro::DriftProtocol p;  p.samples = 10;
//   auto s = gyro::predict_slope_closed_form(datasheet, p);   // mean 0.0178 deg/s
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "gyro/noise_terms.h"
#include "gyro/result.h"
#include "gyro/sensor_model.h"

namespace gyro {

/// The paper's measurement protocol (Table 2 defaults): the bias is the mean
/// of `samples` readings `sample_interval_s` apart (a wait of T = samples *
/// sample_interval_s); then the bias-corrected rate is integrated and
/// `readings` yaw values are taken `reading_interval_s` apart (t_i = i *
/// reading_interval_s, i = 1..readings); the measured drift slope is the
/// least-squares slope of |yaw| against t.
struct DriftProtocol {
  int samples = 100;                  ///< N, readings averaged for the bias (>= 1)
  double sample_interval_s = 0.005;   ///< spacing of the bias readings, s (> 0)
  int readings = 4000;                ///< yaw readings per run (>= 2)
  double reading_interval_s = 0.015;  ///< spacing of the yaw readings, s (> 0)
  int rounds = 5;                     ///< runs per N, for the expected maximum (>= 1)
  /// Equivalent noise bandwidth of the DLPF, Hz; 0 = bias samples are
  /// independent averages over their interval (variance N^2 / dt each).
  double dlpf_bandwidth_hz = 0.0;
};

/// The closed form's inputs that describe a sensor configuration exactly
/// (up to quantisation and the discrete calibration samples).
struct ClosedFormInputs {
  /// N, K and the bias instability process (terms.gauss_markov) of the
  /// sensor; Q, B and R zero.
  NoiseTerms terms;
  double dlpf_bandwidth_hz = 0;  ///< of the DLPF setting asked for, Hz
};

/// The sensor model's noise as closed-form inputs, for DLPF_CFG `dlpf_cfg`
/// (put dlpf_bandwidth_hz into DriftProtocol).
ClosedFormInputs closed_form_inputs(const SensorConfig& sensor, std::uint8_t dlpf_cfg) noexcept;

/// The slope's distribution from the closed form.
struct SlopeMoments {
  double mean_dps = 0;           ///< E[slope], deg/s
  std::optional<double> sd_dps;  ///< its standard deviation, deg/s (absent when R != 0 or not asked)
  double bias_error_sd_dps = 0;  ///< sd of the bias estimate's error (all terms), deg/s
  bool approximate = false;      ///< true when B > 0 (see the file comment)
};

/// Closed-form mean (and, with `with_sd`, standard deviation: O(readings^2))
/// of the drift slope, the Gauss-Markov bias terms.gauss_markov (if any) on
/// top of the other terms. Exact for the Gaussian yaw of white noise, random
/// walks, a rate ramp, quantisation and a Gauss-Markov bias; bias
/// instability B only approximately (SlopeMoments::approximate). Fails with
/// invalid_argument (protocol out of its domain, negative or non-finite
/// terms, terms.gauss_markov.sd_dps > 0 with tau_s <= 0).
Result<SlopeMoments> predict_slope_closed_form(const NoiseTerms& terms, const DriftProtocol& protocol,
                                               bool with_sd = false);

/// E|yaw(t)| under the closed form's model (terms.gauss_markov included),
/// deg, for t_s >= 0 (the curve the slope is fitted to; useful to plot
/// against Fig. 3-7). Fails as predict_slope_closed_form, or t_s < 0.
Result<double> expected_abs_yaw_deg(const NoiseTerms& terms, const DriftProtocol& protocol, double t_s);

/// Options of the Monte Carlo.
struct MonteCarloOptions {
  std::uint64_t seed = 1;             ///< run r uses seed + r
  int runs = 200;                     ///< simulated runs (>= protocol.rounds)
  double settle_s = 0.2;              ///< still time before the first bias sample, s
  double integration_step_s = 0.001;  ///< the firmware loop's step, s (> 0); readings fall on multiples of it
  std::uint8_t dlpf_cfg = 2;          ///< CONFIG.DLPF_CFG (the firmware's choice: 98 Hz)
  std::uint8_t fs_sel = 0;            ///< GYRO_CONFIG.FS_SEL (0: 131 LSB per deg/s)
  int axis = 2;                       ///< gyro axis (2 = Z, the paper's yaw)
};

/// The slope's distribution from simulated runs.
struct SlopeDistribution {
  double mean_dps = 0;             ///< mean slope, deg/s
  double sd_dps = 0;               ///< sample standard deviation of the slopes, deg/s
  double standard_error_dps = 0;   ///< of the mean: sd / sqrt(runs)
  double expected_max_dps = 0;     ///< E[max of `rounds` runs], deg/s
  std::vector<double> slopes_dps;  ///< every run's slope, in run order
};

/// Monte Carlo of the protocol on the shared sensor model `sensor`. Fails
/// with invalid_argument (protocol or options out of domain, e.g. a reading
/// interval that is not a whole number of integration steps).
Result<SlopeDistribution> predict_slope_monte_carlo(const SensorConfig& sensor, const DriftProtocol& protocol,
                                                    const MonteCarloOptions& options = {});

/// The `probability` quantile of the maximum slope over `rounds`
/// independent runs, estimated from simulated runs `slopes_dps` (e.g. a
/// SlopeDistribution's), deg/s: the probability^(1/rounds) quantile of one
/// run's slope, from the sorted runs with linear interpolation between order
/// statistics (Hyndman & Fan's type 7, numpy's default: position
/// p (runs - 1) from 0). O(runs log runs). Fails with invalid_argument:
/// fewer than 2 runs, rounds < 1, probability outside [0, 1], or a
/// non-finite slope.
Result<double> max_of_rounds_quantile(const std::vector<double>& slopes_dps, int rounds, double probability);

/// Draws of one run's slope from the closed form's own Gaussian model (the
/// model predict_slope_closed_form takes the mean of),
/// sampled exactly at the reading times: the constant rate error after
/// calibration, the white noise's angle random walk, the rate random walk
/// and terms.gauss_markov (each by its exact discrete step), Q on each
/// reading and the rate ramp's mean. No quantisation and no integration step:
/// a few normals per reading, about 100 times cheaper than
/// predict_slope_monte_carlo, so the thousands of runs a band of the maximum
/// over many rounds needs take seconds. Run r uses the generator
/// gyro::Rng(seed + r): reproducible on every platform. Fails with
/// invalid_argument (terms, their Gauss-Markov bias included, or protocol
/// out of domain, runs < 1).
Result<std::vector<double>> sample_slopes(const NoiseTerms& terms, const DriftProtocol& protocol, int runs,
                                          std::uint64_t seed);

/// E[max of `rounds` draws without replacement] from the runs `slopes_dps`
/// (order statistics; every run counts), deg/s. Needs rounds >= 1 and at
/// least `rounds` finite slopes (else invalid_argument).
Result<double> expected_max_of_rounds(const std::vector<double>& slopes_dps, int rounds);

/// How far off the coverage of a band edge estimated from `runs` simulated
/// runs is: the edge at the max's `probability` quantile is one run's
/// p = probability^(1/rounds) quantile; its true distribution value F(edge)
/// scatters like a uniform order statistic, sd sqrt(p (1 - p) / runs), so
/// P(max <= edge) = F(edge)^rounds scatters with sd
/// rounds p^(rounds - 1) sqrt(p (1 - p) / runs). Distribution-free. For
/// rounds >= 1, runs >= 1, probability in (0, 1) (else NaN).
double max_band_edge_coverage_sd(int rounds, double probability, int runs) noexcept;

/// The smallest number of runs for which both edges (the max's p_low and
/// p_high quantiles) have max_band_edge_coverage_sd <= `coverage_sd`, and at
/// least `rounds` and 2: 225 for 1 round, 652 for 3, 1079 for 5, 4279 for 20
/// with the defaults (it grows like rounds: the 0.9^(1/R) quantile moves
/// into the tail). Arguments as max_band_edge_coverage_sd, coverage_sd > 0.
int max_band_runs(int rounds, double p_low = 0.1, double p_high = 0.9, double coverage_sd = 0.02) noexcept;

/// The band of the maximum over `rounds` runs with its own accuracy.
struct MaxBand {
  double low_dps = 0, high_dps = 0;                  ///< the max's p_low / p_high quantiles, deg/s
  double low_se_dps = 0, high_se_dps = 0;            ///< Monte Carlo standard error of each edge, deg/s
  double low_coverage_sd = 0, high_coverage_sd = 0;  ///< max_band_edge_coverage_sd of each edge
  int runs = 0;                                      ///< simulated runs it comes from
};

/// The band from simulated runs: edges by max_of_rounds_quantile; each
/// edge's standard error the half-distance between the runs' quantiles at
/// p -+ sqrt(p (1 - p) / runs) (the order statistics one binomial sd either
/// side, distribution-free). Fails as max_of_rounds_quantile.
Result<MaxBand> max_of_rounds_band(const std::vector<double>& slopes_dps, int rounds, double p_low = 0.1,
                                   double p_high = 0.9);

/// A sensor configuration whose physics has these terms: white density N,
/// rate random walk K; bias instability B as the Gauss-Markov process of
/// gyro/sensor_model.h with correlation time `bias_tau_s` and sd 1.52 B (a
/// Gauss-Markov ADEV peaks at 0.437 sd, which the flicker floor 0.664 B
/// matches). A Gauss-Markov bias in the terms (terms.gauss_markov.sd_dps > 0)
/// is the sensor's bias process as it is instead (its sd and tau_s; B and
/// `bias_tau_s` are then unused: the model has one such process). Q and R
/// have no counterpart there and are ignored (quantisation comes from the
/// int16 output). Other fields are taken from `base`.
SensorConfig sensor_config_from_terms(const NoiseTerms& terms, SensorConfig base = {},
                                      double bias_tau_s = 30.0);

/// The datasheet's noise: N = 0.005 deg/s/sqrt(Hz) and nothing else.
NoiseTerms datasheet_noise_terms() noexcept;

/// What to ask of recommend_protocol().
struct RecommendRequest {
  std::optional<double> max_wait_s;        ///< longest still wait allowed for the bias, s
  std::optional<double> target_slope_dps;  ///< slope to reach, deg/s
  /// Candidate sample intervals, s (e.g. the sensor's output periods).
  std::vector<double> sample_intervals_s{0.001, 0.002, 0.005, 0.010};
  int max_samples = 100000;  ///< largest N considered
  DriftProtocol protocol;    ///< readings, reading interval, DLPF (samples/interval are chosen)
};

/// The choice and why.
struct Recommendation {
  int samples = 0;                ///< N to use
  double sample_interval_s = 0;   ///< interval to use, s
  double wait_s = 0;              ///< N * interval, s
  double expected_slope_dps = 0;  ///< closed-form mean slope with that choice, deg/s
  bool target_reached = false;    ///< when a target was given: expected <= target
  /// T* = sqrt(3) N / K: the wait that minimises the bias error (white
  /// noise averages down, rate random walk grows); infinite when K = 0.
  double best_wait_s = 0;
  /// Slope with an unlimited wait at the best interval (the floor set by B
  /// and K), deg/s.
  double floor_slope_dps = 0;
  bool approximate = false;  ///< the closed form was approximate (B > 0)
};

/// Chooses N and the sample interval: with only max_wait_s, the smallest
/// expected slope within the wait (a tie goes to fewer samples); with a
/// target, the shortest wait that reaches it (within max_wait_s if given;
/// else the best possible, with target_reached false). terms.gauss_markov
/// counts as in predict_slope_closed_form. Fails with invalid_argument
/// (neither given, or bad values: terms as predict_slope_closed_form).
Result<Recommendation> recommend_protocol(const NoiseTerms& terms, const RecommendRequest& request);

}  // namespace gyro
