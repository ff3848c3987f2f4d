// Helpers shared by gyro-report's subcommands (see subcommand_util.h).
#include "subcommand_util.h"

#include <fmt/format.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <string>
#include <utility>

#include "json_input.h"

namespace gyro::report {

std::string json_number(double v) {
  if (!std::isfinite(v)) return "null";
  // fmt's shortest "-0" reads back as the integer 0 in JSON readers: keep the sign.
  if (v == 0.0 && std::signbit(v)) return "-0.0";
  return fmt::format("{}", v);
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
  NoiseTerms t;
  // The five IEEE terms must be there; the Gauss-Markov bias's two keys are
  // optional (files written before allan fitted it have neither: no such
  // bias), but never read as none when wrong.
  struct Key {
    std::string_view name;
    double* dst;
    bool required;
  };
  const nlohmann::json& terms = doc->at("noise_terms");
  for (const Key& k : {Key{"quantization_deg", &t.quantization_deg, true},
                       Key{"angle_random_walk_dps_per_sqrt_hz", &t.angle_random_walk_dps_rthz, true},
                       Key{"bias_instability_dps", &t.bias_instability_dps, true},
                       Key{"rate_random_walk_dps_per_sqrt_s", &t.rate_random_walk_dps_rts, true},
                       Key{"rate_ramp_dps2", &t.rate_ramp_dps2, true},
                       Key{"gauss_markov_sd_dps", &t.gauss_markov.sd_dps, false},
                       Key{"gauss_markov_tau_s", &t.gauss_markov.tau_s, false}}) {
    if (!k.required && !terms.contains(k.name)) continue;
    const std::string pointer = fmt::format("/noise_terms/{}", k.name);
    auto v = json_number_at(*doc, pointer, name);
    if (!v) return refuse(std::move(v).error());
    if (!(std::isfinite(*v) && *v >= 0.0)) {
      return make_error(
          Errc::parse_error,
          fmt::format("{}: {}: is {}, not a non-negative number (a noise term is finite and >= 0)", name,
                      pointer, json_number(*v)));
    }
    *k.dst = *v;
  }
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

CLI::App& subcommand(CLI::App& parent, const std::string& name, const std::string& help,
                     std::size_t column_width) {
  CLI::App* app = parent.add_subcommand(name, help);
  // Its own formatter: the parent's (shared by default) lists subcommands by one line.
  auto formatter = std::make_shared<CLI::Formatter>();
  formatter->column_width(column_width);
  app->formatter(formatter);
  return *app;
}

std::string SubcommandListing::make_subcommand(const CLI::App* sub) const {
  const std::string& help = sub->get_description();
  std::stringstream out;
  CLI::detail::format_help(out, sub->get_name(), help.substr(0, help.find('\n')), get_column_width());
  return out.str();
}

}  // namespace gyro::report
