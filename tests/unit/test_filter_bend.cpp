// test_filter_bend.cpp: the tau below which the DLPF bends the Allan curve
// (gyro/filter_bend.h) against the exact ADEV of the sensor model's filter
// as a stream samples it, and against long series through the model
// (SensorModel) at every DLPF setting; the check that tells a fit of a bent
// curve without the filter's bandwidth.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "gyro/allan.h"
#include "gyro/filter_bend.h"
#include "gyro/noise_terms.h"
#include "gyro/sensor_model.h"
#include "sensor_model_stream.h"

namespace {

using gyro::NoiseTerm;

std::size_t idx(NoiseTerm t) { return static_cast<std::size_t>(t); }

/// The model's filter as gyro/sensor_model.h runs it: y += (1 - a)(x - y)
/// at the gyro's internal rate, a = exp(-2 pi corner / fs), corner 2B/pi.
struct ModelFilter {
  double bandwidth_hz;
  double internal_hz;
  [[nodiscard]] double alpha() const {
    return std::exp(-2.0 * std::numbers::pi * (2.0 * bandwidth_hz / std::numbers::pi) / internal_hz);
  }
};

ModelFilter model_filter(std::uint8_t cfg) {
  return {gyro::dlpf_bandwidth_hz(cfg), (cfg == 0 || cfg == 7) ? 8000.0 : 1000.0};
}

/// The exact Allan variance of an AR(1) series (autocorrelation phi^|j|,
/// unit variance) averaged over m samples, written out from its definition:
/// Var(mean of m) - Cov(two adjacent means).
double ar1_avar(double phi, std::uint64_t m) {
  const auto md = static_cast<double>(m);
  double v = md, c = 0.0, p = 1.0;
  for (std::uint64_t j = 1; j < 2 * m; ++j) {
    p *= phi;
    const auto jd = static_cast<double>(j);
    if (j < m) v += 2.0 * (md - jd) * p;
    c += (md - std::abs(md - jd)) * p;
  }
  return (v - c) / (md * md);
}

TEST(FilterBend, TimeConstantAndTheBoundScaleAsOneOverTheBandwidth) {
  EXPECT_DOUBLE_EQ(gyro::first_order_time_constant_s(98.0), 1.0 / 392.0);
  // Setup: the bound at 2 % for the firmware's 98 Hz (docs/allan.md).
  const double b98 = gyro::filter_bend_tau_s(98.0);
  EXPECT_NEAR(b98, 0.0966, 0.0005);
  EXPECT_NEAR(gyro::filter_bend_tau_s(9.8), 10.0 * b98, 1e-9);
  // At the bound the ratio is 1 - tolerance; the asymptote 1 - 3T/(4 tau) is close.
  EXPECT_NEAR(gyro::filtered_white_adev_ratio(b98, 98.0), 0.98, 1e-9);
  EXPECT_NEAR(1.0 - 3.0 / (4.0 * 392.0 * b98), 0.98, 0.001);
  EXPECT_TRUE(std::isnan(gyro::filter_bend_tau_s(0.0)));
  EXPECT_TRUE(std::isnan(gyro::filter_bend_tau_s(98.0, 1.5)));
  EXPECT_TRUE(std::isnan(gyro::filtered_white_adev_ratio(-1.0, 98.0)));
  // Flat start: for tau << T the ratio is sqrt(tau / 3T).
  const double t = gyro::first_order_time_constant_s(98.0);
  EXPECT_NEAR(gyro::filtered_white_adev_ratio(1e-6 * t, 98.0), std::sqrt(1e-6 / 3.0), 1e-8);
}

TEST(FilterBend, BoundHoldsForTheModelsFilterAsAStreamSamplesItAtEveryDlpfSetting) {
  // For every DLPF_CFG and stream interval 1, 2 and 5 ms: the exact ADEV of
  // the model's discrete filter read every tau0 is within 2 % of its own
  // white asymptote (s^2 L / m, L = sum of the autocorrelation) at every tau
  // from the bound up, and where the bound is above tau0 the continuous form
  // has bent more than 2 % at half the bound (the bound is not loose).
  for (std::uint8_t cfg = 0; cfg < 8; ++cfg) {
    const ModelFilter f = model_filter(cfg);
    const double bound = gyro::filter_bend_tau_s(f.bandwidth_hz);
    for (const double tau0 : {0.001, 0.002, 0.005}) {
      const auto k = static_cast<int>(std::lround(tau0 * f.internal_hz));
      const double phi = std::pow(f.alpha(), k);
      const double l = (1.0 + phi) / (1.0 - phi);
      const auto m0 = std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::ceil(bound / tau0 - 1e-9)));
      for (const std::uint64_t m : {m0, m0 + 1, m0 + 3, 2 * m0, 5 * m0, 20 * m0}) {
        const double ratio = std::sqrt(ar1_avar(phi, m) / (l / static_cast<double>(m)));
        EXPECT_GE(ratio, 1.0 - gyro::kFilterBendTolerance - 1e-3)
            << "DLPF_CFG " << int(cfg) << ", tau0 " << tau0 << ", m " << m;
        EXPECT_LE(ratio, 1.0 + 1e-9);
      }
      // The white level of the samples: the point-sampling factor.
      const double sd2 = 2.0 * f.bandwidth_hz;  // sample variance per N^2 (gyro::white_sd_dps)
      EXPECT_NEAR(std::sqrt(sd2 * tau0 * l), gyro::point_sampled_white_factor(f.bandwidth_hz, tau0), 0.01)
          << "DLPF_CFG " << int(cfg) << ", tau0 " << tau0;
    }
    EXPECT_LT(gyro::filtered_white_adev_ratio(0.5 * bound, f.bandwidth_hz), 1.0 - gyro::kFilterBendTolerance);
  }
  EXPECT_NEAR(gyro::point_sampled_white_factor(98.0, 0.005), 1.141, 0.002);
}

