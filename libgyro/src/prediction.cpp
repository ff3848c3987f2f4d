// Drift-slope prediction: closed form, Monte Carlo on the shared sensor
// model, and the choice of N (see gyro/prediction.h).
#include "gyro/prediction.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "gyro/mpu6050.h"

namespace gyro {
namespace {

constexpr double kPi = std::numbers::pi;

bool finite_nonneg(double v) { return std::isfinite(v) && v >= 0.0; }

Result<void> check_terms(const NoiseTerms& t) {
  // The five IEEE terms; the Gauss-Markov sd has its own message below.
  const auto values = noise_term_values(t);
  for (std::size_t k = 0; k < static_cast<std::size_t>(NoiseTerm::gauss_markov); ++k)
    if (!finite_nonneg(values[k]))
      return make_error(Errc::invalid_argument, "noise terms must be finite and >= 0");
  if (!t.gauss_markov.valid())
    return make_error(Errc::invalid_argument, "Gauss-Markov bias: sd must be >= 0 and tau_s > 0");
  return {};
}

Result<void> check_protocol(const DriftProtocol& p) {
  if (p.samples < 1)
    return make_error(Errc::invalid_argument, fmt::format("samples must be >= 1, got {}", p.samples));
  if (p.readings < 2)
    return make_error(Errc::invalid_argument, fmt::format("readings must be >= 2, got {}", p.readings));
  if (p.rounds < 1)
    return make_error(Errc::invalid_argument, fmt::format("rounds must be >= 1, got {}", p.rounds));
  if (!(std::isfinite(p.sample_interval_s) && p.sample_interval_s > 0.0) ||
      !(std::isfinite(p.reading_interval_s) && p.reading_interval_s > 0.0))
    return make_error(Errc::invalid_argument, "sample and reading intervals must be finite and > 0");
  if (!finite_nonneg(p.dlpf_bandwidth_hz))
    return make_error(Errc::invalid_argument, "dlpf_bandwidth_hz must be finite and >= 0");
  return {};
}

/// Variance of the bias estimate's error from white noise alone, (deg/s)^2.
double white_bias_variance(double n_coef, double samples, double dt, double bw_hz) {
  const double wait = samples * dt;
  if (bw_hz <= 0.0) return n_coef * n_coef / wait;
  // Mean of n samples of an exponentially correlated process:
  // var_s / n^2 * (n + 2 sum_{k=1}^{n-1} (n - k) rho^k), rho = exp(-4 B dt).
  const double x = 4.0 * bw_hz * dt;
  const double rho = std::exp(-x);
  const double one_minus_rho = -std::expm1(-x);
  const double one_minus_rho_n = -std::expm1(-x * samples);
  const double sum = rho * (samples * one_minus_rho - one_minus_rho_n) / (one_minus_rho * one_minus_rho);
  const double var_s = 2.0 * bw_hz * n_coef * n_coef;
  return var_s / (samples * samples) * (samples + 2.0 * sum);
}

/// The Gaussian model of yaw(t): error-rate variance, and the pieces of
/// Var(yaw) and E[yaw].
struct YawModel {
  double n2 = 0, k2 = 0, q2 = 0, r = 0, wait = 0;
  double var_e = 0;               ///< variance of the constant rate error after calibration
  double gm_var = 0, gm_tau = 1;  ///< Gauss-Markov bias: sd^2, correlation time
  /// 1 - e^{-T/tau} and Var(g_hat) / sd^2 (constants of every gm_cov pair).
  double gm_one_minus_eT = 0, gm_var_hat = 0;
  double mean(double t) const { return r * (t * t / 2.0 + wait * t / 2.0); }
  double var(double t) const { return n2 * t + var_e * t * t + k2 * t * t * t / 3.0 + q2 + gm_cov(t, t); }
  /// Cov(yaw(s), yaw(t)) for s <= t, s != t (no Q: readings are independent).
  double cov(double s, double t) const {
    return var_e * s * t + n2 * s + k2 * (s * s * t / 2.0 - s * s * s / 6.0) + gm_cov(s, t);
  }
  /// cov(s, t) with es = e^{-s/tau}, et = e^{-t/tau} given (no exp per pair:
  /// the closed form's sd takes readings^2 / 2 of them).
  double cov(double s, double t, double es, double et) const {
    return var_e * s * t + n2 * s + k2 * (s * s * t / 2.0 - s * s * s / 6.0) + gm_cov(s, t, es, et);
  }
  /// Var(g(0) - g_hat): the Gauss-Markov part of the rate error at t = 0.
  double gm_rate_error_var() const {
    if (gm_var <= 0.0) return 0.0;
    const double tau = gm_tau, tt = wait;
    const double var_hat = 2.0 * tau * tau * (tt / tau + std::expm1(-tt / tau)) / (tt * tt);
    return gm_var * (1.0 - 2.0 * tau * -std::expm1(-tt / tau) / tt + var_hat);
  }
  /// Gauss-Markov part of Cov(yaw(a), yaw(b)), a <= b: yaw gets
  /// int_0^t (g(s) - g_hat) ds with g_hat the average of g over [-T, 0].
  double gm_cov(double a, double b) const {
    if (gm_var <= 0.0) return 0.0;
    return gm_cov(a, b, std::exp(-a / gm_tau), std::exp(-b / gm_tau));
  }
  double gm_cov(double a, double b, double ea, double eb) const {
    if (gm_var <= 0.0) return 0.0;
    const double tau = gm_tau, tt = wait;
    const double eba = ea > 1e-200 ? eb / ea : std::exp(-(b - a) / tau);
    const double c_ab = 2.0 * tau * a - tau * tau * (1.0 - ea - eb + eba);  // int_0^a int_0^b e^-|s-u|/tau
    const double eT = gm_one_minus_eT, var_hat = gm_var_hat;
    const double cross_a = tau * tau * (1.0 - ea) * eT / tt;  // Cov(int_0^a g, g_hat) / sd^2
    const double cross_b = tau * tau * (1.0 - eb) * eT / tt;
    return gm_var * (c_ab - b * cross_a - a * cross_b + a * b * var_hat);
  }
};

YawModel make_model(const NoiseTerms& terms, const DriftProtocol& p) {
  YawModel m;
  const GaussMarkovBias& gm = terms.gauss_markov;
  const double n = terms.angle_random_walk_dps_rthz;
  const double k = terms.rate_random_walk_dps_rts;
  const double b = terms.bias_instability_dps;
  m.n2 = n * n;
  m.k2 = k * k;
  m.q2 = terms.quantization_deg * terms.quantization_deg;
  m.r = terms.rate_ramp_dps2;
  m.wait = static_cast<double>(p.samples) * p.sample_interval_s;
  m.var_e = white_bias_variance(n, static_cast<double>(p.samples), p.sample_interval_s, p.dlpf_bandwidth_hz) +
            m.k2 * m.wait / 3.0 + 4.0 * std::numbers::ln2 / kPi * b * b;
  m.gm_var = gm.sd_dps * gm.sd_dps;
  m.gm_tau = gm.tau_s > 0.0 ? gm.tau_s : 1.0;
  if (m.wait > 0.0) {
    m.gm_one_minus_eT = -std::expm1(-m.wait / m.gm_tau);
    m.gm_var_hat =
        2.0 * m.gm_tau * m.gm_tau * (m.wait / m.gm_tau + std::expm1(-m.wait / m.gm_tau)) / (m.wait * m.wait);
  }
  return m;
}

/// Folded-normal mean E|X|, X ~ N(mu, var).
double folded_mean(double mu, double var) {
  if (var <= 0.0) return std::fabs(mu);
  const double sd = std::sqrt(var);
  return sd * std::sqrt(2.0 / kPi) * std::exp(-mu * mu / (2.0 * var)) +
         mu * std::erf(mu / (sd * std::sqrt(2.0)));
}

/// Least-squares slope weights c_i for t_i = i * dt, i = 1..m.
std::vector<double> slope_weights(int m, double dt) {
  std::vector<double> c(static_cast<std::size_t>(m));
  const double mean_i = (static_cast<double>(m) + 1.0) / 2.0;
  double sxx = 0;
  for (int i = 1; i <= m; ++i) sxx += (i - mean_i) * (i - mean_i);
  for (int i = 1; i <= m; ++i) c[static_cast<std::size_t>(i - 1)] = (i - mean_i) / (sxx * dt);
  return c;
}

double mean_slope(const YawModel& model, const DriftProtocol& p, const std::vector<double>& c) {
  double s = 0;
  for (int i = 1; i <= p.readings; ++i) {
    const double t = i * p.reading_interval_s;
    s += c[static_cast<std::size_t>(i - 1)] * folded_mean(model.mean(t), model.var(t));
  }
  return s;
}

/// The type-7 quantile (linear between order statistics) of sorted values.
double sorted_quantile(const std::vector<double>& sorted, double p) {
  const double h = std::clamp(p, 0.0, 1.0) * static_cast<double>(sorted.size() - 1);
  const auto lo = static_cast<std::size_t>(std::floor(h));
  if (lo + 1 >= sorted.size()) return sorted.back();
  return sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo]);
}

