// test_prediction.cpp: the closed form against the independent white-noise
// Monte Carlo numbers of docs/design.md and against the shared sensor
// model's Monte Carlo; the order-statistic maximum; the choice of N.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "gyro/prediction.h"

namespace {

using gyro::DriftProtocol;
using gyro::NoiseTerms;

TEST(Prediction, ClosedFormReproducesDesignWhiteNoiseNumbers) {
  // docs/design.md, "White noise alone": a Monte Carlo of the protocol with
  // white noise alone at 0.005 deg/s/sqrt(Hz) gives these mean slopes (4
  // significant digits).
  const NoiseTerms datasheet = gyro::datasheet_noise_terms();
  const int n[] = {10, 50, 100, 500, 1000};
  const double want[] = {0.0176, 0.0080, 0.0059, 0.0025, 0.0018};
  for (int i = 0; i < 5; ++i) {
    DriftProtocol p;
    p.samples = n[i];
    auto s = gyro::predict_slope_closed_form(datasheet, p);
    ASSERT_TRUE(s) << s.error().message;
    EXPECT_NEAR(s->mean_dps / want[i], 1.0, 0.05) << "N=" << n[i] << " got " << s->mean_dps;
    EXPECT_FALSE(s->approximate);
  }
}

TEST(Prediction, ClosedFormMatchesTheSensorModelMonteCarlo) {
  // White noise through the firmware's DLPF (98 Hz), quantised: the closed
  // form with the DLPF in it must agree with the shared model's simulation.
  gyro::SensorConfig cfg;
  cfg.bias_instability_dps = 0.0;
  cfg.rate_random_walk_dps_rts = 0.0;
  NoiseTerms terms = gyro::datasheet_noise_terms();
  for (int n : {10, 1000}) {
    DriftProtocol p;
    p.samples = n;
    p.readings = 2000;  // 30 s keeps the test fast
    p.dlpf_bandwidth_hz = gyro::dlpf_bandwidth_hz(2);
    gyro::MonteCarloOptions mc;
    mc.runs = 40;
    mc.seed = 7;
    auto sim = gyro::predict_slope_monte_carlo(cfg, p, mc);
    ASSERT_TRUE(sim) << sim.error().message;
    auto cf = gyro::predict_slope_closed_form(terms, p, /*with_sd=*/true);
    ASSERT_TRUE(cf && cf->sd_dps);
    EXPECT_NEAR(sim->mean_dps, cf->mean_dps, 3.5 * cf->sd_dps.value() / std::sqrt(40.0) + 0.03 * cf->mean_dps)
        << "N=" << n;
    EXPECT_NEAR(sim->sd_dps / *cf->sd_dps, 1.0, 0.35) << "N=" << n;
  }
}

TEST(Prediction, ClosedFormStandardDeviationMatchesAGaussianCheck) {
  // When the bias error dominates, slope ~ |e| (1 + small): sd ~ sqrt(1 - 2/pi) sd(e).
  NoiseTerms t = gyro::datasheet_noise_terms();
  DriftProtocol p;
  p.samples = 10;
  auto s = gyro::predict_slope_closed_form(t, p, true);
  ASSERT_TRUE(s && s->sd_dps);
  EXPECT_NEAR(*s->sd_dps / (std::sqrt(1.0 - 2.0 / M_PI) * s->bias_error_sd_dps), 1.0, 0.05);
  EXPECT_NEAR(s->bias_error_sd_dps, 0.005 / std::sqrt(0.05), 1e-12);
}

TEST(Prediction, MonteCarloIsReproducibleAndItsMaximumIsAnOrderStatistic) {
  gyro::SensorConfig cfg;
  DriftProtocol p;
  p.samples = 10;
  p.readings = 200;
  gyro::MonteCarloOptions mc;
  mc.runs = 12;
  auto a = gyro::predict_slope_monte_carlo(cfg, p, mc);
  auto b = gyro::predict_slope_monte_carlo(cfg, p, mc);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->slopes_dps, b->slopes_dps);
  const double mx = *std::max_element(a->slopes_dps.begin(), a->slopes_dps.end());
  EXPECT_GT(a->expected_max_dps, a->mean_dps);
  EXPECT_LT(a->expected_max_dps, mx);
  p.rounds = 1;  // the max of one draw is the mean
  auto one = gyro::predict_slope_monte_carlo(cfg, p, mc);
  ASSERT_TRUE(one);
  EXPECT_NEAR(one->expected_max_dps, one->mean_dps, 1e-12);
  p.rounds = 12;  // the max of all draws is the maximum
  auto all = gyro::predict_slope_monte_carlo(cfg, p, mc);
  ASSERT_TRUE(all);
  EXPECT_NEAR(all->expected_max_dps, mx, 1e-12);
}

