// gyro/accel_noise_terms.h: the IEEE Std 952 terms and the Gauss-Markov
// bias of an accelerometer axis and the units people quote them in.
//
// The fit is the gyro's (gyro/noise_terms.h, fit_noise_terms) run on an
// accelerometer column in g: each NoiseTerms member then holds the
// accelerometer's term in g units (the member names keep the gyro's words;
// accel_user_units() says which is which). The terms and their units:
// docs/allan.md, "The accelerometer".
//
//   auto fit = gyro::fit_noise_terms(curve_of_ax_g.points);
//   for (const gyro::TermValue& v : gyro::describe_accel(fit->terms))
//     print(v.value.label, v.value.value, v.value.unit, fit->resolved[int(v.term)]);
#pragma once

#include <string_view>
#include <vector>

#include "gyro/noise_terms.h"

namespace gyro {

/// Standard gravity g0, m/s^2 (exact by definition, CGPM 1901): the g of the
/// IMU stream.
inline constexpr double kStandardGravity = 9.80665;

/// An accelerometer axis's terms in the units users quote (each member's
/// factor beside it; g0 = kStandardGravity, 1 ug = 1e-6 g).
struct AccelTermsUserUnits {
  double velocity_random_walk_m_per_s_per_sqrt_h = 0;  ///< N * g0 * 60
  double velocity_random_walk_ug_per_sqrt_hz = 0;      ///< N * 1e6
  double bias_instability_ug = 0;                      ///< B * 1e6
  double bias_instability_m_per_s2 = 0;                ///< B * g0
  double gauss_markov_sd_ug = 0;                       ///< Gauss-Markov sd * 1e6
  double accel_random_walk_m_per_s3_per_sqrt_hz = 0;   ///< K * g0
  double kalibr_accelerometer_noise_density = 0;       ///< N * g0, m/s^2/sqrt(Hz)
  double kalibr_accelerometer_random_walk = 0;         ///< K * g0, m/s^3/sqrt(Hz)
};

/// Converts terms fitted to a column in g (exact factors; any value, no
/// check: a term not resolved is 0 and stays 0). The members of `terms_g`
/// hold, in g units:
///   quantization_deg            Q, velocity quantisation    g s
///   angle_random_walk_dps_rthz  N, velocity random walk     g/sqrt(Hz) (= g sqrt(s))
///   bias_instability_dps        B, bias instability         g
///   rate_random_walk_dps_rts    K, acceleration random walk g/sqrt(s) (= g/s/sqrt(Hz))
///   rate_ramp_dps2              R, acceleration ramp        g/s
///   gauss_markov.sd_dps         Gauss-Markov bias sd        g (its tau_s in s)
AccelTermsUserUnits accel_user_units(const NoiseTerms& terms_g) noexcept;

/// One labelled value and the fitted term it comes from (to tell whether
/// that term was resolved).
struct TermValue {
  LabelledValue value;
  NoiseTerm term;
};

/// Every accelerometer term in every unit above, in a fixed order: the six
/// fitted terms in g units (and the Gauss-Markov T in s), then the user units, then the two Kalibr names
/// (accelerometer_noise_density, accelerometer_random_walk). The machine
/// names (JSON keys) include velocity_random_walk_ug_per_sqrt_hz,
/// velocity_random_walk_m_per_s_per_sqrt_h, bias_instability_ug and
/// accel_random_walk_m_per_s3_per_sqrt_hz.
std::vector<TermValue> describe_accel(const NoiseTerms& terms_g);

/// The unit each fitted term of an accelerometer axis is in (index by
/// NoiseTerm): "g s", "g/sqrt(Hz)", "g", "g/sqrt(s)", "g/s", and "g" for the
/// Gauss-Markov sd.
std::string_view accel_term_unit(NoiseTerm term) noexcept;

}  // namespace gyro
