// test_noise_terms.cpp: the IEEE 952 fit recovers known parameters from
// generated series and from exact model curves; the unit conversions.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "allan_testdata.h"
#include "gyro/filter_bend.h"
#include "gyro/noise_term_names.h"
#include "gyro/noise_terms.h"
#include "gyro/prediction.h"
#include "gyro/sensor_model.h"

namespace {

using gyro::NoiseTerm;
using gyro::NoiseTerms;

std::size_t idx(NoiseTerm t) { return static_cast<std::size_t>(t); }

TEST(NoiseTerms, RecoversWhiteNoiseAndRateRandomWalkFromAGeneratedSeries) {
  // Setup: white rate N = 0.005 deg/s/sqrt(Hz) and rate random walk K = 2e-4
  // deg/s/sqrt(s), 2e6 samples at 100 Hz (5.5 h).
  const double tau0 = 0.01, n_true = 0.005, k_true = 2e-4;
  const auto rate =
      gyro::testdata::rate_series(2'000'000, 77, n_true / std::sqrt(tau0), k_true * std::sqrt(tau0));
  auto curve = gyro::allan_from_rate(rate, tau0);
  ASSERT_TRUE(curve);
  // Act
  auto fit = gyro::fit_noise_terms(curve->points);
  ASSERT_TRUE(fit) << fit.error().message;
  // Check: each known parameter within 10 %, the absent ones small.
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / n_true, 1.0, 0.10);
  EXPECT_NEAR(fit->terms.rate_random_walk_dps_rts / k_true, 1.0, 0.10);
  EXPECT_TRUE(fit->resolved[idx(NoiseTerm::angle_random_walk)]);
  EXPECT_TRUE(fit->resolved[idx(NoiseTerm::rate_random_walk)]);
  // A flat floor this data does not have: far below the curve's minimum.
  double min_adev = 1e9;
  for (const auto& p : curve->points) min_adev = std::min(min_adev, p.adev_dps);
  EXPECT_LT(fit->terms.bias_instability_dps, 0.3 * min_adev);
  EXPECT_GT(fit->standard_error[idx(NoiseTerm::angle_random_walk)], 0.0);
}

std::vector<double> sensor_rate(std::uint64_t step_ns, std::size_t n) {
  gyro::SensorConfig cfg;
  cfg.bias_instability_dps = 0.0;
  cfg.rate_random_walk_dps_rts = 0.0;
  gyro::SensorModel s(cfg, 5);
  s.set_dlpf(2);
  std::vector<double> rate;
  rate.reserve(n);
  for (std::uint64_t k = 1; k <= n; ++k) {
    s.advance_to_ns(k * step_ns);
    rate.push_back(s.measured_dps(2));
  }
  return rate;
}

TEST(NoiseTerms, RecoversTheSharedSensorModelsDensity) {
  // One model, three users: the rig's physics at the firmware's DLPF (98 Hz)
  // and output rate (1 kHz), 200 s, must show its configured density as the
  // angle random walk (the convention of docs/design.md, "The noise of one
  // sample", which the prediction uses).
  const auto rate = sensor_rate(1'000'000, 200'000);
  auto curve = gyro::allan_from_rate(rate, 0.001);
  ASSERT_TRUE(curve);
  gyro::NoiseFitOptions o;
  o.tau_min_s = 0.02;  // well above the DLPF's correlation time (2.6 ms)
  auto fit = gyro::fit_noise_terms(curve->points, o);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / 0.005, 1.0, 0.10);
}

TEST(NoiseTerms, PointSamplesFarApartAliasAsThePredictionSays) {
  // Samples 5 ms apart of the same 98 Hz DLPF output are only weakly
  // correlated: their averages wander more than N^2/T. The prediction's
  // correlated-sample variance says by how much; the Allan fit must see it.
  const auto rate = sensor_rate(5'000'000, 80'000);
  auto curve = gyro::allan_from_rate(rate, 0.005);
  ASSERT_TRUE(curve);
  gyro::NoiseFitOptions o;
  o.tau_min_s = 0.05;
  auto fit = gyro::fit_noise_terms(curve->points, o);
  ASSERT_TRUE(fit);
  gyro::DriftProtocol p;
  p.samples = 1000;  // a 5 s average
  p.dlpf_bandwidth_hz = gyro::dlpf_bandwidth_hz(2);
  auto pred = gyro::predict_slope_closed_form(gyro::datasheet_noise_terms(), p);
  ASSERT_TRUE(pred);
  const double effective = pred->bias_error_sd_dps * std::sqrt(5.0);  // N_eff = sd(mean) sqrt(T)
  EXPECT_GT(effective / 0.005, 1.1);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / effective, 1.0, 0.06);
}

