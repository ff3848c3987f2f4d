// Kalibr's imu.yaml from the per-axis noise terms (see gyro/kalibr_imu_yaml.h).
#include "gyro/kalibr_imu_yaml.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "gyro/accel_noise_terms.h"

namespace gyro {
namespace {

/// One axis's value of `term` in its curve's unit, and whether it is the
/// upper bound (the fit did not resolve it).
struct AxisValue {
  double value = 0;
  bool bound = false;
};

AxisValue axis_value(const KalibrAxis& a, NoiseTerm term) {
  const auto i = static_cast<std::size_t>(term);
  if (a.fit.resolved[i]) {
    return {term == NoiseTerm::angle_random_walk ? a.fit.terms.angle_random_walk_dps_rthz
                                                 : a.fit.terms.rate_random_walk_dps_rts,
            false};
  }
  return {term_upper_bound(a.curve, term), true};
}

Result<KalibrValue> combine(std::span<const KalibrAxis> axes, NoiseTerm term, double factor, KalibrAxes how,
                            std::string_view what) {
  std::vector<AxisValue> v;
  std::vector<std::string> bounds;
  for (const KalibrAxis& a : axes) {
    v.push_back(axis_value(a, term));
    if (!(std::isfinite(v.back().value) && v.back().value >= 0.0)) {
      return make_error(
          Errc::invalid_argument,
          fmt::format("kalibr: {} of {} is neither fitted nor bounded (no curve)", what, a.column));
    }
    if (v.back().bound) bounds.push_back(a.column);
  }
  KalibrValue out;
  std::string bound_text;
  if (!bounds.empty()) {
    std::string names;
    for (const auto& b : bounds) names += (names.empty() ? "" : ", ") + b;
    bound_text = fmt::format(
        "; not resolved by the fit on {}, where the upper bound read from the curve is used (the "
        "largest value whose line stays under the curve's upper confidence limit)",
        names);
  }
  if (how == KalibrAxes::worst) {
    std::size_t worst = 0;
    for (std::size_t k = 1; k < v.size(); ++k)
      if (v[k].value > v[worst].value) worst = k;
    out.value = v[worst].value * factor;
    out.upper_bound = v[worst].bound;
    out.how = fmt::format("the worst axis, {}{}", axes[worst].column, bound_text);
  } else {
    double sum = 0;
    std::string names;
    for (std::size_t k = 0; k < v.size(); ++k) {
      sum += v[k].value;
      names += (names.empty() ? "" : ", ") + axes[k].column;
    }
    out.value = sum / static_cast<double>(v.size()) * factor;
    out.upper_bound = !bounds.empty();
    out.how = fmt::format("the mean of {}{}", names, bound_text);
  }
  return out;
}

}  // namespace

Result<void> check_kalibr_rostopic(std::string_view t) {
  const bool bad = t.empty() || std::any_of(t.begin(), t.end(), [](char c) {
                     const auto u = static_cast<unsigned char>(c);
                     return u <= 0x20 || u == 0x7f || c == '#' || c == '"' || c == '\'' || c == ':';
                   });
  if (!bad) return {};
  std::string shown;
  for (const char c : t) shown += static_cast<unsigned char>(c) < 0x20 || c == 0x7f ? '?' : c;
  return make_error(Errc::invalid_argument,
                    fmt::format("rostopic '{}' must be a non-empty topic name without blanks, quotes, ':' or "
                                "'#' (e.g. /imu0)",
                                shown));
}

double term_upper_bound(std::span<const AllanPoint> curve, NoiseTerm term) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  if (term != NoiseTerm::angle_random_walk && term != NoiseTerm::rate_random_walk) return kNaN;
  double best = std::numeric_limits<double>::infinity();
  for (const AllanPoint& p : curve) {
    if (!(p.tau_s > 0.0)) continue;
    const double high = p.ci_high_dps > 0.0 ? p.ci_high_dps : p.adev_dps;
    if (!(high > 0.0) || !std::isfinite(high)) continue;
    const double b =
        term == NoiseTerm::angle_random_walk ? high * std::sqrt(p.tau_s) : high * std::sqrt(3.0 / p.tau_s);
    best = std::min(best, b);
  }
  return std::isfinite(best) ? best : kNaN;
}

