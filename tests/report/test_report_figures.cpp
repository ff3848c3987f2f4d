// gyro_report_core's figure data (apps/gyro-report/paper_figures.h): the series of
// the paper's Fig. 3-9 built from a small campaign with exact numbers
// (report_test_campaign.h) and its traces, and the --predict overlay. The
// data, not the drawing: the SVG/PNG/PDF bytes are report.golden's and
// report.figures.*'s.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "paper_figures.h"
#include "report_command.h"
#include "report_test_campaign.h"

namespace {

using gyro::report::Figure;
using gyro::report::RunTrace;
using gyro::report::test::small_campaign;

std::vector<std::string> stems(const std::vector<Figure>& figures) {
  std::vector<std::string> out;
  for (const Figure& f : figures) out.push_back(f.stem);
  return out;
}

std::vector<RunTrace> traces() {
  return {{10, 2, "b.csv", {{0.0, 0.0}, {1.5, -0.25}}},
          {100, 1, "c.csv", {{0.0, 0.5}}},
          {10, 1, "a.csv", {{0.0, 0.125}, {1.0, 0.25}, {2.0, 0.5}}}};
}

TEST(ReportFigures, YawFiguresOnePerNWithTheRoundsInOrder) {
  const auto figures = gyro::report::campaign_figures(small_campaign(), traces());
  ASSERT_EQ(stems(figures), (std::vector<std::string>{"yaw_n10", "yaw_n100", "average_slope", "max_slope"}));
  const gyro::report::Plot& n10 = figures[0].plot;
  EXPECT_EQ(n10.title, "Yaw against time, N = 10, 2 rounds (paper Fig. 3)");
  EXPECT_EQ(n10.x_label, "Time since the first reading, t (s)");
  EXPECT_EQ(n10.y_label, "Yaw (deg)");
  EXPECT_TRUE(n10.zero_line);
  EXPECT_FALSE(n10.log_x);
  ASSERT_EQ(n10.series.size(), 2u);
  EXPECT_EQ(n10.series[0].label, "Round 1");  // by round, not by the traces' order
  EXPECT_EQ(n10.series[0].x, (std::vector<double>{0.0, 1.0, 2.0}));
  EXPECT_EQ(n10.series[0].y, (std::vector<double>{0.125, 0.25, 0.5}));
  EXPECT_EQ(n10.series[1].label, "Round 2");
  EXPECT_EQ(n10.series[1].x, (std::vector<double>{0.0, 1.5}));
  EXPECT_EQ(n10.series[1].y, (std::vector<double>{0.0, -0.25}));
  EXPECT_EQ(figures[1].plot.title, "Yaw against time, N = 100, 1 round (paper Fig. 5)");
  EXPECT_EQ(figures[1].plot.series.at(0).y, std::vector<double>{0.5});
}

TEST(ReportFigures, NoTracesNoYawFigures) {
  EXPECT_EQ(stems(gyro::report::campaign_figures(small_campaign(), {})),
            (std::vector<std::string>{"average_slope", "max_slope"}));
}

TEST(ReportFigures, AverageSlopeWithStandardErrorBarsOnALogNAxis) {
  const auto figures = gyro::report::campaign_figures(small_campaign(), {});
  const gyro::report::Plot& avg = figures[0].plot;
  EXPECT_EQ(avg.title, "Average drift slope against N (paper Fig. 8)");
  EXPECT_TRUE(avg.log_x);
  EXPECT_TRUE(avg.x_ticks_at_data);
  EXPECT_TRUE(avg.y_from_zero);
  ASSERT_EQ(avg.series.size(), 1u);
  const gyro::report::Series& s = avg.series[0];
  EXPECT_EQ(s.label, "Average of the rounds +- 1 standard error");
  EXPECT_EQ(s.x, (std::vector<double>{10, 100}));
  EXPECT_EQ(s.y, (std::vector<double>{0.5, 0.125}));
  EXPECT_EQ(s.y_err, (std::vector<double>{0.25, 0.0}));  // N = 100 has one run: no bar
  EXPECT_TRUE(s.markers);
  EXPECT_TRUE(s.values);
}

TEST(ReportFigures, AverageSlopeWithoutAnyStandardErrorHasNoBars) {
  auto c =
      gyro::build_campaign({{10, 1, 0.5, 0.25, 0.75, 4, "a.csv"}, {50, 1, 0.5, 0.125, 0.75, 4, "b.csv"}});
  ASSERT_TRUE(c) << c.error().message;
  const auto figures = gyro::report::campaign_figures(*c, {});
  const gyro::report::Series& s = figures.at(0).plot.series.at(0);
  EXPECT_TRUE(s.y_err.empty());
  EXPECT_EQ(s.label, "Average of the rounds (one round: no standard error)");
}

TEST(ReportFigures, MaxSlopeIsTheLargestRoundPerN) {
  const auto figures = gyro::report::campaign_figures(small_campaign(), {});
  const gyro::report::Plot& mx = figures[1].plot;
  EXPECT_EQ(mx.title, "Maximum drift slope against N (paper Fig. 9)");
  EXPECT_EQ(mx.y_label, "Maximum drift slope (deg/s)");
  ASSERT_EQ(mx.series.size(), 1u);
  EXPECT_EQ(mx.series[0].x, (std::vector<double>{10, 100}));
  EXPECT_EQ(mx.series[0].y, (std::vector<double>{0.75, 0.125}));
  EXPECT_TRUE(mx.series[0].y_err.empty());
}

/// A prediction for N = 10 and 100, the first N with every band, the second
/// without a mean band and without a Monte Carlo.
gyro::report::ReportPrediction prediction() {
  gyro::report::ReportPrediction p;
  p.model = "datasheet";
  p.rounds = 2;
  p.max_band_low_probability = 0.1;
  p.max_band_high_probability = 0.9;
  gyro::report::ReportPrediction::Row a;
  a.samples = 10;
  a.closed_form_mean_dps = 0.5;
  a.mean_band_low_dps = 0.375;
  a.mean_band_high_dps = 0.625;
  a.mc_expected_max_dps = 0.75;
  a.max_band_low_dps = 0.5;
  a.max_band_high_dps = 1.0;
  gyro::report::ReportPrediction::Row b;
  b.samples = 100;
  b.closed_form_mean_dps = 0.125;
  p.rows = {a, b};
  return p;
}

TEST(ReportFigures, PredictionOverlayPerRow) {
  const gyro::report::PredictionOverlay o = gyro::report::prediction_overlay(prediction());
  EXPECT_EQ(o.model, "datasheet");
  EXPECT_EQ(o.rounds, 2);
  EXPECT_EQ(o.samples, (std::vector<double>{10, 100}));
  EXPECT_EQ(o.mean_dps, (std::vector<double>{0.5, 0.125}));
  ASSERT_EQ(o.mean_low_dps.size(), 2u);
  EXPECT_EQ(o.mean_low_dps[0], 0.375);
  EXPECT_TRUE(std::isnan(o.mean_low_dps[1]));  // no band there: left out of it
  EXPECT_EQ(o.mean_high_dps[0], 0.625);
  EXPECT_EQ(o.expected_max_dps, std::vector<double>{0.75});  // only the rows with a Monte Carlo
  EXPECT_EQ(o.max_low_dps, std::vector<double>{0.5});
  EXPECT_EQ(o.max_high_dps, std::vector<double>{1.0});
}

TEST(ReportFigures, OverlayDrawsThePredictedMeanBehindTheMeasuredPoints) {
  auto figures = gyro::report::campaign_figures(small_campaign(), traces());
  gyro::report::overlay_prediction(figures, gyro::report::prediction_overlay(prediction()));
  EXPECT_EQ(figures[0].plot.series.size(), 2u);  // the yaw figures are untouched
  const gyro::report::Plot& avg = figures[2].plot;
  EXPECT_TRUE(avg.legend_inside);
  ASSERT_EQ(avg.series.size(), 2u);
  const gyro::report::Series& predicted = avg.series[0];
  EXPECT_EQ(predicted.label, "predicted (datasheet): mean +- 1 SE of 2 rounds");
  EXPECT_EQ(predicted.x, (std::vector<double>{10, 100}));
  EXPECT_EQ(predicted.y, (std::vector<double>{0.5, 0.125}));
  EXPECT_TRUE(predicted.band);
  EXPECT_EQ(predicted.y_low.at(0), 0.375);
  EXPECT_EQ(predicted.y_high.at(0), 0.625);
  EXPECT_EQ(avg.series[1].label, "measured (mean +- 1 SE)");
  EXPECT_EQ(avg.series[1].y, (std::vector<double>{0.5, 0.125}));
  // Fig. 9: the expected maximum has one value for two N, so it is not drawn.
  const gyro::report::Plot& mx = figures[3].plot;
  ASSERT_EQ(mx.series.size(), 1u);
  EXPECT_EQ(mx.series[0].label, "Largest slope of the rounds");
}

TEST(ReportFigures, OverlayDrawsTheExpectedMaximumInItsQuantileBand) {
  auto p = prediction();
  p.rows.pop_back();
  auto c = gyro::build_campaign({{10, 1, 0.5, 0.25, 0.75, 4, "a.csv"}, {10, 2, 0.5, 0.75, 0.75, 4, "b.csv"}});
  ASSERT_TRUE(c) << c.error().message;
  auto figures = gyro::report::campaign_figures(*c, {});
  gyro::report::overlay_prediction(figures, gyro::report::prediction_overlay(p));
  const gyro::report::Plot& mx = figures.at(1).plot;
  ASSERT_EQ(mx.series.size(), 2u);
  EXPECT_EQ(mx.series[0].label, "predicted (datasheet): max of 2, 10-90 % band");
  EXPECT_EQ(mx.series[0].y, std::vector<double>{0.75});
  EXPECT_EQ(mx.series[0].y_low, std::vector<double>{0.5});
  EXPECT_EQ(mx.series[0].y_high, std::vector<double>{1.0});
  EXPECT_EQ(mx.series[1].label, "measured (largest round)");
  EXPECT_EQ(mx.series[1].y, std::vector<double>{0.75});
}

}  // namespace
