// allan_noise_id.h (internal): the noise type of every point of an Allan
// curve, read from the curve's own local slopes (AllanOptions::auto_noise);
// the EDF of each point depends on it (allan_edf, gyro/allan.h).
#pragma once

#include <vector>

#include "gyro/allan.h"

namespace gyro::detail {

/// Sets AllanPoint::noise of every point of `pts` (tau increasing, adev_dps,
/// terms and m filled in): from its smoothed local slope, lone jumps
/// smoothed out, white phase only at the short end (see the .cpp).
void identify_noise(std::vector<AllanPoint>& pts);

}  // namespace gyro::detail
