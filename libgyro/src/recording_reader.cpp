// Other loggers' recordings (gyro/recording_reader.h), on the project's CSV
// reader (csv_table_reader.h: its block reads, header row, field splitter
// and number parser); this file adds the rows' own shape: a timestamp kept
// exact until its epoch is subtracted, several rate columns, units.
#include "gyro/recording_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>

#include "csv_table_reader.h"
#include "decimal_parse.h"
#include "gyro/imu_log.h"  // kImuLogMagic
#include "gyro/name_list.h"
#include "gyro/text_escape.h"

namespace gyro {
namespace {

/// A timestamp as read: whole units and the fraction of one (the same
/// sign), so that subtracting the first one loses nothing a double would.
struct Stamp {
  std::int64_t whole = 0;
  double frac = 0;
};

/// Most whole units a timestamp may have (2^62, 4.6e18: a Unix time in ns
/// is 1.7e18), so that the difference of two fits an int64.
constexpr std::uint64_t kMaxWhole = std::uint64_t{1} << 62;

/// `-?digits(.digits)?` with at most kMaxWhole whole units and a fraction of at most 19 digits and a mantissa
/// <= 2^53 (one correctly rounded division, decimal_parse.h). Returns the end of the number, or nullptr when
/// the text does not start with that form.
const char* parse_stamp_simple(const char* p, const char* end, Stamp& out) noexcept {
  bool negative = false;
  if (p != end && *p == '-') {
    negative = true;
    ++p;
  }
  std::uint64_t whole = 0;
  std::size_t whole_digits = 0;
  p = detail::read_digits(p, end, whole, whole_digits);
  if (whole_digits == 0 || whole_digits > 19 || whole > kMaxWhole) return nullptr;
  double frac = 0;
  if (p != end && *p == '.') {
    std::uint64_t m = 0;
    std::size_t frac_digits = 0;
    p = detail::read_digits(p + 1, end, m, frac_digits);
    if (frac_digits == 0 || frac_digits > 19 || m > detail::kTwoTo53) return nullptr;
    frac = static_cast<double>(m) / detail::kPow10[frac_digits];
  }
  const auto w = static_cast<std::int64_t>(whole);
  out = negative ? Stamp{-w, -frac} : Stamp{w, frac};
  return p;
}

/// A whole field as a timestamp: the simple form exactly, any other number
/// (`1.7e18`, `5.`) as a double split into whole and fraction.
std::optional<Stamp> parse_stamp_field(std::string_view text) noexcept {
  const char* const e = text.data() + text.size();
  Stamp s;
  if (const char* q = parse_stamp_simple(text.data(), e, s); q == e) return s;
  const auto v = detail::parse_number_field(text);
  if (!v || !(std::fabs(*v) <= static_cast<double>(kMaxWhole))) return std::nullopt;
  const double w = std::trunc(*v);
  return Stamp{static_cast<std::int64_t>(w), *v - w};
}

bool is_nan_text(std::string_view f) noexcept {
  return f.size() == 3 && (f[0] == 'n' || f[0] == 'N') && (f[1] == 'a' || f[1] == 'A') &&
         (f[2] == 'n' || f[2] == 'N');
}

constexpr bool is_blank(char c) noexcept { return c == ' ' || c == '\t'; }

/// A column's role in a row: a rate column's index (>= 0) or one of these.
constexpr int kIgnored = -1;
constexpr int kTime = -2;

}  // namespace

Result<TimeUnit> parse_time_unit(std::string_view text) {
  for (const TimeUnit u : {TimeUnit::s, TimeUnit::ms, TimeUnit::us, TimeUnit::ns}) {
    if (text == time_unit_name(u)) return u;
  }
  return make_error(Errc::invalid_argument,
                    fmt::format("time unit {}: expected s, ms, us or ns", quoted_excerpt(text)));
}

std::string_view time_unit_name(TimeUnit unit) noexcept {
  switch (unit) {
    case TimeUnit::s:
      return "s";
    case TimeUnit::ms:
      return "ms";
    case TimeUnit::us:
      return "us";
    case TimeUnit::ns:
      return "ns";
  }
  return "s";
}

Result<RateUnit> parse_rate_unit(std::string_view text) {
  if (text == "deg/s") return RateUnit{RateUnit::Kind::deg_per_s, 0};
  if (text == "rad/s") return RateUnit{RateUnit::Kind::rad_per_s, 0};
  if (text.starts_with("lsb:")) {
    const auto scale = detail::parse_number_field(text.substr(4));
    if (scale && *scale > 0.0) return RateUnit{RateUnit::Kind::lsb, *scale};
  }
  return make_error(Errc::invalid_argument,
                    fmt::format("rate unit {}: expected deg/s, rad/s or lsb:SCALE (SCALE in LSB per deg/s, a "
                                "positive number, e.g. lsb:131)",
                                quoted_excerpt(text)));
}

std::string rate_unit_name(const RateUnit& unit) {
  switch (unit.kind) {
    case RateUnit::Kind::deg_per_s:
      return "deg/s";
    case RateUnit::Kind::rad_per_s:
      return "rad/s";
    case RateUnit::Kind::lsb:
      return fmt::format("lsb:{}", unit.lsb_per_dps);
  }
  return "deg/s";
}

struct RecordingReader::Impl {
  std::unique_ptr<detail::CsvTableReader> table;
  RecordingLayout layout;
  std::vector<int> roles;  // per column of the header: kTime, kIgnored or the rate index
  std::size_t time_index = 0;
  std::size_t columns = 0;       // rate columns and plain columns
  std::size_t rate_columns = 0;  // the first ones, converted from rate_unit
  double units_per_second = 1;
  bool have_origin = false;
  Stamp origin;
  double last_units = 0;  // the last row's time since the origin, in the file's unit
  std::uint64_t last_line = 0;
  std::vector<double> t_s, rates;  // the batch, sized once to batch_rows (x columns)

