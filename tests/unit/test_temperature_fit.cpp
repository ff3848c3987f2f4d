// test_temperature_fit.cpp: rate against die temperature over bins of time
// (gyro/temperature_fit.h) and the IMU stream's columns it reads
// (gyro/temperature_record.h), on synthetic records with a known
// coefficient: k and its standard error, R^2, the too-small-range refusal,
// NaN rows and thin bins skipped, the errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include "gyro/sensor_model.h"
#include "gyro/temperature_fit.h"
#include "gyro/temperature_record.h"

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

/// A record at `rate_hz` for `seconds`: a die cooling from 45 C to 25 C
/// (tau 20 s), rate = 1.5 + k * T + white noise of sd `noise_dps`.
struct Synthetic {
  std::vector<double> t, temp, rate;
};
Synthetic cooling(double k, double noise_dps, double seconds, double rate_hz = 200.0,
                  std::uint64_t seed = 7) {
  Synthetic s;
  gyro::Rng rng(seed);
  const auto n = static_cast<std::size_t>(seconds * rate_hz);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / rate_hz;
    const double temp = 25.0 + 20.0 * std::exp(-t / 20.0);
    s.t.push_back(t);
    s.temp.push_back(temp);
    s.rate.push_back(1.5 + k * temp + noise_dps * rng.normal());
  }
  return s;
}

TEST(TemperatureFit, AnExactLineGivesItsCoefficientWithR2OfOne) {
  const Synthetic s = cooling(0.03, 0.0, 60.0);
  gyro::TemperatureFitOptions opt;
  opt.bin_s = 2.0;
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(f->resolved);
  EXPECT_NEAR(f->coeff_dps_per_c, 0.03, 1e-12);
  EXPECT_NEAR(f->intercept_dps, 1.5, 1e-9);
  EXPECT_NEAR(f->r2, 1.0, 1e-12);
  EXPECT_LT(f->coeff_se_dps_per_c, 1e-10);
  EXPECT_EQ(f->bins, 30u);
  EXPECT_EQ(f->rows, 12000u);
  // The bins' means: the coolest is the last bin's mean, the warmest the first's.
  EXPECT_GT(f->temp_max_c, 43.0);
  EXPECT_LT(f->temp_max_c, 45.0);
  EXPECT_NEAR(f->temp_min_c, 25.0 + 20.0 * std::exp(-59.0 / 20.0), 0.1);
}

TEST(TemperatureFit, NoiseGivesTheCoefficientWithinItsStandardErrorAndR2BelowOne) {
  // 0.07 deg/s per sample (the rig's white noise at 98 Hz) and k = -0.02.
  int within_2se = 0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const Synthetic s = cooling(-0.02, 0.07, 60.0, 200.0, seed);
    gyro::TemperatureFitOptions opt;
    opt.bin_s = 2.0;
    auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_TRUE(f->resolved);
    // se: 0.07 / sqrt(400 rows) = 0.0035 per bin over S_TT of ~30 bins.
    EXPECT_GT(f->coeff_se_dps_per_c, 1e-5);
    EXPECT_LT(f->coeff_se_dps_per_c, 5e-4);
    EXPECT_NEAR(f->coeff_dps_per_c, -0.02, 0.02 * 0.1);
    EXPECT_LT(f->r2, 1.0);
    EXPECT_GT(f->r2, 0.9);
    if (std::fabs(f->coeff_dps_per_c + 0.02) < 2.0 * f->coeff_se_dps_per_c) ++within_2se;
  }
  // ~95 % of the runs within 2 se: the se is the spread, not a decoration.
  EXPECT_GE(within_2se, 16);
}

TEST(TemperatureFit, ACorrelatedBiasWidensTheStandardErrorToTheScatterOfK) {
  // Setup: 400 hours in 10 s bins (one row each): a die warming up from 35
  // to 30 C (tau 300 s), k = 0.004 deg/s per C, a Gauss-Markov bias of sd
  // 0.004 deg/s over 30 s (the rig's; neighbouring bins correlate by
  // exp(-1/3)) and the bins' white noise (0.005 deg/s/sqrt(Hz) over 10 s).
  constexpr double k = 0.004, bin = 10.0, gm_sd = 0.004;
  const double phi = std::exp(-bin / 30.0);
  const double white = 0.005 / std::sqrt(bin);
  gyro::TemperatureFitOptions opt;
  opt.bin_s = bin;
  int covered = 0;
  double sum_k = 0, sum_k2 = 0, sum_se = 0;
  constexpr int kRuns = 400;
  for (int run = 0; run < kRuns; ++run) {
    gyro::Rng rng(static_cast<std::uint64_t>(1000 + run));
    double gm = gm_sd * rng.normal();
    std::vector<double> t, temp, rate;
    for (int i = 0; i < 360; ++i) {
      t.push_back(bin * i);
      temp.push_back(30.0 + 5.0 * std::exp(-t.back() / 300.0));
      gm = phi * gm + gm_sd * std::sqrt(1.0 - phi * phi) * rng.normal();
      rate.push_back(0.5 + k * temp.back() + gm + white * rng.normal());
    }
    // Act.
    auto f = gyro::fit_temperature_coefficient(t, temp, rate, opt);
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_TRUE(f->resolved);
    if (std::fabs(f->coeff_dps_per_c - k) < 1.96 * f->coeff_se_dps_per_c) ++covered;
    sum_k += f->coeff_dps_per_c;
    sum_k2 += f->coeff_dps_per_c * f->coeff_dps_per_c;
    sum_se += f->coeff_se_dps_per_c;
  }
  // Check: the se is the scatter of k over the runs (within 25 %), and
  // +-1.96 se holds k in about 95 % of them (binomial sd 1.1 %). A se that
  // took the bins as independent covered about half.
  const double mean_k = sum_k / kRuns;
  const double sd_k = std::sqrt((sum_k2 - kRuns * mean_k * mean_k) / (kRuns - 1));
  EXPECT_NEAR(sum_se / kRuns / sd_k, 1.0, 0.25);
  EXPECT_GE(covered, static_cast<int>(0.91 * kRuns));
  EXPECT_LE(covered, static_cast<int>(0.99 * kRuns));
}

