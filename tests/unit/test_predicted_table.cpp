// test_predicted_table.cpp: the rows of gyro-report predict (gyro/predicted_table.h):
// the paper's columns for exactly its N at 5 ms, the mean band as mean +-
// sd / sqrt(rounds), the Monte Carlo columns as the functions of
// gyro/prediction.h give them on the same seed, the runs, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <optional>
#include <vector>

#include "gyro/predicted_table.h"

namespace {

using gyro::MeanBandFrom;
using gyro::PredictionOptions;

/// A short protocol (400 readings) so that the Monte Carlo takes little time, also under ASan.
PredictionOptions short_options(std::optional<int> mc_runs) {
  PredictionOptions o;
  o.protocol.readings = 400;
  o.mc_runs = mc_runs;
  return o;
}

TEST(PredictedTable, PaperColumnsAppearForExactlyThePapersN) {
  const auto paper = gyro::paper_slopes();
  ASSERT_EQ(paper.size(), 5u);
  EXPECT_EQ(paper[0].samples, 10);
  EXPECT_EQ(paper[0].average_dps, 0.0198);
  EXPECT_EQ(paper[0].max_dps, 0.0755);
  EXPECT_EQ(paper[4].samples, 1000);
  EXPECT_EQ(paper[4].average_dps, 0.0033);

  const std::vector<int> ns{1, 10, 11, 50, 100, 499, 500, 1000, 2000};
  auto t = gyro::predict_table(gyro::datasheet_noise_terms(), ns, short_options(0));
  ASSERT_TRUE(t) << t.error().message;
  ASSERT_EQ(t->rows.size(), ns.size());
  for (std::size_t i = 0; i < ns.size(); ++i) {
    const gyro::PredictedSlopes& r = t->rows[i];
    EXPECT_EQ(r.samples, ns[i]);
    const gyro::PaperSlopes* want = nullptr;
    for (const gyro::PaperSlopes& p : paper) {
      if (p.samples == ns[i]) want = &p;
    }
    ASSERT_EQ(r.paper_average_dps.has_value(), want != nullptr) << "N=" << ns[i];
    ASSERT_EQ(r.paper_max_dps.has_value(), want != nullptr) << "N=" << ns[i];
    if (want) {
      EXPECT_EQ(*r.paper_average_dps, want->average_dps);
      EXPECT_EQ(*r.paper_max_dps, want->max_dps);
    }
  }

  // Only at the paper's 5 ms: another interval has no measurement to show.
  PredictionOptions at_10ms = short_options(0);
  at_10ms.protocol.sample_interval_s = 0.010;
  auto other = gyro::predict_table(gyro::datasheet_noise_terms(), {10, 100}, at_10ms);
  ASSERT_TRUE(other) << other.error().message;
  for (const auto& r : other->rows) {
    EXPECT_FALSE(r.paper_average_dps);
    EXPECT_FALSE(r.paper_max_dps);
  }
  EXPECT_TRUE(gyro::paper_slopes_for(500, 0.005));
  EXPECT_FALSE(gyro::paper_slopes_for(500, 0.0051));
  EXPECT_FALSE(gyro::paper_slopes_for(0, 0.005));
}

TEST(PredictedTable, ClosedFormColumnsAreTheClosedForms) {
  const gyro::NoiseTerms terms = gyro::datasheet_noise_terms();
  PredictionOptions o = short_options(0);
  auto r = gyro::predict_slopes(terms, 50, o);
  ASSERT_TRUE(r) << r.error().message;
  gyro::DriftProtocol p = o.protocol;
  p.samples = 50;
  auto cf = gyro::predict_slope_closed_form(terms, p, true);
  ASSERT_TRUE(cf) << cf.error().message;
  EXPECT_EQ(r->closed_form_mean_dps, cf->mean_dps);
  ASSERT_TRUE(r->closed_form_sd_dps && cf->sd_dps);
  EXPECT_EQ(*r->closed_form_sd_dps, *cf->sd_dps);
  EXPECT_EQ(r->bias_error_sd_dps, cf->bias_error_sd_dps);
  EXPECT_FALSE(r->approximate);
  // No Monte Carlo asked: none of its columns.
  EXPECT_FALSE(r->mc_mean_dps || r->mc_expected_max_dps || r->max_band_low_dps || r->max_band_high_dps ||
               r->max_band_low_se_dps || r->max_band_high_se_dps);
}

TEST(PredictedTable, MeanBandIsTheMeanPlusMinusSdOverSqrtRounds) {
  const gyro::NoiseTerms terms = gyro::datasheet_noise_terms();
  for (int rounds : {1, 3, 5, 20}) {
    PredictionOptions o = short_options(0);
    o.protocol.rounds = rounds;
    auto r = gyro::predict_slopes(terms, 100, o);
    ASSERT_TRUE(r) << r.error().message;
    ASSERT_TRUE(r->closed_form_sd_dps && r->mean_band_low_dps && r->mean_band_high_dps);
    const double se = *r->closed_form_sd_dps / std::sqrt(static_cast<double>(rounds));
    EXPECT_EQ(r->mean_band_from, MeanBandFrom::closed_form);
    EXPECT_DOUBLE_EQ(*r->mean_band_low_dps, r->closed_form_mean_dps - se) << rounds;
    EXPECT_DOUBLE_EQ(*r->mean_band_high_dps, r->closed_form_mean_dps + se) << rounds;
  }

  // Without the closed form's sd the Monte Carlo's sd (n - 1) is used, around the closed-form mean.
  PredictionOptions o = short_options(300);
  o.protocol.rounds = 4;
  o.closed_form_sd = false;
  o.seed = 11;
  auto r = gyro::predict_slopes(terms, 100, o);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_FALSE(r->closed_form_sd_dps);
  EXPECT_EQ(r->mean_band_from, MeanBandFrom::monte_carlo);
  gyro::DriftProtocol p = o.protocol;
  p.samples = 100;
  auto draws = gyro::sample_slopes(terms, p, 300, 11);
  ASSERT_TRUE(draws) << draws.error().message;
  const double mean = std::accumulate(draws->begin(), draws->end(), 0.0) / 300.0;
  double ss = 0;
  for (double v : *draws) ss += (v - mean) * (v - mean);
  const double se = std::sqrt(ss / 299.0) / 2.0;  // sqrt(4 rounds)
  ASSERT_TRUE(r->mean_band_low_dps && r->mean_band_high_dps);
  EXPECT_NEAR(*r->mean_band_low_dps, r->closed_form_mean_dps - se, 1e-15);
  EXPECT_NEAR(*r->mean_band_high_dps, r->closed_form_mean_dps + se, 1e-15);

  // Neither: no band, and it says so.
  o.mc_runs = 0;
  auto none = gyro::predict_slopes(terms, 100, o);
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_EQ(none->mean_band_from, MeanBandFrom::none);
  EXPECT_FALSE(none->mean_band_low_dps || none->mean_band_high_dps);
  EXPECT_EQ(gyro::mean_band_from_name(MeanBandFrom::closed_form), "closed_form");
  EXPECT_EQ(gyro::mean_band_from_name(MeanBandFrom::monte_carlo), "monte_carlo");
  EXPECT_EQ(gyro::mean_band_from_name(MeanBandFrom::none), "");
}

TEST(PredictedTable, MonteCarloColumnsAreReproducibleBySeed) {
  gyro::NoiseTerms terms = gyro::datasheet_noise_terms();
  terms.rate_random_walk_dps_rts = 1e-3;
  PredictionOptions o = short_options(200);
  o.seed = 42;
  auto a = gyro::predict_table(terms, {10, 100}, o);
  auto b = gyro::predict_table(terms, {10, 100}, o);
  ASSERT_TRUE(a && b);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto &x = a->rows[i], &y = b->rows[i];
    ASSERT_TRUE(x.mc_mean_dps && x.mc_expected_max_dps && x.max_band_low_dps && x.max_band_high_dps &&
                x.max_band_low_se_dps && x.max_band_high_se_dps);
    EXPECT_EQ(x.mc_mean_dps, y.mc_mean_dps);
    EXPECT_EQ(x.mc_expected_max_dps, y.mc_expected_max_dps);
    EXPECT_EQ(x.max_band_low_dps, y.max_band_low_dps);
    EXPECT_EQ(x.max_band_high_dps, y.max_band_high_dps);
    EXPECT_EQ(x.max_band_low_se_dps, y.max_band_low_se_dps);
    EXPECT_EQ(x.max_band_high_se_dps, y.max_band_high_se_dps);
  }

