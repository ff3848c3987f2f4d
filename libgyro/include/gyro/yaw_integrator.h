// gyro/yaw_integrator.h: the firmware's yaw integrator, the paper's
// equations (2)-(4) in exact int64 fixed point, for both sides. Freestanding
// C++11 (only <stdint.h> and gyro/wire.h), so the Arduino sketch compiles this
// very file (exported into its src/gyro/, as gyro/wire.h) and libgyro's
// protocol replay (gyro/protocol_replay.h) integrates a recorded rate stream
// with the same arithmetic. The arithmetic and its ranges: docs/firmware.md,
// "What the firmware computes".
//
//   gyro::YawIntegrator in;
//   in.reset(bias_sum, N, t_done_us, 0);      // after the N-th bias sample
//   in.step(raw, now_us);                     // every loop pass
//   frame.yaw_udeg = in.yaw_udeg();           // or binary16_from_float(in.yaw_deg())
#ifndef GYRO_YAW_INTEGRATOR_H
#define GYRO_YAW_INTEGRATOR_H

#include <stdint.h>

#include "wire.h"

namespace gyro {

/// Fixed-point yaw integrator: acc += (raw * N - bias_sum) * dt_us in int64,
/// N times the exact integral of (raw - bias) in LSB * us, so no rounding
/// accumulates; the yaw is converted only when asked. Never fails.
class YawIntegrator {
 public:
  /// The longest step integrated as is (us); longer gaps are clamped to it
  /// and set saturated() (the loop steps about every millisecond, so only a
  /// stalled device gets there).
  static constexpr uint32_t kMaxStepUs = static_cast<uint32_t>(1) << 30;
  /// |acc| is held at or below this (LSB * us * N); reaching it sets
  /// saturated().
  static constexpr int64_t kAccLimit = static_cast<int64_t>(1) << 61;

  /// An integrator at yaw 0 with bias 0 over N = 1, time 0, FS_SEL 0.
  YawIntegrator()
      : acc_(0),
        bias_sum_(0),
        t_prev_us_(0),
        steps_(0),
        samples_(1),
        sensitivity_x10_(wire::sensitivity_x10(0)),
        clamped_(false) {}

  /// Starts from Yaw(0) = 0 with a bias of `bias_sum` / `samples` LSB
  /// (samples 1..65535; 0 is treated as 1), the time `t0_us` (micros()) as
  /// t_prev, and the sensitivity of `fs_sel` (0..3, gyro/wire.h). Clears
  /// saturated().
  void reset(int32_t bias_sum, uint16_t samples, uint32_t t0_us, uint8_t fs_sel) {
    acc_ = 0;
    bias_sum_ = bias_sum;
    samples_ = samples == 0 ? static_cast<uint16_t>(1) : samples;
    t_prev_us_ = t0_us;
    steps_ = 0;
    sensitivity_x10_ = wire::sensitivity_x10(fs_sel);
    clamped_ = false;
  }

  /// Yaw = 0 now; keeps the bias and t_prev. Clears saturated().
  void zero() {
    acc_ = 0;
    clamped_ = false;
  }

  /// One step of equations (2)-(4): `raw_lsb` read at `now_us` (micros()).
  /// dt = now_us - t_prev (unsigned, wrap-safe), clamped to kMaxStepUs.
  void step(int16_t raw_lsb, uint32_t now_us) {
    uint32_t dt_us = now_us - t_prev_us_;  // unsigned: correct across the wrap
    t_prev_us_ = now_us;
    ++steps_;
    if (dt_us > kMaxStepUs) {
      dt_us = kMaxStepUs;
      clamped_ = true;
    }
    // (2): N * (raw - bias) = raw * N - bias_sum, exact, |.| < 2^32.
    const int64_t calib = static_cast<int64_t>(raw_lsb) * samples_ - bias_sum_;
    // (4): |calib * dt| < 2^32 * 2^30 = 2^62; |acc| <= 2^61: no overflow.
    acc_ += calib * static_cast<int64_t>(dt_us);
    if (acc_ > kAccLimit) {
      acc_ = kAccLimit;
      clamped_ = true;
    } else if (acc_ < -kAccLimit) {
      acc_ = -kAccLimit;
      clamped_ = true;
    }
  }

  /// The accumulator: N * integral of (raw - bias) dt, in LSB * us.
  int64_t accumulator() const { return acc_; }

  /// Yaw in micro-degrees, acc * 10 / (N * sensitivity_x10) (acc / (131 N)
  /// at FS_SEL 0), rounded to nearest (ties away from zero), saturated to
  /// +-INT32_MAX (+-2147 deg).
  int32_t yaw_udeg() const {
    const bool negative = acc_ < 0;
    const uint64_t mag = static_cast<uint64_t>(negative ? -acc_ : acc_);
    if (mag >= static_cast<uint64_t>(kAccYawLimit)) return negative ? -kInt32Max : kInt32Max;
    // yaw_udeg = acc / (N * sens) = acc * 10 / (N * sens_x10), rounded.
    const uint64_t d = divisor_x10();
    const uint64_t q = (mag * 10u + d / 2u) / d;
    if (q > static_cast<uint64_t>(kInt32Max)) return negative ? -kInt32Max : kInt32Max;
    const int32_t v = static_cast<int32_t>(q);
    return negative ? -v : v;
  }

  /// Yaw in degrees as a float (binary32 on the AVR and on the host),
  /// for the paper frame; relative error about 1e-7.
  float yaw_deg() const {
    // acc * 10 / (N * sens_x10 * 1e6), in binary32.
    const float denom = static_cast<float>(divisor_x10()) * 1e5f;
    return static_cast<float>(acc_) / denom;
  }

  /// True when acc hit kAccLimit or a step was clamped (both until the next
  /// reset() or zero()), or while |yaw| exceeds the int32 micro-degree range.
  bool saturated() const {
    if (clamped_) return true;
    const uint64_t mag = static_cast<uint64_t>(acc_ < 0 ? -acc_ : acc_);
    if (mag >= static_cast<uint64_t>(kAccYawLimit)) return true;
    const uint64_t d = divisor_x10();
    return (mag * 10u + d / 2u) / d > static_cast<uint64_t>(kInt32Max);
  }

  /// t_prev: the time (micros()) of the last step, or t0_us after reset().
  uint32_t last_us() const { return t_prev_us_; }
  /// Steps since reset().
  uint32_t steps() const { return steps_; }
  /// The bias sum and N given to reset().
  int32_t bias_sum() const { return bias_sum_; }
  uint16_t samples() const { return samples_; }

 private:
  static constexpr int32_t kInt32Max = 2147483647;
  // |acc| at or above this gives |yaw_udeg| > INT32_MAX for every N and
  // FS_SEL (2^59 * 10 / (65535 * 1310) > 2^35), and acc * 10 < 2^63 below it.
  static constexpr int64_t kAccYawLimit = static_cast<int64_t>(1) << 59;

  /// N * sensitivity_x10: the divisor of acc * 10 (< 2^27).
  uint32_t divisor_x10() const { return static_cast<uint32_t>(samples_) * sensitivity_x10_; }

  int64_t acc_;
  int32_t bias_sum_;
  uint32_t t_prev_us_;
  uint32_t steps_;
  uint16_t samples_;
  uint16_t sensitivity_x10_;
  bool clamped_;
};

}  // namespace gyro

#endif  // GYRO_YAW_INTEGRATOR_H
