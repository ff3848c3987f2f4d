// JSON input files through nlohmann::json (see json_input.h).
#include "json_input.h"

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <fstream>
#include <string>

#include "gyro/noise_term_names.h"
#include "json_output.h"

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

Result<NoiseTerms> read_allan_json_terms(const std::filesystem::path& path) {
  const std::string name = path.generic_string();
  auto doc = read_json_file(path);
  if (!doc) return std::move(doc).error();
  // Every key error says where such a file comes from.
  auto refuse = [](Error e) {
    e.message += " (expected the output of gyro-report allan --json)";
    return e;
  };
  if (auto obj = json_require_object(*doc, "/noise_terms", name); !obj) return refuse(obj.error());
  // The five IEEE terms must be there; the Gauss-Markov bias's two keys are
  // optional (files written before allan fitted it have neither: no such
  // bias), but never read as none when wrong.
  constexpr std::size_t kIeee = static_cast<std::size_t>(NoiseTerm::gauss_markov);
  std::array<double, kNoiseTermFieldNames.size()> fields{};
  const nlohmann::json& terms = doc->at("noise_terms");
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string_view key = kNoiseTermFieldNames[i];
    if (i >= kIeee && !terms.contains(key)) continue;
    const std::string pointer = fmt::format("/noise_terms/{}", key);
    auto v = json_number_at(*doc, pointer, name);
    if (!v) return refuse(std::move(v).error());
    if (!(std::isfinite(*v) && *v >= 0.0)) {
      return make_error(
          Errc::parse_error,
          fmt::format("{}: {}: is {}, not a non-negative number (a noise term is finite and >= 0)", name,
                      pointer, json_number(*v)));
    }
    fields[i] = *v;
  }
  const NoiseTerms t = noise_terms_from_fields(fields);
  if (t.gauss_markov.sd_dps > 0.0 && !(t.gauss_markov.tau_s > 0.0)) {
    return make_error(
        Errc::parse_error,
        fmt::format(
            "{}: /noise_terms/gauss_markov_tau_s: is {}, but gauss_markov_sd_dps is {}: a "
            "Gauss-Markov bias needs its correlation time (> 0 s)",
            name,
            terms.contains("gauss_markov_tau_s") ? json_number(t.gauss_markov.tau_s) : std::string("missing"),
            json_number(t.gauss_markov.sd_dps)));
  }
  return t;
}

}  // namespace gyro::report