  // The columns are those of the seeded draws (run r from seed + r).
  gyro::DriftProtocol p = o.protocol;
  p.samples = 10;
  auto draws = gyro::sample_slopes(terms, p, 200, 42);
  ASSERT_TRUE(draws) << draws.error().message;
  const auto& row = a->rows[0];
  EXPECT_NEAR(*row.mc_mean_dps, std::accumulate(draws->begin(), draws->end(), 0.0) / 200.0, 1e-15);
  auto emax = gyro::expected_max_of_rounds(*draws, p.rounds);
  auto band =
      gyro::max_of_rounds_band(*draws, p.rounds, gyro::kMaxBandLowProbability, gyro::kMaxBandHighProbability);
  ASSERT_TRUE(emax && band);
  EXPECT_EQ(*row.mc_expected_max_dps, *emax);
  EXPECT_EQ(*row.max_band_low_dps, band->low_dps);
  EXPECT_EQ(*row.max_band_high_dps, band->high_dps);
  EXPECT_EQ(*row.max_band_low_se_dps, band->low_se_dps);
  EXPECT_EQ(*row.max_band_high_se_dps, band->high_se_dps);
  EXPECT_LT(*row.max_band_low_dps, *row.mc_expected_max_dps);
  EXPECT_LT(*row.mc_expected_max_dps, *row.max_band_high_dps);

