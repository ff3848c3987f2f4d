// fit, 1e8 points: StreamingLineFit against a closed-form exact reference
// (the other fit tests are in tests/unit/test_fit.cpp; this one is a binary
// of its own, labelled "slow", because it takes several seconds in a
// Debug+ASan build).
#include "gyro/fit.h"

#include <gtest/gtest.h>

#include "../unit/fit_reference.h"

#include <cmath>
#include <cstdint>

namespace {

using gyro::LinearFit;

using gyro_test::AlternatingLine;
using gyro_test::near_rel;

LinearFit must(const gyro::Result<LinearFit>& r) {
  EXPECT_TRUE(r.ok()) << (r.ok() ? "" : r.error().message);
  return r.ok() ? *r : LinearFit{NAN, NAN, NAN, 0};
}

TEST(FitLarge, HundredMillionStreamedPointsMatchClosedForm) {
  // setup: 1e8 points 15 ms apart (t up to 1.5e6 s), paper-like line
  // y = 0.0366 + 0.0198 t with +-0.07 deg alternating noise. The doubles fed
  // to the fit are the exact values rounded once (relative 1e-16), far below
  // the 1e-9 checked here.
  const AlternatingLine line{0.0L, 0.015L, 0.0366L, 0.0198L, 0.07L, 100'000'000};
  const auto exact = line.exact();
  // act
  gyro::StreamingLineFit s;
  for (std::uint64_t i = 0; i < line.n; ++i) {
    const double ti = 0.015 * static_cast<double>(i);
    s.add(ti, 0.0366 + 0.0198 * ti + ((i & 1u) ? -0.07 : 0.07));
  }
  const LinearFit f = must(s.result());
  // check
  EXPECT_TRUE(near_rel("slope", f.slope, exact.slope, 1e-9));
  EXPECT_TRUE(near_rel("intercept", f.intercept, exact.intercept, 1e-9));
  EXPECT_TRUE(near_rel("r2", f.r2, exact.r2, 1e-9));
  EXPECT_EQ(f.points, line.n);
}

}  // namespace