/// E[max of r draws without replacement] from sorted values:
/// sum_i C(i-1, r-1) / C(K, r) x_(i).
double sorted_expected_max(const std::vector<double>& sorted, int r) {
  const auto kk = static_cast<int>(sorted.size());
  const double log_ckr = std::lgamma(kk + 1.0) - std::lgamma(r + 1.0) - std::lgamma(kk - r + 1.0);
  double emax = 0;
  for (int i = r; i <= kk; ++i) {
    const double log_w = std::lgamma(static_cast<double>(i)) - std::lgamma(static_cast<double>(r)) -
                         std::lgamma(static_cast<double>(i - r + 1)) - log_ckr;
    emax += std::exp(log_w) * sorted[static_cast<std::size_t>(i - 1)];
  }
  return emax;
}

/// One exact step of length dt of a Gauss-Markov process g (sd^2 var, time
/// constant tau) and of its integral over the step, given g at the start:
/// the innovations h(dt) and int_0^dt h are jointly Gaussian.
struct GaussMarkovStep {
  double phi = 1, one_minus_phi = 0, tau = 1;  ///< e^{-dt/tau}, 1 - phi
  double sd_g = 0, gain = 0, sd_i = 0;         ///< sd of h(dt); E[int h | h(dt)] / h(dt); residual sd
  GaussMarkovStep(double var, double tau_s, double dt) : tau(tau_s) {
    one_minus_phi = -std::expm1(-dt / tau);
    phi = 1.0 - one_minus_phi;
    const double vg = var * one_minus_phi * (1.0 + phi);
    const double vi =
        var * (2.0 * tau * dt - 2.0 * tau * tau * one_minus_phi - tau * tau * one_minus_phi * one_minus_phi);
    const double c = var * tau * one_minus_phi * one_minus_phi;
    sd_g = std::sqrt(std::max(0.0, vg));
    gain = vg > 0.0 ? c / vg : 0.0;
    sd_i = std::sqrt(std::max(0.0, vi - gain * c));
  }
};

}  // namespace

