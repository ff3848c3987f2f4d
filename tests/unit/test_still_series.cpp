// test_still_series.cpp: a still recording's files made into the series the
// Allan deviation takes (gyro/still_series.h), on small hand-made files: the
// kinds told apart, the NaN separator between files, tau0 and the time
// gaps, another logger's layout, an IMU stream's gyro and temp_c columns,
// the resample flag, and the errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gyro/rate_series.h"
#include "gyro/still_series.h"

namespace {

namespace fs = std::filesystem;
using gyro::StillInput;
using gyro::StillSeriesOptions;

/// A directory of its own for each test, removed after it.
class StillSeriesTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("still_series_" + std::to_string(::getpid()) + "_" + std::string(info->name()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

/// `v` with each NaN as the string "nan", to compare series whole.
std::vector<std::string> text_of(const std::vector<double>& v) {
  std::vector<std::string> out;
  for (const double x : v) out.push_back(std::isnan(x) ? "nan" : std::to_string(x));
  return out;
}

const std::string kRunLogHead = "# gyro-drift log v1\n# samples: 100\n# round: 1\nseq,t_s,yaw_deg\n";
const std::string kRateHead = "# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n";

TEST_F(StillSeriesTest, ARunLogIsTheYawAngleAgainstItsTimes) {
  const std::string log = write("run.csv", kRunLogHead + "0,0.0,0.5\n1,0.1,0.75\n2,0.2,1.0\n3,0.3,1.25\n");
  const std::vector<std::string> files{log};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->kind, StillInput::angle);
  EXPECT_FALSE(s->layout);
  EXPECT_FALSE(s->imu);
  EXPECT_EQ(s->t_s, (std::vector<double>{0.0, 0.1, 0.2, 0.3}));
  ASSERT_EQ(s->values.size(), 1u);
  EXPECT_EQ(s->values[0], (std::vector<double>{0.5, 0.75, 1.0, 1.25}));
  EXPECT_EQ(s->file_boundaries, 0u);
  EXPECT_EQ(s->sampling.timestamps, 4u);
  EXPECT_NEAR(s->sampling.median_step_s, 0.1, 1e-12);
  EXPECT_EQ(s->sampling.segments, 1u);
}

TEST_F(StillSeriesTest, ARateStreamHasTheStatedIntervalAsTau0AndAGapMarked) {
  // 6 decimals: the median step is not 0.005 exactly, the interval is.
  const std::string rate = write("rate.csv", kRateHead +
                                                 "0,0.000000,1,131\n1,0.005000,2,262\n2,0.010000,3,393\n"
                                                 "3,0.030000,4,524\n4,0.035000,5,655\n");
  const std::vector<std::string> files{rate};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->kind, StillInput::rate);
  EXPECT_FALSE(s->layout);
  EXPECT_EQ(s->rate_tau0_s, 0.005);
  EXPECT_TRUE(s->t_s.empty());  // the gaps are in the values
  ASSERT_EQ(s->values.size(), 1u);
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 2, 3, NAN, 4, 5}));
  EXPECT_EQ(s->rate_time_gaps, 1u);
  EXPECT_EQ(s->sampling.outside_window, 1u);
}

TEST_F(StillSeriesTest, AStepInsideTheMeasuredWindowButNotTau0sIsAGap) {
  // The stated 5004 us is within 0.1 % of the 5 ms median, so it is tau0,
  // and its window starts at 3.336 ms: the 3.335 ms step is inside the
  // window the sampling measured around the median (3.333 ms on) but is a
  // gap of the split.
  const std::string rate =
      write("rate5004.csv",
            "# gyro-drift rate stream v1\n# interval_us: 5004\nseq,t_s,rate_dps,raw_lsb\n"
            "0,0.000000,1,0\n1,0.005000,2,0\n2,0.010000,3,0\n3,0.013335,4,0\n"
            "4,0.018335,5,0\n5,0.023335,6,0\n6,0.028335,7,0\n");
  const std::vector<std::string> files{rate};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->rate_tau0_s, 0.005004);
  EXPECT_EQ(s->sampling.outside_window, 0u);
  EXPECT_EQ(s->rate_time_gaps, 1u);
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 2, 3, NAN, 4, 5, 6, 7}));
}