Result<KalibrImu> kalibr_imu(const KalibrInput& in) {
  if (in.gyro.empty() || in.accel.empty()) {
    return make_error(Errc::invalid_argument,
                      fmt::format("kalibr: imu.yaml needs gyro and accelerometer axes ({} gyro, {} accel)",
                                  in.gyro.size(), in.accel.size()));
  }
  if (!(in.update_rate_hz > 0.0) || !std::isfinite(in.update_rate_hz)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("kalibr: update rate {} Hz (must be > 0)", in.update_rate_hz));
  }
  if (auto t = check_kalibr_rostopic(in.rostopic); !t) {
    return make_error(Errc::invalid_argument, "kalibr: " + t.error().message);
  }
  constexpr double kDegToRad = std::numbers::pi / 180.0;
  KalibrImu k;
  auto set = [&](KalibrValue& dst, std::span<const KalibrAxis> axes, NoiseTerm t, double f,
                 std::string_view what) -> Result<void> {
    auto v = combine(axes, t, f, in.axes, what);
    if (!v) return std::move(v).error();
    dst = std::move(*v);
    return {};
  };
  if (auto r = set(k.accelerometer_noise_density, in.accel, NoiseTerm::angle_random_walk, kStandardGravity,
                   "the velocity random walk");
      !r)
    return r.error();
  if (auto r = set(k.accelerometer_random_walk, in.accel, NoiseTerm::rate_random_walk, kStandardGravity,
                   "the acceleration random walk");
      !r)
    return r.error();
  if (auto r = set(k.gyroscope_noise_density, in.gyro, NoiseTerm::angle_random_walk, kDegToRad,
                   "the angle random walk");
      !r)
    return r.error();
  if (auto r = set(k.gyroscope_random_walk, in.gyro, NoiseTerm::rate_random_walk, kDegToRad,
                   "the rate random walk");
      !r)
    return r.error();
  k.update_rate_hz = in.update_rate_hz;
  k.rostopic = in.rostopic;
  k.axes = in.axes;
  k.source = in.source;
  return k;
}

std::string kalibr_imu_yaml(const KalibrImu& k) {
  auto comment_safe = [](std::string s) {
    for (char& c : s)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) c = '?';
    return s;
  };
  std::string o;
  o += "# Kalibr IMU configuration (imu.yaml), written by gyro-report allan\n";
  if (!k.source.empty()) o += "# from the still record " + comment_safe(k.source) + "\n";
  o += fmt::format(
      "# Each noise value is {} (IEEE 952 fit of the Allan deviation per axis; --kalibr-axes {}).\n",
      k.axes == KalibrAxes::worst ? "the worst axis's (the largest), so that Kalibr trusts no axis too much"
                                  : "the mean over the axes",
      k.axes == KalibrAxes::worst ? "worst" : "mean");
  o += "# Densities from the white-noise part (the -1/2 slope), random walks from the +1/2 slope;\n"
       "# accelerometer g converted with g0 = 9.80665 m/s^2, gyro deg with pi/180.\n"
       "# The values are what the record measured, NOT inflated. A still bench record misses the\n"
       "# vibration, temperature changes and unmodelled effects of a real calibration run:\n"
       "# Kalibr users commonly multiply the noise densities by about 5 to 10 and the random\n"
       "# walks by about 10 before calibrating (docs/allan.md, \"Kalibr's imu.yaml\").\n";
  auto line = [&](std::string_view key, const KalibrValue& v, std::string_view unit) {
    std::string s = fmt::format("#   {}: {}\n", key, comment_safe(v.how));
    if (v.upper_bound) {
      s += fmt::format(
          "#   {} is an UPPER BOUND, not a measurement: the record is too short or too quiet for the\n"
          "#   fit to see this term (0 would tell Kalibr it does not exist); record longer to measure it.\n",
          key);
    }
    s += fmt::format("{}: {:.10g}  # {}\n", key, v.value, unit);
    return s;
  };
  o += "\n# Accelerometers\n";
  o += line("accelerometer_noise_density", k.accelerometer_noise_density, "m/s^2/sqrt(Hz)");
  o += line("accelerometer_random_walk", k.accelerometer_random_walk, "m/s^3/sqrt(Hz)");
  o += "\n# Gyroscopes\n";
  o += line("gyroscope_noise_density", k.gyroscope_noise_density, "rad/s/sqrt(Hz)");
  o += line("gyroscope_random_walk", k.gyroscope_random_walk, "rad/s^2/sqrt(Hz)");
  o += "\n";
  o += fmt::format("rostopic: {}  # the IMU topic of the bag (--kalibr-rostopic)\n", k.rostopic);
  o += fmt::format("update_rate: {:.10g}  # Hz, 1 / the stream's interval\n", k.update_rate_hz);
  return o;
}

}  // namespace gyro
