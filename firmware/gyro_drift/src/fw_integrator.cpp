// fw_integrator.cpp: see fw_integrator.h.
#include "fw_integrator.h"

#include "gyro/wire.h"

namespace gyro {
namespace fw {

namespace {
const int32_t kInt32Max = 2147483647;
// |acc| at or above this gives |yaw_udeg| > INT32_MAX for every N and
// FS_SEL (2^59 * 10 / (65535 * 1310) > 2^35), and acc * 10 < 2^63 below it.
const int64_t kAccYawLimit = static_cast<int64_t>(1) << 59;
}  // namespace

// Definitions of the in-class constants (needed when they are bound to a
// reference, e.g. by a test's EXPECT_EQ).
const uint32_t Integrator::kMaxStepUs;
const int64_t Integrator::kAccLimit;

Integrator::Integrator()
    : acc_(0),
      bias_sum_(0),
      t_prev_us_(0),
      steps_(0),
      samples_(1),
      sensitivity_x10_(wire::sensitivity_x10(0)),
      clamped_(false) {}

void Integrator::reset(int32_t bias_sum, uint16_t samples, uint32_t t0_us, uint8_t fs_sel) {
  acc_ = 0;
  bias_sum_ = bias_sum;
  samples_ = samples == 0 ? static_cast<uint16_t>(1) : samples;
  t_prev_us_ = t0_us;
  steps_ = 0;
  sensitivity_x10_ = wire::sensitivity_x10(fs_sel);
  clamped_ = false;
}

void Integrator::zero() {
  acc_ = 0;
  clamped_ = false;
}

void Integrator::step(int16_t raw_lsb, uint32_t now_us) {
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

uint32_t Integrator::divisor_x10() const {
  return static_cast<uint32_t>(samples_) * sensitivity_x10_;
}

int32_t Integrator::yaw_udeg() const {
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

float Integrator::yaw_deg() const {
  // acc * 10 / (N * sens_x10 * 1e6), in binary32.
  const float denom = static_cast<float>(divisor_x10()) * 1e5f;
  return static_cast<float>(acc_) / denom;
}

bool Integrator::saturated() const {
  if (clamped_) return true;
  const uint64_t mag = static_cast<uint64_t>(acc_ < 0 ? -acc_ : acc_);
  if (mag >= static_cast<uint64_t>(kAccYawLimit)) return true;
  const uint64_t d = divisor_x10();
  return (mag * 10u + d / 2u) / d > static_cast<uint64_t>(kInt32Max);
}

}  // namespace fw
}  // namespace gyro