TEST_F(StillSeriesTest, TwoFilesArePooledWithOneSeparatorNotCountedAsTheFilesNaN) {
  const std::string a = write("a.csv", kRateHead + "0,0.000,1,0\n1,0.005,2,0\n2,0.010,3,0\n");
  const std::string b = write("b.csv", kRateHead + "0,0.000,4,0\n1,0.005,nan,nan\n2,0.010,6,0\n");
  const std::vector<std::string> files{a, b};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->file_boundaries, 1u);
  EXPECT_EQ(s->rate_time_gaps, 0u);
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 2, 3, NAN, 4, NAN, 6}));
  EXPECT_EQ(s->sampling.non_finite, 0u);  // the separator is ours, the lost sample is a value
  EXPECT_EQ(s->sampling.timestamps, 6u);
  EXPECT_EQ(s->sampling.segments, 2u);  // the file boundary ends a segment

  // Run logs too: the separator is in the times and in the angle.
  const std::string r1 = write("r1.csv", kRunLogHead + "0,0.0,1\n1,0.1,2\n");
  const std::string r2 = write("r2.csv", kRunLogHead + "0,0.0,3\n1,0.1,4\n");
  const std::vector<std::string> logs{r1, r2};
  auto l = gyro::read_still_series(logs, StillSeriesOptions{});
  ASSERT_TRUE(l) << l.error().message;
  EXPECT_EQ(l->file_boundaries, 1u);
  EXPECT_EQ(text_of(l->t_s), text_of({0.0, 0.1, NAN, 0.0, 0.1}));
  EXPECT_EQ(text_of(l->values[0]), text_of({1, 2, NAN, 3, 4}));
  EXPECT_EQ(l->sampling.non_finite, 0u);
}

TEST_F(StillSeriesTest, AnotherLoggersFileIsReadWithTheLayoutOneSeriesPerColumn) {
  const std::string f = write("phone.csv", "stamp;gx;gy\n1000;131;262\n1010;0;-131\n1020;nan;131\n");
  StillSeriesOptions opt;
  gyro::RecordingLayout layout;
  layout.time_column = "stamp";
  layout.time_unit = gyro::TimeUnit::ms;
  layout.rate_columns = {"gx", "gy"};
  layout.rate_unit = *gyro::parse_rate_unit("lsb:131");
  opt.layout = layout;
  const std::vector<std::string> files{f};
  auto s = gyro::read_still_series(files, opt);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->kind, StillInput::rate);
  ASSERT_TRUE(s->layout);
  EXPECT_EQ(s->layout->rate_columns, layout.rate_columns);
  EXPECT_FALSE(s->imu);
  EXPECT_NEAR(s->rate_tau0_s, 0.010, 1e-12);
  ASSERT_EQ(s->values.size(), 2u);
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 0, NAN}));
  EXPECT_EQ(text_of(s->values[1]), text_of({2, -1, 1}));

  // Without the layout it is neither of our formats: say what to type.
  auto bare = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_FALSE(bare);
  EXPECT_NE(bare.error().message.find("name its columns with --time-column and --rate-column"),
            std::string::npos)
      << bare.error().message;
}