TEST(Prediction, RateRandomWalkMatchesTheVarianceFormula) {
  // E|yaw(t)| = sqrt(2/pi) sqrt(N^2 t + (N^2/T + K^2 T/3) t^2 + K^2 t^3 / 3).
  NoiseTerms t;
  t.angle_random_walk_dps_rthz = 0.005;
  t.rate_random_walk_dps_rts = 1e-4;
  DriftProtocol p;
  p.samples = 200;
  const double wait = 1.0, tt = 30.0, n2 = 0.005 * 0.005, k2 = 1e-8;
  const double var = n2 * tt + (n2 / wait + k2 * wait / 3.0) * tt * tt + k2 * tt * tt * tt / 3.0;
  auto e = gyro::expected_abs_yaw_deg(t, p, tt);
  ASSERT_TRUE(e);
  EXPECT_NEAR(*e, std::sqrt(2.0 / M_PI * var), 1e-12);
}

TEST(Prediction, RecommendWithinAWaitAndForATarget) {
  const NoiseTerms datasheet = gyro::datasheet_noise_terms();
  gyro::RecommendRequest req;
  req.max_wait_s = 1.0;
  req.sample_intervals_s = {0.005};
  auto r = gyro::recommend_protocol(datasheet, req);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->samples, 200);  // white noise only: use the whole wait
  DriftProtocol p;
  p.samples = 200;
  EXPECT_NEAR(r->expected_slope_dps, gyro::predict_slope_closed_form(datasheet, p)->mean_dps, 1e-15);
  EXPECT_TRUE(std::isinf(r->best_wait_s));

  gyro::RecommendRequest target;
  target.target_slope_dps = 0.004;
  target.sample_intervals_s = {0.005};
  auto q = gyro::recommend_protocol(datasheet, target);
  ASSERT_TRUE(q);
  EXPECT_TRUE(q->target_reached);
  EXPECT_LE(q->expected_slope_dps, 0.004);
  p.samples = q->samples - 1;
  EXPECT_GT(gyro::predict_slope_closed_form(datasheet, p)->mean_dps, 0.004) << "N must be the smallest";
}

TEST(Prediction, IndependentSamplesTieAndFewerSamplesWin) {
  // Without the DLPF in the model only the wait counts: every interval gives
  // the same slope for a 1 s wait, so the longest interval (fewest samples) wins.
  gyro::RecommendRequest req;
  req.max_wait_s = 1.0;
  req.sample_intervals_s = {0.001, 0.002, 0.005, 0.010};
  auto r = gyro::recommend_protocol(gyro::datasheet_noise_terms(), req);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->samples, 100);
  EXPECT_DOUBLE_EQ(r->sample_interval_s, 0.010);
  // With the 98 Hz DLPF the 1 ms interval is best (its samples still add information).
  req.protocol.dlpf_bandwidth_hz = 98.0;
  auto d = gyro::recommend_protocol(gyro::datasheet_noise_terms(), req);
  ASSERT_TRUE(d);
  EXPECT_DOUBLE_EQ(d->sample_interval_s, 0.001);
  EXPECT_EQ(d->samples, 1000);
}

TEST(Prediction, RateRandomWalkSetsTheBestWait) {
  NoiseTerms t;
  t.angle_random_walk_dps_rthz = 0.005;
  t.rate_random_walk_dps_rts = 2e-3;  // large, so T* = sqrt(3) N / K = 4.3 s falls inside the wait
  gyro::RecommendRequest req;
  req.max_wait_s = 60.0;
  req.sample_intervals_s = {0.005};
  auto r = gyro::recommend_protocol(t, req);
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->best_wait_s, std::sqrt(3.0) * 0.005 / 2e-3, 1e-12);
  EXPECT_LT(r->wait_s, 30.0) << "waiting longer must stop helping";
  EXPECT_GT(r->wait_s, 0.5);
}

