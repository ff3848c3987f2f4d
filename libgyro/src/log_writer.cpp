// The run log writer (gyro/log.h).
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <iterator>

#include "csv_table_reader.h"
#include "gyro/log.h"
#include "gyro/text_escape.h"
#include "text_file_writer.h"

namespace gyro {

namespace {
using detail::trim_blanks;

bool has_line_end(std::string_view s) noexcept {
  return s.find('\n') != std::string_view::npos || s.find('\r') != std::string_view::npos;
}
bool has_surrounding_blanks(std::string_view s) noexcept { return trim_blanks(s).size() != s.size(); }
}  // namespace

struct LogWriter::Impl {
  explicit Impl(detail::TextFileWriter f) : file(std::move(f)) {}
  detail::TextFileWriter file;
  std::size_t extra_columns = 0;
  struct Slot {
    std::string key;
    std::uint64_t offset;  // of the value's first byte in the file
    std::size_t width;
  };
  std::vector<Slot> reserved;
};

LogWriter::LogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&&) noexcept = default;
LogWriter::~LogWriter() = default;

Result<LogWriter> LogWriter::create(const std::filesystem::path& path, int samples, int round,
                                    const std::vector<std::pair<std::string, std::string>>& extra_metadata,
                                    const std::vector<std::string>& extra_columns, CreateMode mode,
                                    const std::vector<ReservedMetadata>& reserved) {
  const auto invalid = [](std::string message) {
    return make_error(Errc::invalid_argument, std::move(message));
  };
  if (samples < 1) return invalid(fmt::format("samples must be >= 1, got {}", samples));
  if (round < 1) return invalid(fmt::format("round must be >= 1, got {}", round));
  for (std::size_t i = 0; i < extra_metadata.size(); ++i) {
    const auto& [key, value] = extra_metadata[i];
    if (key.empty() || key.find(':') != std::string::npos || has_line_end(key) ||
        has_surrounding_blanks(key) || key == "samples" || key == "round") {
      return invalid(
          fmt::format("metadata key {} is not allowed (empty, ':', a line end, surrounding blanks, "
                      "or samples/round)",
                      quoted_excerpt(key)));
    }
    if (has_line_end(value) || has_surrounding_blanks(value)) {
      return invalid(fmt::format("metadata value of '{}' has a line end or surrounding blanks: {}", key,
                                 quoted_excerpt(value)));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (extra_metadata[j].first == key) return invalid(fmt::format("metadata key '{}' given twice", key));
    }
  }
  constexpr std::size_t kMaxReservedWidth = 64;
  for (std::size_t i = 0; i < reserved.size(); ++i) {
    const ReservedMetadata& r = reserved[i];
    if (r.key.empty() || r.key.find(':') != std::string::npos || has_line_end(r.key) ||
        has_surrounding_blanks(r.key) || r.key == "samples" || r.key == "round")
      return invalid(
          fmt::format("reserved metadata key {} is not allowed (empty, ':', a line end, "
                      "surrounding blanks, or samples/round)",
                      quoted_excerpt(r.key)));
    const auto same = [&](const auto& e) { return e.first == r.key; };
    if (std::any_of(extra_metadata.begin(), extra_metadata.end(), same) ||
        std::any_of(reserved.begin(), reserved.begin() + static_cast<std::ptrdiff_t>(i),
                    [&](const ReservedMetadata& o) { return o.key == r.key; }))
      return invalid(fmt::format("metadata key '{}' given twice", r.key));
    if (r.width < 1 || r.width > kMaxReservedWidth || r.initial.empty() || r.initial.size() > r.width ||
        has_line_end(r.initial) || has_surrounding_blanks(r.initial))
      return invalid(
          fmt::format("reserved metadata '{}': the width must be 1..{} and the initial value "
                      "non-empty, that long at most, with no line end or surrounding blanks",
                      r.key, kMaxReservedWidth));
  }
  for (std::size_t i = 0; i < extra_columns.size(); ++i) {
    const std::string& name = extra_columns[i];
    if (name.empty() || name.find_first_of(",#\"\n\r") != std::string::npos || name == "seq" ||
        name == "t_s" || name == "yaw_deg" ||
        std::find(extra_columns.begin(), extra_columns.begin() + static_cast<std::ptrdiff_t>(i), name) !=
            extra_columns.begin() + static_cast<std::ptrdiff_t>(i)) {
      return invalid(
          fmt::format("column name {} is not allowed (empty, repeated, seq/t_s/yaw_deg, or one of "
                      ",#\" or a line end)",
                      quoted_excerpt(name)));
    }
  }

  auto file = detail::TextFileWriter::create(path, mode);
  if (!file) return file.error();
  auto impl = std::make_unique<Impl>(std::move(*file));
  impl->extra_columns = extra_columns.size();
  std::string& buffer = impl->file.buffer();
  auto out = std::back_inserter(buffer);
  fmt::format_to(out, "{}\n# samples: {}\n# round: {}\n", kLogMagic, samples, round);
  for (const auto& [key, value] : extra_metadata) fmt::format_to(out, "# {}: {}\n", key, value);
  for (const ReservedMetadata& r : reserved) {
    fmt::format_to(out, "# {}: ", r.key);
    // Nothing has been written yet: the buffer's offset is the file's.
    impl->reserved.push_back({r.key, buffer.size(), r.width});
    fmt::format_to(out, "{:<{}}\n", r.initial, r.width);
  }
  buffer += "seq,t_s,yaw_deg";
  for (const auto& name : extra_columns) fmt::format_to(out, ",{}", name);
  buffer += '\n';
  return LogWriter(std::move(impl));
}