TEST_F(StillSeriesTest, AnImuStreamGivesItsGyroColumnsAndTheDieTemperature) {
  const std::string head =
      "# gyro-drift imu stream v1\n# interval_us: 1000\n# channels: gx,gz,ax,temp\n"
      "# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\n# temp_lsb_per_c: 340\n"
      "# temp_offset_c: 36.53\nseq,t_s,gx_dps,gz_dps,ax_g,temp_c\n";
  const std::string a = write("imu_a.csv", head + "0,0.000,1,4,0.5,30.0\n1,0.001,2,5,0.5,nan\n");
  const std::string b = write("imu_b.csv", head + "0,0.000,3,6,0.5,31.5\n1,0.001,nan,nan,nan,29.5\n");
  const std::vector<std::string> files{a, b};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_TRUE(s->imu);
  EXPECT_EQ(s->kind, StillInput::rate);
  ASSERT_TRUE(s->layout);
  EXPECT_EQ(s->layout->rate_columns, (std::vector<std::string>{"gx_dps", "gz_dps"}));
  EXPECT_EQ(s->accel_columns, "ax_g");
  EXPECT_EQ(s->rate_tau0_s, 0.001);
  ASSERT_EQ(s->values.size(), 2u);
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 2, NAN, 3, NAN}));
  EXPECT_EQ(text_of(s->values[1]), text_of({4, 5, NAN, 6, NAN}));
  ASSERT_TRUE(s->temperature);
  const gyro::TemperatureSummary& t = *s->temperature;
  EXPECT_EQ(t.column, "temp_c");
  EXPECT_EQ(t.readings, 3u);
  EXPECT_EQ(t.lost, 1u);
  EXPECT_EQ(t.first_c, 30.0);
  EXPECT_EQ(t.last_c, 29.5);
  EXPECT_EQ(t.min_c, 29.5);
  EXPECT_EQ(t.max_c, 31.5);
  EXPECT_DOUBLE_EQ(t.mean_c(), 91.0 / 3.0);

  // A rate unit given for the gyro columns is not the temperature's: it
  // stays in deg C, read with them.
  StillSeriesOptions rad;
  rad.layout.emplace();
  rad.layout->rate_columns = {"gz_dps"};
  rad.layout->rate_unit = *gyro::parse_rate_unit("rad/s");
  auto r = gyro::read_still_series(files, rad);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_DOUBLE_EQ(r->values[0][0], 4 * 180.0 / M_PI);
  ASSERT_TRUE(r->temperature);
  EXPECT_EQ(r->temperature->readings, 3u);
  EXPECT_EQ(r->temperature->max_c, 31.5);

  // Without a gyro column there is nothing to analyse: say so.
  const std::string accel = write("imu_accel.csv",
                                  "# gyro-drift imu stream v1\n# interval_us: 1000\n# channels: ax\n"
                                  "# sensitivity_lsb_per_g: 16384\nseq,t_s,ax_g\n0,0.000,0.5\n1,0.001,0.5\n");
  const std::vector<std::string> only_accel{accel};
  auto none = gyro::read_still_series(only_accel, StillSeriesOptions{});
  ASSERT_FALSE(none);
  EXPECT_NE(none.error().message.find("an IMU stream without a gyro column (its columns: seq, t_s, ax_g)"),
            std::string::npos)
      << none.error().message;
}

// imu_accel: the accelerometer columns too, after the gyro's, in g.
TEST_F(StillSeriesTest, AnImuStreamGivesItsAccelColumnsWhenAsked) {
  const std::string head =
      "# gyro-drift imu stream v1\n# interval_us: 1000\n# channels: gz,ax,az\n"
      "# sensitivity_lsb_per_dps: 131\n# sensitivity_lsb_per_g: 16384\nseq,t_s,gz_dps,ax_g,az_g\n";
  const std::string a =
      write("imu_acc.csv", head + "0,0.000,4,0.25,1.0\n1,0.001,5,nan,0.75\n2,0.002,6,0.5,1.25\n");
  const std::vector<std::string> files{a};
  StillSeriesOptions opt;
  opt.imu_accel = true;
  auto s = gyro::read_still_series(files, opt);
  ASSERT_TRUE(s) << s.error().message;
  ASSERT_TRUE(s->layout);
  EXPECT_EQ(s->layout->rate_columns, (std::vector<std::string>{"gz_dps", "ax_g", "az_g"}));
  EXPECT_EQ(s->accel_columns, "ax_g, az_g");
  ASSERT_EQ(s->values.size(), 3u);
  EXPECT_EQ(text_of(s->values[0]), text_of({4, 5, 6}));
  EXPECT_EQ(text_of(s->values[1]), text_of({0.25, NAN, 0.5}));
  EXPECT_EQ(text_of(s->values[2]), text_of({1.0, 0.75, 1.25}));
  // Not asked: the gyro columns alone, as before.
  auto g = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(g);
  EXPECT_EQ(g->layout->rate_columns, (std::vector<std::string>{"gz_dps"}));
  EXPECT_EQ(g->values.size(), 1u);
}

TEST_F(StillSeriesTest, FilesOfDifferentKindsAreRefusedNamingBoth) {
  const std::string log = write("run.csv", kRunLogHead + "0,0.0,1\n1,0.1,2\n");
  const std::string rate = write("rate.csv", kRateHead + "0,0.000,1,0\n1,0.005,2,0\n");
  const std::vector<std::string> files{log, rate};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(s.error().message,
            rate + " is a rate stream but " + log + " is a run log: give files of one kind");
}