TEST(Prediction, DlpfMakesShorterIntervalsStopHelping) {
  // The paper's open question: more samples in the same 0.5 s wait. With
  // independent samples the bias error falls as 1/sqrt(n); through the
  // 98 Hz DLPF, samples 1 ms apart are correlated and gain little.
  const NoiseTerms datasheet = gyro::datasheet_noise_terms();
  auto slope = [&](double dt, double bw) {
    DriftProtocol p;
    p.samples = static_cast<int>(std::lround(0.5 / dt));
    p.sample_interval_s = dt;
    p.dlpf_bandwidth_hz = bw;
    return gyro::predict_slope_closed_form(datasheet, p)->bias_error_sd_dps;
  };
  const double ratio_dlpf = slope(0.001, 98.0) / slope(0.005, 98.0);
  const double ratio_indep = slope(0.001, 0.0) / slope(0.005, 0.0);
  EXPECT_NEAR(ratio_indep, 1.0, 1e-12);  // DESIGN's convention: the wait alone counts
  EXPECT_GT(ratio_dlpf, 0.8);
  EXPECT_LT(ratio_dlpf, 0.97);
  // A wide DLPF aliases: 5 ms samples at 256 Hz are worse than the wait's N^2/T.
  EXPECT_GT(slope(0.005, 256.0), 1.5 * slope(0.005, 0.0));
}

TEST(Prediction, FailuresAreErrors) {
  NoiseTerms bad;
  bad.angle_random_walk_dps_rthz = -1.0;
  EXPECT_EQ(gyro::predict_slope_closed_form(bad, {}).error().code, gyro::Errc::invalid_argument);
  DriftProtocol p;
  p.samples = 0;
  EXPECT_FALSE(gyro::predict_slope_closed_form(gyro::datasheet_noise_terms(), p));
  gyro::RecommendRequest none;
  EXPECT_FALSE(gyro::recommend_protocol(gyro::datasheet_noise_terms(), none));
  gyro::MonteCarloOptions mc;
  mc.integration_step_s = 0.004;  // 15 ms is not a multiple
  EXPECT_FALSE(gyro::predict_slope_monte_carlo({}, {}, mc));
}

}  // namespace

