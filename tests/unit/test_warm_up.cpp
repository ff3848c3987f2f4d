// test_warm_up.cpp: the wait after power-on from the warm-up curve of the
// die temperature (gyro/warm_up.h): an exponential recovered with its time
// constant and the wait tau ln(|A|/tol), warming and cooling, a record that
// ends before the die settles (extrapolated), one with no settling in it (a
// straight line: unknown), one settled from the start, NaN rows, errors.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "gyro/sensor_noise.h"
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

}  // namespace
