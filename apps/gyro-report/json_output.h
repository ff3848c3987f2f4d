// JSON output of gyro-report: each document (the report, predict, recommend)
// is built as an nlohmann::ordered_json, so keys and nesting come from one
// typed structure rather than spliced text, then printed here in the
// project's layout: a container that holds only scalars (or arrays of
// scalars) on one line, any other container one member per line, indented by
// two spaces. Doubles print in shortest round-trip form (`json_number`), so
// they read back exactly; NaN and infinity print as null.
//
//   nlohmann::ordered_json doc;
//   doc["samples"] = 10;
//   doc["runs"] = nlohmann::ordered_json::array({{{"round", 1}, {"slope", 0.0124}}});
//   std::string text = json_text(doc);
//   // {
//   //   "samples": 10,
//   //   "runs": [
//   //     {"round": 1, "slope": 0.0124}
//   //   ]
//   // }
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace gyro::report {

/// `doc` as text in the layout above, ending with a newline. Strings are
/// escaped as json_quote does (escape.h); keys print in insertion order.
std::string json_text(const nlohmann::ordered_json& doc);

/// A JSON number in shortest round-trip form; `null` for NaN or infinity.
std::string json_number(double v);

/// A value that is null when `v` is empty (an optional term or band edge).
nlohmann::ordered_json json_or_null(const std::optional<double>& v);

}  // namespace gyro::report