TEST(NoiseTerms, RecoversQuantisationFromWhiteAngleNoise) {
  // White angle noise of sd s gives sigma^2 = 3 s^2 / tau^2 exactly: Q = s.
  const double tau0 = 0.005, q_true = 2e-3, n_true = 0.005;
  const auto angle = gyro::testdata::angle_series(400'000, 3, q_true, n_true / std::sqrt(tau0), tau0);
  auto curve = gyro::allan_from_angle(angle, tau0);
  ASSERT_TRUE(curve);
  gyro::NoiseFitOptions o;
  o.fit = {true, true, true, false, false};
  auto fit = gyro::fit_noise_terms(curve->points, o);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_NEAR(fit->terms.quantization_deg / q_true, 1.0, 0.10);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / n_true, 1.0, 0.10);
  EXPECT_EQ(fit->terms.rate_random_walk_dps_rts, 0.0);  // not fitted
}

/// Every term, of sizes that each lead the model somewhere in 1e-3 .. 1e5 s
/// but the rate ramp (`ramp`, deg/s^2).
NoiseTerms five_terms(double ramp) {
  NoiseTerms t;
  t.quantization_deg = 1e-4;
  t.angle_random_walk_dps_rthz = 0.005;
  t.bias_instability_dps = 0.004;
  t.rate_random_walk_dps_rts = 5e-5;
  t.rate_ramp_dps2 = ramp;
  return t;
}

/// Taus 20 a decade from 10^lo to 10^hi s.
std::vector<double> log_taus(int lo, int hi) {
  std::vector<double> tau;
  for (int i = 0; i <= 20 * (hi - lo); ++i) tau.push_back(std::pow(10.0, lo + i / 20.0));
  return tau;
}

/// The model's exact Allan deviation at each tau.
std::vector<double> model_curve(const NoiseTerms& terms, const std::vector<double>& tau) {
  std::vector<double> dev;
  for (const double t : tau) dev.push_back(gyro::noise_model_adev(terms, t));
  return dev;
}

TEST(NoiseTerms, RecoversAllFiveTermsFromAnExactModelCurve) {
  const NoiseTerms truth = five_terms(1e-7);
  std::vector<double> tau = log_taus(-3, 5), dev = model_curve(truth, tau);
  // The rate ramp leads the model only above 3.3e5 s, past these taus: the
  // least squares alone must still find it.
  gyro::NoiseFitOptions every_term;
  every_term.leading_terms_only = false;
  auto fit = gyro::fit_noise_terms(tau, dev, {}, every_term);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_NEAR(fit->terms.quantization_deg / truth.quantization_deg, 1.0, 1e-6);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / truth.angle_random_walk_dps_rthz, 1.0, 1e-6);
  EXPECT_NEAR(fit->terms.bias_instability_dps / truth.bias_instability_dps, 1.0, 1e-6);
  EXPECT_NEAR(fit->terms.rate_random_walk_dps_rts / truth.rate_random_walk_dps_rts, 1.0, 1e-6);
  EXPECT_NEAR(fit->terms.rate_ramp_dps2 / truth.rate_ramp_dps2, 1.0, 1e-6);
  for (std::size_t i = 0; i < 5; ++i) EXPECT_TRUE(fit->resolved[i]) << i;
  // An exact IEEE curve has no bump: no Gauss-Markov bias is found in it.
  EXPECT_FALSE(fit->resolved[static_cast<std::size_t>(NoiseTerm::gauss_markov)]);
  EXPECT_EQ(fit->terms.gauss_markov.sd_dps, 0.0);
}

