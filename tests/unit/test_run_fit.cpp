// gyro/run_fit.h: a run log to its drift fit.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "gyro/run_fit.h"

namespace {

namespace fs = std::filesystem;

fs::path write_log(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
  std::ofstream(p) << text;
  return p;
}

// yaw = -0.5 - 0.25 t, so |yaw| = 0.5 + 0.25 t exactly.
std::string line_log(int rows) {
  std::string s = "# gyro-drift log v1\n# samples: 100\n# round: 3\n# interval_ms: 15\nseq,t_s,yaw_deg\n";
  for (int k = 0; k < rows; ++k)
    s += std::to_string(k) + "," + std::to_string(k) + "," + std::to_string(-0.5 - 0.25 * k) + "\n";
  return s;
}

TEST(RunFit, FitsTheDriftErrorAndKeepsTheMetadata) {
  const auto p = write_log("gyro-run-fit-", line_log(1000));
  auto fit = gyro::fit_run_log(p);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_EQ(fit->info.samples, 100);
  EXPECT_EQ(fit->info.round, 3);
  EXPECT_EQ(fit->info.get("interval_ms"), "15");
  EXPECT_NEAR(fit->line.slope, 0.25, 1e-12);
  EXPECT_NEAR(fit->line.intercept, 0.5, 1e-9);
  EXPECT_EQ(fit->line.points, 1000u);
  EXPECT_TRUE(fit->warnings.empty());
  fs::remove(p);
}

TEST(RunFit, TheTargetIsSubtractedBeforeTheAbsoluteValue) {
  const auto p = write_log("gyro-run-fit-target-", line_log(100));
  gyro::RunFitOptions o;
  o.target_deg = -0.5;  // |yaw + 0.5| = 0.25 t
  auto fit = gyro::fit_run_log(p, o);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_NEAR(fit->line.slope, 0.25, 1e-12);
  EXPECT_NEAR(fit->line.intercept, 0.0, 1e-9);
  fs::remove(p);
}

TEST(RunFit, EveryBatchReachesTheObserverInOrder) {
  const auto p = write_log("gyro-run-fit-batches-", line_log(1000));
  gyro::RunFitOptions o;
  o.read.batch_rows = 64;
  std::uint64_t seen = 0, calls = 0, last_so_far = 0;
  double next_t = 0.0;
  bool in_order = true;
  o.on_batch = [&](std::span<const gyro::LogRow> rows, std::uint64_t so_far) {
    ++calls;
    for (const auto& r : rows) {
      in_order = in_order && r.t_s == next_t;
      next_t += 1.0;
    }
    seen += rows.size();
    last_so_far = so_far;
  };
  auto fit = gyro::fit_run_log(p, o);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_EQ(seen, 1000u);
  EXPECT_EQ(last_so_far, 1000u);
  EXPECT_EQ(calls, 16u);  // ceil(1000 / 64)
  EXPECT_TRUE(in_order);
  fs::remove(p);
}

TEST(RunFit, ErrorsNameTheFile) {
  const auto one_row = write_log("gyro-run-fit-short-", line_log(1));
  auto fit = gyro::fit_run_log(one_row);
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().code, gyro::Errc::too_few_points);
  EXPECT_EQ(fit.error().message.rfind(one_row.string() + ": cannot fit the drift error", 0), 0u)
      << fit.error().message;
  fs::remove(one_row);

  const auto bad = write_log("gyro-run-fit-bad-", line_log(3) + "3,x,0\n");
  fit = gyro::fit_run_log(bad);
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().code, gyro::Errc::parse_error);
  EXPECT_NE(fit.error().message.find(bad.string() + ":9"), std::string::npos) << fit.error().message;
  fs::remove(bad);

  fit = gyro::fit_run_log("/nonexistent/gyro-run-fit.csv");
  ASSERT_FALSE(fit);
  EXPECT_EQ(fit.error().code, gyro::Errc::io_error);
}

TEST(RunFit, ACutLastLineIsAWarningNotAnError) {
  std::string text = line_log(10);
  text += "10,10,-3.";  // no line end
  const auto p = write_log("gyro-run-fit-cut-", text);
  auto fit = gyro::fit_run_log(p);
  ASSERT_TRUE(fit) << fit.error().message;
  EXPECT_EQ(fit->line.points, 10u);
  ASSERT_EQ(fit->warnings.size(), 1u);
  EXPECT_NE(fit->warnings[0].find("no line end"), std::string::npos);
  fs::remove(p);
}

}  // namespace