  Result<void> bind();
  bool parse_fast(const char*& p_io, const char* end, Stamp& t, double* raw) const noexcept;
  Result<bool> parse_slow(Stamp& t, double* raw);
  Result<void> accept(const Stamp& t, double* raw, std::size_t row);
  Result<RecordingBatch> next_batch();
};

// Maps the layout's names to the header's columns.
Result<void> RecordingReader::Impl::bind() {
  const auto& names = table->info.columns;
  const auto& source = table->info.source;
  if (layout.rate_columns.empty()) {
    return make_error(Errc::invalid_argument, fmt::format("{}: no rate column asked for", source));
  }
  std::vector<std::string> wanted = layout.rate_columns;  // the rate columns, then the plain ones
  wanted.insert(wanted.end(), layout.plain_columns.begin(), layout.plain_columns.end());
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    const std::string& c = wanted[k];
    if (c == layout.time_column) {
      return make_error(Errc::invalid_argument,
                        fmt::format("{}: column {} asked for as both the time and a rate column", source,
                                    quoted_excerpt(c)));
    }
    if (std::find(wanted.begin(), wanted.begin() + static_cast<std::ptrdiff_t>(k), c) !=
        wanted.begin() + static_cast<std::ptrdiff_t>(k)) {
      return make_error(Errc::invalid_argument,
                        fmt::format("{}: {} column {} asked for twice", source,
                                    k < layout.rate_columns.size() ? "rate" : "plain", quoted_excerpt(c)));
    }
  }
  roles.assign(names.size(), kIgnored);
  auto find = [&](const std::string& name, int role) -> Result<void> {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) {
      return table->fail(Errc::missing_metadata,
                         fmt::format("{}: the header row has no column {} (its columns: {})",
                                     table->where(table->line), quoted_excerpt(name), name_list(names)));
    }
    roles[static_cast<std::size_t>(it - names.begin())] = role;
    if (role == kTime) time_index = static_cast<std::size_t>(it - names.begin());
    return {};
  };
  if (auto r = find(layout.time_column, kTime); !r) return r;
  for (std::size_t k = 0; k < wanted.size(); ++k) {
    if (auto r = find(wanted[k], static_cast<int>(k)); !r) return r;
  }
  columns = wanted.size();
  rate_columns = layout.rate_columns.size();
  constexpr double kPerSecond[] = {1.0, 1e3, 1e6, 1e9};
  units_per_second = kPerSecond[static_cast<std::size_t>(layout.time_unit)];
  const std::size_t want = table->options.batch_rows;
  t_s.resize(want);
  rates.resize(want * columns);
  return {};
}

