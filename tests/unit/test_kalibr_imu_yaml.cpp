// test_kalibr_imu_yaml.cpp: Kalibr's imu.yaml from per-axis fits: the worst
// axis or the mean, converted by hand, an unresolved term's upper bound and
// its comment, the refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "gyro/kalibr_imu_yaml.h"

namespace {

using gyro::NoiseTerm;

/// An axis with density n and random walk k (resolved unless k is 0), and a
/// curve of white noise n / sqrt(tau) with ci_high 10 % above.
gyro::KalibrAxis axis(std::string name, double n, double k) {
  gyro::KalibrAxis a;
  a.column = std::move(name);
  a.fit.terms.angle_random_walk_dps_rthz = n;
  a.fit.terms.rate_random_walk_dps_rts = k;
  a.fit.resolved[static_cast<std::size_t>(NoiseTerm::angle_random_walk)] = true;
  a.fit.resolved[static_cast<std::size_t>(NoiseTerm::rate_random_walk)] = k > 0;
  for (double tau : {0.01, 0.1, 1.0, 10.0, 100.0}) {
    gyro::AllanPoint p;
    p.tau_s = tau;
    p.adev_dps = n / std::sqrt(tau);
    p.ci_high_dps = 1.1 * p.adev_dps;
    a.curve.push_back(p);
  }
  return a;
}

gyro::KalibrInput input() {
  gyro::KalibrInput in;
  in.gyro = {axis("gx_dps", 0.005, 1e-4), axis("gy_dps", 0.007, 3e-5), axis("gz_dps", 0.006, 2e-4)};
  in.accel = {axis("ax_g", 4e-4, 2e-5), axis("ay_g", 3e-4, 5e-5), axis("az_g", 5e-4, 1e-5)};
  in.update_rate_hz = 1000;
  in.source = "imu.csv";
  return in;
}

double value_of(const std::string& yaml, const std::string& key) {
  const auto at = yaml.find("\n" + key + ": ");
  EXPECT_NE(at, std::string::npos) << key;
  return std::stod(yaml.substr(at + key.size() + 3));
}

TEST(KalibrImuYaml, WorstAxisConvertedByHand) {
  auto k = gyro::kalibr_imu(input());
  ASSERT_TRUE(k) << k.error().message;
  const double rad = std::numbers::pi / 180.0;
  EXPECT_NEAR(k->gyroscope_noise_density.value, 0.007 * rad, 1e-15);  // gy the worst
  EXPECT_NEAR(k->gyroscope_random_walk.value, 2e-4 * rad, 1e-16);     // gz the worst
  EXPECT_NEAR(k->accelerometer_noise_density.value, 5e-4 * 9.80665, 1e-15);
  EXPECT_NEAR(k->accelerometer_random_walk.value, 5e-5 * 9.80665, 1e-16);
  EXPECT_NE(k->gyroscope_noise_density.how.find("gy_dps"), std::string::npos);
  EXPECT_NE(k->accelerometer_random_walk.how.find("ay_g"), std::string::npos);
  const std::string y = gyro::kalibr_imu_yaml(*k);
  EXPECT_NEAR(value_of(y, "gyroscope_noise_density"), 1.221730476e-4, 1e-12);
  EXPECT_NEAR(value_of(y, "gyroscope_random_walk"), 3.490658504e-6, 1e-14);
  EXPECT_NEAR(value_of(y, "accelerometer_noise_density"), 4.903325e-3, 1e-12);
  EXPECT_NEAR(value_of(y, "accelerometer_random_walk"), 4.903325e-4, 1e-13);
  EXPECT_EQ(value_of(y, "update_rate"), 1000.0);
  EXPECT_NE(y.find("\nrostopic: /imu0"), std::string::npos);
  EXPECT_NE(y.find("the worst axis"), std::string::npos);
  EXPECT_NE(y.find("NOT inflated"), std::string::npos);
  EXPECT_NE(y.find("by about 5 to 10"), std::string::npos);
  EXPECT_EQ(y.find("UPPER BOUND"), std::string::npos);
}

TEST(KalibrImuYaml, MeanOfTheAxes) {
  auto in = input();
  in.axes = gyro::KalibrAxes::mean;
  in.rostopic = "/camera/imu";
  auto k = gyro::kalibr_imu(in);
  ASSERT_TRUE(k);
  EXPECT_NEAR(k->gyroscope_noise_density.value, 0.006 * std::numbers::pi / 180.0, 1e-15);
  EXPECT_NEAR(k->accelerometer_random_walk.value, (2e-5 + 5e-5 + 1e-5) / 3 * 9.80665, 1e-16);
  const std::string y = gyro::kalibr_imu_yaml(*k);
  EXPECT_NE(y.find("the mean over the axes"), std::string::npos);
  EXPECT_NE(y.find("\nrostopic: /camera/imu"), std::string::npos);
}

TEST(KalibrImuYaml, UnresolvedRandomWalkIsAnUpperBoundSaidSo) {
  auto in = input();
  in.accel[1] = axis("ay_g", 3e-4, 0.0);  // the worst walk now not resolved
  // Its bound: min over tau of 1.1 n / sqrt(tau) * sqrt(3 / tau), at tau 100 s.
  const double bound = 1.1 * 3e-4 / std::sqrt(100.0) * std::sqrt(3.0 / 100.0);
  EXPECT_NEAR(gyro::term_upper_bound(in.accel[1].curve, NoiseTerm::rate_random_walk), bound, 1e-18);
  EXPECT_NEAR(gyro::term_upper_bound(in.accel[1].curve, NoiseTerm::angle_random_walk), 1.1 * 3e-4, 1e-15);
  EXPECT_TRUE(std::isnan(gyro::term_upper_bound(in.accel[1].curve, NoiseTerm::bias_instability)));
  auto k = gyro::kalibr_imu(in);
  ASSERT_TRUE(k);
  // The bound (5.7e-6 g/sqrt(s)) is below ax's 2e-5: ax is the worst, and the
  // comment still names ay as bounded.
  EXPECT_NEAR(k->accelerometer_random_walk.value, 2e-5 * 9.80665, 1e-16);
  EXPECT_FALSE(k->accelerometer_random_walk.upper_bound);
  EXPECT_NE(k->accelerometer_random_walk.how.find("not resolved by the fit on ay_g"), std::string::npos);
  // Every axis unresolved: the largest bound, marked as one.
  for (auto& a : in.accel) a = axis(a.column, a.fit.terms.angle_random_walk_dps_rthz, 0.0);
  k = gyro::kalibr_imu(in);
  ASSERT_TRUE(k);
  EXPECT_NEAR(k->accelerometer_random_walk.value, 1.1 * 5e-4 / 10.0 * std::sqrt(0.03) * 9.80665, 1e-15);
  EXPECT_TRUE(k->accelerometer_random_walk.upper_bound);
  const std::string y = gyro::kalibr_imu_yaml(*k);
  EXPECT_NE(y.find("accelerometer_random_walk is an UPPER BOUND"), std::string::npos);
  EXPECT_GT(value_of(y, "accelerometer_random_walk"), 0.0);
}

TEST(KalibrImuYaml, Refusals) {
  auto in = input();
  in.accel.clear();
  EXPECT_FALSE(gyro::kalibr_imu(in));
  in = input();
  in.update_rate_hz = 0;
  EXPECT_FALSE(gyro::kalibr_imu(in));
  for (const char* bad : {"", "/imu 0", "/imu#0", "a:b"}) {
    in = input();
    in.rostopic = bad;
    auto k = gyro::kalibr_imu(in);
    ASSERT_FALSE(k) << bad;
    EXPECT_NE(k.error().message.find("rostopic"), std::string::npos);
  }
  in = input();
  in.gyro[0].fit.resolved = {};
  in.gyro[0].curve.clear();
  auto k = gyro::kalibr_imu(in);
  ASSERT_FALSE(k);
  EXPECT_NE(k.error().message.find("gx_dps"), std::string::npos);
}

}  // namespace
