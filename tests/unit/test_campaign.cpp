// campaign: runs -> conditions sorted by N, runs by round, aggregated; the
// reduction between the smallest and largest N; duplicates and bad runs.
#include <fmt/core.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/campaign.h"

namespace {

using gyro::Errc;
using gyro::RunFit;

RunFit run(int samples, int round, double intercept, double slope, double r2, std::string source = {}) {
  RunFit r;
  r.samples = samples;
  r.round = round;
  r.intercept_deg = intercept;
  r.slope_dps = slope;
  r.r2 = r2;
  r.source = source.empty() ? fmt::format("n{}_r{}.csv", samples, round) : source;
  return r;
}

/// The paper's 25 runs, in file order.
std::vector<RunFit> paper_runs() {
  std::ifstream in(GYRO_FIXTURES_DIR "/paper/regression_rounds.csv");
  EXPECT_TRUE(in.good());
  std::vector<RunFit> runs;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[5];
    for (auto& x : f) std::getline(ss, x, ',');
    runs.push_back(run(std::stoi(f[0]), std::stoi(f[1]), std::stod(f[2]), std::stod(f[3]), std::stod(f[4])));
  }
  return runs;
}

TEST(Campaign, GroupsBySamplesAndSortsByRound) {
  // setup: shuffled input, source names that sort differently than rounds
  std::vector<RunFit> runs{run(100, 2, 0.0, 0.2, 0.9, "z.csv"), run(10, 3, 0.0, 3.0, 0.9, "a.csv"),
                        run(100, 1, 0.0, 0.1, 0.9, "y.csv"), run(10, 1, 0.0, 1.0, 0.9, "c.csv"),
                        run(10, 2, 0.0, 2.0, 0.9, "b.csv")};
  // act
  const auto c = gyro::build_campaign(runs);
  // check
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->conditions.size(), 2u);
  EXPECT_EQ(c->conditions[0].samples, 10);
  EXPECT_EQ(c->conditions[1].samples, 100);
  ASSERT_EQ(c->conditions[0].runs.size(), 3u);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(c->conditions[0].runs[static_cast<std::size_t>(i)].round, i + 1);
  EXPECT_EQ(c->conditions[0].runs[0].source, "c.csv");
  EXPECT_EQ(c->conditions[1].runs[0].source, "y.csv");
  EXPECT_DOUBLE_EQ(c->conditions[0].average.slope_dps, 2.0);
  ASSERT_TRUE(c->conditions[0].standard_error.has_value());
  EXPECT_DOUBLE_EQ(c->conditions[0].standard_error->slope_dps, 1.0 / std::sqrt(3.0));  // sd 1, n 3
  EXPECT_EQ(c->conditions[0].max_slope_dps, 3.0);
  EXPECT_EQ(c->conditions[1].max_slope_dps, 0.2);
  ASSERT_TRUE(c->reduction.has_value());
  EXPECT_EQ(c->reduction->from_samples, 10);
  EXPECT_EQ(c->reduction->to_samples, 100);
  EXPECT_DOUBLE_EQ(c->reduction->average_slope_percent, (2.0 - 0.15) / 2.0 * 100.0);
  EXPECT_DOUBLE_EQ(c->reduction->max_slope_percent, (3.0 - 0.2) / 3.0 * 100.0);
}

TEST(Campaign, PaperRoundsGiveThePaperReductions) {
  // setup
  auto runs = paper_runs();
  ASSERT_EQ(runs.size(), 25u);
  // act
  const auto c = gyro::build_campaign(std::move(runs));
  // check: 83.22 % from the unrounded averages (the paper prints 83.33 %
  // from its rounded ones) and 90.73 % for the maximum slope
  ASSERT_TRUE(c.ok()) << c.error().message;
  ASSERT_EQ(c->conditions.size(), 5u);
  ASSERT_TRUE(c->reduction.has_value());
  EXPECT_EQ(c->reduction->from_samples, 10);
  EXPECT_EQ(c->reduction->to_samples, 1000);
  EXPECT_NEAR(c->reduction->average_slope_percent, 83.22, 0.005);
  EXPECT_NEAR(c->reduction->max_slope_percent, 90.73, 0.005);
  EXPECT_NEAR(c->conditions[0].average.slope_dps, 0.0198, 1e-4);
  EXPECT_NEAR(c->conditions[0].standard_error->slope_dps, 0.0140, 1e-4);
  EXPECT_NEAR(c->conditions[4].average.slope_dps, 0.0033, 1e-4);
  EXPECT_NEAR(c->conditions[4].standard_error->slope_dps, 0.0010, 1e-4);
}

