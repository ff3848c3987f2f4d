// allan's outputs from its results (apps/gyro-report allan_column.h,
// allan_json.h, allan_plot.h, allan_text.h): the JSON layouts of one curve
// and of several columns, the figure's term lines and files, the split
// counts without our separators.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "allan_column.h"
#include "allan_json.h"
#include "allan_plot.h"
#include "allan_text.h"
#include "gyro/allan.h"
#include "gyro/noise_terms.h"

namespace {

using gyro::report::ColumnResult;
using gyro::report::PooledSeries;

constexpr double kTau0 = 0.01;
constexpr double kWhite = 0.005;  // deg/s/sqrt(Hz)

/// A column of white rate noise, its curve and an ARW-only fit.
ColumnResult white_column(const std::string& name, unsigned seed, bool accel = false) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, kWhite / std::sqrt(kTau0));
  std::vector<double> rate(20000);
  for (double& v : rate) v = n(rng);
  ColumnResult r;
  r.name = name;
  r.accel = accel;
  auto curve = gyro::allan_from_rate(rate, kTau0);
  EXPECT_TRUE(curve);
  gyro::NoiseFitOptions fit_opt;
  fit_opt.fit = {};
  fit_opt.fit[static_cast<std::size_t>(gyro::NoiseTerm::angle_random_walk)] = true;
  auto fit = gyro::fit_noise_terms(curve->points, fit_opt);
  EXPECT_TRUE(fit);
  r.curve = std::move(*curve);
  r.fit = std::move(*fit);
  return r;
}

PooledSeries rate_series() {
  PooledSeries p;
  p.kind = gyro::StillInput::rate;
  p.rate_tau0_s = kTau0;
  return p;
}

std::vector<std::string> keys_of(const nlohmann::ordered_json& o) {
  std::vector<std::string> k;
  for (auto it = o.begin(); it != o.end(); ++it) k.push_back(it.key());
  return k;
}

TEST(AllanJson, OneCurveKeepsItsMembersAtTheTopInTheirOrderAndItsDoublesExact) {
  const ColumnResult r = white_column("", 1);
  const std::vector<ColumnResult> results{r};
  const std::string text = gyro::report::allan_json({"a.csv"}, rate_series(), results, {}, "decade20");
  const auto doc = nlohmann::ordered_json::parse(text);
  EXPECT_EQ(keys_of(doc), (std::vector<std::string>{"files", "input", "tau0_s", "samples_used", "split",
                                                    "notes", "sampling", "resample", "taus", "confidence",
                                                    "curve", "noise_terms", "noise_terms_labelled", "fit"}));
  EXPECT_EQ(doc["input"], "rate");
  EXPECT_EQ(doc["taus"], "decade20");
  ASSERT_EQ(doc["curve"]["tau_s"].size(), r.curve.points.size());
  for (std::size_t i = 0; i < r.curve.points.size(); ++i) {
    EXPECT_EQ(doc["curve"]["adev_dps"][i].get<double>(), r.curve.points[i].adev_dps) << i;  // bit for bit
  }
  EXPECT_TRUE(doc["fit"]["resolved"]["angle_random_walk"].get<bool>());
  EXPECT_FALSE(doc["fit"]["resolved"]["bias_instability"].get<bool>());
  EXPECT_FALSE(doc.contains("temperature"));  // not an IMU stream
}

TEST(AllanJson, SeveralColumnsShareTheTopAndNestTheirOwnMembersByName) {
  PooledSeries p = rate_series();
  p.imu = true;
  const std::vector<ColumnResult> results{white_column("gx_dps", 1), white_column("gy_dps", 2),
                                          white_column("ax_g", 3, true)};
  const auto doc =
      nlohmann::ordered_json::parse(gyro::report::allan_json({"imu.csv"}, p, results, {}, "octave"));
  EXPECT_FALSE(doc.contains("curve"));
  EXPECT_FALSE(doc.contains("samples_used"));
  EXPECT_EQ(doc["rate_columns"], (std::vector<std::string>{"gx_dps", "gy_dps", "ax_g"}));
  EXPECT_EQ(keys_of(doc["columns"]["gy_dps"]),
            (std::vector<std::string>{"samples_used", "split", "notes", "curve", "noise_terms",
                                      "noise_terms_labelled", "fit"}));
  EXPECT_TRUE(doc["columns"]["ax_g"]["curve"].contains("adev_g"));  // an accel curve is in g
  EXPECT_EQ(doc["accel_columns"], (std::vector<std::string>{"ax_g"}));
  EXPECT_TRUE(doc.contains("mean_over_axes"));
  EXPECT_TRUE(doc.contains("accel_mean_over_axes"));
  EXPECT_TRUE(doc["temperature"].is_null());  // an IMU stream without temp_c
}

