// faults.cpp: parsing of fault commands and schedules (see faults.h).
#include "faults.h"

#include <fmt/format.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace gyro::rig {

namespace {

std::vector<std::string_view> words(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && (s[i] == ' ' || s[i] == '\t' || s[i] == '\r')) ++i;
    std::size_t j = i;
    while (j < s.size() && s[j] != ' ' && s[j] != '\t' && s[j] != '\r') ++j;
    if (j > i) out.push_back(s.substr(i, j - i));
    i = j;
  }
  return out;
}

bool parse_double(std::string_view w, double& out) {
  const char* end = w.data() + w.size();
  auto [p, ec] = std::from_chars(w.data(), end, out);
  return ec == std::errc() && p == end && std::isfinite(out);
}

}  // namespace

std::string_view fault_name(FaultKind kind) noexcept {
  switch (kind) {
    case FaultKind::disconnect: return "disconnect";
    case FaultKind::garbage: return "garbage";
    case FaultKind::stall: return "stall";
    case FaultKind::i2c_off: return "i2c-off";
    case FaultKind::i2c_on: return "i2c-on";
    case FaultKind::delay: return "delay";
    case FaultKind::sda_low: return "sda-low";
    case FaultKind::hang: return "hang";
  }
  return "?";
}

Result<FaultCommand> parse_fault_command(std::string_view line) {
  const auto w = words(line);
  auto bad = [&](std::string_view why) {
    return make_error(Errc::parse_error, fmt::format("fault command '{}': {}", line, why));
  };
  if (w.empty()) return bad("empty");
  FaultCommand c;
  bool needs_arg = true, arg_optional = false;
  if (w[0] == "disconnect") {
    c.kind = FaultKind::disconnect;
  } else if (w[0] == "garbage") {
    c.kind = FaultKind::garbage;
  } else if (w[0] == "stall") {
    c.kind = FaultKind::stall;
  } else if (w[0] == "i2c-off") {
    c.kind = FaultKind::i2c_off;
    arg_optional = true;
  } else if (w[0] == "delay") {
    c.kind = FaultKind::delay;
  } else if (w[0] == "sda-low") {
    c.kind = FaultKind::sda_low;
    c.arg = kDefaultSdaLowClocks;
    arg_optional = true;
  } else if (w[0] == "i2c-on") {
    c.kind = FaultKind::i2c_on;
    needs_arg = false;
  } else if (w[0] == "hang") {
    c.kind = FaultKind::hang;
    needs_arg = false;
  } else {
    return bad("unknown action (expected disconnect, garbage, stall, delay, i2c-off, i2c-on, sda-low or hang)");
  }
  const std::size_t max_words = needs_arg ? 2 : 1;
  if (w.size() > max_words) return bad("too many words");
  if (needs_arg && w.size() < 2 && !arg_optional) return bad("missing argument");
  if (w.size() == 2) {
    if (!parse_double(w[1], c.arg) || c.arg < 0.0) return bad("argument must be a number >= 0");
    if (c.kind == FaultKind::garbage &&
        (c.arg < 1.0 || c.arg > 65536.0 || std::floor(c.arg) != c.arg)) {
      return bad("garbage count must be a whole number in 1..65536");
    }
    if (c.kind == FaultKind::sda_low && (c.arg < 1.0 || c.arg > 100.0 || std::floor(c.arg) != c.arg)) {
      return bad("sda-low clock count must be a whole number in 1..100");
    }
  }
  return c;
}

Result<std::vector<ScheduledFault>> parse_fault_schedule(std::string_view text, const std::string& source) {
  std::vector<ScheduledFault> out;
  std::size_t line_no = 0, pos = 0;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line = text.substr(pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    const auto w = words(line);
    if (w.empty()) {
      if (nl == text.size()) break;
      continue;
    }
    ScheduledFault f;
    if (!parse_double(w[0], f.at_s) || f.at_s < 0.0) {
      return make_error(Errc::parse_error,
                        fmt::format("{}:{}: expected a time in simulated seconds >= 0, got '{}'", source, line_no, w[0]));
    }
    const auto rest = static_cast<std::size_t>(w[0].data() - line.data()) + w[0].size();
    auto cmd = parse_fault_command(line.substr(rest));
    if (!cmd) return make_error(Errc::parse_error, fmt::format("{}:{}: {}", source, line_no, cmd.error().message));
    f.command = *cmd;
    out.push_back(f);
    if (nl == text.size()) break;
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const ScheduledFault& a, const ScheduledFault& b) { return a.at_s < b.at_s; });
  return out;
}

Result<std::vector<ScheduledFault>> read_fault_schedule(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  if (in) text << in.rdbuf();
  if (!in || in.bad()) {
    return make_error(Errc::io_error,
                      fmt::format("{}: cannot read the fault schedule: {}", path, std::strerror(errno)));
  }
  return parse_fault_schedule(text.str(), path);
}

}  // namespace gyro::rig
