// test_warm_up.cpp: the wait after power-on from the warm-up curve of the
// die temperature (gyro/warm_up.h): an exponential recovered with its time
// constant and the wait tau ln(|A|/tol), warming and cooling, a record that
// ends before the die settles (extrapolated), one with no settling in it (a
// straight line: unknown), one settled from the start, NaN rows, errors; the
// wait for a bias tolerance through the record's largest fitted coefficient.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gyro/sensor_model.h"
#include "gyro/temperature_record.h"
#include "gyro/warm_up.h"

namespace {

struct Record {
  std::vector<double> t, temp;
};
/// T(t) = final + amplitude * exp(-t / tau) at 100 Hz for `seconds`, with
/// white noise of sd `noise_c` and TEMP_OUT's quantisation (1/340 C).
Record curve(double final_c, double amplitude_c, double tau_s, double seconds, double noise_c = 0.0) {
  Record r;
  gyro::Rng rng(3);
  for (int i = 0; i < static_cast<int>(seconds * 100.0); ++i) {
    const double t = i / 100.0;
    const double v = final_c + amplitude_c * std::exp(-t / tau_s) + noise_c * rng.normal();
    r.t.push_back(t);
    r.temp.push_back(std::round(v * 340.0) / 340.0);
  }
  return r;
}

TEST(WarmUp, ACoolingDieGivesItsCurveAndTheWaitTauLnAmplitudeOverTolerance) {
  const Record r = curve(25.3, 19.7, 5.0, 60.0, 0.02);
  gyro::WarmUpOptions opt;  // 1 s bins, 0.5 C
  auto w = gyro::fit_warm_up(r.t, r.temp, opt);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_NEAR(w->final_c, 25.3, 0.01);
  EXPECT_NEAR(w->amplitude_c, 19.7, 0.2);
  EXPECT_NEAR(w->tau_s, 5.0, 0.05);
  EXPECT_NEAR(w->wait_s, 5.0 * std::log(19.7 / 0.5), 0.3);
  EXPECT_TRUE(w->within_record);
  EXPECT_TRUE(w->settling_seen);
  EXPECT_FALSE(w->settled_from_start);
  EXPECT_LT(w->residual_rms_c, 0.2);  // a 1 s bin's mean of the curve is off its value at the mean time
  EXPECT_EQ(w->bins, 60u);
  // A tighter tolerance waits longer, by tau ln(ratio).
  opt.tolerance_c = 0.1;
  auto tight = gyro::fit_warm_up(r.t, r.temp, opt);
  ASSERT_TRUE(tight);
  EXPECT_NEAR(tight->wait_s - w->wait_s, 5.0 * std::log(5.0), 0.3);
}

TEST(WarmUp, AWarmingDieHasANegativeAmplitudeAndTheSameRule) {
  const Record r = curve(38.0, -8.0, 30.0, 240.0);
  gyro::WarmUpOptions opt;
  opt.bin_s = 5.0;
  opt.tolerance_c = 0.25;
  auto w = gyro::fit_warm_up(r.t, r.temp, opt);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_NEAR(w->amplitude_c, -8.0, 0.2);
  EXPECT_NEAR(w->tau_s, 30.0, 0.6);
  EXPECT_NEAR(w->wait_s, 30.0 * std::log(8.0 / 0.25), 2.0);
  EXPECT_TRUE(w->within_record);
}

TEST(WarmUp, ARecordCutBeforeTheDieSettlesExtrapolatesTheWait) {
  // 1.5 tau of a 40 s warm-up: the curve still bends, the wait is past the end.
  const Record r = curve(40.0, -15.0, 40.0, 60.0);
  gyro::WarmUpOptions opt;
  opt.bin_s = 2.0;
  auto w = gyro::fit_warm_up(r.t, r.temp, opt);
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_TRUE(w->settling_seen);
  EXPECT_FALSE(w->within_record);
  EXPECT_NEAR(w->final_c, 40.0, 0.1);
  EXPECT_NEAR(w->wait_s, 40.0 * std::log(15.0 / 0.5), 3.0);
  EXPECT_GT(w->wait_s, w->record_s);
}

TEST(WarmUp, AStraightLineShowsNoSettlingAndGivesNoWait) {
  Record r;
  for (int i = 0; i < 6000; ++i) {
    r.t.push_back(i / 100.0);
    r.temp.push_back(30.0 + 0.1 * r.t.back());  // 6 C over the minute, no bend
  }
  auto w = gyro::fit_warm_up(r.t, r.temp, gyro::WarmUpOptions{});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_FALSE(w->settling_seen);
  EXPECT_FALSE(w->settled_from_start);
  EXPECT_TRUE(std::isnan(w->wait_s));
  EXPECT_FALSE(w->within_record);
}

TEST(WarmUp, AFlatNoisyRecordHasSettledFromTheStart) {
  const Record r = curve(25.3, 0.0, 5.0, 60.0, 0.05);
  auto w = gyro::fit_warm_up(r.t, r.temp, gyro::WarmUpOptions{});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_TRUE(w->settled_from_start);
  EXPECT_EQ(w->wait_s, 0.0);
  EXPECT_TRUE(w->within_record);
}

TEST(WarmUp, NanRowsAreSkipped) {
  Record r = curve(25.3, 19.7, 5.0, 60.0);
  for (std::size_t i = 0; i < r.temp.size(); i += 13) r.temp[i] = std::numeric_limits<double>::quiet_NaN();
  auto w = gyro::fit_warm_up(r.t, r.temp, gyro::WarmUpOptions{});
  ASSERT_TRUE(w) << w.error().message;
  EXPECT_NEAR(w->tau_s, 5.0, 0.05);
  EXPECT_NEAR(w->wait_s, 5.0 * std::log(19.7 / 0.5), 0.3);
}

TEST(WarmUp, TooShortARecordAndBadOptionsAreErrors) {
  const Record r = curve(25.3, 19.7, 5.0, 3.0);
  auto w = gyro::fit_warm_up(r.t, r.temp, gyro::WarmUpOptions{});
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::too_few_points);
  EXPECT_NE(w.error().message.find("3 usable bins of 1 s"), std::string::npos) << w.error().message;
  gyro::WarmUpOptions opt;
  opt.tolerance_c = 0.0;
  EXPECT_EQ(gyro::fit_warm_up(r.t, r.temp, opt).error().code, gyro::Errc::invalid_argument);
  opt.tolerance_c = 0.5;
  opt.bin_s = -1.0;
  EXPECT_EQ(gyro::fit_warm_up(r.t, r.temp, opt).error().code, gyro::Errc::invalid_argument);
}