namespace {

TEST(Prediction, ClosedFormOfTheRigDefaultsMatchesItsMonteCarlo) {
  // The rig's default physics (white N, Gauss-Markov bias 0.004 deg/s over
  // 30 s, rate random walk 5e-5) taken exactly by the closed form.
  const gyro::SensorConfig cfg;
  const gyro::ClosedFormInputs in = gyro::closed_form_inputs(cfg, 2);
  gyro::DriftProtocol p;
  p.samples = 1000;
  p.readings = 2000;
  p.dlpf_bandwidth_hz = in.dlpf_bandwidth_hz;
  EXPECT_EQ(in.terms.gauss_markov.sd_dps, cfg.bias_instability_dps);
  EXPECT_EQ(in.terms.gauss_markov.tau_s, cfg.bias_tau_s);
  auto cf = gyro::predict_slope_closed_form(in.terms, p, true);
  ASSERT_TRUE(cf && cf->sd_dps) << (cf ? "" : cf.error().message);
  EXPECT_FALSE(cf->approximate);
  gyro::MonteCarloOptions mc;
  mc.runs = 40;
  mc.seed = 99;
  auto sim = gyro::predict_slope_monte_carlo(cfg, p, mc);
  ASSERT_TRUE(sim);
  EXPECT_NEAR(sim->mean_dps, cf->mean_dps, 3.5 * *cf->sd_dps / std::sqrt(40.0) + 0.03 * cf->mean_dps);
  // And without the Gauss-Markov part the prediction is clearly lower: it is the floor.
  gyro::NoiseTerms no_gm = in.terms;
  no_gm.gauss_markov = {};
  auto white = gyro::predict_slope_closed_form(no_gm, p);
  ASSERT_TRUE(white);
  EXPECT_LT(white->mean_dps, 0.8 * cf->mean_dps);
}

TEST(Prediction, GaussMarkovClosedFormAgreesWithItsLimits) {
  // tau much longer than the run: the Gauss-Markov bias is a random walk of
  // the rate with K^2 = 2 sd^2 / tau over the calibration and the run.
  gyro::DriftProtocol p;
  p.samples = 1000;
  const double sd = 0.01, tau = 1e6;
  gyro::NoiseTerms only_gm;
  only_gm.gauss_markov = {sd, tau};
  gyro::NoiseTerms rrw;
  rrw.rate_random_walk_dps_rts = sd * std::sqrt(2.0 / tau);
  auto gm = gyro::predict_slope_closed_form(only_gm, p);
  auto rw = gyro::predict_slope_closed_form(rrw, p);
  ASSERT_TRUE(gm && rw);
  EXPECT_NEAR(gm->mean_dps / rw->mean_dps, 1.0, 0.01);
  // E|yaw(t)| takes it too: at the end of the run, the random walk's.
  auto e_gm = gyro::expected_abs_yaw_deg(only_gm, p, 60.0);
  auto e_rw = gyro::expected_abs_yaw_deg(rrw, p, 60.0);
  ASSERT_TRUE(e_gm && e_rw);
  EXPECT_NEAR(*e_gm / *e_rw, 1.0, 0.01);
}

TEST(Prediction, AGaussMarkovBiasOutOfItsDomainIsRefusedEverywhere) {
  // terms.gauss_markov is checked as the five terms are: by every function
  // that takes the terms, never read as no bias.
  gyro::DriftProtocol p;
  p.readings = 50;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const gyro::GaussMarkovBias bad[] = {{0.01, 0.0},   {0.01, -1.0},
                                       {-0.01, 30.0}, {nan, 30.0},
                                       {0.01, nan},   {std::numeric_limits<double>::infinity(), 30.0}};
  for (const gyro::GaussMarkovBias& gm : bad) {
    NoiseTerms t = gyro::datasheet_noise_terms();
    t.gauss_markov = gm;
    const std::string what = "sd " + std::to_string(gm.sd_dps) + " tau " + std::to_string(gm.tau_s);
    auto cf = gyro::predict_slope_closed_form(t, p);
    ASSERT_FALSE(cf) << what;
    EXPECT_EQ(cf.error().code, gyro::Errc::invalid_argument) << what;
    EXPECT_NE(cf.error().message.find("Gauss-Markov"), std::string::npos) << cf.error().message;
    EXPECT_FALSE(gyro::sample_slopes(t, p, 5, 1)) << what;
    EXPECT_FALSE(gyro::expected_abs_yaw_deg(t, p, 1.0)) << what;
    gyro::RecommendRequest req;
    req.max_wait_s = 1.0;
    EXPECT_FALSE(gyro::recommend_protocol(t, req)) << what;
  }
  // No sd: the correlation time does not matter (no bias at all).
  NoiseTerms no_sd = gyro::datasheet_noise_terms();
  no_sd.gauss_markov = {0.0, 0.0};
  EXPECT_TRUE(gyro::predict_slope_closed_form(no_sd, p));
}

TEST(Prediction, RecommendTakesTheTermsGaussMarkovBias) {
  // A bias process decorrelating within the 6 s run raises the expected
  // slope at any wait, and with it the floor: the recommendation sees it
  // through the terms alone.
  NoiseTerms gm = gyro::datasheet_noise_terms();
  gm.gauss_markov = {0.01, 2.0};
  gyro::RecommendRequest req;
  req.max_wait_s = 2.0;
  req.protocol.readings = 400;
  auto with = gyro::recommend_protocol(gm, req);
  auto without = gyro::recommend_protocol(gyro::datasheet_noise_terms(), req);
  ASSERT_TRUE(with && without);
  EXPECT_GT(with->expected_slope_dps, 1.2 * without->expected_slope_dps);
  EXPECT_GT(with->floor_slope_dps, without->floor_slope_dps);
  EXPECT_FALSE(with->approximate) << "a Gauss-Markov bias is exact, not the flicker approximation";
}

TEST(Prediction, SensorConfigFromTermsKeepsTheirGaussMarkovBias) {
  // closed_form_inputs and back: the sensor's bias process as it is; without
  // one, B becomes a process matched to its flicker floor.
  gyro::SensorConfig cfg;
  cfg.bias_instability_dps = 0.003;
  cfg.bias_tau_s = 12.0;
  const gyro::SensorConfig back = gyro::sensor_config_from_terms(gyro::closed_form_inputs(cfg, 2).terms);
  EXPECT_EQ(back.bias_instability_dps, 0.003);
  EXPECT_EQ(back.bias_tau_s, 12.0);
  EXPECT_EQ(back.noise_density_dps_rthz, cfg.noise_density_dps_rthz);
  NoiseTerms flicker;
  flicker.bias_instability_dps = 0.001;
  const gyro::SensorConfig from_b = gyro::sensor_config_from_terms(flicker, {}, 40.0);
  EXPECT_DOUBLE_EQ(from_b.bias_instability_dps, 0.00152);
  EXPECT_EQ(from_b.bias_tau_s, 40.0);
}

TEST(Prediction, MaxOfRoundsQuantileIsTheRootQuantileOfOneRun) {
  // Runs on an even grid of [0, 1] (shuffled): linear interpolation between
  // them is the uniform distribution's quantile, so the max of r runs has
  // the q quantile q^(1/r) exactly.
  std::vector<double> grid;
  for (int i = 0; i <= 400; ++i) grid.push_back((i * 173 % 401) / 400.0);
  for (int rounds : {1, 2, 5}) {
    for (double q : {0.0, 0.1, 0.5, 0.9, 1.0}) {
      auto v = gyro::max_of_rounds_quantile(grid, rounds, q);
      ASSERT_TRUE(v) << v.error().message;
      EXPECT_NEAR(*v, std::pow(q, 1.0 / rounds), 1e-12) << "rounds " << rounds << " q " << q;
    }
  }
  // One round: the ordinary median of the runs.
  auto median = gyro::max_of_rounds_quantile({5.0, 1.0, 4.0, 2.0, 3.0}, 1, 0.5);
  ASSERT_TRUE(median);
  EXPECT_DOUBLE_EQ(*median, 3.0);
}

TEST(Prediction, MaxOfRoundsQuantileMatchesSimulatedMaxima) {
  // Setup: exponential runs (mean 1). Act: the estimate from 20000 runs.
  // Check: against the empirical quantiles of 20000 maxima of 5 fresh runs
  // each, and against the exact -ln(1 - q^(1/5)).
  std::mt19937_64 rng(42);
  std::exponential_distribution<double> draw(1.0);
  std::vector<double> runs(20000), maxima(20000);
  for (double& r : runs) r = draw(rng);
  for (double& m : maxima) {
    m = 0.0;
    for (int k = 0; k < 5; ++k) m = std::max(m, draw(rng));
  }
  std::sort(maxima.begin(), maxima.end());
  for (double q : {0.1, 0.5, 0.9}) {
    auto v = gyro::max_of_rounds_quantile(runs, 5, q);
    ASSERT_TRUE(v);
    const double simulated = maxima[static_cast<std::size_t>(q * static_cast<double>(maxima.size() - 1))];
    const double exact = -std::log(1.0 - std::pow(q, 0.2));
    EXPECT_NEAR(*v / exact, 1.0, 0.04) << "q " << q;
    EXPECT_NEAR(*v / simulated, 1.0, 0.05) << "q " << q;
  }
}

TEST(Prediction, MaxOfRoundsQuantileBracketsTheMonteCarloExpectedMaximum) {
  const DriftProtocol p{.samples = 10, .readings = 200};
  auto d = gyro::predict_slope_monte_carlo(gyro::SensorConfig{}, p, {.runs = 60});
  ASSERT_TRUE(d);
  auto lo = gyro::max_of_rounds_quantile(d->slopes_dps, p.rounds, 0.1);
  auto hi = gyro::max_of_rounds_quantile(d->slopes_dps, p.rounds, 0.9);
  ASSERT_TRUE(lo && hi);
  EXPECT_LT(*lo, d->expected_max_dps);
  EXPECT_GT(*hi, d->expected_max_dps);
  EXPECT_GT(*lo, d->mean_dps) << "the max of 5 is rarely below one run's mean";
}

TEST(Prediction, MaxOfRoundsQuantileRejectsBadInput) {
  const std::vector<double> ok{1.0, 2.0, 3.0};
  EXPECT_FALSE(gyro::max_of_rounds_quantile({1.0}, 5, 0.5)) << "one run";
  EXPECT_FALSE(gyro::max_of_rounds_quantile(ok, 0, 0.5)) << "no rounds";
  EXPECT_FALSE(gyro::max_of_rounds_quantile(ok, 5, 1.5)) << "probability above 1";
  EXPECT_FALSE(gyro::max_of_rounds_quantile(ok, 5, -0.1)) << "probability below 0";
  EXPECT_FALSE(gyro::max_of_rounds_quantile({1.0, std::nan("")}, 5, 0.5)) << "NaN slope";
  auto e = gyro::max_of_rounds_quantile(ok, 5, std::nan(""));
  ASSERT_FALSE(e);
  EXPECT_EQ(e.error().code, gyro::Errc::invalid_argument);
}

}  // namespace

