// fw_bias.h: the bias estimate of the paper's equation (1),
//   Z_bias = (1/N) * sum_{i=1..N} Z_raw(i),
// kept in integers: the estimator holds the exact sum of the N raw samples
// (int32: |sum| <= 65535 * 32768 < 2^31) and never divides it; the integrator
// (fw_integrator.h) works with N * raw - sum, so the bias is exact to the
// last LSB/N. It also measures how still the sensor was: the sample standard
// deviation (n - 1) of the N samples, from the exact integer sum of squares
// (uint64: <= 65535 * 2^30 < 2^46), in milli-LSB, so the PC can reject a
// calibration made while the sensor moved.
//
// Timing is not its business: fw_device.cpp feeds it one sample every
// interval_us (a state machine, so the protocol keeps answering).
//
// Freestanding C++11, no Arduino headers.
#ifndef GYRO_FW_BIAS_H
#define GYRO_FW_BIAS_H

#include <stdint.h>

namespace gyro {
namespace fw {

/// Accumulates N raw Z samples; see the file comment.
class BiasEstimator {
 public:
  /// An estimator with no estimate running (done() is false, samples() 0).
  BiasEstimator();

  /// Starts an estimate over `samples` raw values (1..65535; 0 is treated as
  /// 1). Forgets any previous estimate.
  void start(uint16_t samples);

  /// Adds one raw sample (LSB). Returns true when this sample completed the
  /// estimate. Samples beyond N are ignored (and return false).
  bool add(int16_t raw_lsb);

  /// True once N samples have been added.
  bool done() const { return samples_ != 0 && count_ == samples_; }
  /// N of the running or finished estimate.
  uint16_t samples() const { return samples_; }
  /// Samples added so far.
  uint16_t count() const { return count_; }
  /// Exact sum of the samples added so far (LSB); bias = sum() / samples().
  int32_t sum() const { return sum_; }

  /// Sample standard deviation (divisor n - 1) of the samples added so far,
  /// in milli-LSB, rounded down (exact integer arithmetic: floor of
  /// sqrt(floor(variance * 1e6))). 0 with fewer than 2 samples.
  uint32_t spread_mlsb() const;

 private:
  uint16_t samples_;
  uint16_t count_;
  int32_t sum_;
  uint64_t sum_sq_;
};

/// floor(sqrt(v)) for any 64-bit v (bitwise method; no floating point).
uint32_t isqrt64(uint64_t v);

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_BIAS_H