NoiseTerms datasheet_noise_terms() noexcept {
  NoiseTerms t;
  t.angle_random_walk_dps_rthz = 0.005;
  return t;
}

Result<SlopeMoments> predict_slope_closed_form(const NoiseTerms& terms, const DriftProtocol& protocol,
                                               bool with_sd) {
  if (auto r = check_terms(terms); !r) return r.error();
  if (auto r = check_protocol(protocol); !r) return r.error();
  const YawModel model = make_model(terms, protocol);
  const std::vector<double> c = slope_weights(protocol.readings, protocol.reading_interval_s);
  SlopeMoments out;
  out.mean_dps = mean_slope(model, protocol, c);
  out.bias_error_sd_dps = std::sqrt(model.var_e + model.gm_rate_error_var());
  out.approximate = terms.bias_instability_dps > 0.0;
  if (with_sd && model.r == 0.0) {
    const auto m = static_cast<std::size_t>(protocol.readings);
    std::vector<double> t(m), sd(m), ex(m);
    for (std::size_t i = 0; i < m; ++i) {
      t[i] = static_cast<double>(i + 1) * protocol.reading_interval_s;
      sd[i] = std::sqrt(model.var(t[i]));
      ex[i] = std::exp(-t[i] / model.gm_tau);
    }
    double var = 0;
    for (std::size_t i = 0; i < m; ++i) {
      var += c[i] * c[i] * sd[i] * sd[i] * (1.0 - 2.0 / kPi);
      if (sd[i] == 0.0) continue;
      double row = 0;
      for (std::size_t j = i + 1; j < m; ++j) {
        if (sd[j] == 0.0) continue;
        const double r = std::clamp(model.cov(t[i], t[j], ex[i], ex[j]) / (sd[i] * sd[j]), -1.0, 1.0);
        row += c[j] * sd[j] * (std::sqrt(1.0 - r * r) + r * std::asin(r) - 1.0);
      }
      var += 2.0 * c[i] * sd[i] * (2.0 / kPi) * row;
    }
    out.sd_dps = std::sqrt(std::max(0.0, var));
  }
  return out;
}