TEST(NoiseTerms, ATermThatLeadsAtNoTauIsNotResolvedAndTheRestRefitted) {
  // Setup: the exact curve of four terms and a rate ramp that would lead
  // only above 3.3e7 s, fitted over 1e-3 .. 1e5 s.
  NoiseTerms truth = five_terms(1e-8);
  std::vector<double> tau = log_taus(-3, 5), dev = model_curve(truth, tau);
  // Act: the default fit.
  auto fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit) << fit.error().message;
  // Check: the ramp is dropped, not kept as a small value, and says why;
  // the terms that lead somewhere stay, close to the truth (the ramp's
  // share of the curve, at most 0.6 % of the variance at 1e5 s, goes to
  // the random walk).
  const auto ramp = static_cast<std::size_t>(NoiseTerm::rate_ramp);
  EXPECT_FALSE(fit->resolved[ramp]);
  EXPECT_TRUE(fit->not_leading[ramp]);
  EXPECT_EQ(fit->terms.rate_ramp_dps2, 0.0);
  EXPECT_EQ(fit->standard_error[ramp], 0.0);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_TRUE(fit->resolved[j]) << j;
    EXPECT_FALSE(fit->not_leading[j]) << j;
  }
  EXPECT_NEAR(fit->terms.quantization_deg / truth.quantization_deg, 1.0, 1e-3);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / truth.angle_random_walk_dps_rthz, 1.0, 1e-3);
  EXPECT_NEAR(fit->terms.bias_instability_dps / truth.bias_instability_dps, 1.0, 1e-3);
  EXPECT_NEAR(fit->terms.rate_random_walk_dps_rts / truth.rate_random_walk_dps_rts, 1.0, 1e-2);

  // A ramp of 1e-7 deg/s^2, which leads above 3.3e5 s, over taus to 1e7 s:
  // it is kept.
  truth.rate_ramp_dps2 = 1e-7;
  tau = log_taus(-3, 7);
  dev = model_curve(truth, tau);
  fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[ramp]);
  EXPECT_FALSE(fit->not_leading[ramp]);
  EXPECT_NEAR(fit->terms.rate_ramp_dps2 / truth.rate_ramp_dps2, 1.0, 1e-6);
}

TEST(NoiseTerms, ATermMustLeadAtATauOfTheWindowWithEnoughDegreesOfFreedom) {
  // Setup: white noise and a flat floor that leads above 0.78 s only.
  NoiseTerms truth;
  truth.angle_random_walk_dps_rthz = 0.005;
  truth.bias_instability_dps = 0.0085;
  std::vector<double> tau, dev;
  for (double lt = -3; lt <= 2.0; lt += 0.1) {
    tau.push_back(std::pow(10.0, lt));
    dev.push_back(gyro::noise_model_adev(truth, tau.back()));
  }
  const auto flat = static_cast<std::size_t>(NoiseTerm::bias_instability);
  gyro::NoiseFitOptions opt;
  opt.fit = {false, true, true, false, false};
  // Act, check: over every tau the floor leads above 0.78 s and stays.
  auto fit = gyro::fit_noise_terms(tau, dev, {}, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[flat]);
  EXPECT_NEAR(fit->terms.bias_instability_dps / truth.bias_instability_dps, 1.0, 1e-6);
  // Below 0.1 s it leads nowhere: not resolved, and the white noise alone
  // is fitted (its value within the floor's share of those taus).
  opt.tau_max_s = 0.1;
  fit = gyro::fit_noise_terms(tau, dev, {}, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_FALSE(fit->resolved[flat]);
  EXPECT_TRUE(fit->not_leading[flat]);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / truth.angle_random_walk_dps_rthz, 1.0, 0.05);
  // With the rule off, it is kept.
  opt.leading_terms_only = false;
  fit = gyro::fit_noise_terms(tau, dev, {}, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[flat]);
  EXPECT_FALSE(fit->not_leading[flat]);

  // Over every tau again, with EDFs: where the floor leads (above 0.78 s)
  // the points have 19 degrees of freedom, the rest many: not shown.
  opt = {};
  opt.fit = {false, true, true, false, false};
  std::vector<double> edf;
  for (const double t : tau) edf.push_back(t > 0.78 ? 19.0 : 1e4);
  fit = gyro::fit_noise_terms(tau, dev, edf, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->not_leading[flat]);
  EXPECT_TRUE(fit->resolved[static_cast<std::size_t>(NoiseTerm::angle_random_walk)]);
  // With 20 at one of them it is.
  edf.back() = 20.0;
  fit = gyro::fit_noise_terms(tau, dev, edf, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[flat]);
  EXPECT_NEAR(fit->terms.bias_instability_dps / truth.bias_instability_dps, 1.0, 1e-6);
  // When no point has 20, every point counts; the last term is always kept.
  std::fill(edf.begin(), edf.end(), 5.0);
  fit = gyro::fit_noise_terms(tau, dev, edf, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[flat]);
  opt.tau_max_s = 0.1;
  opt.fit = {false, false, true, false, false};
  fit = gyro::fit_noise_terms(tau, dev, edf, opt);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_TRUE(fit->resolved[flat]);
  EXPECT_FALSE(fit->not_leading[flat]);
}

