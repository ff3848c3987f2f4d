// Small helpers shared by gyro-report's subcommands (`allan`, `recommend`,
// `predict`): their command line, JSON numbers, and the reader of the noise terms an
// `allan --json` run wrote.
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <filesystem>
#include <string>
#include <string_view>

#include "escape.h"
#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace gyro::report {

/// Adds subcommand `name` to `parent` with `help` as the text atop its
/// --help (its first line also lists it in the parent's --help, see
/// SubcommandListing) and a formatter of its own, options `column_width`
/// wide. The subcommand is owned by `parent`.
CLI::App& subcommand(CLI::App& parent, const std::string& name, const std::string& help,
                     std::size_t column_width);

/// The main command's help formatter: lists each subcommand by the first
/// line of its help ("gyro-report allan: overlapping Allan deviation ..."),
/// not the whole text its own --help shows.
class SubcommandListing : public CLI::Formatter {
 public:
  std::string make_subcommand(const CLI::App* sub) const override;
};

/// A JSON number in shortest round-trip form; `null` for NaN or infinity.
std::string json_number(double v);

/// Reads the IEEE 952 terms from the `"noise_terms"` object of a JSON file
/// that `gyro-report allan --json` wrote (keys quantization_deg,
/// angle_random_walk_dps_per_sqrt_hz, bias_instability_dps,
/// rate_random_walk_dps_per_sqrt_s, rate_ramp_dps2; other keys are ignored).
/// Every one of the five must be there as a non-negative number (0 for a
/// term the fit did not resolve, as allan writes it). The Gauss-Markov bias
/// (NoiseTerms::gauss_markov) comes from the optional keys
/// gauss_markov_sd_dps and gauss_markov_tau_s (a missing one is 0: files
/// from before allan fitted it have neither, and mean no such bias).
/// io_error naming the file when it cannot be read; parse_error naming the
/// file, and the key as a JSON pointer (/noise_terms/KEY), when it is not
/// JSON, has no "noise_terms" object, or a key is missing (one of the
/// five), not a number (null included) or negative, a Gauss-Markov key is
/// not finite, or gauss_markov_sd_dps > 0 comes without a
/// gauss_markov_tau_s > 0.
Result<NoiseTerms> read_allan_json_terms(const std::filesystem::path& path);

}  // namespace gyro::report
