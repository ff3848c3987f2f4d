// gyro/sensor_model.cpp: the MPU6050 physics (docs/design.md, "What the model simulates").
#include "gyro/sensor_model.h"

#include <cmath>
#include <limits>
#include <utility>

// Reproducibility needs every multiply and add rounded on its own:
// libgyro/CMakeLists.txt compiles this file with -ffp-contract=off (GCC
// fuses across statements whatever the language mode; a pragma is not
// enough), and the pragma covers Clang builds that bypass it.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#endif

namespace gyro {

namespace {

// ln 2 split so that k * kLn2Hi is exact for |k| < 2^11 (fdlibm's constants).
constexpr double kLn2Hi = 6.93147180369123816490e-01;
constexpr double kLn2Lo = 1.90821492927058770002e-10;
constexpr double kLn2 = 0.69314718055994530942;
constexpr double kSqrtHalf = 0.70710678118654752440;
constexpr double kTwoPi = 6.28318530717958647693;
constexpr double kPi = 3.14159265358979323846;

std::uint64_t rotl(std::uint64_t x, int k) noexcept { return (x << k) | (x >> (64 - k)); }

}  // namespace

// --- Rng ---------------------------------------------------------------------

std::uint64_t Rng::splitmix64(std::uint64_t& state) noexcept {
  state += 0x9E3779B97F4A7C15ull;
  std::uint64_t z = state;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

Rng::Rng(std::uint64_t seed) noexcept {
  std::uint64_t st = seed;
  for (auto& word : s_) word = splitmix64(st);
}

std::uint64_t Rng::next_u64() noexcept {
  const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = rotl(s_[3], 45);
  return result;
}

double Rng::uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }

double Rng::normal() noexcept {
  if (has_spare_) {
    has_spare_ = false;
    return spare_;
  }
  for (;;) {
    const double u = 2.0 * uniform() - 1.0;
    const double v = 2.0 * uniform() - 1.0;
    const double s = u * u + v * v;
    if (s >= 1.0 || s == 0.0) continue;
    const double f = std::sqrt(-2.0 * det_log(s) / s);  // sqrt is IEEE exact
    spare_ = v * f;
    has_spare_ = true;
    return u * f;
  }
}

// --- deterministic log / exp ---------------------------------------------------

double det_log(double x) noexcept {
  if (std::isnan(x) || x < 0.0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e = 0;
  double m = std::frexp(x, &e);  // exact: m in [0.5, 1)
  if (m < kSqrtHalf) {
    m *= 2.0;
    --e;
  }
  // log(m) = 2 atanh(s), s = (m - 1) / (m + 1), |s| <= 0.1716.
  const double s = (m - 1.0) / (m + 1.0);
  const double s2 = s * s;
  double term = s;
  double sum = 0.0;
  for (int k = 0; k < 14; ++k) {
    sum += term / static_cast<double>(2 * k + 1);
    term *= s2;
  }
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (de * kLn2Lo + 2.0 * sum);
}

double det_exp(double x) noexcept {
  if (std::isnan(x)) return x;
  if (x > 709.78) return std::numeric_limits<double>::infinity();
  if (x < -745.2) return 0.0;
  const double k = std::floor(x / kLn2 + 0.5);     // floor is exact
  const double r = (x - k * kLn2Hi) - k * kLn2Lo;  // |r| <= ~0.35
  double term = 1.0;
  double sum = 1.0;
  for (int n = 1; n < 22; ++n) {
    term *= r / static_cast<double>(n);
    sum += term;
  }
  return std::ldexp(sum, static_cast<int>(k));  // exact scaling
}

// --- SensorModel ---------------------------------------------------------------

double dlpf_bandwidth_hz(std::uint8_t dlpf_cfg) noexcept {
  switch (dlpf_cfg & 7u) {
    case 0:
      return 256.0;
    case 1:
      return 188.0;
    case 2:
      return 98.0;
    case 3:
      return 42.0;
    case 4:
      return 20.0;
    case 5:
      return 10.0;
    case 6:
      return 5.0;
    default:
      return 3600.0;
  }
}

double white_sd_dps(double density_dps_rthz, std::uint8_t dlpf_cfg) noexcept {
  return density_dps_rthz * std::sqrt(2.0 * dlpf_bandwidth_hz(dlpf_cfg));
}

namespace {

SensorConfig clamped(SensorConfig c) {
  auto nonneg = [](double& v) {
    if (!(v >= 0.0)) v = 0.0;  // also catches NaN
  };
  auto positive = [](double& v) {
    if (!(v > 1e-3)) v = 1e-3;
  };
  nonneg(c.noise_density_dps_rthz);
  nonneg(c.bias_instability_dps);
  nonneg(c.rate_random_walk_dps_rts);
  nonneg(c.accel_noise_density_g_rthz);
  nonneg(c.accel_bias_instability_g);
  nonneg(c.accel_random_walk_g_rts);
  positive(c.accel_bias_tau_s);
  positive(c.bias_tau_s);
  positive(c.temp_tau_s);
  return c;
}

}  // namespace

SensorModel::SensorModel(SensorConfig config, std::uint64_t seed)
    : config_(clamped(std::move(config))), rng_(seed) {
  const double dt_slow_s = static_cast<double>(kSlowTickNs) * 1e-9;
  gm_phi_ = det_exp(-dt_slow_s / config_.bias_tau_s);
  gm_sigma_ = config_.bias_instability_dps * std::sqrt(1.0 - gm_phi_ * gm_phi_);
  rw_sigma_ = config_.rate_random_walk_dps_rts * std::sqrt(dt_slow_s);
  update_filter_constants();
  // Start in the stationary state: no filter transient, the instability
  // already at its steady spread.
  const double sigma_out = white_sd_dps(config_.noise_density_dps_rthz, dlpf_cfg_);
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(a);
    instability_[i] = config_.bias_instability_dps * rng_.normal();
  }
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(a);
    true_rate_[i] = 0.0;
    for (const RotationSegment& seg : config_.rotation) {
      if (0.0 >= seg.start_s && 0.0 < seg.end_s) true_rate_[i] += seg.rate_dps[i];
    }
    filtered_[i] = true_rate_[i] + bias_dps(a) + sigma_out * rng_.normal();
  }
  if (config_.accel_bias_instability_g > 0.0) {  // else no draws: the old streams
    accel_gm_phi_ = det_exp(-dt_slow_s / config_.accel_bias_tau_s);
    accel_gm_sigma_ = config_.accel_bias_instability_g * std::sqrt(1.0 - accel_gm_phi_ * accel_gm_phi_);
    for (double& b : accel_instability_) b = config_.accel_bias_instability_g * rng_.normal();
  }
  accel_rw_sigma_ = config_.accel_random_walk_g_rts * std::sqrt(dt_slow_s);
}