using gyro_test::model_stream;

TEST(FilterBend, SampledShapeIsTheExactAvarOfTheModelsFilterReadEveryTau0) {
  // For every DLPF_CFG at 1, 2 and 5 ms and m from 1 up: the closed form
  // of the sampled filter's Allan variance over its white asymptote equals
  // the AR(1) series' variance summed from the definition; for tau0 << T it
  // is the continuous form's ratio squared; above the bend it is within
  // 2 % of 1 (in ADEV).
  for (std::uint8_t cfg = 0; cfg < 8; ++cfg) {
    const ModelFilter f = model_filter(cfg);
    for (const double tau0 : {0.001, 0.002, 0.005}) {
      const auto k = static_cast<int>(std::lround(tau0 * f.internal_hz));
      const double phi = std::pow(f.alpha(), k);
      const double l = (1.0 + phi) / (1.0 - phi);
      for (const std::uint64_t m : {1U, 2U, 3U, 10U, 37U, 200U, 5000U}) {
        const double tau = static_cast<double>(m) * tau0;
        const double want = ar1_avar(phi, m) / (l / static_cast<double>(m));
        EXPECT_NEAR(gyro::sampled_filtered_white_avar_shape(tau, f.bandwidth_hz, tau0), want,
                    1e-9 * want + 1e-12)
            << "DLPF_CFG " << int(cfg) << ", tau0 " << tau0 << ", m " << m;
      }
      const double bound = gyro::filter_bend_tau_s(f.bandwidth_hz);
      if (bound > tau0) {
        EXPECT_GT(std::sqrt(gyro::sampled_filtered_white_avar_shape(std::ceil(bound / tau0) * tau0,
                                                                    f.bandwidth_hz, tau0)),
                  0.98 - 1e-3);
      }
    }
  }
  // tau0 << T: the continuous form (98 Hz, T = 2.55 ms, read every 1 us).
  for (const double tau : {0.001, 0.01, 0.1}) {
    EXPECT_NEAR(gyro::sampled_filtered_white_avar_shape(tau, 98.0, 1e-6),
                std::pow(gyro::filtered_white_adev_ratio(tau, 98.0), 2), 1e-3);
  }
  // Independent reads (tau0 >> T): 1 at every tau.
  EXPECT_NEAR(gyro::sampled_filtered_white_avar_shape(0.5, 3600.0, 0.5), 1.0, 1e-12);
  EXPECT_TRUE(std::isnan(gyro::sampled_filtered_white_avar_shape(0.1, 0.0, 0.001)));
  EXPECT_TRUE(std::isnan(gyro::sampled_filtered_white_avar_shape(0.1, 98.0, -1.0)));
}