namespace {

// Coverage of the report's bands: campaigns of `rounds` runs are
// simulated from the model itself and the bands must hold what they claim.
// The model: white rate noise through the firmware's DLPF, the closed form's
// Gaussian yaw, yaw(t) = e t + N W(t), e ~ N(0, bias_error_sd^2), sampled
// exactly at the reading times here (independently of libgyro's code).
struct Campaigns {
  std::vector<double> maxima, averages;  ///< one per simulated campaign
};

Campaigns simulate_campaigns(const DriftProtocol& p, double bias_error_sd, int campaigns,
                             std::uint64_t seed) {
  const double n_coef = gyro::datasheet_noise_terms().angle_random_walk_dps_rthz;
  const double dt = p.reading_interval_s;
  const double mean_i = (p.readings + 1.0) / 2.0;
  double sxx = 0;
  for (int i = 1; i <= p.readings; ++i) sxx += (i - mean_i) * (i - mean_i);
  gyro::Rng rng(seed);
  Campaigns out;
  for (int c = 0; c < campaigns; ++c) {
    double mx = 0, sum = 0;
    for (int r = 0; r < p.rounds; ++r) {
      const double e = bias_error_sd * rng.normal();
      double w = 0, slope = 0;
      for (int i = 1; i <= p.readings; ++i) {
        w += n_coef * std::sqrt(dt) * rng.normal();
        slope += (i - mean_i) / (sxx * dt) * std::fabs(e * i * dt + w);
      }
      mx = std::max(mx, slope);
      sum += slope;
    }
    out.maxima.push_back(mx);
    out.averages.push_back(sum / p.rounds);
  }
  return out;
}

/// The band the report draws for the maximum over the rounds: the 10 % / 90 %
/// quantiles from as many runs of the model as max_band_runs asks for.
gyro::MaxBand report_max_band(const DriftProtocol& p) {
  const int runs = gyro::max_band_runs(p.rounds);
  auto d = gyro::sample_slopes(gyro::datasheet_noise_terms(), p, runs,
                               1000 + static_cast<std::uint64_t>(p.samples));
  EXPECT_TRUE(d);
  if (!d) return {};
  auto band = gyro::max_of_rounds_band(*d, p.rounds, 0.1, 0.9);
  EXPECT_TRUE(band);
  return band ? *band : gyro::MaxBand{};
}

TEST(PredictionCoverage, BandsHoldTheirPromiseOverSimulatedCampaigns) {
  // Tolerance: coverage over C campaigns per N (pooled over the N) is
  // binomial, sd sqrt(q (1 - q) / C_total); each band's own Monte Carlo
  // error is promised below 0.03 in coverage (1 sd; max_band_runs gives
  // 0.02 per edge), averaged over the independent bands of the N. The check
  // allows 3.5 sd of the sum: +-0.085 around 80 %; the mean band has no
  // Monte Carlo in it (closed form), so +-0.066 around 68.3 %. Today's
  // failure it guards against: 40 runs gave 68 % (R = 5) and 36 % (R = 20).
  const int campaigns = 600;
  const int ns[] = {10, 100};
  const double band_sd = 0.03;
  for (int rounds : {3, 5, 20}) {
    int max_hits = 0, mean_hits = 0, total = 0;
    for (int n : ns) {
      DriftProtocol p;
      p.samples = n;
      p.readings = 200;
      p.rounds = rounds;
      p.dlpf_bandwidth_hz = gyro::dlpf_bandwidth_hz(2);
      auto cf = gyro::predict_slope_closed_form(gyro::datasheet_noise_terms(), p, /*with_sd=*/true);
      ASSERT_TRUE(cf && cf->sd_dps);
      const gyro::MaxBand band = report_max_band(p);
      EXPECT_LE(band.high_coverage_sd, band_sd) << "R = " << rounds << ": the band's promised accuracy";
      EXPECT_LE(band.low_coverage_sd, band_sd) << "R = " << rounds;
      const double lo = band.low_dps, hi = band.high_dps;
      const double se = *cf->sd_dps / std::sqrt(static_cast<double>(rounds));
      const Campaigns sim = simulate_campaigns(p, cf->bias_error_sd_dps, campaigns,
                                               77 + static_cast<std::uint64_t>(n * rounds));
      for (std::size_t c = 0; c < sim.maxima.size(); ++c) {
        max_hits += sim.maxima[c] >= lo && sim.maxima[c] <= hi;
        mean_hits += std::fabs(sim.averages[c] - cf->mean_dps) <= se;
        ++total;
      }
    }
    const double k = static_cast<double>(std::size(ns));
    const auto tol = [&](double q) { return 3.5 * std::sqrt(q * (1 - q) / total + band_sd * band_sd / k); };
    const double max_cov = static_cast<double>(max_hits) / total;
    const double mean_cov = static_cast<double>(mean_hits) / total;
    EXPECT_NEAR(max_cov, 0.8, tol(0.8)) << "R = " << rounds << ": the 10-90 % band of the maximum";
    EXPECT_NEAR(mean_cov, 0.6827, 3.5 * std::sqrt(0.6827 * 0.3173 / total))
        << "R = " << rounds << ": the mean +- 1 SE band";
  }
}

}  // namespace