TEST(TemperatureFit, NoDependenceGivesAnR2NearZero) {
  const Synthetic s = cooling(0.0, 0.07, 60.0);
  gyro::TemperatureFitOptions opt;
  opt.bin_s = 2.0;
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  ASSERT_TRUE(f->resolved);
  EXPECT_LT(std::fabs(f->coeff_dps_per_c), 4.0 * f->coeff_se_dps_per_c);
  EXPECT_LT(f->r2, 0.4);
}

TEST(TemperatureFit, ARangeBelowTheMinimumIsUnresolvedWithNoNumber) {
  // A die that moves by 0.3 C: k * 0.3 = 0.009 deg/s, buried in the bins' noise.
  Synthetic s;
  for (int i = 0; i < 12000; ++i) {
    const double t = i / 200.0;
    s.t.push_back(t);
    s.temp.push_back(30.0 + 0.3 * t / 60.0);
    s.rate.push_back(1.0 + 0.03 * s.temp.back());
  }
  gyro::TemperatureFitOptions opt;
  opt.bin_s = 2.0;
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_FALSE(f->resolved);
  EXPECT_TRUE(std::isnan(f->coeff_dps_per_c));
  EXPECT_TRUE(std::isnan(f->coeff_se_dps_per_c));
  EXPECT_TRUE(std::isnan(f->r2));
  EXPECT_NEAR(f->range_c(), 0.29, 0.02);
  EXPECT_EQ(f->bins, 30u);
  // The same record with a smaller minimum is fitted.
  opt.min_range_c = 0.2;
  f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_TRUE(f->resolved);
  EXPECT_NEAR(f->coeff_dps_per_c, 0.03, 1e-6);
}

TEST(TemperatureFit, AConstantTemperatureIsUnresolvedEvenWithNoMinimum) {
  Synthetic s;
  for (int i = 0; i < 1000; ++i) {
    s.t.push_back(i * 0.01);
    s.temp.push_back(25.0);
    s.rate.push_back(1.0);
  }
  gyro::TemperatureFitOptions opt;
  opt.bin_s = 1.0;
  opt.min_range_c = 0.0;
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_FALSE(f->resolved);
  EXPECT_TRUE(std::isnan(f->coeff_dps_per_c));
}

TEST(TemperatureFit, NanRowsAreSkippedAndThinBinsDropped) {
  Synthetic s = cooling(0.03, 0.0, 60.0);
  // Lost slots: NaN in every column (as the IMU stream writes them), here
  // and there, and 90 % of bin 10 (t 20..22 s) so it falls below half the
  // fullest bin's rows.
  for (std::size_t i = 0; i < s.t.size(); i += 37) s.temp[i] = s.rate[i] = kNaN;
  for (std::size_t i = 4000; i < 4360; ++i) s.temp[i] = s.rate[i] = kNaN;
  // A NaN in the rate alone (another logger's gap) skips the row too.
  s.rate[5] = kNaN;
  gyro::TemperatureFitOptions opt;
  opt.bin_s = 2.0;
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(f->bins, 29u);
  EXPECT_EQ(f->bins_dropped, 1u);
  EXPECT_NEAR(f->coeff_dps_per_c, 0.03, 1e-12);
  EXPECT_NEAR(f->r2, 1.0, 1e-12);
}