// Slow: ten minutes or more of the model at 1 kHz for each of the eight
// settings, about 50 s under ASan (which skips the Slow suites; the
// shorter FilterBend tests run the same code there).
TEST(FilterBendSlow, ModelSeriesAtEveryDlpfSettingFitTheirWhiteLevel) {
  // Setup: the default sensor model (white noise, the Gauss-Markov bias,
  // the rate random walk) through each DLPF, read every 1 ms, 600 s (longer
  // where the bound is high).
  const gyro::SensorConfig model;
  const double tau0 = 0.001;
  for (std::uint8_t cfg = 0; cfg < 8; ++cfg) {
    const double bw = gyro::dlpf_bandwidth_hz(cfg);
    const double bound = gyro::filter_bend_tau_s(bw);
    const double want = model.noise_density_dps_rthz * gyro::point_sampled_white_factor(bw, tau0);
    const auto rate = model_stream(cfg, tau0, std::max(600.0, 300.0 * bound), 100 + cfg);
    auto curve = gyro::allan_from_rate(rate, tau0);
    ASSERT_TRUE(curve);
    // Act: the fit over every tau with the filter's shape of the white
    // term, and the fit from the bound up.
    gyro::NoiseFitOptions shaped;
    shaped.white_filter = {bw, tau0};
    auto fit = gyro::fit_noise_terms(curve->points, shaped);
    ASSERT_TRUE(fit) << fit.error().message;
    gyro::NoiseFitOptions above;
    above.tau_min_s = bound;
    auto above_fit = gyro::fit_noise_terms(curve->points, above);
    ASSERT_TRUE(above_fit) << above_fit.error().message;
    // Check: the shaped fit passes the check and gives N within 5 % of the
    // samples' white level at every setting; from the bound up that holds
    // only where the white level at the bound stands 3 times above the
    // bias instability (DLPF_CFG 0, 1, 2, 7): at 42 Hz and slower the bound
    // falls where the instability already hides the white noise
    // (docs/allan.md).
    EXPECT_TRUE(gyro::check_short_tau_end(curve->points, *fit, shaped).reliable) << "DLPF_CFG " << int(cfg);
    EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / want, 1.0, 0.05) << "DLPF_CFG " << int(cfg);
    if (want / std::sqrt(bound) > 3.0 * model.bias_instability_dps) {
      EXPECT_NEAR(above_fit->terms.angle_random_walk_dps_rthz / want, 1.0, 0.05) << "DLPF_CFG " << int(cfg);
    }
    // The bias instability within a factor of 2 of the model's, or not
    // resolved (ten minutes show the bias's bump as a rise: docs/allan.md).
    if (fit->resolved[idx(NoiseTerm::bias_instability)]) {
      EXPECT_GE(fit->terms.bias_instability_dps, model.bias_instability_dps / 2) << "DLPF_CFG " << int(cfg);
      EXPECT_LE(fit->terms.bias_instability_dps, model.bias_instability_dps * 2) << "DLPF_CFG " << int(cfg);
    }
  }
}