Result<double> expected_abs_yaw_deg(const NoiseTerms& terms, const DriftProtocol& protocol, double t_s) {
  if (auto r = check_terms(terms); !r) return r.error();
  if (auto r = check_protocol(protocol); !r) return r.error();
  if (!finite_nonneg(t_s)) return make_error(Errc::invalid_argument, "t_s must be finite and >= 0");
  const YawModel model = make_model(terms, protocol);
  return folded_mean(model.mean(t_s), model.var(t_s));
}

ClosedFormInputs closed_form_inputs(const SensorConfig& sensor, std::uint8_t dlpf_cfg) noexcept {
  ClosedFormInputs in;
  in.terms.angle_random_walk_dps_rthz = sensor.noise_density_dps_rthz;
  in.terms.rate_random_walk_dps_rts = sensor.rate_random_walk_dps_rts;
  in.terms.gauss_markov.sd_dps = sensor.bias_instability_dps;
  in.terms.gauss_markov.tau_s = sensor.bias_tau_s;
  in.dlpf_bandwidth_hz = dlpf_bandwidth_hz(dlpf_cfg);
  return in;
}

SensorConfig sensor_config_from_terms(const NoiseTerms& terms, SensorConfig base, double bias_tau_s) {
  base.noise_density_dps_rthz = terms.angle_random_walk_dps_rthz;
  base.rate_random_walk_dps_rts = terms.rate_random_walk_dps_rts;
  if (terms.gauss_markov.sd_dps > 0.0) {  // the process itself, not one matched to a flicker floor
    base.bias_instability_dps = terms.gauss_markov.sd_dps;
    base.bias_tau_s = terms.gauss_markov.tau_s;
  } else {
    base.bias_instability_dps = 1.52 * terms.bias_instability_dps;
    base.bias_tau_s = bias_tau_s;
  }
  return base;
}

