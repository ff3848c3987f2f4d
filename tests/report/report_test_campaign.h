// A small campaign with exact numbers for gyro_report_core's output and
// figure tests: N = 10 with two rounds, N = 100 with one (no standard
// error), every coefficient a short binary fraction, so every average,
// standard error and reduction below is exact.
//
//   N = 10:  rounds (0.5, 0.25, 0.75) and (0.25, 0.75, 1) as (intercept deg,
//            slope deg/s, R^2): average (0.375, 0.5, 0.875), standard error
//            (0.125, 0.25, 0.125), maximum slope 0.75;
//   N = 100: one round (0.125, 0.125, 0.5);
//   reduction 10 -> 100: average slope 75 %, maximum slope 83.33... %.
#pragma once

#include <gtest/gtest.h>

#include <vector>

#include "gyro/campaign.h"

namespace gyro::report::test {

inline Campaign small_campaign() {
  std::vector<RunFit> runs(3);
  runs[0] = {10, 1, 0.5, 0.25, 0.75, 4, "a.csv"};
  runs[1] = {10, 2, 0.25, 0.75, 1.0, 4, "=b.csv"};  // a source a spreadsheet would run as a formula
  runs[2] = {100, 1, 0.125, 0.125, 0.5, 3, "c.csv"};
  auto c = build_campaign(std::move(runs));
  EXPECT_TRUE(c) << c.error().message;
  return c ? std::move(*c) : Campaign{};
}

}  // namespace gyro::report::test