TEST(FilterBendSlow, AnHourBehindTheFirmwaresFilterResolvesTheGaussMarkovBias) {
  // Setup: an hour of the default model behind DLPF_CFG 2 (98 Hz), read
  // every 1 ms, two seeds: long enough that the bias's bump (its Allan
  // deviation peaks at 57 s) is seen at taus of many degrees of freedom.
  const gyro::SensorConfig model;
  const double bw = gyro::dlpf_bandwidth_hz(2);
  for (const std::uint64_t seed : {21U, 22U}) {
    const auto rate = model_stream(2, 0.001, 3600.0, seed);
    auto curve = gyro::allan_from_rate(rate, 0.001);
    ASSERT_TRUE(curve);
    // Act: allan's default fit of such a stream.
    gyro::NoiseFitOptions shaped;
    shaped.white_filter = {bw, 0.001};
    auto fit = gyro::fit_noise_terms(curve->points, shaped);
    ASSERT_TRUE(fit) << fit.error().message;
    // Check: the bump is the model's Gauss-Markov bias (sd within 30 %, T
    // within a factor of 2), not a flicker floor and a random walk (the
    // plain IEEE fit gave B ~ 0.5 sd and K 10 times the model's); N within 5 %.
    const gyro::GaussMarkovBias& gm = fit->terms.gauss_markov;
    EXPECT_TRUE(fit->resolved[idx(NoiseTerm::gauss_markov)]) << "seed " << seed;
    EXPECT_NEAR(gm.sd_dps / model.bias_instability_dps, 1.0, 0.3) << "seed " << seed;
    EXPECT_GE(gm.tau_s, model.bias_tau_s / 2) << "seed " << seed;
    EXPECT_LE(gm.tau_s, model.bias_tau_s * 2) << "seed " << seed;
    EXPECT_FALSE(fit->resolved[idx(NoiseTerm::bias_instability)]) << "seed " << seed;
    EXPECT_LE(fit->terms.rate_random_walk_dps_rts, 2 * model.rate_random_walk_dps_rts) << "seed " << seed;
    EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz /
                    (model.noise_density_dps_rthz * gyro::point_sampled_white_factor(bw, 0.001)),
                1.0, 0.05)
        << "seed " << seed;
  }
}

TEST(FilterBend, TheDefaultModelAt1msGivesItsTermsAboveTheBoundAndAMarkBelowIt) {
  // Setup: the rig's default sensor (white 0.005, Gauss-Markov bias 0.004
  // deg/s over 30 s, rate random walk) behind the firmware's 98 Hz, 120 s at
  // 1 ms: the recording.
  const auto rate = model_stream(2, 0.001, 120.0, 7);
  auto curve = gyro::allan_from_rate(rate, 0.001);
  ASSERT_TRUE(curve);
  // Act: the fit over every tau, and from the bound up.
  gyro::NoiseFitOptions all;
  auto bent = gyro::fit_noise_terms(curve->points, all);
  ASSERT_TRUE(bent);
  gyro::NoiseFitOptions above;
  above.tau_min_s = gyro::filter_bend_tau_s(98.0);
  auto fit = gyro::fit_noise_terms(curve->points, above);
  ASSERT_TRUE(fit);
  // Check: over every tau the check marks the terms (the flat start read
  // as a floor); from the bound up N is within 5 %, B within a factor 2 of
  // the model's instability or not resolved, and the check passes.
  const gyro::FitCheck bad = gyro::check_short_tau_end(curve->points, *bent, all);
  EXPECT_FALSE(bad.reliable);
  EXPECT_NE(bad.reason.find("short-tau end"), std::string::npos) << bad.reason;
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / (0.005 * gyro::point_sampled_white_factor(98.0, 0.001)),
              1.0, 0.05);
  if (fit->resolved[idx(NoiseTerm::bias_instability)]) {
    EXPECT_GT(fit->terms.bias_instability_dps, 0.002);
    EXPECT_LT(fit->terms.bias_instability_dps, 0.008);
  }
  EXPECT_TRUE(gyro::check_short_tau_end(curve->points, *fit, above).reliable);
}

