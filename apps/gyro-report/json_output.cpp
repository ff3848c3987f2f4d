// The printer of json_output.h.
#include "json_output.h"

#include <fmt/format.h>

#include <cmath>
#include <string>

#include "escape.h"

namespace gyro::report {

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  // fmt's shortest "-0" reads back as the integer 0 in JSON readers: keep the sign.
  if (v == 0.0 && std::signbit(v)) return "-0.0";
  return fmt::format("{}", v);
}

namespace {

using nlohmann::ordered_json;

bool is_scalar(const ordered_json& v) { return !v.is_object() && !v.is_array(); }

/// Printed on one line: every member a scalar or an array of scalars.
bool is_flat(const ordered_json& v) {
  for (const auto& m : v) {
    if (is_scalar(m)) continue;
    if (!m.is_array()) return false;
    for (const auto& e : m) {
      if (!is_scalar(e)) return false;
    }
  }
  return true;
}

void append_scalar(const ordered_json& v, std::string& out) {
  switch (v.type()) {
    case ordered_json::value_t::null:
      out += "null";
      break;
    case ordered_json::value_t::boolean:
      out += v.get<bool>() ? "true" : "false";
      break;
    case ordered_json::value_t::number_integer:
      out += fmt::format("{}", v.get<std::int64_t>());
      break;
    case ordered_json::value_t::number_unsigned:
      out += fmt::format("{}", v.get<std::uint64_t>());
      break;
    case ordered_json::value_t::number_float:
      out += json_number(v.get<double>());
      break;
    case ordered_json::value_t::string:
      out += json_quote(v.get_ref<const std::string&>());
      break;
    default:  // binary and discarded values are never built here
      out += "null";
      break;
  }
}

void append(const ordered_json& v, int indent, std::string& out) {
  if (is_scalar(v)) {
    append_scalar(v, out);
    return;
  }
  const bool object = v.is_object();
  const char open = object ? '{' : '[';
  const char close = object ? '}' : ']';
  if (v.empty()) {
    out += open;
    out += close;
    return;
  }
  const bool flat = is_flat(v);
  const std::string pad(static_cast<std::size_t>(indent) + 2, ' ');
  out += open;
  bool first = true;
  for (auto it = v.begin(); it != v.end(); ++it) {
    if (!first) out += ',';
    first = false;
    if (flat) {
      if (it != v.begin()) out += ' ';
    } else {
      out += '\n';
      out += pad;
    }
    if (object) {
      out += json_quote(it.key());
      out += ": ";
    }
    append(*it, indent + 2, out);
  }
  if (!flat) {
    out += '\n';
    out.append(static_cast<std::size_t>(indent), ' ');
  }
  out += close;
}

}  // namespace

std::string json_text(const ordered_json& doc) {
  std::string out;
  append(doc, 0, out);
  out += '\n';
  return out;
}

ordered_json json_or_null(const std::optional<double>& v) {
  return v ? ordered_json(*v) : ordered_json(nullptr);
}

}  // namespace gyro::report
