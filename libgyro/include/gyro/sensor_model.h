// gyro/sensor_model.h: the physics of a simulated MPU6050, seeded and
// reproducible. One model, three users: the virtual rig (apps/gyro-rig), the
// firmware's host tests and the report's Monte Carlo prediction. Pure: no
// clock, no I/O; time is simulated time handed in by the caller. What it
// simulates, each term's default and where the default comes from:
// docs/design.md, "What the model simulates".
//
//   gyro::SensorModel s(gyro::SensorConfig{}, /*seed=*/42);
//   s.advance_to_ns(5'000'000);          // 5 ms of simulated time
//   double z_dps = s.measured_dps(2);    // DLPF output, deg/s
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace gyro {

/// Small, fast, reproducible random numbers: xoshiro256** (Blackman and
/// Vigna) seeded through splitmix64. Bit-identical on every platform.
class Rng {
 public:
  /// Seeds the state from `seed` (any value, 0 included).
  explicit Rng(std::uint64_t seed) noexcept;
  /// The next 64 random bits.
  std::uint64_t next_u64() noexcept;
  /// Uniform in [0, 1), 53 bits of resolution.
  double uniform() noexcept;
  /// Standard normal (mean 0, standard deviation 1), polar method.
  double normal() noexcept;

  /// One step of splitmix64 on `state` (advances it, returns the output);
  /// public so tests can check it against the reference values.
  static std::uint64_t splitmix64(std::uint64_t& state) noexcept;

 private:
  std::array<std::uint64_t, 4> s_{};
  double spare_ = 0.0;
  bool has_spare_ = false;
};

/// Natural logarithm of x > 0 from + - * / only (reproducible everywhere);
/// accurate to a few ulp. Returns -inf for 0 and NaN for x < 0 or NaN.
double det_log(double x) noexcept;
/// e^x from + - * / only (reproducible everywhere); accurate to a few ulp
/// for |x| < 700; 0 below -745, +inf above 709.
double det_exp(double x) noexcept;

/// One segment of the commanded rotation: rate_dps on each axis (X, Y, Z)
/// for start_s <= t < end_s (simulated seconds). Overlapping segments add.
struct RotationSegment {
  double start_s = 0.0;              ///< segment start, s
  double end_s = 0.0;                ///< segment end (exclusive), s
  std::array<double, 3> rate_dps{};  ///< true angular rate, deg/s
};

/// Every parameter of the sensor's physics, with the documented defaults
/// (why each default is what it is: docs/design.md, "What the model
/// simulates").
struct SensorConfig {
  /// Constant zero-rate offset per axis (X, Y, Z), deg/s.
  std::array<double, 3> raw_bias_dps{4.535, 0.047, 1.122};
  /// White rate-noise density, deg/s/sqrt(Hz) (datasheet: 0.005).
  double noise_density_dps_rthz = 0.005;
  /// Standard deviation of the Gauss-Markov bias instability, deg/s.
  double bias_instability_dps = 0.004;
  /// Correlation time of the bias instability, s (> 0).
  double bias_tau_s = 30.0;
  /// Rate random walk, deg/s/sqrt(s).
  double rate_random_walk_dps_rts = 5e-5;
  /// Die temperature far from power-on, deg C.
  double temp_ambient_c = 25.3;
  /// Die temperature at t = 0, deg C (equal to ambient: no warm-up).
  double temp_start_c = 25.3;
  /// Warm-up time constant, s (> 0).
  double temp_tau_s = 120.0;
  /// Bias change per degree C away from temp_ref_c, deg/s/C (same on all axes).
  double temp_coeff_dps_per_c = 0.0;
  /// Temperature at which raw_bias_dps holds, deg C.
  double temp_ref_c = 25.3;
  /// Accelerometer white-noise density, g/sqrt(Hz) (datasheet: 400e-6).
  double accel_noise_density_g_rthz = 400e-6;
  /// Standard deviation of the accelerometer's Gauss-Markov bias
  /// instability, g (0: none, and no draws for it).
  double accel_bias_instability_g = 0.0;
  /// Correlation time of the accelerometer's bias instability, s (> 0).
  double accel_bias_tau_s = 30.0;
  /// Accelerometer bias random walk, g/sqrt(s) (= g/s/sqrt(Hz)); 0: none,
  /// and no draws for it.
  double accel_random_walk_g_rts = 0.0;
  /// Gravity as the accelerometer sees it at rest, g (X, Y, Z).
  std::array<double, 3> gravity_g{0.0, 0.0, 1.0};
  /// The commanded rotation (empty: still).
  std::vector<RotationSegment> rotation;
};

/// DLPF bandwidth of the gyro for CONFIG.DLPF_CFG (0..7, higher bits
/// ignored), Hz: 256, 188, 98, 42, 20, 10, 5, 3600.
double dlpf_bandwidth_hz(std::uint8_t dlpf_cfg) noexcept;

/// Standard deviation of one DLPF output sample of white noise of density
/// `density_dps_rthz` at DLPF_CFG `dlpf_cfg`: density * sqrt(2 B), deg/s.
double white_sd_dps(double density_dps_rthz, std::uint8_t dlpf_cfg) noexcept;

/// The sensor's physical state over simulated time. Time starts at 0 and only
/// moves forward in ticks of 125 us; the DLPF takes one step every tick (8 kHz,
/// DLPF_CFG 0 and 7) or every 8 ticks (1 kHz, the others). The same seed
/// gives the same numbers with any compiler, standard library and -march.
/// Copyable (a copy continues the same random sequence).
class SensorModel {
 public:
  /// The internal rate's period, ns (8 kHz).
  static constexpr std::uint64_t kTickNs = 125'000;
  /// Period of the slow processes (instability, random walk), ns.
  static constexpr std::uint64_t kSlowTickNs = 10'000'000;

  /// A sensor with `config` and `seed`, at t = 0, DLPF_CFG = 0. Parameters
  /// outside their domain (negative noise, tau <= 0) are clamped to the
  /// nearest valid value (0 noise, tau = 1e-3 s).
  SensorModel(SensorConfig config, std::uint64_t seed);

  /// Sets the DLPF configuration (CONFIG.DLPF_CFG, 0..7); takes effect from
  /// the next internal step.
  void set_dlpf(std::uint8_t dlpf_cfg) noexcept;
  /// The DLPF configuration in use.
  [[nodiscard]] std::uint8_t dlpf() const noexcept { return dlpf_cfg_; }

  /// Advances simulated time to t_ns (nanoseconds since t = 0), stepping the
  /// internal rate. An earlier time than now is ignored.
  void advance_to_ns(std::uint64_t t_ns) noexcept;
  /// advance_to_ns for seconds (t_s rounded to the nearest ns; negative: 0).
  void advance_to(double t_s) noexcept;
  /// Simulated time of the last internal step, ns.
  [[nodiscard]] std::uint64_t now_ns() const noexcept { return tick_ * kTickNs; }

  /// DLPF output of gyro axis 0..2 (X, Y, Z) at the last step, deg/s.
  [[nodiscard]] double measured_dps(int axis) const noexcept;
  /// True (commanded) rate of an axis at the last step, deg/s.
  [[nodiscard]] double true_rate_dps(int axis) const noexcept;
  /// Total bias of an axis at the last step (raw + instability + random
  /// walk + temperature), deg/s, without white noise.
  [[nodiscard]] double bias_dps(int axis) const noexcept;
  /// Die temperature at the last step, deg C.
  [[nodiscard]] double temperature_c() const noexcept;
  /// One accelerometer sample of axis 0..2 at the last step (gravity + bias
  /// instability + bias random walk + the DLPF's output of white noise,
  /// correlated with the axis's previous sample by the time between them),
  /// g. Draws one normal from the generator (not const).
  double draw_accel_g(int axis) noexcept;

  /// The configuration in use.
  [[nodiscard]] const SensorConfig& config() const noexcept { return config_; }

 private:
  void step() noexcept;
  void update_filter_constants() noexcept;

  SensorConfig config_;
  Rng rng_;
  std::uint64_t tick_ = 0;
  std::uint8_t dlpf_cfg_ = 0;
  std::uint64_t ticks_per_step_ = 1;  // 1 (8 kHz) or 8 (1 kHz)
  double alpha_ = 0.0;                // filter pole
  double sigma_in_ = 0.0;             // input white-noise sd per tick
  double gm_phi_ = 0.0;               // Gauss-Markov decay per slow tick
  double gm_sigma_ = 0.0;             // Gauss-Markov innovation sd per slow tick
  double rw_sigma_ = 0.0;             // random-walk step sd per slow tick
  std::array<double, 3> filtered_{};
  std::array<double, 3> instability_{};
  std::array<double, 3> walk_{};
  std::array<double, 3> true_rate_{};
  double accel_gm_phi_ = 0.0;    // accelerometer Gauss-Markov decay per slow tick
  double accel_gm_sigma_ = 0.0;  // its innovation sd per slow tick
  std::array<double, 3> accel_instability_{};
  double accel_rw_sigma_ = 0.0;  // accelerometer random-walk step sd per slow tick
  std::array<double, 3> accel_walk_{};
  std::array<double, 3> accel_noise_{};           // the DLPF's output at the last sample
  std::array<std::uint64_t, 3> accel_read_ns_{};  // when it was
  std::array<bool, 3> accel_read_{};              // a sample was drawn
};

}  // namespace gyro