Result<SlopeDistribution> predict_slope_monte_carlo(const SensorConfig& sensor, const DriftProtocol& protocol,
                                                    const MonteCarloOptions& options) {
  if (auto r = check_protocol(protocol); !r) return r.error();
  if (options.runs < protocol.rounds || options.runs < 2)
    return make_error(Errc::invalid_argument, fmt::format("runs ({}) must be >= 2 and >= rounds ({})",
                                                          options.runs, protocol.rounds));
  if (!(std::isfinite(options.integration_step_s) && options.integration_step_s > 0.0) ||
      !finite_nonneg(options.settle_s) || options.axis < 0 || options.axis > 2 || options.dlpf_cfg > 7 ||
      options.fs_sel > 3)
    return make_error(Errc::invalid_argument, "Monte Carlo options out of their domain");
  const auto ns = [](double s) { return static_cast<std::uint64_t>(std::llround(s * 1e9)); };
  const std::uint64_t step_ns = ns(options.integration_step_s);
  const std::uint64_t reading_ns = ns(protocol.reading_interval_s);
  if (step_ns == 0 || reading_ns % step_ns != 0)
    return make_error(Errc::invalid_argument,
                      fmt::format("reading interval {} s is not a whole number of integration steps of {} s",
                                  protocol.reading_interval_s, options.integration_step_s));
  const std::uint64_t steps_per_reading = reading_ns / step_ns;
  const std::uint64_t sample_ns = ns(protocol.sample_interval_s);
  const std::uint64_t settle_ns = ns(options.settle_s);
  const double lsb = gyro_lsb_per_dps(options.fs_sel);
  const double step_s = static_cast<double>(step_ns) * 1e-9;
  const std::vector<double> c = slope_weights(protocol.readings, static_cast<double>(reading_ns) * 1e-9);

  SlopeDistribution out;
  out.slopes_dps.reserve(static_cast<std::size_t>(options.runs));
  for (int run = 0; run < options.runs; ++run) {
    SensorModel s(sensor, options.seed + static_cast<std::uint64_t>(run));
    s.set_dlpf(options.dlpf_cfg);
    auto raw = [&](std::uint64_t t_ns) {
      s.advance_to_ns(t_ns);
      return static_cast<double>(quantise_int16(s.measured_dps(options.axis) * lsb));
    };
    double bias_sum = 0;
    std::uint64_t t_ns = settle_ns;
    for (int k = 0; k < protocol.samples; ++k) {
      bias_sum += raw(t_ns);
      if (k + 1 < protocol.samples) t_ns += sample_ns;
    }
    const double bias = bias_sum / protocol.samples;
    const std::uint64_t t0 = t_ns;  // the firmware stores the time after the last bias sample
    double yaw_deg = 0, slope = 0;
    std::uint64_t k = 0;
    for (int i = 0; i < protocol.readings; ++i) {
      for (std::uint64_t j = 0; j < steps_per_reading; ++j) {
        ++k;
        yaw_deg += (raw(t0 + k * step_ns) - bias) / lsb * step_s;
      }
      slope += c[static_cast<std::size_t>(i)] * std::fabs(yaw_deg);
    }
    out.slopes_dps.push_back(slope);
  }
  const double n = static_cast<double>(out.slopes_dps.size());
  double sum = 0;
  for (double v : out.slopes_dps) sum += v;
  out.mean_dps = sum / n;
  double ss = 0;
  for (double v : out.slopes_dps) ss += (v - out.mean_dps) * (v - out.mean_dps);
  out.sd_dps = std::sqrt(ss / (n - 1.0));
  out.standard_error_dps = out.sd_dps / std::sqrt(n);
  std::vector<double> sorted = out.slopes_dps;
  std::sort(sorted.begin(), sorted.end());
  out.expected_max_dps = sorted_expected_max(sorted, protocol.rounds);
  return out;
}

