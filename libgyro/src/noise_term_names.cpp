// The IEEE 952 terms' keys, units and describe() names (see
// gyro/noise_term_names.h).
#include "gyro/noise_term_names.h"

#include <array>
#include <cstddef>

namespace gyro {
namespace {

constexpr std::array<std::string_view, kNoiseTermCount> kKeys{
    "quantization", "angle_random_walk", "bias_instability", "rate_random_walk", "rate_ramp", "gauss_markov"};
constexpr std::array<std::string_view, kNoiseTermCount> kUnits{"deg",           "deg/s/sqrt(Hz)", "deg/s",
                                                               "deg/s/sqrt(s)", "deg/s^2",        "deg/s"};

}  // namespace

NoiseTerms noise_terms_from_fields(const std::array<double, kNoiseTermCount + 1>& v) noexcept {
  return {v[0], v[1], v[2], v[3], v[4], {v[5], v[6]}};
}

std::string_view noise_term_key(NoiseTerm term) noexcept { return kKeys[static_cast<std::size_t>(term)]; }

std::string_view noise_term_unit(NoiseTerm term) noexcept { return kUnits[static_cast<std::size_t>(term)]; }

NoiseTerm noise_term_of(std::string_view name) noexcept {
  if (name.starts_with("quantization")) return NoiseTerm::quantization;
  if (name.starts_with("angle_random_walk") || name == "gyroscope_noise_density")
    return NoiseTerm::angle_random_walk;
  if (name.starts_with("bias_instability")) return NoiseTerm::bias_instability;
  if (name.starts_with("rate_random_walk") || name == "gyroscope_random_walk")
    return NoiseTerm::rate_random_walk;
  if (name.starts_with("gauss_markov")) return NoiseTerm::gauss_markov;
  return NoiseTerm::rate_ramp;
}

}  // namespace gyro