TEST(TemperatureFit, BinsHoldTheMeansOfTheirUsableRowsFromTheFirstRowsTime) {
  const std::vector<double> t{10.0, 10.5, 11.0, 11.5, 12.0, 12.5, 13.0};
  const std::vector<double> temp{30.0, 32.0, kNaN, 34.0, 36.0, 38.0, 40.0};
  const std::vector<double> rate{1.0, 3.0, kNaN, 5.0, 7.0, kNaN, 9.0};
  auto b = gyro::bin_by_time(t, temp, rate, 1.0);
  ASSERT_TRUE(b) << b.error().message;
  ASSERT_EQ(b->size(), 4u);
  EXPECT_DOUBLE_EQ((*b)[0].t_start_s, 10.0);
  EXPECT_DOUBLE_EQ((*b)[0].t_mean_s, 10.25);
  EXPECT_DOUBLE_EQ((*b)[0].temp_c, 31.0);
  EXPECT_DOUBLE_EQ((*b)[0].rate_dps, 2.0);
  EXPECT_EQ((*b)[1].rows, 1u);  // 11.0 lost
  EXPECT_DOUBLE_EQ((*b)[1].temp_c, 34.0);
  EXPECT_EQ((*b)[2].rows, 1u);  // 12.5: its rate is NaN
  EXPECT_DOUBLE_EQ((*b)[3].t_start_s, 13.0);
  // The temperature alone: 12.5 counts.
  auto tb = gyro::bin_by_time(t, temp, {}, 1.0);
  ASSERT_TRUE(tb);
  EXPECT_DOUBLE_EQ((*tb)[2].temp_c, 37.0);
  EXPECT_DOUBLE_EQ((*tb)[2].rate_dps, 0.0);
}

TEST(TemperatureFit, TooFewBinsAndBadOptionsAreErrors) {
  const Synthetic s = cooling(0.03, 0.0, 5.0);
  gyro::TemperatureFitOptions opt;  // 10 s bins over 5 s: one bin
  auto f = gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt);
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::too_few_points);
  EXPECT_NE(f.error().message.find("1 usable bin of 10 s"), std::string::npos) << f.error().message;
  EXPECT_NE(f.error().message.find("record longer"), std::string::npos);
  opt.bin_s = 0.0;
  EXPECT_EQ(gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt).error().code,
            gyro::Errc::invalid_argument);
  opt.bin_s = 1.0;
  opt.min_range_c = -1.0;
  EXPECT_EQ(gyro::fit_temperature_coefficient(s.t, s.temp, s.rate, opt).error().code,
            gyro::Errc::invalid_argument);
  const std::vector<double> back{0.0, 2.0, 1.0}, three{30.0, 31.0, 32.0};
  auto backwards = gyro::bin_by_time(back, three, three, 0.5);
  ASSERT_FALSE(backwards);
  EXPECT_NE(backwards.error().message.find("goes backwards"), std::string::npos) << backwards.error().message;
  EXPECT_FALSE(gyro::bin_by_time(back, three, three, 1e-300));  // no bin index fits
  const std::vector<double> shorter(s.t.begin(), s.t.end() - 1);
  EXPECT_EQ(gyro::bin_by_time(shorter, s.temp, s.rate, 1.0).error().code, gyro::Errc::invalid_argument);
}

/// A directory of its own for each test, removed after it.
class TemperatureRecordTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           ("temperature_record_" + std::to_string(::getpid()) + "_" + std::string(info->name()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const auto p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  std::filesystem::path dir_;
};

const std::string kImuHead =
    "# gyro-drift imu stream v1\n# interval_us: 1000\n# channels: gx,gz,temp\n"
    "# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\n# temp_lsb_per_c: 340\n"
    "# temp_offset_c: 36.53\n";

TEST_F(TemperatureRecordTest, AnImuStreamGivesItsTimeTemperatureAndGyroColumns) {
  const std::string p = write("imu.csv", kImuHead +
                                             "seq,t_s,gx_dps,gz_dps,temp_c\n"
                                             "0,0.000000,4.5,1.1,31.5\n1,0.001000,nan,nan,nan\n"
                                             "2,0.002000,4.6,1.2,31.25\n");
  auto r = gyro::read_temperature_record(p);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->axes, (std::vector<std::string>{"gx_dps", "gz_dps"}));
  EXPECT_EQ(r->t_s, (std::vector<double>{0.0, 0.001, 0.002}));
  ASSERT_EQ(r->temp_c.size(), 3u);
  EXPECT_EQ(r->temp_c[0], 31.5);
  EXPECT_TRUE(std::isnan(r->temp_c[1]));
  EXPECT_EQ(r->temp_c[2], 31.25);
  EXPECT_EQ(r->rate_dps[1][2], 1.2);
  EXPECT_EQ(r->lost_rows, 1u);
}

TEST_F(TemperatureRecordTest, NoTempColumnOrNotAnImuStreamSaysWhatToRecord) {
  const std::string p = write("notemp.csv", kImuHead + "seq,t_s,gx_dps,gz_dps\n0,0.0,4.5,1.1\n");
  auto r = gyro::read_temperature_record(p);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::missing_metadata);
  EXPECT_NE(r.error().message.find(p), std::string::npos);
  EXPECT_NE(r.error().message.find("no temp_c column"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("--channels gx,gy,gz,temp"), std::string::npos);
  const std::string rate = write(
      "rate.csv", "# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n0,0,1,131\n");
  r = gyro::read_temperature_record(rate);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument);
  EXPECT_NE(r.error().message.find("a rate stream"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("--channels gx,gy,gz,temp"), std::string::npos);
  EXPECT_EQ(gyro::read_temperature_record((dir_ / "missing.csv").string()).error().code,
            gyro::Errc::io_error);
}

}  // namespace
