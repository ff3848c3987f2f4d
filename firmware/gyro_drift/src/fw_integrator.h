// fw_integrator.h: the paper's equations (2)-(4) in fixed point.
//   (2) Z_calib(n) = Z_raw(n) - Z_bias          (deg/s after / 131)
//   (3) dt(n) = t_now(n) - t_prev(n)            (first pass: the time stored
//                                                when the bias was done)
//   (4) Yaw(n) = Yaw(n-1) + Z_calib(n) * dt(n), Yaw(0) = 0
// With bias_sum = sum of the N bias samples, the integrator accumulates
//   acc += (raw * N - bias_sum) * dt_us          (int64, units LSB * us / N)
// which is N times the exact integral of (raw - bias) in LSB * us: no
// floating-point rounding ever accumulates (the paper's future-work remark).
// The yaw is converted only when a frame is sent:
//   yaw_udeg = acc * 10 / (N * sensitivity_x10)   (rounded to nearest)
//   yaw_deg  = the same as a float, for the paper's binary16 frame.
// With FS_SEL = 0 the divisor is N * 131 (131 LSB per deg/s).
//
// Ranges: raw * N and bias_sum lie in (-2^31, 2^31), so their difference
// needs int64; a step is at most kMaxStepUs = 2^30 us long (a longer gap is
// clamped and flagged: the loop steps about every millisecond, so it only
// happens when the device stalled), so one increment is below 2^62, and acc
// is held within +-kAccLimit = 2^61 (saturated() then stays true until the
// next reset() or zero()). The int32 micro-degree yaw saturates at +-2147
// degrees (also saturated()). dt uses unsigned 32-bit subtraction, correct
// across the 71.6-minute wrap of micros().
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_INTEGRATOR_H
#define GYRO_FW_INTEGRATOR_H

#include <stdint.h>

namespace gyro {
namespace fw {

/// Fixed-point yaw integrator; see the file comment.
class Integrator {
 public:
  /// The longest step integrated as is (us); longer gaps are clamped to it.
  static const uint32_t kMaxStepUs = static_cast<uint32_t>(1) << 30;
  /// |acc| is held at or below this (LSB * us * N).
  static const int64_t kAccLimit = static_cast<int64_t>(1) << 61;

  /// An integrator at yaw 0 with bias 0 over N = 1, time 0, FS_SEL 0.
  Integrator();

  /// Starts from Yaw(0) = 0 with a bias of `bias_sum` / `samples` LSB
  /// (samples 1..65535; 0 is treated as 1), the time `t0_us` (micros()) as
  /// t_prev, and the sensitivity of `fs_sel` (0..3, gyro/wire.h).
  void reset(int32_t bias_sum, uint16_t samples, uint32_t t0_us, uint8_t fs_sel);

  /// Yaw = 0 now; keeps the bias and t_prev. Clears saturated().
  void zero();

  /// One step of equations (2)-(4): `raw_lsb` read at `now_us` (micros()).
  /// dt = now_us - t_prev (unsigned, wrap-safe), clamped to kMaxStepUs.
  void step(int16_t raw_lsb, uint32_t now_us);

  /// The accumulator: N * integral of (raw - bias) dt, in LSB * us.
  int64_t accumulator() const { return acc_; }
  /// Yaw in micro-degrees, rounded to nearest (ties away from zero),
  /// saturated to +-INT32_MAX.
  int32_t yaw_udeg() const;
  /// Yaw in degrees as a float (binary32 on the AVR and on the host),
  /// for the paper frame; relative error about 1e-7.
  float yaw_deg() const;
  /// True when acc hit kAccLimit, a step was clamped, or |yaw| exceeds the
  /// int32 micro-degree range.
  bool saturated() const;

  /// t_prev: the time (micros()) of the last step, or t0_us after reset().
  uint32_t last_us() const { return t_prev_us_; }
  /// Steps since reset().
  uint32_t steps() const { return steps_; }
  /// The bias sum and N given to reset().
  int32_t bias_sum() const { return bias_sum_; }
  uint16_t samples() const { return samples_; }

 private:
  /// N * sensitivity_x10: the divisor of acc * 10 (< 2^27).
  uint32_t divisor_x10() const;

  int64_t acc_;
  int32_t bias_sum_;
  uint32_t t_prev_us_;
  uint32_t steps_;
  uint16_t samples_;
  uint16_t sensitivity_x10_;
  bool clamped_;
};

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_INTEGRATOR_H