// The common row: every field in its simplest form (no blanks around it,
// no nan). False when anything differs: parse_slow decides. `p` is at a line
// start inside the complete region, which ends with '\n'.
bool RecordingReader::Impl::parse_fast(const char*& p_io, const char* end, Stamp& t,
                                       double* raw) const noexcept {
  const char* p = p_io;
  const char delim = table->delimiter;
  const bool blanks = delim == ' ';
  if (blanks) {
    while (is_blank(*p)) ++p;
  }
  const std::size_t n = roles.size();
  for (std::size_t i = 0; i < n; ++i) {
    const int role = roles[i];
    if (role == kTime) {
      p = parse_stamp_simple(p, end, t);
      if (p == nullptr) return false;
    } else if (role >= 0) {
      p = detail::parse_simple_decimal(p, end, raw[role]);
      if (p == nullptr) return false;
    } else if (blanks) {
      while (!is_blank(*p) && *p != '\r' && *p != '\n') ++p;
    } else {
      const char* start = p;
      while (*p != delim && *p != '\n') ++p;
      if (p != start && p[-1] == '\r' && *p == '\n') --p;
    }
    if (i + 1 < n) {
      if (blanks) {
        if (!is_blank(*p)) return false;
        while (is_blank(*p)) ++p;
        if (*p == '\r' || *p == '\n') return false;
      } else {
        if (*p != delim) return false;
        ++p;
      }
    } else {
      if (blanks) {
        while (is_blank(*p)) ++p;
      }
      if (*p == '\r') ++p;  // a '\r' is never the last byte of the region
      if (*p != '\n') return false;
      ++p;
    }
  }
  p_io = p;
  return true;
}