void SensorModel::update_filter_constants() noexcept {
  // A first-order low-pass whose equivalent noise bandwidth (pi/2 times its
  // corner) is the DLPF bandwidth B: corner 2B/pi. Fed with white noise of
  // two-sided density Nd^2, its output has variance Nd^2 * 2B and its
  // low-frequency density stays Nd^2 (so the angle random walk is Nd).
  const double bw_hz = dlpf_bandwidth_hz(dlpf_cfg_);
  // The gyro's internal rate: 8 kHz without the DLPF (0 and 7), else 1 kHz.
  ticks_per_step_ = (dlpf_cfg_ == 0 || dlpf_cfg_ == 7) ? 1u : 8u;
  const double fs_hz = 1e9 / static_cast<double>(kTickNs * ticks_per_step_);
  const double corner_hz = 2.0 * bw_hz / kPi;
  alpha_ = det_exp(-kTwoPi * corner_hz / fs_hz);
  // y += (1 - a)(x - y): Var(y) = Var(x) (1 - a) / (1 + a).
  const double sigma_out = white_sd_dps(config_.noise_density_dps_rthz, dlpf_cfg_);
  sigma_in_ = sigma_out * std::sqrt((1.0 + alpha_) / (1.0 - alpha_));
}

void SensorModel::set_dlpf(std::uint8_t dlpf_cfg) noexcept {
  dlpf_cfg_ = static_cast<std::uint8_t>(dlpf_cfg & 7u);
  update_filter_constants();
}

