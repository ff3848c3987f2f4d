// test_accel_noise_terms.cpp: an accelerometer axis's terms in the units
// users quote, against conversions worked by hand.
#include <gtest/gtest.h>

#include <string>
#include <string_view>

#include "gyro/accel_noise_terms.h"

namespace {

gyro::NoiseTerms terms() {
  gyro::NoiseTerms t;
  t.quantization_deg = 2e-6;            // g s
  t.angle_random_walk_dps_rthz = 4e-4;  // g/sqrt(Hz): the MPU6050's datasheet 400 ug/sqrt(Hz)
  t.bias_instability_dps = 5e-5;        // g
  t.rate_random_walk_dps_rts = 1e-5;    // g/sqrt(s)
  t.rate_ramp_dps2 = 3e-7;              // g/s
  return t;
}

TEST(AccelNoiseTerms, UserUnitsAgainstHandConversions) {
  const gyro::AccelTermsUserUnits u = gyro::accel_user_units(terms());
  // 4e-4 g/sqrt(Hz) * 9.80665 m/s^2/g = 3.92266e-3 m/s^2/sqrt(Hz) = m/s/sqrt(s);
  // * sqrt(3600 s/h) = 60: 0.2353596 m/s/sqrt(h).
  EXPECT_NEAR(u.velocity_random_walk_m_per_s_per_sqrt_h, 0.2353596, 1e-9);
  EXPECT_NEAR(u.velocity_random_walk_ug_per_sqrt_hz, 400.0, 1e-9);
  EXPECT_NEAR(u.kalibr_accelerometer_noise_density, 3.92266e-3, 1e-15);
  EXPECT_NEAR(u.bias_instability_ug, 50.0, 1e-9);
  EXPECT_NEAR(u.bias_instability_m_per_s2, 4.903325e-4, 1e-15);
  // 1e-5 g/sqrt(s) * 9.80665 = 9.80665e-5 m/s^2/sqrt(s) = m/s^3/sqrt(Hz).
  EXPECT_NEAR(u.accel_random_walk_m_per_s3_per_sqrt_hz, 9.80665e-5, 1e-17);
  EXPECT_NEAR(u.kalibr_accelerometer_random_walk, 9.80665e-5, 1e-17);
  EXPECT_EQ(gyro::kStandardGravity, 9.80665);
}

TEST(AccelNoiseTerms, ZeroStaysZero) {
  const gyro::AccelTermsUserUnits u = gyro::accel_user_units(gyro::NoiseTerms{});
  EXPECT_EQ(u.velocity_random_walk_ug_per_sqrt_hz, 0.0);
  EXPECT_EQ(u.kalibr_accelerometer_random_walk, 0.0);
}

TEST(AccelNoiseTerms, DescribeNamesUnitsAndTerms) {
  gyro::NoiseTerms t = terms();
  t.gauss_markov = {3e-5, 40.0};
  const auto d = gyro::describe_accel(t);
  ASSERT_EQ(d.size(), 15u);
  auto find = [&](std::string_view name) -> const gyro::TermValue* {
    for (const auto& v : d)
      if (v.value.name == name) return &v;
    return nullptr;
  };
  struct Want {
    std::string_view name, unit;
    double value;
    gyro::NoiseTerm term;
  };
  for (const Want& w : {
           Want{"velocity_random_walk_g_per_sqrt_hz", "g/sqrt(Hz)", 4e-4, gyro::NoiseTerm::angle_random_walk},
           Want{"velocity_random_walk_ug_per_sqrt_hz", "ug/sqrt(Hz)", 400.0,
                gyro::NoiseTerm::angle_random_walk},
           Want{"velocity_random_walk_m_per_s_per_sqrt_h", "m/s/sqrt(h)", 0.2353596,
                gyro::NoiseTerm::angle_random_walk},
           Want{"bias_instability_ug", "ug", 50.0, gyro::NoiseTerm::bias_instability},
           Want{"accel_random_walk_m_per_s3_per_sqrt_hz", "m/s^3/sqrt(Hz) (= m/s^2/sqrt(s))", 9.80665e-5,
                gyro::NoiseTerm::rate_random_walk},
           Want{"accelerometer_noise_density", "m/s^2/sqrt(Hz)", 3.92266e-3,
                gyro::NoiseTerm::angle_random_walk},
           Want{"accelerometer_random_walk", "m/s^3/sqrt(Hz)", 9.80665e-5, gyro::NoiseTerm::rate_random_walk},
           Want{"quantization_g_s", "g s", 2e-6, gyro::NoiseTerm::quantization},
           Want{"accel_ramp_g_per_s", "g/s", 3e-7, gyro::NoiseTerm::rate_ramp},
           Want{"gauss_markov_sd_g", "g", 3e-5, gyro::NoiseTerm::gauss_markov},
           Want{"gauss_markov_sd_ug", "ug", 30.0, gyro::NoiseTerm::gauss_markov},
           Want{"gauss_markov_tau_s", "s", 40.0, gyro::NoiseTerm::gauss_markov},
       }) {
    const gyro::TermValue* v = find(w.name);
    ASSERT_NE(v, nullptr) << w.name;
    EXPECT_EQ(v->value.unit, w.unit) << w.name;
    EXPECT_NEAR(v->value.value, w.value, 1e-9 * w.value) << w.name;
    EXPECT_EQ(v->term, w.term) << w.name;
    EXPECT_FALSE(v->value.label.empty());
  }
  EXPECT_EQ(gyro::accel_term_unit(gyro::NoiseTerm::rate_random_walk), "g/sqrt(s)");
  EXPECT_EQ(gyro::accel_term_unit(gyro::NoiseTerm::angle_random_walk), "g/sqrt(Hz)");
}

}  // namespace
