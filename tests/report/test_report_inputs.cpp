// gyro_report_core's inputs (apps/gyro-report/inputs.cpp, report.h): which
// files a PATH names, what fit_logs() makes of small logs with known lines,
// what --rounds reads, and which reading interval --predict takes.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "report.h"
#include "report_command.h"
#include "report_test_files.h"

namespace {

namespace fs = std::filesystem;
using gyro::report::Diagnostics;
using gyro::report::RunInterval;
using gyro::report::test::run_log;
using gyro::report::test::ScratchDir;

/// Diagnostics that keep the notes for the test to read.
Diagnostics collecting(std::vector<std::string>& notes) {
  Diagnostics d;
  d.note = [&notes](const std::string& line) { notes.push_back(line); };
  return d;
}

// yaw = 0.5 + 0.25 t at t = 0, 1, 2, 3: every sum is exact in binary.
constexpr const char* kLineRows = "0,0,0.5\n1,1,0.75\n2,2,1.0\n3,3,1.25\n";

TEST(ReportInputs, CollectLogsSortsSkipsPartialsAndOtherFiles) {
  ScratchDir dir("collect");
  dir.write("b/n10_r2.csv", "x");
  dir.write("a/n10_r1.csv", "x");
  dir.write("a/n10_r3.csv.partial", "x");
  dir.write("a/notes.txt", "x");
  std::vector<std::string> notes;
  auto logs = gyro::report::collect_logs({dir.path().string()}, false, collecting(notes));
  ASSERT_TRUE(logs) << logs.error().message;
  EXPECT_EQ(*logs, (std::vector<fs::path>{dir.path() / "a/n10_r1.csv", dir.path() / "b/n10_r2.csv"}));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0], "note: skipping " + (dir.path() / "a/n10_r3.csv.partial").generic_string() +
                          " (a run cut short; --include-partial reads it)");

  notes.clear();
  logs = gyro::report::collect_logs({dir.path().string()}, true, collecting(notes));
  ASSERT_TRUE(logs) << logs.error().message;
  EXPECT_EQ(*logs, (std::vector<fs::path>{dir.path() / "a/n10_r1.csv", dir.path() / "a/n10_r3.csv.partial",
                                          dir.path() / "b/n10_r2.csv"}));
  EXPECT_TRUE(notes.empty());
}

TEST(ReportInputs, CollectLogsReadsAFileNamedExplicitlyWhateverItsExtension) {
  ScratchDir dir("explicit");
  const fs::path txt = dir.write("run.txt", "x");
  std::vector<std::string> notes;
  auto logs = gyro::report::collect_logs({txt.string()}, false, collecting(notes));
  ASSERT_TRUE(logs) << logs.error().message;
  EXPECT_EQ(*logs, std::vector<fs::path>{txt});
}

TEST(ReportInputs, CollectLogsNamesAMissingPathAndAnEmptyDirectory) {
  ScratchDir dir("missing");
  std::vector<std::string> notes;
  const std::string missing = (dir.path() / "nope").string();
  auto logs = gyro::report::collect_logs({missing}, false, collecting(notes));
  ASSERT_FALSE(logs);
  EXPECT_EQ(logs.error().code, gyro::Errc::io_error);
  EXPECT_EQ(logs.error().message, missing + ": no such file or directory");

  dir.write("empty/readme.txt", "x");
  const std::string empty = (dir.path() / "empty").string();
  logs = gyro::report::collect_logs({empty}, false, collecting(notes));
  ASSERT_FALSE(logs);
  EXPECT_EQ(logs.error().code, gyro::Errc::not_found);
  EXPECT_EQ(logs.error().message, "no run logs (*.csv) found in " + empty);
}