// The careful row parser: the row, or a line to skip (false: blank or a
// comment), or what is wrong at file:line.
Result<bool> RecordingReader::Impl::parse_slow(Stamp& t, double* raw) {
  detail::CsvTableReader& tb = *table;
  const char* s = tb.data + tb.pos;
  const auto* nl = static_cast<const char*>(std::memchr(s, '\n', tb.complete_end - tb.pos));
  std::string_view text(s, static_cast<std::size_t>(nl - s));
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  const std::uint64_t line_no = tb.line + 1;
  auto advance = [&] {
    tb.pos = static_cast<std::size_t>(nl - tb.data) + 1;
    tb.line = line_no;
  };
  const std::string_view trimmed = detail::trim_blanks(text);
  if (trimmed.empty() || trimmed.front() == '#') {
    advance();
    if (trimmed.empty()) tb.note_blank();
    return false;
  }
  tb.split_fields(text, tb.fields);
  const auto& names = tb.info.columns;
  if (tb.fields.size() != roles.size()) {
    return tb.fail(Errc::parse_error,
                   fmt::format("{}: expected {} fields ({}), got {}: {}", tb.where(line_no), roles.size(),
                               name_list(names), tb.fields.size(), quoted_excerpt(text)));
  }
  for (std::size_t i = 0; i < roles.size(); ++i) {
    const int role = roles[i];
    const std::string_view field = tb.fields[i];
    if (role == kTime) {
      const auto st = parse_stamp_field(field);
      if (!st) {
        return tb.fail(
            Errc::parse_error,
            fmt::format("{}: column {}: expected a time in {} (a number of magnitude at most 2^62), got {}",
                        tb.where(line_no), names[i], time_unit_name(layout.time_unit),
                        quoted_excerpt(field)));
      }
      t = *st;
    } else if (role >= 0) {
      if (is_nan_text(field)) {
        raw[role] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      const auto v = detail::parse_number_field(field);
      if (!v) {
        const std::string what = static_cast<std::size_t>(role) < rate_columns
                                     ? "a rate in " + rate_unit_name(layout.rate_unit)
                                     : std::string("a number");
        return tb.fail(Errc::parse_error,
                       fmt::format("{}: column {}: expected {} (a number, or nan for a lost "
                                   "sample), got {}",
                                   tb.where(line_no), names[i], what, quoted_excerpt(field)));
      }
      raw[role] = *v;
    }
  }
  advance();
  return true;
}

// A parsed row (at table->line) into the batch: its time since the first
// one, never decreasing, and its rates in deg/s.
Result<void> RecordingReader::Impl::accept(const Stamp& t, double* raw, std::size_t row) {
  if (!have_origin) {
    have_origin = true;
    origin = t;
  }
  // Whole units first (exact in int64, and in a double below 2^53 units),
  // then the fractions: nothing is rounded before the epoch is gone.
  const double units = static_cast<double>(t.whole - origin.whole) + (t.frac - origin.frac);
  if (units < last_units) {
    return table->fail(
        Errc::parse_error,
        fmt::format("{}: the clock steps backwards: column {} goes back {:.9g} s from line {} to this line "
                    "(the rows are out of time order, or the logger's clock was reset); sort the rows by "
                    "time, or cut the file at this line and give the parts as separate files",
                    table->where(table->line), table->info.columns[time_index],
                    (last_units - units) / units_per_second, last_line));
  }
  last_units = units;
  last_line = table->line;
  t_s[row] = units / units_per_second;
  double* out = &rates[row * columns];
  switch (layout.rate_unit.kind) {
    case RateUnit::Kind::deg_per_s:
      break;
    case RateUnit::Kind::rad_per_s:
      for (std::size_t k = 0; k < rate_columns; ++k) out[k] = raw[k] * (180.0 / std::numbers::pi);
      break;
    case RateUnit::Kind::lsb:
      for (std::size_t k = 0; k < rate_columns; ++k) out[k] = raw[k] / layout.rate_unit.lsb_per_dps;
      break;
  }
  return {};
}

Result<RecordingBatch> RecordingReader::Impl::next_batch() {
  detail::CsvTableReader& tb = *table;
  if (tb.failure) return *tb.failure;
  const std::size_t want = tb.options.batch_rows;
  std::size_t count = 0;
  while (count < want) {
    if (tb.pos == tb.complete_end) {
      if (!tb.refill()) {
        if (tb.failure) return *tb.failure;
        tb.finish();
        break;
      }
      continue;
    }
    const char* p = tb.data + tb.pos;
    const char* const region_end = tb.data + tb.complete_end;
    while (p != region_end && count < want) {
      if (*p == '\n' || (*p == '\r' && p[1] == '\n')) {  // a blank line
        ++tb.line;
        tb.note_blank();
        p += *p == '\n' ? 1 : 2;
        continue;
      }
      if (*p == '#') {  // a comment
        p = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(region_end - p))) + 1;
        ++tb.line;
        continue;
      }
      Stamp t;
      double* raw = &rates[count * columns];  // parsed in place, converted by accept()
      if (parse_fast(p, region_end, t, raw)) {
        ++tb.line;
      } else {
        tb.pos = static_cast<std::size_t>(p - tb.data);
        auto r = parse_slow(t, raw);
        if (!r) return r.error();
        p = tb.data + tb.pos;
        if (!*r) continue;
      }
      if (auto a = accept(t, raw, count); !a) return a.error();
      ++count;
    }
    tb.pos = static_cast<std::size_t>(p - tb.data);
  }
  tb.rows += count;
  return RecordingBatch{std::span<const double>(t_s.data(), count),
                        std::span<const double>(rates.data(), count * columns), columns};
}

RecordingReader::RecordingReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
RecordingReader::RecordingReader(RecordingReader&&) noexcept = default;
RecordingReader& RecordingReader::operator=(RecordingReader&&) noexcept = default;
RecordingReader::~RecordingReader() = default;

Result<RecordingReader> RecordingReader::open(const std::filesystem::path& path,
                                              const RecordingLayout& layout, const LogReadOptions& options) {
  auto table = detail::open_csv_table(path, options, detail::kForeignSchema);
  if (!table) return std::move(table).error();
  auto impl = std::make_unique<Impl>();
  impl->table = std::move(*table);
  impl->layout = layout;
  if (auto r = impl->bind(); !r) return r.error();
  return RecordingReader(std::move(impl));
}

Result<RecordingReader> RecordingReader::from_text(std::string source, std::string_view text,
                                                   const RecordingLayout& layout,
                                                   const LogReadOptions& options) {
  auto table = detail::csv_table_from_text(std::move(source), text, options, detail::kForeignSchema);
  if (!table) return std::move(table).error();
  auto impl = std::make_unique<Impl>();
  impl->table = std::move(*table);
  impl->layout = layout;
  if (auto r = impl->bind(); !r) return r.error();
  return RecordingReader(std::move(impl));
}

