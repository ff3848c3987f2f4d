// lag_meter.h: how fast the rig's simulated clock fell behind the wall clock.
//
// Paced at real time, the rig runs the AVR flat out whenever it is behind;
// a loaded machine still makes it fall behind now and then. A constant lag
// changes no interval the PC measures; a lag that grows does: over a stretch
// of wall time the device's clock moves less than the PC's by as much as the
// lag grew. LagMeter keeps the most the lag grew within any window of
// kWindowS wall seconds (one poll interval of the paper's protocol: a reply
// window is shorter), the bound the capture tests compare against.
//
//   LagMeter m;
//   m.add(wall_s, wall_s - sim_s);   // at every pacing decision
//   double rise = m.max_rise_s();    // e.g. in the stats line
#pragma once

#include <deque>
#include <utility>

namespace gyro::rig {

class LagMeter {
 public:
  /// The window over which a rise is measured, wall seconds.
  static constexpr double kWindowS = 0.015;

  /// One observation: at wall time `wall_s` (non-decreasing from call to
  /// call) the simulated clock was `lag_s` behind the wall clock (negative:
  /// ahead).
  void add(double wall_s, double lag_s);
  /// The most the lag grew from any observation to a later one at most
  /// kWindowS later, s (0 before two observations, or when it never grew).
  [[nodiscard]] double max_rise_s() const noexcept { return max_rise_s_; }
  /// The largest lag observed, s.
  [[nodiscard]] double max_lag_s() const noexcept { return max_lag_s_; }

 private:
  std::deque<std::pair<double, double>> window_;  // (wall, lag), lags increasing: the sliding minimum
  double max_rise_s_ = 0.0;
  double max_lag_s_ = 0.0;
};

}  // namespace gyro::rig
