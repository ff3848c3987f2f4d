// gyro/kalibr_imu_yaml.h: Kalibr's IMU configuration (imu.yaml) from the
// IEEE 952 terms of every gyro and accelerometer axis (gyro/noise_terms.h,
// gyro/accel_noise_terms.h): the four noise values in SI units, the update
// rate and the topic. The keys, the axes rule and the upper bounds:
// docs/allan.md, "Kalibr's imu.yaml".
//
//   gyro::KalibrInput in;
//   in.gyro = {{"gx_dps", fit_gx, curve_gx.points}, ...};
//   in.accel = {{"ax_g", fit_ax, curve_ax.points}, ...};
//   in.update_rate_hz = 1000;
//   auto k = gyro::kalibr_imu(in);
//   if (!k) return fail(k.error().message);
//   write(path, gyro::kalibr_imu_yaml(*k));
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/allan.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace gyro {

/// One axis: its column, the fit and the curve it was fitted to (the curve
/// gives the upper bound of a term the fit did not resolve).
struct KalibrAxis {
  std::string column;             ///< e.g. "gx_dps", "ax_g"
  NoiseFit fit;                   ///< gyro axes in deg/s units, accel axes in g units
  std::vector<AllanPoint> curve;  ///< adev (and ci_high) in the same unit
};

/// How the axes become one value: the worst axis (the largest value, the
/// default: Kalibr then trusts no axis more than it deserves) or their mean.
enum class KalibrAxes : std::uint8_t { worst, mean };

/// What kalibr_imu() takes.
struct KalibrInput {
  std::vector<KalibrAxis> gyro;    ///< at least one
  std::vector<KalibrAxis> accel;   ///< at least one
  double update_rate_hz = 0;       ///< > 0, finite
  std::string rostopic = "/imu0";  ///< non-empty, no blank, '#', quote or control character
  KalibrAxes axes = KalibrAxes::worst;
  std::string source;  ///< what was read (file names), for the comment
};

/// One of the four noise values and how it was found.
struct KalibrValue {
  double value = 0;  ///< SI unit of its key
  /// How it was found, one line for the comment: the axis (worst) or the
  /// axes (mean), and every axis where it is an upper bound.
  std::string how;
  bool upper_bound = false;  ///< on at least one axis used
};

/// The values of an imu.yaml: accelerometer_noise_density (m/s^2/sqrt(Hz),
/// from the accel axes' N), accelerometer_random_walk (m/s^3/sqrt(Hz), their
/// K), gyroscope_noise_density (rad/s/sqrt(Hz), the gyro axes' N),
/// gyroscope_random_walk (rad/s^2/sqrt(Hz), their K), update_rate (Hz,
/// 1 / the stream's interval) and rostopic (e.g. /imu0).
struct KalibrImu {
  KalibrValue accelerometer_noise_density, accelerometer_random_walk;
  KalibrValue gyroscope_noise_density, gyroscope_random_walk;
  double update_rate_hz = 0;
  std::string rostopic;
  KalibrAxes axes = KalibrAxes::worst;
  std::string source;
};

/// The largest value of `term` (angle_random_walk or rate_random_walk) the
/// curve allows: the term's line alone (N / sqrt(tau), K sqrt(tau / 3))
/// stays under the upper confidence limit ci_high of every point (the ADEV
/// where ci_high is not > 0), i.e. min over the points of ci_high * sqrt(tau)
/// or ci_high * sqrt(3 / tau). In the curve's unit; NaN for an empty curve
/// or another term.
double term_upper_bound(std::span<const AllanPoint> curve, NoiseTerm term) noexcept;

/// Whether `topic` can be written as the rostopic: non-empty, no blank,
/// control character, quote, ':' or '#' (which YAML would read otherwise).
/// invalid_argument saying so.
Result<void> check_kalibr_rostopic(std::string_view topic);

/// The four values, converted (deg -> rad, g -> m/s^2 with g0 =
/// 9.80665), the axes combined as `input.axes` says. A term the fit did not
/// resolve on an axis (usually the random walk of a short record) is not
/// taken as 0, which would tell Kalibr the bias never moves: that axis's
/// value is then its term_upper_bound(), and `how` says so.
/// invalid_argument: no gyro or no accel axis, update_rate_hz not > 0, a bad
/// rostopic, or a term neither resolved nor bounded (an empty curve).
Result<KalibrImu> kalibr_imu(const KalibrInput& input);

/// The file's text: Kalibr's keys, each with its unit, and the comment
/// (source, the axes rule, the upper bounds, the inflation users apply).
/// Nothing is inflated: the values are what the record measured.
/// Numbers in %.10g, enough to read back the values.
std::string kalibr_imu_yaml(const KalibrImu& imu);

}  // namespace gyro
