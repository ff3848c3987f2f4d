// gyro/allan_option_names.h: the words that name the Allan deviation's
// options (gyro/allan.h) on a command line or in Python: the tau spacings
// ("decade20", "decadeK", "octave", "all") and the power-law noise types
// ("white_rate", ...), both ways.
//
//   AllanOptions opt;
//   if (auto r = set_tau_spacing("octave", opt); !r) fail(r.error().message);
//   if (auto n = parse_power_law_noise("flicker_rate")) opt.noise = *n;
//   print(power_law_noise_name(point.noise));  // "white_rate"
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "gyro/allan.h"
#include "gyro/result.h"

namespace gyro {

/// "white_phase", "flicker_phase", "white_rate", "flicker_rate" or
/// "random_walk_rate" (NIST SP 1065's names); "unknown" for a value outside
/// the enum.
[[nodiscard]] std::string_view power_law_noise_name(PowerLawNoise n) noexcept;

/// Every type's name for a message: "white_phase, flicker_phase,
/// white_rate, flicker_rate or random_walk_rate".
[[nodiscard]] std::string power_law_noise_choices();

/// The type power_law_noise_name() names `name`, exactly (case matters), or
/// nullopt.
[[nodiscard]] std::optional<PowerLawNoise> parse_power_law_noise(std::string_view name) noexcept;

/// Sets opt.spacing (and opt.per_decade) from `name`: "decadeK" (K log-spaced
/// taus per decade, K an integer in 1..1000; "decade20" is the default),
/// "octave" or "all". Anything else is an Errc::invalid_argument error whose
/// message quotes `name` as given (escape it before printing it) and lists
/// the choices; opt is then unchanged.
Result<void> set_tau_spacing(std::string_view name, AllanOptions& opt);

}  // namespace gyro
