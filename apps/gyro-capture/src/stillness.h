// stillness.h: is a calibration still enough to use? The firmware reports
// the sample standard deviation of its N bias samples (CalibrationFrame
// spread_mlsb); a sensor that moved during the estimate shows a spread far
// above its own noise, and its bias would turn the motion into drift.
//
//   const double limit = default_max_stillness_sd_dps(id.dlpf_cfg);  // 0.283 at DLPF_CFG 2
//   if (stillness_sd_dps(cal, id.fs_sel) > limit) { /* recalibrate */ }
//
// docs/capture.md ("Moving calibrations") derives the default.
#pragma once

#include <cstdint>

#include "gyro/wire.h"

namespace gyro::capture {

/// The default limit is this many times the sensor's expected noise.
inline constexpr double kStillnessNoiseFactor = 4.0;

/// The standard deviation one still MPU6050 sample has at DLPF_CFG
/// `dlpf_cfg` (0..7), deg/s: the datasheet's rate-noise density through the
/// DLPF's bandwidth (gyro/sensor_model.h, white_sd_dps).
double expected_still_sd_dps(std::uint8_t dlpf_cfg) noexcept;

/// The default --max-stillness-sd-dps for a sensor at `dlpf_cfg`:
/// kStillnessNoiseFactor x expected_still_sd_dps(dlpf_cfg), deg/s.
double default_max_stillness_sd_dps(std::uint8_t dlpf_cfg) noexcept;

/// The calibration's stillness (spread_mlsb) in deg/s at full-scale range
/// `fs_sel` (0..3; the firmware's sensitivity, wire::sensitivity_x10).
double stillness_sd_dps(const wire::CalibrationFrame& cal, std::uint8_t fs_sel) noexcept;

}  // namespace gyro::capture