TEST_F(StillSeriesTest, KeepRateTimesKeepsTheTimesAlignedAndMarksNoGap) {
  const std::string a = write("a.csv", kRateHead + "0,0.000,1,0\n1,0.005,2,0\n2,0.030,3,0\n");
  const std::string b = write("b.csv", kRateHead + "0,0.000,4,0\n1,0.005,5,0\n");
  const std::vector<std::string> files{a, b};
  StillSeriesOptions opt;
  opt.keep_rate_times = true;
  auto s = gyro::read_still_series(files, opt);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(text_of(s->t_s), text_of({0.0, 0.005, 0.030, NAN, 0.0, 0.005}));
  EXPECT_EQ(text_of(s->values[0]), text_of({1, 2, 3, NAN, 4, 5}));  // the gap is left to the bins
  EXPECT_EQ(s->rate_time_gaps, 0u);
  EXPECT_EQ(s->file_boundaries, 1u);
  EXPECT_EQ(s->rate_tau0_s, 0.005);

  // The same files without the flag: the 25 ms step is a gap, no times kept.
  auto split = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(split) << split.error().message;
  EXPECT_TRUE(split->t_s.empty());
  EXPECT_EQ(text_of(split->values[0]), text_of({1, 2, NAN, 3, NAN, 4, 5}));
  EXPECT_EQ(split->rate_time_gaps, 1u);
}

TEST_F(StillSeriesTest, TheGapFactorAndTheWidestSoundWindowAreBothMeasured) {
  // Steps of 5 ms and one of 9 ms: inside a gap factor of 2, outside 1.5.
  const std::string rate = write("rate.csv", kRateHead +
                                                 "0,0.000,1,0\n1,0.005,2,0\n2,0.010,3,0\n"
                                                 "3,0.019,4,0\n4,0.024,5,0\n");
  const std::vector<std::string> files{rate};
  StillSeriesOptions opt;
  opt.gap_factor = 2.0;
  auto s = gyro::read_still_series(files, opt);
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->sampling.gap_factor, 2.0);
  EXPECT_EQ(s->sampling.outside_window, 0u);
  EXPECT_EQ(s->sampling_at_bound.gap_factor, gyro::kTauStepBound);
  EXPECT_EQ(s->sampling_at_bound.outside_window, 1u);
  EXPECT_EQ(s->rate_time_gaps, 0u);
}

TEST_F(StillSeriesTest, TooFewTimestampsNoFileAndAMissingFileAreErrors) {
  const std::string one = write("one.csv", kRateHead + "0,0.000,1,0\n");
  const std::vector<std::string> files{one};
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_FALSE(s);
  EXPECT_EQ(s.error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(s.error().message, one + ": not enough data: need at least 2 increasing timestamps");

  auto none = gyro::read_still_series({}, StillSeriesOptions{});
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, gyro::Errc::invalid_argument);

  const std::vector<std::string> missing{(dir_ / "absent.csv").string()};
  auto absent = gyro::read_still_series(missing, StillSeriesOptions{});
  ASSERT_FALSE(absent);
  EXPECT_NE(absent.error().message.find("absent.csv"), std::string::npos) << absent.error().message;
}