  // Another seed, other draws.
  o.seed = 43;
  auto c = gyro::predict_table(terms, {10}, o);
  ASSERT_TRUE(c) << c.error().message;
  EXPECT_NE(c->rows[0].mc_mean_dps, row.mc_mean_dps);
  EXPECT_EQ(c->rows[0].closed_form_mean_dps, row.closed_form_mean_dps);  // the closed form has no seed
}

TEST(PredictedTable, RunsAreTheBandsOrTheOptions) {
  EXPECT_EQ(gyro::prediction_runs(std::nullopt, 5), 1079);
  EXPECT_EQ(gyro::prediction_runs(std::nullopt, 20), 4279);
  EXPECT_EQ(gyro::prediction_runs(0, 5), 0);
  EXPECT_EQ(gyro::prediction_runs(40, 5), 40);
  EXPECT_EQ(gyro::prediction_runs(1, 5), 5);  // never fewer than the rounds
  EXPECT_EQ(gyro::prediction_runs(1, 1), 2);  // nor than 2

  PredictionOptions o = short_options(40);
  o.protocol.rounds = 3;
  auto t = gyro::predict_table(gyro::datasheet_noise_terms(), {10}, o);
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_EQ(t->rounds, 3);
  EXPECT_EQ(t->mc_runs, 40);
  EXPECT_FALSE(t->mc_runs_automatic);
  EXPECT_EQ(t->max_band_low_coverage_sd, gyro::max_band_edge_coverage_sd(3, 0.1, 40));
  EXPECT_EQ(t->max_band_high_coverage_sd, gyro::max_band_edge_coverage_sd(3, 0.9, 40));

  auto none = gyro::predict_table(gyro::datasheet_noise_terms(), {10}, short_options(0));
  ASSERT_TRUE(none) << none.error().message;
  EXPECT_EQ(none->mc_runs, 0);
  EXPECT_EQ(none->max_band_low_coverage_sd, 0.0);
  EXPECT_EQ(none->max_band_high_coverage_sd, 0.0);

  auto empty = gyro::predict_table(gyro::datasheet_noise_terms(), {}, PredictionOptions{});
  ASSERT_TRUE(empty) << empty.error().message;
  EXPECT_TRUE(empty->rows.empty());
  EXPECT_EQ(empty->mc_runs, 1079);
  EXPECT_TRUE(empty->mc_runs_automatic);
}

TEST(PredictedTable, ApproximateWhenSomeRowIs) {
  gyro::NoiseTerms terms = gyro::datasheet_noise_terms();
  terms.bias_instability_dps = 0.004;
  auto t = gyro::predict_table(terms, {10, 100}, short_options(0));
  ASSERT_TRUE(t) << t.error().message;
  EXPECT_TRUE(t->approximate);
  EXPECT_TRUE(t->rows[0].approximate && t->rows[1].approximate);
  auto exact = gyro::predict_table(gyro::datasheet_noise_terms(), {10}, short_options(0));
  ASSERT_TRUE(exact) << exact.error().message;
  EXPECT_FALSE(exact->approximate);
}