namespace {

TEST(PredictionSampler, MatchesTheClosedFormMeanAndSd) {
  // The sampler draws from the closed form's model: its mean and sd must be
  // the closed form's within their Monte Carlo errors, for white noise
  // through the DLPF, the rig's rate random walk and Gauss-Markov bias, and
  // a rate ramp with quantisation noise (mean only: no closed-form sd).
  const gyro::ClosedFormInputs rig = gyro::closed_form_inputs(gyro::SensorConfig{}, 2);
  NoiseTerms ramp = gyro::datasheet_noise_terms();
  ramp.rate_ramp_dps2 = 2e-4;
  ramp.quantization_deg = 0.01;
  struct Case {
    const char* name;
    NoiseTerms terms;
    int samples;
  };
  const Case cases[] = {
      {"datasheet", gyro::datasheet_noise_terms(), 10}, {"rig", rig.terms, 1000}, {"ramp", ramp, 100}};
  const int runs = 3000;
  for (const Case& c : cases) {
    DriftProtocol p;
    p.samples = c.samples;
    p.readings = 400;
    p.dlpf_bandwidth_hz = rig.dlpf_bandwidth_hz;
    auto cf = gyro::predict_slope_closed_form(c.terms, p, true);
    auto s = gyro::sample_slopes(c.terms, p, runs, 5);
    ASSERT_TRUE(cf && s) << c.name;
    double sum = 0, ss = 0;
    for (double v : *s) sum += v;
    const double mean = sum / runs;
    for (double v : *s) ss += (v - mean) * (v - mean);
    const double sd = std::sqrt(ss / (runs - 1));
    EXPECT_NEAR(mean, cf->mean_dps, 4.0 * sd / std::sqrt(runs)) << c.name;
    if (cf->sd_dps) {
      EXPECT_NEAR(sd / *cf->sd_dps, 1.0, 0.06) << c.name;  // sd of an sd: ~2 % here
    }
  }
}

TEST(PredictionSampler, IsReproducibleAndRejectsBadInput) {
  DriftProtocol p;
  p.readings = 50;
  auto a = gyro::sample_slopes(gyro::datasheet_noise_terms(), p, 20, 3);
  auto b = gyro::sample_slopes(gyro::datasheet_noise_terms(), p, 20, 3);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(*a, *b);
  auto c = gyro::sample_slopes(gyro::datasheet_noise_terms(), p, 20, 4);
  ASSERT_TRUE(c);
  EXPECT_EQ((*a)[1], (*c)[0]) << "run r uses seed + r";
  EXPECT_FALSE(gyro::sample_slopes(gyro::datasheet_noise_terms(), p, 0, 1));
  NoiseTerms gm_without_tau = gyro::datasheet_noise_terms();
  gm_without_tau.gauss_markov = {0.01, 0.0};
  EXPECT_FALSE(gyro::sample_slopes(gm_without_tau, p, 5, 1));
  p.samples = 0;
  EXPECT_FALSE(gyro::sample_slopes(gyro::datasheet_noise_terms(), p, 5, 1));
}

TEST(PredictionSampler, RunsForTheBandFollowTheRounds) {
  // Each edge's coverage sd at the chosen runs is at most 0.02, and one run
  // fewer would not do for the binding (upper) edge.
  for (int rounds : {1, 3, 5, 20, 100}) {
    const int n = gyro::max_band_runs(rounds);
    EXPECT_LE(gyro::max_band_edge_coverage_sd(rounds, 0.9, n), 0.02) << rounds;
    EXPECT_LE(gyro::max_band_edge_coverage_sd(rounds, 0.1, n), 0.02) << rounds;
    EXPECT_GT(gyro::max_band_edge_coverage_sd(rounds, 0.9, n - 1), 0.02) << rounds;
  }
  EXPECT_EQ(gyro::max_band_runs(1), 225);  // 0.3 / 0.02, squared
  EXPECT_EQ(gyro::max_band_runs(3), 652);
  EXPECT_EQ(gyro::max_band_runs(5), 1079);
  EXPECT_EQ(gyro::max_band_runs(20), 4279);
  // 40 runs (the old default) at R = 20: the upper edge's coverage scatters by 0.2.
  EXPECT_GT(gyro::max_band_edge_coverage_sd(20, 0.9, 40), 0.2);
  EXPECT_TRUE(std::isnan(gyro::max_band_edge_coverage_sd(0, 0.9, 40)));
}

TEST(PredictionSampler, BandEdgesCarryTheirStandardErrors) {
  // Exponential runs: the edge's sd over repeated estimates must match the
  // standard error the band reports (within 25 %: 60 repeats).
  std::mt19937_64 rng(11);
  std::exponential_distribution<double> draw(1.0);
  const int runs = 1080, repeats = 60;
  std::vector<double> edges;
  double se_sum = 0;
  for (int k = 0; k < repeats; ++k) {
    std::vector<double> v(runs);
    for (double& x : v) x = draw(rng);
    auto band = gyro::max_of_rounds_band(v, 5, 0.1, 0.9);
    ASSERT_TRUE(band);
    EXPECT_EQ(band->runs, runs);
    edges.push_back(band->high_dps);
    se_sum += band->high_se_dps;
  }
  double mean = 0, ss = 0;
  for (double e : edges) mean += e / repeats;
  for (double e : edges) ss += (e - mean) * (e - mean);
  EXPECT_NEAR(std::sqrt(ss / (repeats - 1)) / (se_sum / repeats), 1.0, 0.25);
  EXPECT_NEAR(mean, -std::log(1.0 - std::pow(0.9, 0.2)), 3.0 * se_sum / repeats / std::sqrt(repeats));
  auto emax = gyro::expected_max_of_rounds({1.0, 2.0, 3.0}, 3);
  ASSERT_TRUE(emax);
  EXPECT_DOUBLE_EQ(*emax, 3.0);
  EXPECT_FALSE(gyro::expected_max_of_rounds({1.0, 2.0}, 3));
}

}  // namespace
