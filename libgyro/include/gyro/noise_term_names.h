// gyro/noise_term_names.h: the names programs give the five IEEE 952 terms
// and the Gauss-Markov bias of gyro/noise_terms.h: each term's stable key (the JSON's "resolved",
// "standard_error" members), its unit in that header's deg and s units, and
// the term a describe() name belongs to. The accelerometer's units are in
// gyro/accel_noise_terms.h.
//
//   for (std::size_t i = 0; i < kNoiseTermCount; ++i)
//     json["resolved"][noise_term_key(NoiseTerm(i))] = fit.resolved[i];
//   for (const LabelledValue& v : describe(terms)) use(noise_term_of(v.name));
#pragma once

#include <string_view>

#include "gyro/noise_terms.h"

namespace gyro {

/// "quantization", "angle_random_walk", "bias_instability",
/// "rate_random_walk", "rate_ramp" or "gauss_markov".
[[nodiscard]] std::string_view noise_term_key(NoiseTerm term) noexcept;

/// The term's unit here: "deg", "deg/s/sqrt(Hz)", "deg/s", "deg/s/sqrt(s)",
/// "deg/s^2" or (the Gauss-Markov sd) "deg/s".
[[nodiscard]] std::string_view noise_term_unit(NoiseTerm term) noexcept;

/// The term a describe() name belongs to (its unit variants and Kalibr
/// names included; gauss_markov for its sd and its T); rate_ramp for a name
/// that is none of the others.
[[nodiscard]] NoiseTerm noise_term_of(std::string_view describe_name) noexcept;

}  // namespace gyro
