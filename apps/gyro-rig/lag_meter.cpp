// The rig's lag meter (lag_meter.h): a sliding-window minimum.
#include "lag_meter.h"

#include <algorithm>

namespace gyro::rig {

void LagMeter::add(double wall_s, double lag_s) {
  while (!window_.empty() && window_.front().first < wall_s - kWindowS) window_.pop_front();
  if (!window_.empty()) max_rise_s_ = std::max(max_rise_s_, lag_s - window_.front().second);
  // Only a smaller lag can be the minimum of a later window: drop the others.
  while (!window_.empty() && window_.back().second >= lag_s) window_.pop_back();
  window_.emplace_back(wall_s, lag_s);
  max_lag_s_ = std::max(max_lag_s_, lag_s);
}

}  // namespace gyro::rig