TEST(NoiseTerms, NegativeCoefficientsAreClampedNotReported) {
  // A pure white-noise curve: the other four terms must come out 0 and
  // unresolved, never negative or NaN.
  NoiseTerms truth;
  truth.angle_random_walk_dps_rthz = 0.01;
  std::vector<double> tau, dev;
  for (double lt = -2; lt <= 2.0; lt += 0.1) {
    tau.push_back(std::pow(10.0, lt));
    // +-3 % deterministic wiggle so the unconstrained fit would go negative somewhere.
    dev.push_back(gyro::noise_model_adev(truth, tau.back()) * (1.0 + 0.03 * std::sin(7.0 * lt)));
  }
  auto fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / 0.01, 1.0, 0.03);
  for (double v : {fit->terms.quantization_deg, fit->terms.bias_instability_dps,
                   fit->terms.rate_random_walk_dps_rts, fit->terms.rate_ramp_dps2}) {
    EXPECT_GE(v, 0.0);
    EXPECT_TRUE(std::isfinite(v));
  }
  EXPECT_TRUE(fit->resolved[idx(NoiseTerm::angle_random_walk)]);
}

TEST(NoiseTerms, TauWindowSelectsPoints) {
  NoiseTerms truth;
  truth.angle_random_walk_dps_rthz = 0.005;
  truth.rate_random_walk_dps_rts = 1e-4;
  std::vector<double> tau, dev;
  for (int k = -20; k <= 30; ++k) {
    tau.push_back(std::pow(10.0, k / 10.0));
    dev.push_back(gyro::noise_model_adev(truth, tau.back()));
  }
  gyro::NoiseFitOptions o;
  o.tau_max_s = 10.0;
  auto fit = gyro::fit_noise_terms(tau, dev, {}, o);
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points_used, 31u);
}