TEST(Campaign, OneRunConditionHasNoStandardError) {
  const auto c = gyro::build_campaign({run(10, 1, 0.1, 0.02, 0.99), run(10, 2, 0.2, 0.04, 0.97),
                                       run(1000, 1, 0.01, 0.003, 0.95)});
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_TRUE(c->conditions[0].standard_error.has_value());
  EXPECT_FALSE(c->conditions[1].standard_error.has_value());
  EXPECT_EQ(c->conditions[1].average.slope_dps, 0.003);
  EXPECT_EQ(c->conditions[1].max_slope_dps, 0.003);
}

TEST(Campaign, OneConditionHasNoReduction) {
  const auto c = gyro::build_campaign({run(50, 1, 0.1, 0.02, 0.99), run(50, 2, 0.2, 0.04, 0.97)});
  ASSERT_TRUE(c.ok());
  EXPECT_EQ(c->conditions.size(), 1u);
  EXPECT_FALSE(c->reduction.has_value());
}

TEST(Campaign, DuplicateRunNamesBothSources) {
  // setup
  std::vector<RunFit> runs{run(10, 1, 0, 0.1, 0.9, "logs/first.csv"), run(10, 2, 0, 0.1, 0.9),
                        run(10, 1, 0, 0.2, 0.9, "other/second.csv")};
  // act
  const auto c = gyro::build_campaign(std::move(runs));
  // check
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(c.error().code, Errc::duplicate_run);
  EXPECT_NE(c.error().message.find("logs/first.csv"), std::string::npos) << c.error().message;
  EXPECT_NE(c.error().message.find("other/second.csv"), std::string::npos) << c.error().message;
}

TEST(Campaign, BadRunsAreErrors) {
  // setup / act
  const auto none = gyro::build_campaign({});
  const auto zero_round = gyro::build_campaign({run(10, 0, 0, 0.1, 0.9, "bad.csv")});
  const auto nan_slope = gyro::build_campaign({run(10, 1, 0, std::nan(""), 0.9, "nan.csv")});
  const auto zero_from = gyro::build_campaign({run(10, 1, 0, 0.0, 0.9), run(100, 1, 0, 0.1, 0.9)});
  // check
  ASSERT_FALSE(none.ok());
  EXPECT_EQ(none.error().code, Errc::too_few_points);
  ASSERT_FALSE(zero_round.ok());
  EXPECT_EQ(zero_round.error().code, Errc::invalid_argument);
  EXPECT_NE(zero_round.error().message.find("bad.csv"), std::string::npos);
  ASSERT_FALSE(nan_slope.ok());
  EXPECT_NE(nan_slope.error().message.find("nan.csv"), std::string::npos);
  ASSERT_FALSE(zero_from.ok());
  EXPECT_EQ(zero_from.error().code, Errc::invalid_argument);
}

TEST(Campaign, RunFromFitKeepsCoefficientsAndPoints) {
  const gyro::LinearFit f{0.5, 0.25, 0.75, 4000};
  const RunFit r = RunFit::from_fit(100, 3, f, "x.csv");
  EXPECT_EQ(r.samples, 100);
  EXPECT_EQ(r.round, 3);
  EXPECT_EQ(r.intercept_deg, 0.5);
  EXPECT_EQ(r.slope_dps, 0.25);
  EXPECT_EQ(r.r2, 0.75);
  ASSERT_TRUE(r.points.has_value());
  EXPECT_EQ(*r.points, 4000u);
  EXPECT_EQ(r.source, "x.csv");
}

}  // namespace