Result<double> max_of_rounds_quantile(const std::vector<double>& slopes_dps, int rounds, double probability) {
  if (slopes_dps.size() < 2 || rounds < 1 || !(probability >= 0.0 && probability <= 1.0))
    return make_error(Errc::invalid_argument,
                      "max_of_rounds_quantile: need >= 2 runs, rounds >= 1 and a probability in [0, 1]");
  std::vector<double> sorted = slopes_dps;
  for (double v : sorted)
    if (!std::isfinite(v))
      return make_error(Errc::invalid_argument, "max_of_rounds_quantile: a slope is not finite");
  std::sort(sorted.begin(), sorted.end());
  // P(max of r <= x) = F(x)^r: the max's q quantile is F's q^(1/r) quantile.
  return sorted_quantile(sorted, std::pow(probability, 1.0 / rounds));
}

Result<std::vector<double>> sample_slopes(const NoiseTerms& terms, const DriftProtocol& protocol, int runs,
                                          std::uint64_t seed) {
  if (auto r = check_terms(terms); !r) return r.error();
  if (auto r = check_protocol(protocol); !r) return r.error();
  if (runs < 1) return make_error(Errc::invalid_argument, fmt::format("runs must be >= 1, got {}", runs));
  const YawModel m = make_model(terms, protocol);
  const double dt = protocol.reading_interval_s;
  const std::vector<double> c = slope_weights(protocol.readings, dt);
  const double sd_e = std::sqrt(m.var_e);
  const double k = std::sqrt(m.k2);
  // Rate random walk B(t): increment sd sqrt(dt); int of (B - B(start)) over
  // a step: mean dB dt / 2, residual variance dt^3 / 12.
  const double sd_db = std::sqrt(dt);
  const double q = std::sqrt(m.q2);
  const bool with_gm = m.gm_var > 0.0;
  const GaussMarkovStep gm_step(m.gm_var, m.gm_tau, dt);
  // The integrals' residuals (given the processes' own steps) are
  // independent of everything else, as is the white noise's increment: one
  // normal of their summed variance draws all three exactly.
  const double sd_w =
      std::sqrt(m.n2 * dt + m.k2 * dt * dt * dt / 12.0 + (with_gm ? gm_step.sd_i * gm_step.sd_i : 0.0));
  // The calibration's estimate g_hat (a continuous mean over the wait) and
  // g(0): Var(g_hat) = var * var_hat, Cov(g_hat, g(0)) = var tau (1 - e^{-T/tau}) / T.
  double hat_gain = 0, hat_sd = 0;
  if (with_gm) {
    const double tau = m.gm_tau, tt = m.wait;
    const double var_hat = 2.0 * tau * tau * (tt / tau + std::expm1(-tt / tau)) / (tt * tt);
    hat_gain = tau * -std::expm1(-tt / tau) / tt;
    hat_sd = std::sqrt(std::max(0.0, m.gm_var * (var_hat - hat_gain * hat_gain)));
  }
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(runs));
  for (int run = 0; run < runs; ++run) {
    Rng rng(seed + static_cast<std::uint64_t>(run));
    const double e = sd_e * rng.normal();
    double g = 0, g_hat = 0;
    if (with_gm) {
      g = std::sqrt(m.gm_var) * rng.normal();
      g_hat = hat_gain * g + hat_sd * rng.normal();
    }
    double w = 0, b = 0, ib = 0, ig = 0, slope = 0;
    for (int i = 1; i <= protocol.readings; ++i) {
      const double t = i * dt;
      w += sd_w * rng.normal();
      if (k > 0.0) {
        const double db = sd_db * rng.normal();
        ib += b * dt + db * dt / 2.0;
        b += db;
      }
      if (with_gm) {
        const double h = gm_step.sd_g * rng.normal();
        ig += g * m.gm_tau * gm_step.one_minus_phi + gm_step.gain * h;
        g = gm_step.phi * g + h;
      }
      double yaw = e * t + w + k * ib + ig - g_hat * t + m.mean(t);
      if (q > 0.0) yaw += q * rng.normal();
      slope += c[static_cast<std::size_t>(i - 1)] * std::fabs(yaw);
    }
    out.push_back(slope);
  }
  return out;
}