TEST(ReportInputs, FitLogsFitsTheDriftErrorAndKeepsTracesIntervalsStillness) {
  ScratchDir dir("fit");
  const fs::path a =
      dir.write("n10_r2.csv", run_log(10, 2, "# interval_ms: 15\n# stillness_sd_dps: 0.125\n", kLineRows));
  const fs::path b = dir.write("n50_r1.csv", run_log(50, 1, "", "0,0,-1\n1,0.5,-1.5\n2,1,-2\n"));
  std::vector<std::string> notes;
  std::vector<gyro::report::RunTrace> traces;
  std::vector<RunInterval> intervals;
  std::vector<gyro::report::RunStillness> stillness;
  auto runs = gyro::report::fit_logs({a, b}, 0.0, collecting(notes), &traces, &intervals, &stillness);
  ASSERT_TRUE(runs) << runs.error().message;
  ASSERT_EQ(runs->size(), 2u);
  const gyro::RunFit& r0 = (*runs)[0];
  EXPECT_EQ(r0.samples, 10);
  EXPECT_EQ(r0.round, 2);
  EXPECT_NEAR(r0.intercept_deg, 0.5, 1e-12);
  EXPECT_NEAR(r0.slope_dps, 0.25, 1e-12);
  EXPECT_NEAR(r0.r2, 1.0, 1e-12);
  EXPECT_EQ(r0.points, 4u);
  EXPECT_EQ(r0.source, a.generic_string());
  // The drift error is |yaw - target|: a falling yaw drifts upwards.
  const gyro::RunFit& r1 = (*runs)[1];
  EXPECT_EQ(r1.samples, 50);
  EXPECT_EQ(r1.round, 1);
  EXPECT_NEAR(r1.intercept_deg, 1.0, 1e-12);
  EXPECT_NEAR(r1.slope_dps, 1.0, 1e-12);
  EXPECT_EQ(r1.points, 3u);

  ASSERT_EQ(traces.size(), 2u);
  EXPECT_EQ(traces[0].samples, 10);
  EXPECT_EQ(traces[0].round, 2);
  EXPECT_EQ(traces[0].source, a.generic_string());
  ASSERT_EQ(traces[0].points.size(), 4u);  // fewer than kTracePoints: every row, the yaw as logged
  EXPECT_EQ(traces[0].points[3].x, 3.0);
  EXPECT_EQ(traces[0].points[3].y, 1.25);
  ASSERT_EQ(traces[1].points.size(), 3u);
  EXPECT_EQ(traces[1].points[1].x, 0.5);
  EXPECT_EQ(traces[1].points[1].y, -1.5);

  ASSERT_EQ(intervals.size(), 2u);
  EXPECT_EQ(intervals[0].interval_ms, "15");
  EXPECT_FALSE(intervals[1].interval_ms);
  ASSERT_EQ(stillness.size(), 2u);
  EXPECT_EQ(stillness[0].stillness_sd_dps, 0.125);
  EXPECT_FALSE(stillness[1].stillness_sd_dps);
  EXPECT_TRUE(notes.empty());
}

TEST(ReportInputs, FitLogsSubtractsTheTarget) {
  ScratchDir dir("target");
  const fs::path a = dir.write("n10_r1.csv", run_log(10, 1, "", kLineRows));
  std::vector<std::string> notes;
  auto runs = gyro::report::fit_logs({a}, 2.0, collecting(notes));
  ASSERT_TRUE(runs) << runs.error().message;
  ASSERT_EQ(runs->size(), 1u);
  EXPECT_NEAR((*runs)[0].intercept_deg, 1.5, 1e-12);  // |0.5 + 0.25 t - 2| for t <= 3
  EXPECT_NEAR((*runs)[0].slope_dps, -0.25, 1e-12);
}

TEST(ReportInputs, FitLogsNamesTheFileAndLineOfABadNumber) {
  ScratchDir dir("bad");
  const fs::path a = dir.write("n10_r1.csv", run_log(10, 1, "", "0,0,0.5\n1,1,0.x5\n2,2,1.0\n"));
  std::vector<std::string> notes;
  auto runs = gyro::report::fit_logs({a}, 0.0, collecting(notes));
  ASSERT_FALSE(runs);
  // The header ends at line 4: the bad row is line 6.
  EXPECT_EQ(runs.error().message.rfind(a.generic_string() + ":6:", 0), 0u) << runs.error().message;
}