TEST(FilterBend, ASlowFilterNeedsTheShapedWhiteTermNotTheBound) {
  // Setup: 120 s of the default model at 1 ms behind the 10 Hz DLPF
  // (DLPF_CFG 5, bound 0.95 s, where the 0.004 deg/s instability already
  // rivals the white noise).
  const double bw = gyro::dlpf_bandwidth_hz(5);
  const double want = 0.005 * gyro::point_sampled_white_factor(bw, 0.001);
  const auto rate = model_stream(5, 0.001, 120.0, 105);
  auto curve = gyro::allan_from_rate(rate, 0.001);
  ASSERT_TRUE(curve);
  // Act: from the bound up, and over every tau with the shaped white term.
  gyro::NoiseFitOptions above;
  above.tau_min_s = gyro::filter_bend_tau_s(bw);
  auto bound_fit = gyro::fit_noise_terms(curve->points, above);
  gyro::NoiseFitOptions shaped;
  shaped.white_filter = {bw, 0.001};
  auto fit = gyro::fit_noise_terms(curve->points, shaped);
  ASSERT_TRUE(bound_fit);
  ASSERT_TRUE(fit);
  // Check: the bound's window misses N by more than the 5 % asked; the shaped fit
  // reads it within 5 % and passes the check; the model line bends with it.
  EXPECT_GT(std::abs(bound_fit->terms.angle_random_walk_dps_rthz / want - 1.0), 0.05);
  EXPECT_NEAR(fit->terms.angle_random_walk_dps_rthz / want, 1.0, 0.05);
  EXPECT_TRUE(gyro::check_short_tau_end(curve->points, *fit, shaped).reliable);
  gyro::NoiseTerms white;
  white.angle_random_walk_dps_rthz = want;
  EXPECT_NEAR(gyro::noise_model_adev(white, 0.001, shaped.white_filter),
              want / std::sqrt(0.001) * std::sqrt(gyro::sampled_filtered_white_avar_shape(0.001, bw, 0.001)),
              1e-12);
  EXPECT_NEAR(gyro::noise_model_adev(white, 100.0, shaped.white_filter), want / 10.0, 1e-4 * want);
}

TEST(FilterBend, CheckMarksAHighReducedChi2AndPassesAGoodFit) {
  // Setup: an exact white-noise curve with tight intervals, and a fit of
  // other terms; the check's thresholds.
  std::vector<gyro::AllanPoint> pts;
  for (int i = 0; i < 30; ++i) {
    gyro::AllanPoint p;
    p.tau_s = 0.01 * std::pow(10.0, i / 10.0);
    p.m = static_cast<std::uint64_t>(i + 1);
    p.adev_dps = 0.005 / std::sqrt(p.tau_s);
    p.edf = 1e4;
    pts.push_back(p);
  }
  gyro::NoiseFit good;
  good.terms.angle_random_walk_dps_rthz = 0.005;
  good.reduced_chi2 = 1.1;
  EXPECT_TRUE(gyro::check_short_tau_end(pts, good, {}).reliable);
  EXPECT_NEAR(gyro::check_short_tau_end(pts, good, {}).curve_slope, -0.5, 1e-9);
  gyro::NoiseFit poor = good;
  poor.reduced_chi2 = 300.0;
  const gyro::FitCheck c = gyro::check_short_tau_end(pts, poor, {});
  EXPECT_FALSE(c.reliable);
  EXPECT_NE(c.reason.find("reduced chi^2 of the fit is 300"), std::string::npos) << c.reason;
  // A flat model against a falling curve is not the filter's signature.
  gyro::NoiseFit floor = good;
  floor.terms.bias_instability_dps = 1.0;
  EXPECT_TRUE(gyro::check_short_tau_end(pts, floor, {}).reliable);
}

}  // namespace
