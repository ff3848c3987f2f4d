// The Allan deviation's option names (see gyro/allan_option_names.h).
#include "gyro/allan_option_names.h"

#include <array>
#include <charconv>
#include <string>

namespace gyro {

namespace {

constexpr std::array<PowerLawNoise, 5> kNoiseTypes{PowerLawNoise::white_phase, PowerLawNoise::flicker_phase,
                                                   PowerLawNoise::white_rate, PowerLawNoise::flicker_rate,
                                                   PowerLawNoise::random_walk_rate};

}  // namespace

std::string_view power_law_noise_name(PowerLawNoise n) noexcept {
  switch (n) {
    case PowerLawNoise::white_phase:
      return "white_phase";
    case PowerLawNoise::flicker_phase:
      return "flicker_phase";
    case PowerLawNoise::white_rate:
      return "white_rate";
    case PowerLawNoise::flicker_rate:
      return "flicker_rate";
    case PowerLawNoise::random_walk_rate:
      return "random_walk_rate";
  }
  return "unknown";
}

std::string power_law_noise_choices() {
  std::string s;
  for (std::size_t i = 0; i < kNoiseTypes.size(); ++i) {
    s += i == 0 ? "" : i + 1 == kNoiseTypes.size() ? " or " : ", ";
    s += power_law_noise_name(kNoiseTypes[i]);
  }
  return s;
}

std::optional<PowerLawNoise> parse_power_law_noise(std::string_view name) noexcept {
  for (const PowerLawNoise n : kNoiseTypes) {
    if (power_law_noise_name(n) == name) return n;
  }
  return std::nullopt;
}

Result<void> set_tau_spacing(std::string_view name, AllanOptions& opt) {
  if (name == "octave") {
    opt.spacing = TauSpacing::octave;
    return {};
  }
  if (name == "all") {
    opt.spacing = TauSpacing::all;
    return {};
  }
  if (name.starts_with("decade")) {
    const std::string_view k = name.substr(6);
    int per = 0;
    const auto [end, ec] = std::from_chars(k.data(), k.data() + k.size(), per);
    if (ec == std::errc{} && end == k.data() + k.size() && !k.empty() && per >= 1 && per <= 1000) {
      opt.spacing = TauSpacing::per_decade;
      opt.per_decade = per;
      return {};
    }
    return make_error(
        Errc::invalid_argument,
        "'" + std::string(name) + "' is not decadeK with K an integer in 1..1000 (e.g. decade20)");
  }
  return make_error(Errc::invalid_argument,
                    "'" + std::string(name) + "' is not decade20, decadeK, octave or all");
}

}  // namespace gyro
