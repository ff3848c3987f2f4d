// gyro-rig --rotate START:END:RATE: a segment of the commanded rotation
// about Z (gyro/sensor_model.h's RotationSegment) from its option text.
//
//   auto seg = gyro::rig::parse_rotation("10:20:90");  // 90 deg/s from 10 s to 20 s
//   if (!seg) return usage(seg.error().message);
//   config.rotation.push_back(*seg);
#pragma once

#include <string_view>

#include "gyro/result.h"
#include "gyro/sensor_model.h"

namespace gyro::rig {

/// START:END:RATE (simulated seconds, deg/s about Z; blanks around the
/// numbers allowed) with 0 <= START < END and every number finite. Anything
/// else is an invalid_argument error naming --rotate and quoting `text`
/// with its control characters escaped.
Result<RotationSegment> parse_rotation(std::string_view text);

}  // namespace gyro::rig
