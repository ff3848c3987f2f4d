// gyro_report_core's outputs (apps/gyro-report/outputs.cpp, report.h): the
// text tables, the JSON contract of docs/formats.md, the tidy CSV and the
// Markdown of a small campaign with exact numbers (report_test_campaign.h).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "report.h"
#include "report_command.h"
#include "report_test_campaign.h"
#include "report_test_files.h"

namespace {

using gyro::report::OutputOptions;
using gyro::report::test::small_campaign;

TEST(ReportOutputs, TextTablesPerNThenTheSummaryAndTheReduction) {
  OutputOptions opt;
  opt.decimals = 2;
  // fmt rounds the exact binary 0.125 half to even (0.12); the rounding note
  // rounds half away from zero (0.13), as it always has.
  EXPECT_EQ(gyro::report::format_text(small_campaign(), opt),
            "Drift error fit, N = 10 (2 runs)\n"
            "Round           Intercept (deg)  Slope (deg/s)   R^2  Points  Source\n"
            "--------------------------------------------------------------------\n"
            "1                          0.50           0.25  0.75       4   a.csv\n"
            "2                          0.25           0.75  1.00       4  =b.csv\n"
            "Average                    0.38           0.50  0.88\n"
            "Standard error             0.12           0.25  0.12\n"
            "\n"
            "Drift error fit, N = 100 (1 run)\n"
            "Round           Intercept (deg)  Slope (deg/s)   R^2  Points  Source\n"
            "--------------------------------------------------------------------\n"
            "1                          0.12           0.12  0.50       3   c.csv\n"
            "Average                    0.12           0.12  0.50\n"
            "Standard error                -              -     -\n"
            "\n"
            "Summary over N\n"
            "N    Runs  Average slope (deg/s)  Standard error  Maximum slope (deg/s)\n"
            "-----------------------------------------------------------------------\n"
            "10      2                   0.50            0.25                   0.75\n"
            "100     1                   0.12               -                   0.12\n"
            "\n"
            "Reduction from N=10 -> N=100: average slope 75.00 %, maximum slope 83.33 %\n"
            "Note: from the averages rounded to 2 decimals (0.50 and 0.13 deg/s) the average-slope reduction "
            "is 74.00 % (what a table of rounded averages, like the paper's, gives); from the unrounded "
            "averages it is 75.00 %.\n");
}

TEST(ReportOutputs, TextWithoutSourcesForRounds) {
  OutputOptions opt;
  opt.decimals = 3;
  opt.with_sources = false;
  const std::string text = gyro::report::format_text(small_campaign(), opt);
  EXPECT_NE(text.find("Round           Intercept (deg)  Slope (deg/s)    R^2\n"), std::string::npos) << text;
  EXPECT_NE(text.find("2                         0.250          0.750  1.000\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("Source"), std::string::npos) << text;
  EXPECT_EQ(text.find("Note:"), std::string::npos) << text;  // 0.500 and 0.125: the same 75.00 %
}

TEST(ReportOutputs, JsonHasEveryNumberAtFullPrecision) {
  const auto j = nlohmann::json::parse(gyro::report::format_json(small_campaign(), OutputOptions{}));
  ASSERT_EQ(j["conditions"].size(), 2u);
  const auto& n10 = j["conditions"][0];
  EXPECT_EQ(n10["samples"], 10);
  ASSERT_EQ(n10["runs"].size(), 2u);
  EXPECT_EQ(n10["runs"][1],
            nlohmann::json::parse(R"({"round": 2, "points": 4, "intercept": 0.25, "slope": 0.75,
                                                       "r2": 1.0, "source": "=b.csv"})"));
  EXPECT_EQ(n10["average"], nlohmann::json::parse(R"({"intercept": 0.375, "slope": 0.5, "r2": 0.875})"));
  EXPECT_EQ(n10["standard_error"],
            nlohmann::json::parse(R"({"intercept": 0.125, "slope": 0.25, "r2": 0.125})"));
  EXPECT_EQ(n10["max_slope"], 0.75);
  const auto& n100 = j["conditions"][1];
  EXPECT_TRUE(n100["standard_error"].is_null());  // one run
  EXPECT_EQ(n100["max_slope"], 0.125);
  EXPECT_EQ(j["reduction"]["from_samples"], 10);
  EXPECT_EQ(j["reduction"]["to_samples"], 100);
  EXPECT_EQ(j["reduction"]["average_slope_percent"], 75.0);
  EXPECT_EQ(j["reduction"]["max_slope_percent"].get<double>(), (0.75 - 0.125) / 0.75 * 100);
  EXPECT_FALSE(j.contains("stillness"));  // no log says stillness_sd_dps
}

TEST(ReportOutputs, JsonWithoutSourcesHasNoPointsOrSource) {
  OutputOptions opt;
  opt.with_sources = false;
  const auto j = nlohmann::json::parse(gyro::report::format_json(small_campaign(), opt));
  EXPECT_EQ(j["conditions"][0]["runs"][0],
            nlohmann::json::parse(R"({"round": 1, "intercept": 0.5, "slope": 0.25, "r2": 0.75})"));
}

TEST(ReportOutputs, CsvIsOneTidyTableWithTextCellsNeutralised) {
  const std::string reduction_max = fmt::format("{}", (0.75 - 0.125) / 0.75 * 100);
  EXPECT_EQ(gyro::report::format_csv(small_campaign(), OutputOptions{}),
            "samples,statistic,round,intercept_deg,slope_deg_per_s,r2,points,source,to_samples,percent\n"
            "10,run,1,0.5,0.25,0.75,4,a.csv,,\n"
            "10,run,2,0.25,0.75,1,4,'=b.csv,,\n"
            "10,average,,0.375,0.5,0.875,,,,\n"
            "10,standard_error,,0.125,0.25,0.125,,,,\n"
            "10,max_slope,,,0.75,,,,,\n"
            "100,run,1,0.125,0.125,0.5,3,c.csv,,\n"
            "100,average,,0.125,0.125,0.5,,,,\n"
            "100,standard_error,,,,,,,,\n"
            "100,max_slope,,,0.125,,,,,\n"
            "10,average_slope_reduction,,,,,,,100,75\n"
            "10,max_slope_reduction,,,,,,,100," +
                reduction_max + "\n");
}

TEST(ReportOutputs, MarkdownTablesWithSourcesAsCodeCells) {
  OutputOptions opt;
  opt.decimals = 2;
  const std::string md = gyro::report::format_markdown(small_campaign(), opt);
  EXPECT_EQ(md.rfind("# Drift error report\n\n## N = 10\n\n"
                     "| Round | Intercept (deg) | Slope (deg/s) | R² | Points | Source |\n"
                     "|:---|---:|---:|---:|---:|:---|\n"
                     "| 1 | 0.50 | 0.25 | 0.75 | 4 | `a.csv` |\n"
                     "| 2 | 0.25 | 0.75 | 1.00 | 4 | `=b.csv` |\n"
                     "| **Average** | 0.38 | 0.50 | 0.88 |  |  |\n"
                     "| **Standard error** | 0.12 | 0.25 | 0.12 |  |  |\n",
                     0),
            0u)
      << md;
  EXPECT_NE(md.find("| **Standard error** | – | – | – |  |  |\n"), std::string::npos) << md;
  EXPECT_NE(md.find("\nReduction from N=10 → N=100: average slope 75.00 %, maximum slope 83.33 %.\n"),
            std::string::npos)
      << md;
}

TEST(ReportOutputs, JsonWithThePredictionAddsItLastAndKeepsTheRest) {
  const std::string json = gyro::report::format_json(small_campaign(), OutputOptions{});
  EXPECT_EQ(gyro::report::report_json(small_campaign(), OutputOptions{}, nullptr), json);
  gyro::report::ReportPrediction p;
  p.model = "datasheet";
  p.rows.push_back({});
  p.rows[0].samples = 10;
  p.rows[0].closed_form_mean_dps = 0.5;
  const std::string with = gyro::report::report_json(small_campaign(), OutputOptions{}, &p);
  const auto j = nlohmann::ordered_json::parse(with);
  auto without = j;
  without.erase("prediction");
  EXPECT_EQ(without, nlohmann::ordered_json::parse(json));
  EXPECT_EQ(j.back(), gyro::report::prediction_json(p));  // added last
  EXPECT_EQ(j["prediction"]["slopes"][0]["closed_form_mean_slope_dps"], 0.5);
  EXPECT_EQ(j["prediction"]["slopes"][0]["monte_carlo_mean_slope_dps"], nullptr);
  EXPECT_EQ(with.substr(with.size() - 3), "\n}\n");  // the object closes the file
}

TEST(ReportOutputs, RoundingNoteOnlyWhenRoundedAveragesDisagree) {
  const auto c = small_campaign();
  EXPECT_EQ(gyro::report::rounding_note(c, 3), "");
  EXPECT_NE(gyro::report::rounding_note(c, 1), "");  // 0.5 and 0.1: 80.00 %
  EXPECT_NE(gyro::report::rounding_note(c, 1).find("80.00 %"), std::string::npos);
}

TEST(ReportOutputs, WriteOutputNamesAFileItCannotCreate) {
  gyro::report::test::ScratchDir dir("write");
  const std::string path = (dir.path() / "no_such_dir" / "r.json").string();
  auto w = gyro::report::write_output(path, "{}\n");
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::io_error);
  EXPECT_EQ(w.error().message, path + ": cannot create: No such file or directory");
  const std::string ok = (dir.path() / "r.json").string();
  ASSERT_TRUE(gyro::report::write_output(ok, "{}\n"));
  std::ifstream in(ok);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "{}\n");
}

}  // namespace
