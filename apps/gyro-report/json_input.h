// Reading the JSON files gyro-report takes as input (today the noise terms
// of `gyro-report allan --json`, read_allan_json_terms()), through nlohmann::json, so that a file
// that is not JSON, a missing key or a value of the wrong type is an error
// naming the file and the key (a JSON pointer), never a silent default.
//
//   auto doc = read_json_file("allan.json");
//   if (!doc) return doc.error();
//   auto b = json_number_at(*doc, "/noise_terms/bias_instability_dps", "allan.json");
//   if (!b) return b.error();   // "allan.json: /noise_terms/bias_instability_dps: missing"
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string_view>

#include "gyro/noise_terms.h"
#include "gyro/result.h"

namespace gyro::report {

/// Parses the whole file at `path` as one JSON value. io_error naming the
/// file when it cannot be opened or read; parse_error naming the file and
/// the parser's byte position when it is not valid JSON (and naming the
/// file when a number in it is beyond a double, e.g. 1e999).
Result<nlohmann::json> read_json_file(const std::filesystem::path& path);

/// Checks that `pointer` (a JSON pointer such as "/noise_terms") names an
/// object in `doc`. parse_error "FILE: POINTER: missing" or "FILE: POINTER:
/// is a string, not an object"; `file` is only used in the messages.
Result<void> json_require_object(const nlohmann::json& doc, std::string_view pointer, std::string_view file);

/// The number at `pointer` in `doc`, as the double the JSON text denotes
/// (integers convert exactly up to 2^53). parse_error naming `file` and
/// `pointer` when the key is missing, when `pointer` is not a valid JSON
/// pointer, or when the value is not a number (null included: a writer puts
/// null for a value that is not finite, and that is no number to compute on).
Result<double> json_number_at(const nlohmann::json& doc, std::string_view pointer, std::string_view file);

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