const LogInfo& RecordingReader::info() const noexcept { return impl_->table->info; }
char RecordingReader::delimiter() const noexcept { return impl_->table->delimiter; }
Result<RecordingBatch> RecordingReader::next_batch() { return impl_->next_batch(); }
std::uint64_t RecordingReader::rows_read() const noexcept { return impl_->table->rows; }
const std::vector<std::string>& RecordingReader::warnings() const noexcept { return impl_->table->warnings; }

namespace {

/// The IMU stream's magic family: a first line starting with it and naming
/// another version is refused rather than read as another logger's file.
constexpr std::string_view kImuMagicFamily = "# gyro-drift imu stream v";

/// The first line of `path` (at most `limit` bytes, without a UTF-8 BOM,
/// its line end and trailing blanks): enough to compare with a magic line.
std::string first_line(const std::filesystem::path& path, std::size_t limit) {
  std::ifstream in(path, std::ios::binary);
  std::string head(limit, '\0');
  in.read(head.data(), static_cast<std::streamsize>(limit));
  head.resize(static_cast<std::size_t>(in.gcount()));
  if (head.starts_with("\xEF\xBB\xBF")) head.erase(0, 3);
  head.resize(std::min(head.find('\n'), head.size()));
  while (!head.empty() && (head.back() == '\r' || head.back() == ' ' || head.back() == '\t')) head.pop_back();
  return head;
}

/// The value of `# key: value` among the leading '#' lines of `path` (its
/// first 64 KiB; blanks trimmed), if any: an IMU stream's own metadata, which
/// the foreign-table reader takes for comments.
std::optional<std::string> leading_metadata(const std::filesystem::path& path, std::string_view key) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  for (std::size_t read = 0; read < (std::size_t{1} << 16) && std::getline(in, line);
       read += line.size() + 1) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (!line.starts_with('#')) break;
    const std::string_view body = detail::trim_blanks(std::string_view(line).substr(1));
    const auto colon = body.find(':');
    if (colon == std::string_view::npos || detail::trim_blanks(body.substr(0, colon)) != key) continue;
    return std::string(detail::trim_blanks(body.substr(colon + 1)));
  }
  return std::nullopt;
}

}  // namespace

Result<RecordingHead> read_recording_head(const std::filesystem::path& path) {
  LogReadOptions options;
  options.block_bytes = std::size_t{1} << 16;  // the head only
  options.batch_rows = 1;
  auto table = detail::open_csv_table(path, options, detail::kForeignSchema);
  if (!table) return std::move(table).error();
  RecordingHead head;
  head.columns = (*table)->info.columns;
  auto has = [&](std::string_view n) {
    return std::find(head.columns.begin(), head.columns.end(), n) != head.columns.end();
  };
  // The magic is on line 1 (what ImuLogWriter writes); a longer line is not it.
  const std::string line1 = first_line(path, 256);
  if (line1 == kImuLogMagic) {
    head.kind = RecordingKind::imu_stream;
    // The device's slot period: exact, where the 6-decimal timestamps' median
    // step is not (gyro/rate_series.h).
    if (const auto v = leading_metadata(path, "interval_us")) {
      std::uint64_t us = 0;
      const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), us);
      if (ec != std::errc{} || end != v->data() + v->size() || us == 0)
        return make_error(Errc::parse_error,
                          fmt::format("{}: interval_us {} is not a positive integer of microseconds",
                                      path.string(), quoted_excerpt(*v)));
      head.interval_us = static_cast<double>(us);
    }
  } else if (line1.starts_with(kImuMagicFamily)) {
    return make_error(Errc::parse_error,
                      fmt::format("{}:1: unsupported imu stream version {} (this reader reads '{}')",
                                  path.string(), quoted_excerpt(line1), kImuLogMagic));
  } else if (has("rate_dps")) {
    head.kind = RecordingKind::rate_stream;
  } else if (has("yaw_deg")) {
    head.kind = RecordingKind::run_log;
  }
  return head;
}

Result<RecordingKind> recording_kind(const std::filesystem::path& path) {
  auto head = read_recording_head(path);
  if (!head) return std::move(head).error();
  return head->kind;
}

}  // namespace gyro
