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

#include <array>
#include <string_view>

#include "gyro/noise_terms.h"

namespace gyro {

/// The names that hold the terms in this header's units, in describe() and
/// in `gyro-report allan --json`'s "noise_terms": each term's in NoiseTerm
/// order (the Gauss-Markov bias's sd last of them), then the bias's
/// correlation time. Readers of a terms mapping take these keys.
inline constexpr std::array<std::string_view, kNoiseTermCount + 1> kNoiseTermFieldNames{
    "quantization_deg",     "angle_random_walk_dps_per_sqrt_hz",
    "bias_instability_dps", "rate_random_walk_dps_per_sqrt_s",
    "rate_ramp_dps2",       "gauss_markov_sd_dps",
    "gauss_markov_tau_s"};

/// The terms from values in kNoiseTermFieldNames' order.
[[nodiscard]] NoiseTerms noise_terms_from_fields(const std::array<double, kNoiseTermCount + 1>& v) noexcept;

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