Result<double> expected_max_of_rounds(const std::vector<double>& slopes_dps, int rounds) {
  if (rounds < 1 || slopes_dps.size() < static_cast<std::size_t>(rounds))
    return make_error(Errc::invalid_argument,
                      fmt::format("expected_max_of_rounds: need rounds >= 1 and >= {} runs, got {}", rounds,
                                  slopes_dps.size()));
  for (double v : slopes_dps)
    if (!std::isfinite(v))
      return make_error(Errc::invalid_argument, "expected_max_of_rounds: a slope is not finite");
  std::vector<double> sorted = slopes_dps;
  std::sort(sorted.begin(), sorted.end());
  return sorted_expected_max(sorted, rounds);
}

double max_band_edge_coverage_sd(int rounds, double probability, int runs) noexcept {
  if (rounds < 1 || runs < 1 || !(probability > 0.0 && probability < 1.0))
    return std::numeric_limits<double>::quiet_NaN();
  const double p = std::pow(probability, 1.0 / rounds);
  return rounds * std::pow(p, rounds - 1) * std::sqrt(p * (1.0 - p) / runs);
}

int max_band_runs(int rounds, double p_low, double p_high, double coverage_sd) noexcept {
  if (rounds < 1 || !(coverage_sd > 0.0)) return 0;
  double need = 2.0;
  for (double q : {p_low, p_high}) {
    const double sd1 = max_band_edge_coverage_sd(rounds, q, 1);  // sd with one run; falls as 1/sqrt(runs)
    if (std::isfinite(sd1))
      need = std::max(need, std::ceil((sd1 / coverage_sd) * (sd1 / coverage_sd) - 1e-9));
  }
  return static_cast<int>(std::max<double>(need, rounds));
}

Result<MaxBand> max_of_rounds_band(const std::vector<double>& slopes_dps, int rounds, double p_low,
                                   double p_high) {
  auto lo = max_of_rounds_quantile(slopes_dps, rounds, p_low);
  if (!lo) return lo.error();
  auto hi = max_of_rounds_quantile(slopes_dps, rounds, p_high);
  if (!hi) return hi.error();
  std::vector<double> sorted = slopes_dps;
  std::sort(sorted.begin(), sorted.end());
  const auto n = static_cast<double>(sorted.size());
  auto se = [&](double q) {
    const double p = std::pow(q, 1.0 / rounds);
    const double s = std::sqrt(p * (1.0 - p) / n);
    return (sorted_quantile(sorted, p + s) - sorted_quantile(sorted, p - s)) / 2.0;
  };
  MaxBand band;
  band.low_dps = *lo;
  band.high_dps = *hi;
  band.low_se_dps = se(p_low);
  band.high_se_dps = se(p_high);
  const int runs = static_cast<int>(sorted.size());
  band.low_coverage_sd = max_band_edge_coverage_sd(rounds, p_low, runs);
  band.high_coverage_sd = max_band_edge_coverage_sd(rounds, p_high, runs);
  band.runs = runs;
  return band;
}

