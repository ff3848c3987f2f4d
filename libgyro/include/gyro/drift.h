// gyro/drift.h: the drift error of one reading.
//
// The paper's sensor never moves, so the ideal angle is 0 deg and every
// degree the integrated yaw shows is error. The drift error of a reading is
// the absolute difference between the yaw the device reports and the angle
// it should report (the target), in degrees:
//
//   drift_error_deg(yaw_deg, target_deg) = |yaw_deg - target_deg|
//
// gyro-report fits a straight line to the drift error against time (see
// gyro/fit.h); the slope (deg/s) is the drift rate the paper tabulates.
//
//   double e = gyro::drift_error_deg(-0.25);        // 0.25 deg
//   double f = gyro::drift_error_deg(89.5, 90.0);   // 0.5 deg
#pragma once

#include <cmath>

namespace gyro {

/// The drift error |yaw_deg - target_deg| in degrees. Never fails: a NaN or
/// infinite input gives NaN or +inf, which the fit then reports as an error.
[[nodiscard]] inline double drift_error_deg(double yaw_deg, double target_deg = 0.0) noexcept {
  return std::fabs(yaw_deg - target_deg);
}

}  // namespace gyro
