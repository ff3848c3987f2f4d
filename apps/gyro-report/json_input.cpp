// JSON input files through nlohmann::json (see json_input.h).
#include "json_input.h"

#include <fmt/format.h>

#include <fstream>
#include <string>

namespace gyro::report {

namespace {

/// The node at `pointer`, or an error naming the file and the pointer.
Result<const nlohmann::json*> node_at(const nlohmann::json& doc, std::string_view pointer,
                                      std::string_view file) {
  try {
    const nlohmann::json::json_pointer ptr{std::string(pointer)};
    if (!doc.contains(ptr))
      return make_error(Errc::parse_error, fmt::format("{}: {}: missing", file, pointer));
    return &doc.at(ptr);
  } catch (const nlohmann::json::exception& e) {
    // A malformed pointer, or a path through an array by a non-index name.
    return make_error(Errc::parse_error, fmt::format("{}: {}: {}", file, pointer, e.what()));
  }
}

}  // namespace

Result<nlohmann::json> read_json_file(const std::filesystem::path& path) {
  const std::string name = path.generic_string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Errc::io_error, fmt::format("{}: cannot open the JSON file", name));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return make_error(Errc::io_error, fmt::format("{}: read failed", name));
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // e.byte is 1-based; what() carries nlohmann's own description.
    return make_error(Errc::parse_error,
                      fmt::format("{}: not valid JSON (at byte {}): {}", name, e.byte, e.what()));
  } catch (const nlohmann::json::out_of_range& e) {
    // A number beyond a double (e.g. 1e999): nlohmann's "number overflow".
    return make_error(Errc::parse_error, fmt::format("{}: not valid JSON here: {}", name, e.what()));
  }
}

Result<void> json_require_object(const nlohmann::json& doc, std::string_view pointer, std::string_view file) {
  auto node = node_at(doc, pointer, file);
  if (!node) return std::move(node).error();
  if (!(*node)->is_object()) {
    return make_error(Errc::parse_error, fmt::format("{}: {}: is a JSON {}, not an object", file, pointer,
                                                     (*node)->type_name()));
  }
  return {};
}

Result<double> json_number_at(const nlohmann::json& doc, std::string_view pointer, std::string_view file) {
  auto node = node_at(doc, pointer, file);
  if (!node) return std::move(node).error();
  const nlohmann::json& v = **node;
  if (v.is_null())
    return make_error(Errc::parse_error, fmt::format("{}: {}: is null, not a number", file, pointer));
  if (!v.is_number()) {
    std::string text = v.dump();
    if (text.size() > 40)
      text = text.substr(0, 37) + "...";  // the type says enough; a hint of the value helps
    return make_error(Errc::parse_error, fmt::format("{}: {}: is a JSON {} ({}), not a number", file, pointer,
                                                     v.type_name(), text));
  }
  return v.get<double>();
}

}  // namespace gyro::report