Result<Recommendation> recommend_protocol(const NoiseTerms& terms, const RecommendRequest& req) {
  if (auto r = check_terms(terms); !r) return r.error();
  if (!req.max_wait_s && !req.target_slope_dps)
    return make_error(Errc::invalid_argument, "recommend: give a maximum wait, a target slope, or both");
  if (req.max_wait_s && !(std::isfinite(*req.max_wait_s) && *req.max_wait_s > 0.0))
    return make_error(Errc::invalid_argument, "recommend: max_wait_s must be finite and > 0");
  if (req.target_slope_dps && !(std::isfinite(*req.target_slope_dps) && *req.target_slope_dps > 0.0))
    return make_error(Errc::invalid_argument, "recommend: target_slope_dps must be finite and > 0");
  if (req.sample_intervals_s.empty() || req.max_samples < 1)
    return make_error(Errc::invalid_argument, "recommend: need sample intervals and max_samples >= 1");
  for (double dt : req.sample_intervals_s)
    if (!(std::isfinite(dt) && dt > 0.0))
      return make_error(Errc::invalid_argument, "recommend: bad interval");
  DriftProtocol base = req.protocol;
  base.samples = 1;
  base.sample_interval_s = req.sample_intervals_s.front();
  if (auto r = check_protocol(base); !r) return r.error();

  const std::vector<double> c = slope_weights(base.readings, base.reading_interval_s);
  auto slope_at = [&](int n, double dt) {
    DriftProtocol p = base;
    p.samples = n;
    p.sample_interval_s = dt;
    return mean_slope(make_model(terms, p), p, c);
  };

  const double k = terms.rate_random_walk_dps_rts;
  Recommendation best;
  best.best_wait_s =
      k > 0 ? std::sqrt(3.0) * terms.angle_random_walk_dps_rthz / k : std::numeric_limits<double>::infinity();
  best.approximate = terms.bias_instability_dps > 0.0;
  bool have = false;
  for (double dt : req.sample_intervals_s) {
    int n_cap = req.max_samples;
    if (req.max_wait_s)
      n_cap = static_cast<int>(std::min<double>(n_cap, std::floor(*req.max_wait_s / dt + 1e-9)));
    if (n_cap < 1) continue;
    // A geometric grid of N (60 per decade) plus the cap.
    std::vector<int> grid;
    for (int i = 0;; ++i) {
      const double v = std::round(std::pow(10.0, i / 60.0));
      if (v > n_cap) break;
      if (grid.empty() || grid.back() != static_cast<int>(v)) grid.push_back(static_cast<int>(v));
    }
    if (grid.empty() || grid.back() != n_cap) grid.push_back(n_cap);
    int prev_n = 0;
    for (int n : grid) {
      const double s = slope_at(n, dt);
      const double wait = n * dt;
      bool take = false;
      bool reached = req.target_slope_dps && s <= *req.target_slope_dps;
      if (reached) {
        // Refine: the smallest N in (prev_n, n] that still reaches the target.
        int lo = prev_n, hi = n;
        while (hi - lo > 1) {
          const int mid = lo + (hi - lo) / 2;
          if (slope_at(mid, dt) <= *req.target_slope_dps)
            hi = mid;
          else
            lo = mid;
        }
        const double s_hi = slope_at(hi, dt);
        if (!have || !best.target_reached || hi * dt < best.wait_s) {
          best.samples = hi;
          best.sample_interval_s = dt;
          best.wait_s = hi * dt;
          best.expected_slope_dps = s_hi;
          best.target_reached = true;
          have = true;
        }
        break;  // longer waits at this interval only cost time
      }
      // Smaller expected slope wins; a tie (within 1e-9) goes to fewer samples.
      if (!have)
        take = true;
      else if (!best.target_reached) {
        const double tie = 1e-9 * best.expected_slope_dps;
        take = s < best.expected_slope_dps - tie || (s <= best.expected_slope_dps + tie && n < best.samples);
      }
      if (take) {
        best.samples = n;
        best.sample_interval_s = dt;
        best.wait_s = wait;
        best.expected_slope_dps = s;
        have = true;
      }
      prev_n = n;
    }
  }
  if (!have)
    return make_error(
        Errc::invalid_argument,
        fmt::format("recommend: no sample interval fits in a wait of {} s", req.max_wait_s.value_or(0)));
  // The floor: the best interval with the wait T* (or 1000 s without random walk).
  const double floor_wait = std::min(best.best_wait_s, 1000.0);
  const double dt = best.sample_interval_s;
  const int n_floor = static_cast<int>(std::clamp(std::round(floor_wait / dt), 1.0, 1e9));
  best.floor_slope_dps = slope_at(n_floor, dt);
  return best;
}

}  // namespace gyro