TEST_F(StillSeriesTest, LongRateStreamsArePooledAsEachFileSplitOnItsOwn) {
  // Several batches a file, later files with rows half as long as the
  // first file's (the arrays are sized from the first file's bytes per row,
  // so they must grow), gaps and lost slots: the series read while reading
  // is each file split on its own (append_split_at_gaps) with a NaN between.
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> pick(0, 999);
  std::vector<std::string> files;
  std::vector<gyro::RateRecording> recordings;
  std::vector<double> want;
  std::size_t want_gaps = 0;
  for (int f = 0; f < 3; ++f) {
    std::string text = kRateHead;
    std::vector<double> t, r;
    std::int64_t us = 0;
    for (int k = 0; k < 9000 + 3000 * f; ++k) {
      const int c = pick(rng);
      us += c == 0 ? 40000 : 5000;
      const bool lost = c == 1;
      char time[32], row[160];
      std::snprintf(time, sizeof time, "%lld.%06lld", static_cast<long long>(us / 1000000),
                    static_cast<long long>(us % 1000000));
      std::snprintf(row, sizeof row, "%d,%s,%s,%d%s\n", k, time,
                    lost ? "nan" : (f == 2 ? "1234.567891" : "0.500000"), k,
                    f == 0 ? "0000000000000000000000000000000000000000" : "");
      text += row;
      t.push_back(std::strtod(time, nullptr));  // what the reader gives (LogTest checks it against strtod)
      r.push_back(lost ? NAN : (f == 2 ? 1234.567891 : 0.5));
    }
    if (f > 0) want.push_back(NAN);
    recordings.push_back({t, r, 5000.0});
    want_gaps += gyro::append_split_at_gaps(t, r, 0.005, 1.5, want);
    files.push_back(write("long" + std::to_string(f) + ".csv", text));
  }
  auto s = gyro::read_still_series(files, StillSeriesOptions{});
  ASSERT_TRUE(s) << s.error().message;
  EXPECT_EQ(s->rate_tau0_s, 0.005);
  EXPECT_EQ(s->file_boundaries, 2u);
  ASSERT_GT(want_gaps, 10u);
  EXPECT_EQ(s->rate_time_gaps, want_gaps);
  EXPECT_TRUE(s->t_s.empty());
  EXPECT_EQ(text_of(s->values[0]), text_of(want));

  // The same rows already in memory pool to the same series, steps and tau0.
  auto m = gyro::pool_rate_recordings(recordings, StillSeriesOptions{}, "rows");
  ASSERT_TRUE(m) << m.error().message;
  EXPECT_EQ(m->kind, StillInput::rate);
  EXPECT_EQ(m->rate_tau0_s, s->rate_tau0_s);
  EXPECT_EQ(m->file_boundaries, s->file_boundaries);
  EXPECT_EQ(m->rate_time_gaps, s->rate_time_gaps);
  EXPECT_EQ(text_of(m->values[0]), text_of(s->values[0]));
  EXPECT_EQ(m->sampling.median_step_s, s->sampling.median_step_s);
  EXPECT_EQ(m->sampling.non_finite, s->sampling.non_finite);
  EXPECT_EQ(m->sampling.segments, s->sampling.segments);
  EXPECT_EQ(m->sampling.p99_step_s, s->sampling.p99_step_s);
}

TEST(StillSeriesInMemory, KeepsTheTimesWhenAskedAndRefusesWhatItCannotPool) {
  const std::vector<gyro::RateRecording> two{{{0.0, 0.01, 0.02}, {1.0, 2.0, 3.0}, std::nullopt},
                                             {{5.0, 5.01}, {4.0, NAN}, std::nullopt}};
  StillSeriesOptions keep;
  keep.keep_rate_times = true;
  auto k = gyro::pool_rate_recordings(two, keep, "two");
  ASSERT_TRUE(k) << k.error().message;
  EXPECT_EQ(text_of(k->t_s), text_of({0.0, 0.01, 0.02, NAN, 5.0, 5.01}));
  EXPECT_EQ(text_of(k->values[0]), text_of({1.0, 2.0, 3.0, NAN, 4.0, NAN}));
  EXPECT_EQ(k->sampling.non_finite, 0u);  // the separator is ours
  EXPECT_NEAR(k->rate_tau0_s, 0.01, 1e-15);

  auto none = gyro::pool_rate_recordings({}, StillSeriesOptions{}, "nothing");
  ASSERT_FALSE(none);
  EXPECT_EQ(none.error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(none.error().message, "nothing: no recording");
  const std::vector<gyro::RateRecording> uneven{{{0.0, 0.01}, {1.0}, std::nullopt}};
  auto u = gyro::pool_rate_recordings(uneven, StillSeriesOptions{}, "uneven.csv");
  ASSERT_FALSE(u);
  EXPECT_NE(u.error().message.find("uneven.csv: recording 1 has 2 timestamps but 1 rates"), std::string::npos)
      << u.error().message;
  const std::vector<gyro::RateRecording> one_row{{{0.0}, {1.0}, std::nullopt}};
  auto o = gyro::pool_rate_recordings(one_row, StillSeriesOptions{}, "short.csv");
  ASSERT_FALSE(o);
  EXPECT_EQ(o.error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(o.error().message, "short.csv: not enough data: need at least 2 increasing timestamps");
}

}  // namespace
