// stillness.h: the calibration-stillness review the report's outputs show
// (its rule and data stage are libgyro's gyro/calibration_stillness.h; the
// names are the report's too).
#pragma once

#include "gyro/calibration_stillness.h"

namespace gyro::report {

using gyro::kStillnessMinSamples;
using gyro::kStillnessRatio;
using gyro::review_stillness;
using gyro::RunStillness;
using gyro::stillness_rule_text;
using gyro::stillness_sentence;
using gyro::StillnessReview;
using gyro::StillnessVerdict;

}  // namespace gyro::report
