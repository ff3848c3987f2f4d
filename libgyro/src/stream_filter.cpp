// The filter a stream file states (see gyro/stream_filter.h).
#include "gyro/stream_filter.h"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

#include "gyro/log.h"
#include "gyro/sensor_model.h"

namespace gyro {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

}  // namespace

Result<std::optional<StreamFilter>> read_stream_filter(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Errc::io_error, fmt::format("{}: cannot open", path.string()));
  std::optional<double> bandwidth;
  std::optional<int> cfg;
  std::string line;
  for (std::size_t n = 1; std::getline(in, line); ++n) {
    const std::string_view l = trim(line);
    if (l.empty()) continue;
    if (l.front() != '#') break;  // the header row: the metadata is over
    const std::string_view body = trim(l.substr(1));
    const auto colon = body.find(':');
    if (colon == std::string_view::npos) continue;  // a comment
    const std::string_view key = trim(body.substr(0, colon));
    const std::string_view value = trim(body.substr(colon + 1));
    if (key == "dlpf_bandwidth_hz") {
      const auto v = parse_log_number(value);
      if (!v || !(*v > 0.0)) {
        return make_error(Errc::parse_error,
                          fmt::format("{}:{}: dlpf_bandwidth_hz '{}' is not a positive number of Hz",
                                      path.string(), n, value));
      }
      bandwidth = *v;
    } else if (key == "dlpf_cfg") {
      const auto v = parse_log_number(value);
      if (!v || *v != std::floor(*v) || *v < 0 || *v > 7) {
        return make_error(Errc::parse_error, fmt::format("{}:{}: dlpf_cfg '{}' is not an integer 0..7",
                                                         path.string(), n, value));
      }
      cfg = static_cast<int>(*v);
    }
  }
  if (in.bad()) return make_error(Errc::io_error, fmt::format("{}: cannot read", path.string()));
  if (!bandwidth && !cfg) return std::optional<StreamFilter>{};
  StreamFilter f;
  f.dlpf_cfg = cfg;
  f.bandwidth_from_cfg = !bandwidth.has_value();
  f.bandwidth_hz = bandwidth ? *bandwidth : dlpf_bandwidth_hz(static_cast<std::uint8_t>(*cfg));
  return std::optional<StreamFilter>{f};
}

}  // namespace gyro