/// A record of `r`'s temperature with two axes of coefficients k1, k2.
gyro::TemperatureRecord with_rates(const Record& r, double k1, double k2) {
  gyro::TemperatureRecord rec;
  rec.source = "synthetic.csv";
  rec.t_s = r.t;
  rec.temp_c = r.temp;
  rec.axes = {"gx_dps", "gy_dps"};
  rec.rate_dps.assign(2, {});
  for (const double T : r.temp) {
    rec.rate_dps[0].push_back(4.5 + k1 * T);
    rec.rate_dps[1].push_back(0.1 + k2 * T);
  }
  return rec;
}

TEST(WarmUp, ABiasToleranceIsATemperatureToleranceOverTheLargestCoefficient) {
  const Record r = curve(25.3, 19.7, 5.0, 60.0);
  gyro::TemperatureFitOptions fit;
  fit.bin_s = 1.0;
  // |k| 0.04 on Y beats 0.01 on X: 0.02 deg/s of bias is 0.5 C.
  auto b = gyro::fit_warm_up_for_bias(with_rates(r, 0.01, -0.04), 0.02, gyro::WarmUpOptions{}, fit);
  ASSERT_TRUE(b) << b.error().message;
  EXPECT_EQ(b->axis, "gy_dps");
  EXPECT_NEAR(b->coeff_dps_per_c, -0.04, 1e-9);
  EXPECT_NEAR(b->tolerance_c, 0.5, 1e-6);
  auto w = gyro::fit_warm_up(r.t, r.temp, gyro::WarmUpOptions{});
  ASSERT_TRUE(w);
  EXPECT_NEAR(b->warm_up.wait_s, w->wait_s, 1e-6);
  // A bias that ignores the die: nothing moves it, no wait.
  auto zero = gyro::fit_warm_up_for_bias(with_rates(r, 0.0, 0.0), 0.02, gyro::WarmUpOptions{}, fit);
  ASSERT_TRUE(zero) << zero.error().message;
  EXPECT_EQ(zero->warm_up.wait_s, 0.0);
  // A die that barely moves: no coefficient resolved to turn the tolerance into.
  const Record flat = curve(25.3, 0.3, 5.0, 60.0);
  auto none = gyro::fit_warm_up_for_bias(with_rates(flat, 0.01, 0.02), 0.02, gyro::WarmUpOptions{}, fit);
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, gyro::Errc::not_found);
  EXPECT_NE(none.error().message.find("temperature tolerance instead"), std::string::npos)
      << none.error().message;
  EXPECT_EQ(
      gyro::fit_warm_up_for_bias(with_rates(r, 0.01, 0.0), 0.0, gyro::WarmUpOptions{}, fit).error().code,
      gyro::Errc::invalid_argument);
  gyro::TemperatureRecord no_axes = with_rates(r, 0.01, 0.0);
  no_axes.axes.clear();
  no_axes.rate_dps.clear();
  EXPECT_EQ(gyro::fit_warm_up_for_bias(no_axes, 0.02, gyro::WarmUpOptions{}, fit).error().code,
            gyro::Errc::invalid_argument);
}

}  // namespace