Result<void> LogWriter::write_row(std::uint64_t seq, double t_s, double yaw_deg,
                                  std::span<const double> extra) {
  Impl& w = *impl_;
  if (auto bad = w.file.unusable()) return *bad;
  if (extra.size() != w.extra_columns) {
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: row {} has {} extra values, the log has {} extra columns",
                                  w.file.path().string(), seq, extra.size(), w.extra_columns));
  }
  bool finite = std::isfinite(t_s) && std::isfinite(yaw_deg);
  for (const double v : extra) finite = finite && std::isfinite(v);
  if (!finite) {
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: row {} has a NaN or infinite value", w.file.path().string(), seq));
  }
  auto out = std::back_inserter(w.file.buffer());
  fmt::format_to(out, "{},{:.6f},{:.6f}", seq, t_s, yaw_deg);
  for (const double v : extra) fmt::format_to(out, ",{:.6f}", v);
  w.file.buffer() += '\n';
  return w.file.push_if_full();
}

Result<void> LogWriter::fill_reserved(std::string_view key, std::string_view value) {
  Impl& w = *impl_;
  const auto slot =
      std::find_if(w.reserved.begin(), w.reserved.end(), [&](const Impl::Slot& s) { return s.key == key; });
  if (slot == w.reserved.end())
    return make_error(Errc::invalid_argument,
                      fmt::format("{}: no reserved metadata '{}'", w.file.path().string(), key));
  if (value.empty() || value.size() > slot->width || has_line_end(value) || has_surrounding_blanks(value))
    return make_error(
        Errc::invalid_argument,
        fmt::format("{}: reserved metadata '{}': the value {} is empty, longer than {} bytes, or "
                    "has a line end or surrounding blanks",
                    w.file.path().string(), key, quoted_excerpt(value), slot->width));
  return w.file.write_at(slot->offset, fmt::format("{:<{}}", value, slot->width));
}

Result<void> LogWriter::flush(bool durable) { return impl_->file.flush(durable); }

Result<void> LogWriter::close() { return impl_->file.close(); }

const std::filesystem::path& LogWriter::path() const noexcept { return impl_->file.path(); }

}  // namespace gyro