TEST(ReportInputs, ReadRoundsTakesColumnsInAnyOrderAndNamesBadCells) {
  ScratchDir dir("rounds");
  const fs::path p = dir.write("rounds.csv",
                               "# the paper's rounds\n"
                               "r2,slope_deg_per_s,note,round,samples,intercept_deg\n"
                               "0.5,0.25,first,1,10,-0.125\n"
                               "0.75,0.0625,second,2,10,+1.5\n");
  auto runs = gyro::report::read_rounds(p);
  ASSERT_TRUE(runs) << runs.error().message;
  ASSERT_EQ(runs->size(), 2u);
  EXPECT_EQ((*runs)[0].samples, 10);
  EXPECT_EQ((*runs)[0].round, 1);
  EXPECT_EQ((*runs)[0].intercept_deg, -0.125);
  EXPECT_EQ((*runs)[0].slope_dps, 0.25);
  EXPECT_EQ((*runs)[0].r2, 0.5);
  EXPECT_FALSE((*runs)[0].points);
  EXPECT_EQ((*runs)[0].source, p.generic_string() + ":3");
  EXPECT_EQ((*runs)[1].round, 2);
  EXPECT_EQ((*runs)[1].intercept_deg, 1.5);

  const fs::path bad = dir.write("bad.csv", "samples,round,intercept_deg,slope_deg_per_s,r2\n10,0,0,0,0\n");
  runs = gyro::report::read_rounds(bad);
  ASSERT_FALSE(runs);
  EXPECT_EQ(runs.error().message,
            bad.generic_string() + ":2: column round: expected an integer >= 1, got '0'");

  const fs::path no_col = dir.write("nocol.csv", "samples,round,intercept_deg,r2\n");
  runs = gyro::report::read_rounds(no_col);
  ASSERT_FALSE(runs);
  EXPECT_EQ(runs.error().code, gyro::Errc::missing_metadata);
  EXPECT_EQ(runs.error().message, no_col.generic_string() +
                                      ":1: header row has no column 'slope_deg_per_s' (needs samples, round, "
                                      "intercept_deg, slope_deg_per_s, r2)");
}

TEST(ReportInputs, ReadingIntervalIsTheLogsWhenAllAgree) {
  auto c = gyro::report::choose_reading_interval({{"a.csv", "20"}, {"b.csv", "20.0"}});
  EXPECT_TRUE(c.from_logs);
  EXPECT_DOUBLE_EQ(c.interval_s, 0.020);
  EXPECT_TRUE(c.note.empty());
}

TEST(ReportInputs, ReadingIntervalFallsBackToThePapersWithTheReason) {
  auto c = gyro::report::choose_reading_interval({{"a.csv", "15"}, {"b.csv", "20"}});
  EXPECT_FALSE(c.from_logs);
  EXPECT_EQ(c.interval_s, gyro::report::kPaperReadingIntervalS);
  EXPECT_EQ(c.note, "the logs disagree on interval_ms (15 in a.csv, 20 in b.csv): the paper's 15 ms is used");

  c = gyro::report::choose_reading_interval(
      {{"a.csv", "15"}, {"b.csv", std::nullopt}, {"c.csv", std::nullopt}});
  EXPECT_FALSE(c.from_logs);
  EXPECT_EQ(c.note, "2 of 3 logs have no interval_ms metadata (e.g. b.csv): the paper's 15 ms is used");

  c = gyro::report::choose_reading_interval({{"a.csv", "15.5"}});
  EXPECT_FALSE(c.from_logs);
  EXPECT_EQ(
      c.note,
      "the logs' interval_ms 15.5 is not a whole number of the Monte Carlo's 1 ms integration steps: the "
      "paper's 15 ms is used");

  c = gyro::report::choose_reading_interval({});
  EXPECT_FALSE(c.from_logs);
  EXPECT_EQ(c.note, "no run logs (--rounds): the paper's 15 ms is used");
}

TEST(ReportInputs, UsageProblemsOfTheCommandLineInTheirOrder) {
  gyro::report::ReportRequest r;
  EXPECT_EQ(gyro::report::usage_problem(r), "give at least one PATH (or --rounds FILE.csv)");
  r.rounds_path = "rounds.csv";
  EXPECT_EQ(gyro::report::usage_problem(r), std::nullopt);
  r.target_deg = 1.0;
  EXPECT_EQ(gyro::report::usage_problem(r),
            "--include-partial and --target-deg apply to logs, not to --rounds");
  r.paths = {"logs"};
  EXPECT_EQ(gyro::report::usage_problem(r), "--rounds takes no PATH arguments");
  r.rounds_path.clear();
  EXPECT_EQ(gyro::report::usage_problem(r), std::nullopt);
  r.target_deg = std::numeric_limits<double>::infinity();
  EXPECT_EQ(gyro::report::usage_problem(r), "--target-deg must be a finite angle in degrees");
  r.target_deg = 0.0;
  r.json_path = "-";
  r.markdown_path = "-";
  EXPECT_EQ(gyro::report::usage_problem(r),
            "only one of --json, --csv, --markdown can write to stdout ('-')");
  r.markdown_path = "r.md";
  r.plot_formats = "png,gif";
  EXPECT_EQ(gyro::report::usage_problem(r),
            "--plot-format: 'gif' is not a format (give png, svg, pdf, comma-separated)");
  r.plot_formats = "SVG, png";
  r.html_path = "-";
  EXPECT_EQ(gyro::report::usage_problem(r), "--html needs a FILE (not '-')");
}

}  // namespace