TEST(NoiseTerms, FailuresAreErrors) {
  std::vector<double> one{1.0}, dev1{0.01};
  EXPECT_EQ(gyro::fit_noise_terms(one, dev1, {}).error().code, gyro::Errc::too_few_points);
  std::vector<double> same{1.0, 1.0, 1.0}, dev3{0.01, 0.011, 0.009};
  gyro::NoiseFitOptions two;
  two.fit = {false, true, true, false, false};
  EXPECT_EQ(gyro::fit_noise_terms(same, dev3, {}, two).error().code, gyro::Errc::rank_deficient);
  std::vector<double> neg{0.1, 1.0, 10.0}, devneg{0.01, -0.01, 0.01};
  EXPECT_EQ(gyro::fit_noise_terms(neg, devneg, {}).error().code, gyro::Errc::invalid_argument);
  gyro::NoiseFitOptions none;
  none.fit = {false, false, false, false, false};
  EXPECT_EQ(gyro::fit_noise_terms(neg, dev3, {}, none).error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(gyro::fit_noise_terms(neg, dev1, {}).error().code, gyro::Errc::invalid_argument);
}

TEST(NoiseTerms, UserUnitsAndKalibrNames) {
  NoiseTerms t;
  t.angle_random_walk_dps_rthz = 0.005;  // datasheet density
  t.bias_instability_dps = 0.004;
  t.rate_random_walk_dps_rts = 5e-5;
  t.quantization_deg = 1e-3;
  t.rate_ramp_dps2 = 1e-6;
  const auto u = gyro::user_units(t);
  EXPECT_DOUBLE_EQ(u.angle_random_walk_deg_per_sqrt_h, 0.3);  // 0.005 deg/sqrt(s) * sqrt(3600)
  EXPECT_DOUBLE_EQ(u.bias_instability_deg_per_h, 14.4);
  EXPECT_NEAR(u.rate_random_walk_deg_per_h_per_sqrt_h, 10.8, 1e-12);  // 5e-5 * 3600^1.5
  EXPECT_NEAR(u.quantization_arcsec, 3.6, 1e-12);
  EXPECT_NEAR(u.rate_ramp_deg_per_h2, 12.96, 1e-12);
  EXPECT_NEAR(u.kalibr_gyroscope_noise_density, 8.726646259971648e-05, 1e-18);
  EXPECT_NEAR(u.kalibr_gyroscope_random_walk, 8.726646259971648e-07, 1e-20);
  const auto d = gyro::describe(t);
  auto find = [&](std::string_view name) {
    for (const auto& v : d)
      if (v.name == name) return v.value;
    ADD_FAILURE() << "missing " << name;
    return 0.0;
  };
  EXPECT_DOUBLE_EQ(find("angle_random_walk_deg_per_sqrt_h"), 0.3);
  EXPECT_DOUBLE_EQ(find("bias_instability_deg_per_h"), 14.4);
  EXPECT_NEAR(find("rate_random_walk_deg_per_h_per_sqrt_h"), 10.8, 1e-12);
  EXPECT_NEAR(find("gyroscope_noise_density"), 8.726646259971648e-05, 1e-18);
  EXPECT_NEAR(find("gyroscope_random_walk"), 8.726646259971648e-07, 1e-20);
}

TEST(NoiseTerms, ModelAdevAddsTheTermsInQuadrature) {
  NoiseTerms t;
  t.angle_random_walk_dps_rthz = 0.005;
  t.rate_random_walk_dps_rts = 1e-4;
  const double tau = 4.0;
  const double n = gyro::noise_term_adev(t, NoiseTerm::angle_random_walk, tau);
  const double k = gyro::noise_term_adev(t, NoiseTerm::rate_random_walk, tau);
  EXPECT_DOUBLE_EQ(n, 0.005 / 2.0);
  EXPECT_DOUBLE_EQ(k, 1e-4 * std::sqrt(4.0 / 3.0));
  EXPECT_DOUBLE_EQ(gyro::noise_model_adev(t, tau), std::sqrt(n * n + k * k));
  EXPECT_TRUE(std::isnan(gyro::noise_model_adev(t, 0.0)));
}

TEST(NoiseTerms, TheGaussMarkovBumpIsAFirstOrderFiltersOutput) {
  // A Gauss-Markov bias of sd s and time T is white noise of density
  // sqrt(2 s^2 T) through a first-order low-pass of time constant T
  // (bandwidth 1 / (4 T)): the filtered-white closed form, derived apart
  // (gyro/filter_bend.h), read every T * 1e-9 s, must give the same curve.
  NoiseTerms gm;
  gm.gauss_markov = {0.004, 30.0};
  const double density2 = 2.0 * 0.004 * 0.004 * 30.0;
  for (const double tau : {1e-4, 0.03, 1.0, 30.0, 56.7, 300.0, 1e5}) {
    const double want =
        std::sqrt(density2 / tau * gyro::sampled_filtered_white_avar_shape(tau, 1.0 / (4.0 * 30.0), 30e-9));
    EXPECT_NEAR(gyro::noise_term_adev(gm, NoiseTerm::gauss_markov, tau) / want, 1.0, 1e-4) << tau;
  }
  // Its limits: a rate random walk of K^2 = 2 s^2 / T below T, a white
  // noise of N^2 = 2 s^2 T above it, and a peak of 0.6174 s at 1.893 T.
  EXPECT_NEAR(gyro::noise_term_adev(gm, NoiseTerm::gauss_markov, 1e-3),
              std::sqrt(2.0 * 0.004 * 0.004 / 30.0 * 1e-3 / 3.0), 1e-6 * 0.004);
  EXPECT_NEAR(gyro::noise_term_adev(gm, NoiseTerm::gauss_markov, 1e6), std::sqrt(density2 / 1e6),
              1e-4 * 0.004);
  EXPECT_NEAR(gyro::noise_term_adev(gm, NoiseTerm::gauss_markov, 1.893 * 30.0) / 0.004, 0.6174, 1e-4);
}

TEST(NoiseTerms, AGaussMarkovBumpIsFittedAsOneNotAsAFloorAndARandomWalk) {
  // Setup: the exact curve of the rig's white noise and Gauss-Markov bias,
  // 1e-2 .. 1e4 s.
  NoiseTerms truth;
  truth.angle_random_walk_dps_rthz = 0.005;
  truth.gauss_markov = {0.004, 30.0};
  const std::vector<double> tau = log_taus(-2, 4), dev = model_curve(truth, tau);
  // Act: the default fit, and the IEEE terms alone.
  auto fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit) << fit.error().message;
  gyro::NoiseFitOptions ieee;
  ieee.fit[static_cast<std::size_t>(NoiseTerm::gauss_markov)] = false;
  auto plain = gyro::fit_noise_terms(tau, dev, {}, ieee);
  ASSERT_TRUE(plain) << plain.error().message;
  // Check: the bias's sd and T (T from a grid of 16 per decade refined by a
  // parabola: within 2 %); no flicker floor, no random walk.
  const auto gm = static_cast<std::size_t>(NoiseTerm::gauss_markov);
  EXPECT_TRUE(fit->resolved[gm]);
  EXPECT_NEAR(fit->terms.gauss_markov.sd_dps / 0.004, 1.0, 0.01);
  EXPECT_NEAR(fit->terms.gauss_markov.tau_s / 30.0, 1.0, 0.02);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / 0.005, 1.0, 0.01);
  EXPECT_FALSE(fit->resolved[static_cast<std::size_t>(NoiseTerm::bias_instability)]);
  EXPECT_FALSE(fit->resolved[static_cast<std::size_t>(NoiseTerm::rate_random_walk)]);
  EXPECT_TRUE(fit->gauss_markov_left_out.empty());
  // The IEEE terms alone read the bump as B ~ half the sd and a K the
  // truth does not have.
  EXPECT_LT(plain->terms.bias_instability_dps, 0.7 * 0.004);
  EXPECT_GT(plain->reduced_chi2, 10.0 * std::max(fit->reduced_chi2, 1e-6));
}

