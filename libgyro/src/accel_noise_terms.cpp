// An accelerometer axis's IEEE 952 terms in the units users quote (see
// gyro/accel_noise_terms.h).
#include "gyro/accel_noise_terms.h"

namespace gyro {

AccelTermsUserUnits accel_user_units(const NoiseTerms& t) noexcept {
  const double n = t.angle_random_walk_dps_rthz;  // g/sqrt(Hz)
  const double b = t.bias_instability_dps;        // g
  const double k = t.rate_random_walk_dps_rts;    // g/sqrt(s)
  AccelTermsUserUnits u;
  u.velocity_random_walk_m_per_s_per_sqrt_h = n * kStandardGravity * 60.0;
  u.velocity_random_walk_ug_per_sqrt_hz = n * 1e6;
  u.bias_instability_ug = b * 1e6;
  u.bias_instability_m_per_s2 = b * kStandardGravity;
  u.gauss_markov_sd_ug = t.gauss_markov.sd_dps * 1e6;
  u.accel_random_walk_m_per_s3_per_sqrt_hz = k * kStandardGravity;
  u.kalibr_accelerometer_noise_density = n * kStandardGravity;
  u.kalibr_accelerometer_random_walk = k * kStandardGravity;
  return u;
}

std::string_view accel_term_unit(NoiseTerm term) noexcept {
  switch (term) {
    case NoiseTerm::quantization:
      return "g s";
    case NoiseTerm::angle_random_walk:
      return "g/sqrt(Hz)";
    case NoiseTerm::bias_instability:
      return "g";
    case NoiseTerm::rate_random_walk:
      return "g/sqrt(s)";
    case NoiseTerm::rate_ramp:
      return "g/s";
    case NoiseTerm::gauss_markov:
      return "g";
  }
  return "";
}

std::vector<TermValue> describe_accel(const NoiseTerms& t) {
  const AccelTermsUserUnits u = accel_user_units(t);
  using T = NoiseTerm;
  return {
      {{"quantization_g_s", "velocity quantisation Q", t.quantization_deg, "g s"}, T::quantization},
      {{"velocity_random_walk_g_per_sqrt_hz", "velocity random walk N (white noise density)",
        t.angle_random_walk_dps_rthz, "g/sqrt(Hz)"},
       T::angle_random_walk},
      {{"bias_instability_g", "bias instability B (flicker floor, not a random walk)", t.bias_instability_dps,
        "g"},
       T::bias_instability},
      {{"accel_random_walk_g_per_sqrt_s", "acceleration random walk K (random walk of the bias)",
        t.rate_random_walk_dps_rts, "g/sqrt(s)"},
       T::rate_random_walk},
      {{"accel_ramp_g_per_s", "acceleration ramp R", t.rate_ramp_dps2, "g/s"}, T::rate_ramp},
      {{"gauss_markov_sd_g", "Gauss-Markov bias sd (a correlated bias, beyond IEEE 952)",
        t.gauss_markov.sd_dps, "g"},
       T::gauss_markov},
      {{"gauss_markov_tau_s", "Gauss-Markov bias correlation time T", t.gauss_markov.tau_s, "s"},
       T::gauss_markov},
      {{"velocity_random_walk_m_per_s_per_sqrt_h", "velocity random walk N",
        u.velocity_random_walk_m_per_s_per_sqrt_h, "m/s/sqrt(h)"},
       T::angle_random_walk},
      {{"velocity_random_walk_ug_per_sqrt_hz", "velocity random walk N",
        u.velocity_random_walk_ug_per_sqrt_hz, "ug/sqrt(Hz)"},
       T::angle_random_walk},
      {{"bias_instability_ug", "bias instability B", u.bias_instability_ug, "ug"}, T::bias_instability},
      {{"bias_instability_m_per_s2", "bias instability B", u.bias_instability_m_per_s2, "m/s^2"},
       T::bias_instability},
      {{"gauss_markov_sd_ug", "Gauss-Markov bias sd", u.gauss_markov_sd_ug, "ug"}, T::gauss_markov},
      {{"accel_random_walk_m_per_s3_per_sqrt_hz", "acceleration random walk K",
        u.accel_random_walk_m_per_s3_per_sqrt_hz, "m/s^3/sqrt(Hz) (= m/s^2/sqrt(s))"},
       T::rate_random_walk},
      {{"accelerometer_noise_density", "Kalibr accelerometer_noise_density (from N)",
        u.kalibr_accelerometer_noise_density, "m/s^2/sqrt(Hz)"},
       T::angle_random_walk},
      {{"accelerometer_random_walk", "Kalibr accelerometer_random_walk (from K)",
        u.kalibr_accelerometer_random_walk, "m/s^3/sqrt(Hz)"},
       T::rate_random_walk},
  };
}

}  // namespace gyro
