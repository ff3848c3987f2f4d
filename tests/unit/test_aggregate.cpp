// aggregate: mean, sample sd, standard error, min, max and the reduction,
// against hand-computed values and against the paper's Tables 3-7
// (tests/fixtures/paper/: per-round coefficients and the printed Average and
// Standard error rows, rounded to 4 decimals).
#include "gyro/aggregate.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "reference_csv.h"

namespace {

using gyro::Errc;

using gyro::testdata::read_csv_rows;

TEST(Aggregate, HandComputedSummary) {
  // setup: {1, 2, 3, 4}: mean 2.5, sum of squares 5, sd sqrt(5/3), se sd/2
  const std::vector<double> v{3.0, 1.0, 4.0, 2.0};
  // act
  const auto s = gyro::summarize(v);
  // check
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_EQ(s->count, 4u);
  EXPECT_DOUBLE_EQ(s->mean, 2.5);
  ASSERT_TRUE(s->sample_sd.has_value());
  EXPECT_DOUBLE_EQ(*s->sample_sd, std::sqrt(5.0 / 3.0));
  ASSERT_TRUE(s->standard_error.has_value());
  EXPECT_DOUBLE_EQ(*s->standard_error, std::sqrt(5.0 / 3.0) / 2.0);
  EXPECT_EQ(s->min, 1.0);
  EXPECT_EQ(s->max, 4.0);
  EXPECT_DOUBLE_EQ(*gyro::mean(v), 2.5);
  EXPECT_DOUBLE_EQ(*gyro::sample_sd(v), std::sqrt(5.0 / 3.0));
  EXPECT_DOUBLE_EQ(*gyro::standard_error(v), std::sqrt(5.0 / 3.0) / 2.0);
  EXPECT_EQ(*gyro::min_value(v), 1.0);
  EXPECT_EQ(*gyro::max_value(v), 4.0);
}

TEST(Aggregate, LargeCommonOffsetKeepsTheSpread) {
  // setup: 1e9 + {1, 2, 3}: sd 1 exactly
  const std::vector<double> v{1e9 + 1, 1e9 + 2, 1e9 + 3};
  // act
  const auto sd = gyro::sample_sd(v);
  // check
  ASSERT_TRUE(sd.ok());
  EXPECT_NEAR(*sd, 1.0, 1e-12);
}

TEST(Aggregate, OneValueHasNoStandardError) {
  const std::vector<double> v{0.0033};
  const auto s = gyro::summarize(v);
  ASSERT_TRUE(s.ok());
  EXPECT_EQ(s->mean, 0.0033);
  EXPECT_FALSE(s->sample_sd.has_value());
  EXPECT_FALSE(s->standard_error.has_value());
  const auto se = gyro::standard_error(v);
  ASSERT_FALSE(se.ok());
  EXPECT_EQ(se.error().code, Errc::too_few_points);
  EXPECT_NE(se.error().message.find("at least 2"), std::string::npos) << se.error().message;
}

TEST(Aggregate, EmptyAndNonFiniteInputAreErrors) {
  // setup
  const std::vector<double> none;
  const std::vector<double> bad{1.0, std::numeric_limits<double>::quiet_NaN()};
  // act / check
  for (const auto& r : {gyro::mean(none), gyro::min_value(none), gyro::max_value(none), gyro::sample_sd(none)}) {
    ASSERT_FALSE(r.ok());
    EXPECT_EQ(r.error().code, Errc::too_few_points);
  }
  EXPECT_FALSE(gyro::summarize(none).ok());
  const auto m = gyro::mean(bad);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.error().code, Errc::invalid_argument);
  EXPECT_NE(m.error().message.find("value 2 of 2"), std::string::npos) << m.error().message;
}

TEST(Aggregate, ReductionPercent) {
  // setup / act
  const auto half = gyro::reduction_percent(0.02, 0.01);
  const auto paper_rounded = gyro::reduction_percent(0.0198, 0.0033);
  const auto growth = gyro::reduction_percent(1.0, 1.5);
  const auto from_zero = gyro::reduction_percent(0.0, 1.0);
  const auto nan = gyro::reduction_percent(1.0, std::numeric_limits<double>::quiet_NaN());
  // check
  EXPECT_DOUBLE_EQ(*half, 50.0);
  EXPECT_NEAR(*paper_rounded, 83.3333333333, 1e-9);  // the paper's printed 83.33 %
  EXPECT_DOUBLE_EQ(*growth, -50.0);
  ASSERT_FALSE(from_zero.ok());
  EXPECT_EQ(from_zero.error().code, Errc::invalid_argument);
  ASSERT_FALSE(nan.ok());
  EXPECT_EQ(nan.error().code, Errc::invalid_argument);
}

TEST(Aggregate, ReproducesThePaperTables) {
  // setup: per-round coefficients grouped by N, and the printed summaries
  std::map<int, std::vector<std::vector<double>>> rounds;  // N -> [intercept, slope, r2] columns
  for (const auto& row : read_csv_rows(GYRO_FIXTURES_DIR "/paper/regression_rounds.csv")) {
    ASSERT_EQ(row.size(), 5u);
    auto& cols = rounds[std::stoi(row[0])];
    cols.resize(3);
    for (std::size_t c = 0; c < 3; ++c) cols[c].push_back(std::stod(row[2 + c]));
  }
  const auto summary = read_csv_rows(GYRO_FIXTURES_DIR "/paper/regression_summary.csv");
  ASSERT_EQ(summary.size(), 10u);
  ASSERT_EQ(rounds.size(), 5u);
  // act / check: every Average and Standard error cell within 0.0001
  for (const auto& row : summary) {
    const int n = std::stoi(row[0]);
    for (std::size_t c = 0; c < 3; ++c) {
      const auto& values = rounds.at(n)[c];
      ASSERT_EQ(values.size(), 5u);
      const double printed = std::stod(row[2 + c]);
      const auto got = row[1] == "average" ? gyro::mean(values) : gyro::standard_error(values);
      ASSERT_TRUE(got.ok());
      EXPECT_NEAR(*got, printed, 1e-4) << "N=" << n << " " << row[1] << " column " << c;
    }
  }
  // the maximum slopes of the headline: 0.0755 at N=10, 0.0070 at N=1000
  EXPECT_EQ(*gyro::max_value(rounds.at(10)[1]), 0.0755);
  EXPECT_EQ(*gyro::max_value(rounds.at(1000)[1]), 0.0070);
}

}  // namespace
