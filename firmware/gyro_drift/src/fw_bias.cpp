// fw_bias.cpp: see fw_bias.h.
#include "fw_bias.h"

namespace gyro {
namespace fw {

BiasEstimator::BiasEstimator() : samples_(0), count_(0), sum_(0), sum_sq_(0) {}

void BiasEstimator::start(uint16_t samples) {
  samples_ = samples == 0 ? static_cast<uint16_t>(1) : samples;
  count_ = 0;
  sum_ = 0;
  sum_sq_ = 0;
}

bool BiasEstimator::add(int16_t raw_lsb) {
  if (samples_ == 0 || count_ >= samples_) return false;
  const int32_t r = raw_lsb;
  sum_ += r;
  sum_sq_ += static_cast<uint64_t>(r * static_cast<int64_t>(r));
  ++count_;
  return count_ == samples_;
}

uint32_t isqrt64(uint64_t v) {
  uint64_t result = 0;
  uint64_t bit = static_cast<uint64_t>(1) << 62;
  while (bit > v) bit >>= 2;
  while (bit != 0) {
    if (v >= result + bit) {
      v -= result + bit;
      result = (result >> 1) + bit;
    } else {
      result >>= 1;
    }
    bit >>= 2;
  }
  return static_cast<uint32_t>(result);
}

uint32_t BiasEstimator::spread_mlsb() const {
  if (count_ < 2) return 0;
  const uint64_t n = count_;
  // n * sum(x^2) - (sum x)^2 = n (n - 1) * variance; both terms < 2^62.
  const int64_t s = sum_;
  const uint64_t sum_sq_of_sum = static_cast<uint64_t>(s * s);
  const uint64_t num = n * sum_sq_ - sum_sq_of_sum;  // >= 0 (Cauchy-Schwarz)
  const uint64_t den = n * (n - 1);                   // < 2^32
  // variance * 1e6 without overflow: quotient and remainder separately.
  const uint64_t q = num / den;                       // <= 2^30: fits * 1e6
  const uint64_t r = num % den;                       // < 2^32: r * 1e6 < 2^52
  const uint64_t million = 1000000u;
  const uint64_t var_x1e6 = q * million + (r * million) / den;
  return isqrt64(var_x1e6);
}

}  // namespace fw
}  // namespace gyro