TEST(AllanPlot, OneCurveDrawsTheResolvedTermsOnlyAndAboveADecadeBelowTheData) {
  const std::vector<ColumnResult> results{white_column("", 4)};
  const gyro::report::Plot plot = gyro::report::allan_plot(results, 0.683);
  ASSERT_EQ(plot.series.size(), 3u);  // the data, the fit, the one resolved term (N)
  EXPECT_EQ(plot.series[0].label, "ADEV (68% CI)");
  EXPECT_EQ(plot.series[1].label, "fit");
  EXPECT_EQ(plot.series[2].label, "ARW N");
  double lowest = INFINITY;
  for (const double y : plot.series[0].y) lowest = std::min(lowest, y);
  for (const double y : plot.series[2].y) EXPECT_GT(y, 0.1 * lowest);
}

TEST(AllanPlot, AccelerometerColumnsGetAFigureOfTheirOwnBesideTheGyros) {
  const std::vector<ColumnResult> both{white_column("gx_dps", 1), white_column("ax_g", 2, true)};
  const auto figures = gyro::report::allan_figures(both, "out/allan.svg", 0.683);
  ASSERT_EQ(figures.size(), 2u);
  EXPECT_EQ(figures[0].first, "out/allan.svg");
  EXPECT_EQ(figures[1].first, "out/allan-accel.svg");
  EXPECT_NE(figures[0].second.title, figures[1].second.title);
  const std::vector<ColumnResult> accel_only{white_column("ax_g", 2, true)};
  const auto one = gyro::report::allan_figures(accel_only, "out/allan.svg", 0.683);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].first, "out/allan.svg");
}

TEST(AllanPlot, TheFormatIsTheExtensionsInAnyCase) {
  EXPECT_EQ(*gyro::report::plot_format_of_path("a.PNG"), gyro::report::PlotFormat::png);
  EXPECT_EQ(*gyro::report::plot_format_of_path("dir.v2/a.pdf"), gyro::report::PlotFormat::pdf);
  const auto bad = gyro::report::plot_format_of_path("a.gif");
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.error().message.find("--plot a.gif"), std::string::npos) << bad.error().message;
  EXPECT_FALSE(gyro::report::plot_format_of_path("svg"));
  EXPECT_FALSE(gyro::report::plot_format_of_path("a.svgz"));
  EXPECT_FALSE(gyro::report::plot_format_of_path("a."));
}

TEST(AllanColumn, TheSplitCountsNeitherFileBoundariesNorMarkedGapsAsNaN) {
  PooledSeries p = rate_series();
  p.file_boundaries = 2;
  p.rate_time_gaps = 1;
  gyro::AllanCurve c;
  c.segments = 5;
  c.non_finite = 4;  // 2 separators between files, 1 at the gap, 1 NaN in the data
  const auto s = gyro::report::summarise_split(c, p);
  EXPECT_EQ(s.file_boundaries, 2u);
  EXPECT_EQ(s.time_gaps, 1u);
  EXPECT_EQ(s.non_finite, 1u);
  ASSERT_EQ(s.notes.size(), 1u);
  EXPECT_NE(s.notes[0].find("1 time gap(s), 1 NaN value(s), dropped and 2 file boundary(ies)"),
            std::string::npos)
      << s.notes[0];
  c.non_finite = 3;  // our separators alone
  EXPECT_EQ(gyro::report::summarise_split(c, p).non_finite, 0u);
}

TEST(AllanText, SeveralGyroAxesGetTheirMeansAndOneDoesNot) {
  PooledSeries p = rate_series();
  p.imu = true;
  const std::vector<ColumnResult> one{white_column("gx_dps", 1)};
  const std::vector<ColumnResult> two{white_column("gx_dps", 1), white_column("gy_dps", 2)};
  const std::string a = gyro::report::allan_text({"imu.csv"}, p, one, 0.683);
  const std::string b = gyro::report::allan_text({"imu.csv"}, p, two, 0.683);
  EXPECT_EQ(a.find("mean over"), std::string::npos) << a;
  EXPECT_NE(b.find("mean over"), std::string::npos) << b;
  EXPECT_TRUE(b.starts_with(a));  // the first column's text, then the second's
}

}  // namespace