TEST(PredictedTable, TakesTheGaussMarkovBiasFromTheTerms) {
  // A bias process in terms.gauss_markov, its correlation time a third of
  // the 6 s run: the row is the closed form and the sampler of those terms
  // (nothing else carries it), and clearly above the same terms without it.
  gyro::NoiseTerms gm = gyro::datasheet_noise_terms();
  gm.gauss_markov = {0.01, 2.0};
  const PredictionOptions o = short_options(300);
  auto with = gyro::predict_slopes(gm, 100, o);
  auto without = gyro::predict_slopes(gyro::datasheet_noise_terms(), 100, o);
  ASSERT_TRUE(with && without) << (with ? without.error().message : with.error().message);
  gyro::DriftProtocol p = o.protocol;
  p.samples = 100;
  auto cf = gyro::predict_slope_closed_form(gm, p, true);
  auto mc = gyro::monte_carlo_slopes(gm, p, 300, o.seed);
  ASSERT_TRUE(cf && mc);
  EXPECT_EQ(with->closed_form_mean_dps, cf->mean_dps);
  EXPECT_EQ(with->closed_form_sd_dps, cf->sd_dps);
  EXPECT_EQ(with->mc_mean_dps, mc->distribution.mean_dps);
  EXPECT_EQ(with->max_band_high_dps, mc->max_band.high_dps);
  EXPECT_FALSE(with->approximate);
  EXPECT_GT(with->closed_form_mean_dps, 1.2 * without->closed_form_mean_dps);
  EXPECT_GT(*with->max_band_high_dps, 1.2 * *without->max_band_high_dps);
}

TEST(PredictedTable, BadInputIsAnErrorNotNumbers) {
  const gyro::NoiseTerms terms = gyro::datasheet_noise_terms();
  auto expect_invalid = [](const auto& r, const char* what) {
    ASSERT_FALSE(r) << what;
    EXPECT_EQ(r.error().code, gyro::Errc::invalid_argument) << what;
    EXPECT_FALSE(r.error().message.empty()) << what;
  };
  auto n0 = gyro::predict_table(terms, {10, 0}, short_options(0));
  expect_invalid(n0, "N = 0");
  EXPECT_NE(n0.error().message.find("N = 0"), std::string::npos) << n0.error().message;
  expect_invalid(gyro::predict_slopes(terms, -3, short_options(0)), "N < 0");

  PredictionOptions no_rounds = short_options(0);
  no_rounds.protocol.rounds = 0;
  expect_invalid(gyro::predict_table(terms, {10}, no_rounds), "rounds 0");
  expect_invalid(gyro::predict_table(terms, {}, no_rounds), "rounds 0 with no N");
  expect_invalid(gyro::predict_table(terms, {}, short_options(-1)), "mc_runs < 0");
  expect_invalid(gyro::predict_slopes(terms, 10, short_options(-5)), "mc_runs < 0");

  PredictionOptions nan_interval = short_options(0);
  nan_interval.protocol.sample_interval_s = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(gyro::predict_slopes(terms, 10, nan_interval), "NaN interval");
  PredictionOptions one_reading = short_options(0);
  one_reading.protocol.readings = 1;
  expect_invalid(gyro::predict_slopes(terms, 10, one_reading), "1 reading");

  gyro::NoiseTerms negative = terms;
  negative.angle_random_walk_dps_rthz = -0.005;
  expect_invalid(gyro::predict_slopes(negative, 10, short_options(0)), "negative term");
  gyro::NoiseTerms bad_gm = terms;
  bad_gm.gauss_markov = {0.004, 0.0};  // an sd without a correlation time
  expect_invalid(gyro::predict_slopes(bad_gm, 10, short_options(20)), "Gauss-Markov without tau");

  gyro::DriftProtocol p;
  p.readings = 100;
  expect_invalid(gyro::monte_carlo_slopes(terms, p, 4, 1), "fewer runs than rounds");
}

}  // namespace
