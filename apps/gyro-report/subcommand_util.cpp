// Helpers shared by gyro-report's subcommands (see subcommand_util.h).
#include "subcommand_util.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <sstream>

#include "gyro/log.h"

namespace gyro::report {

std::string json_number(double v) { return std::isfinite(v) ? fmt::format("{}", v) : std::string("null"); }

Result<NoiseTerms> read_allan_json_terms(const std::filesystem::path& path) {
  const std::string name = path.generic_string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Errc::io_error, fmt::format("{}: cannot open the Allan JSON file", name));
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) return make_error(Errc::io_error, fmt::format("{}: read failed", name));
  const std::size_t key = text.find("\"noise_terms\"");
  const std::size_t open = key == std::string::npos ? std::string::npos : text.find('{', key);
  const std::size_t close = open == std::string::npos ? std::string::npos : text.find('}', open);
  if (close == std::string::npos) {
    return make_error(
        Errc::parse_error,
        fmt::format("{}: no \"noise_terms\" object (is it the output of gyro-report allan --json?)", name));
  }
  const std::string_view obj(text.data() + open, close - open);
  auto get = [&](std::string_view k, double& out) -> Result<void> {
    const std::string quoted = fmt::format("\"{}\"", k);
    const std::size_t at = obj.find(quoted);
    if (at == std::string_view::npos) {
      out = 0.0;
      return {};
    }
    std::size_t p = obj.find(':', at + quoted.size());
    if (p == std::string_view::npos)
      return make_error(Errc::parse_error, fmt::format("{}: {} has no value", name, k));
    ++p;
    while (p < obj.size() && (obj[p] == ' ' || obj[p] == '\n' || obj[p] == '\t' || obj[p] == '\r')) ++p;
    std::size_t e = p;
    while (e < obj.size() && obj[e] != ',' && obj[e] != '}' && obj[e] != '\n' && obj[e] != ' ') ++e;
    const std::string_view value = obj.substr(p, e - p);
    if (value == "null") {
      out = 0.0;
      return {};
    }
    const auto v = parse_log_number(value);
    if (!v || *v < 0.0) {
      return make_error(Errc::parse_error,
                        fmt::format("{}: noise_terms.{} is '{}', not a non-negative number", name, k, value));
    }
    out = *v;
    return {};
  };
  NoiseTerms t;
  for (auto [k, dst] : {std::pair<std::string_view, double*>{"quantization_deg", &t.quantization_deg},
                        {"angle_random_walk_dps_per_sqrt_hz", &t.angle_random_walk_dps_rthz},
                        {"bias_instability_dps", &t.bias_instability_dps},
                        {"rate_random_walk_dps_per_sqrt_s", &t.rate_random_walk_dps_rts},
                        {"rate_ramp_dps2", &t.rate_ramp_dps2}}) {
    if (auto r = get(k, *dst); !r) return r.error();
  }
  return t;
}

int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // app.exit prints the help or the error; it returns 0 for a help request.
    return app.exit(e) == 0 ? kSubExitOk : kSubExitUsage;
  }
  return -1;
}

}  // namespace gyro::report