TEST(NoiseTerms, ARiseThatNeverTurnsIsARandomWalkNotAGaussMarkovBias) {
  // Setup: white noise and a rate random walk, no bump, 1e-2 .. 1e4 s.
  NoiseTerms truth;
  truth.angle_random_walk_dps_rthz = 0.005;
  truth.rate_random_walk_dps_rts = 5e-4;
  const std::vector<double> tau = log_taus(-2, 4), dev = model_curve(truth, tau);
  // Act: the default fit.
  auto fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit) << fit.error().message;
  // Check: K and N as they are; no Gauss-Markov bias.
  EXPECT_FALSE(fit->resolved[static_cast<std::size_t>(NoiseTerm::gauss_markov)]);
  EXPECT_NEAR(fit->terms.rate_random_walk_dps_rts / 5e-4, 1.0, 1e-3);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / 0.005, 1.0, 1e-3);
}

TEST(NoiseTerms, AFiltersBendIsNoGaussMarkovBias) {
  // Setup: white noise through a 20 Hz first-order low-pass read every
  // 1 ms (a filtered white noise is a Gauss-Markov process), and a bias
  // instability floor, 1e-3 .. 1e3 s; the fit is not told of the filter.
  const double bw = 20.0, tau0 = 0.001;
  NoiseTerms floor_only;
  floor_only.bias_instability_dps = 0.004;
  std::vector<double> tau = log_taus(-3, 3), dev;
  for (const double t : tau)
    dev.push_back(std::sqrt(0.005 * 0.005 / t * gyro::sampled_filtered_white_avar_shape(t, bw, tau0) +
                            std::pow(gyro::noise_model_adev(floor_only, t), 2)));
  // Act: the default fit, without the filter.
  auto fit = gyro::fit_noise_terms(tau, dev, {});
  ASSERT_TRUE(fit) << fit.error().message;
  // Check: the filter's bump is not called a bias: it is left out, and
  // says why (the white noise leads nowhere below it).
  EXPECT_FALSE(fit->resolved[static_cast<std::size_t>(NoiseTerm::gauss_markov)]);
  EXPECT_NE(fit->gauss_markov_left_out.find("filter"), std::string::npos) << fit->gauss_markov_left_out;
  EXPECT_GT(fit->terms.angle_random_walk_dps_rthz, 0.0);
}

}  // namespace

TEST(NoiseTerms, TheFieldNamesAreDescribesAndReadBackIntoTheTerms) {
  gyro::NoiseTerms t{0.1, 0.2, 0.3, 0.4, 0.5, {0.6, 7.0}};
  const auto d = gyro::describe(t);
  const std::array<double, gyro::kNoiseTermCount + 1> fields{0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 7.0};
  for (std::size_t i = 0; i < gyro::kNoiseTermFieldNames.size(); ++i) {
    ASSERT_GT(d.size(), i);
    EXPECT_EQ(d[i].name, gyro::kNoiseTermFieldNames[i]) << i;
    EXPECT_EQ(d[i].value, fields[i]) << i;
  }
  const gyro::NoiseTerms back = gyro::noise_terms_from_fields(fields);
  EXPECT_EQ(gyro::noise_term_values(back), gyro::noise_term_values(t));
  EXPECT_EQ(back.gauss_markov.tau_s, 7.0);
}
