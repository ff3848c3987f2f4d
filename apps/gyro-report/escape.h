// Escaping text for gyro-report's outputs: JSON string literals and
// XML/HTML text (the HTML page and the SVG figures' <title>/<desc>).
#pragma once

#include <string>
#include <string_view>

namespace gyro::report {

/// A JSON string literal: quotes added; '"', '\\' and control characters
/// escaped (\n, \r, \t, or \u00XX).
std::string json_quote(std::string_view s);

/// Text safe inside XML/HTML elements and attribute values: & < > " '
/// replaced by their entities.
std::string xml_escape(std::string_view s);

}  // namespace gyro::report
