// Reading the JSON files gyro-report takes as input (today the noise terms
// of `gyro-report allan --json`), through nlohmann::json, so that a file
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

}  // namespace gyro::report