void SensorModel::step() noexcept {
  ++tick_;
  const std::uint64_t t_ns = tick_ * kTickNs;
  const bool slow = t_ns % kSlowTickNs == 0;
  if (!slow && tick_ % ticks_per_step_ != 0) return;  // between two internal samples
  if (slow) {
    for (std::size_t i = 0; i < 3; ++i) {
      instability_[i] = gm_phi_ * instability_[i] + gm_sigma_ * rng_.normal();
      walk_[i] += rw_sigma_ * rng_.normal();
    }
    if (config_.accel_bias_instability_g > 0.0) {
      for (double& b : accel_instability_) b = accel_gm_phi_ * b + accel_gm_sigma_ * rng_.normal();
    }
    if (config_.accel_random_walk_g_rts > 0.0) {
      for (double& w : accel_walk_) w += accel_rw_sigma_ * rng_.normal();
    }
  }
  const double t_s = static_cast<double>(t_ns) / 1e9;
  for (int a = 0; a < 3; ++a) {
    const auto i = static_cast<std::size_t>(a);
    double rate = 0.0;
    for (const RotationSegment& seg : config_.rotation) {
      if (t_s >= seg.start_s && t_s < seg.end_s) rate += seg.rate_dps[i];
    }
    true_rate_[i] = rate;
    const double x = rate + bias_dps(a) + sigma_in_ * rng_.normal();
    filtered_[i] += (1.0 - alpha_) * (x - filtered_[i]);
  }
}

void SensorModel::advance_to_ns(std::uint64_t t_ns) noexcept {
  const std::uint64_t target_tick = t_ns / kTickNs;
  while (tick_ < target_tick) step();
}

void SensorModel::advance_to(double t_s) noexcept {
  if (!(t_s > 0.0)) return;
  advance_to_ns(static_cast<std::uint64_t>(std::llround(t_s * 1e9)));
}

double SensorModel::measured_dps(int axis) const noexcept {
  return filtered_[static_cast<std::size_t>(axis % 3)];
}

double SensorModel::true_rate_dps(int axis) const noexcept {
  return true_rate_[static_cast<std::size_t>(axis % 3)];
}

double SensorModel::temperature_c() const noexcept {
  const double t_s = static_cast<double>(now_ns()) / 1e9;
  return config_.temp_ambient_c +
         (config_.temp_start_c - config_.temp_ambient_c) * det_exp(-t_s / config_.temp_tau_s);
}

double SensorModel::bias_dps(int axis) const noexcept {
  const auto i = static_cast<std::size_t>(axis % 3);
  double b = config_.raw_bias_dps[i] + instability_[i] + walk_[i];
  if (config_.temp_coeff_dps_per_c != 0.0) {
    b += config_.temp_coeff_dps_per_c * (temperature_c() - config_.temp_ref_c);
  }
  return b;
}

double SensorModel::draw_accel_g(int axis) noexcept {
  const auto i = static_cast<std::size_t>(axis % 3);
  const double sigma = white_sd_dps(config_.accel_noise_density_g_rthz, dlpf_cfg_);
  // The DLPF's output (a first-order low-pass of equivalent noise bandwidth
  // B: correlation time 1 / (4 B)) sampled now: an exact step over the time
  // since this axis's last sample, from the stationary state at the first.
  const double e = rng_.normal();
  const std::uint64_t now = now_ns();
  if (!accel_read_[i]) {
    accel_noise_[i] = sigma * e;
    accel_read_[i] = true;
  } else {
    const double dt_s = static_cast<double>(now - accel_read_ns_[i]) * 1e-9;
    const double phi = det_exp(-dt_s * 4.0 * dlpf_bandwidth_hz(dlpf_cfg_));
    accel_noise_[i] = phi * accel_noise_[i] + sigma * std::sqrt(1.0 - phi * phi) * e;
  }
  accel_read_ns_[i] = now;
  return config_.gravity_g[i] + accel_instability_[i] + accel_walk_[i] + accel_noise_[i];
}

}  // namespace gyro
