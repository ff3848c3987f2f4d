// The run log reader and writer (gyro/log.h tells the whole story).
//
// Reader layout: the bytes live in one buffer (the caller's text, or a block
// read from the file). [pos_, complete_end_) holds whole lines only (it ends
// just after a '\n'), [complete_end_, filled_) is the start of a line whose
// end has not been read yet. Because every line of the complete region ends
// with '\n', the row scanner stops at a '\n' at the latest and needs no bound
// checks; it handles the common row shape only and hands anything unusual
// (an exponent, an error, a long number) to a slow, careful row parser that
// either accepts the row or says exactly what is wrong with it.
#include "gyro/log.h"
#include "gyro/text_escape.h"
#include "gyro/text_lines.h"  // kMaxLineBytes, the cap every line reader shares

#include "text_file_writer.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <fast_float/fast_float.h>
#include <iterator>
#include <system_error>

namespace gyro {

namespace {

constexpr std::array<double, 23> kPow10 = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,
                                           1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
                                           1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
constexpr std::uint64_t kTwoTo53 = std::uint64_t{1} << 53;
/// Most metadata lines and most columns (keeps the duplicate checks, which
/// are linear searches, and the memory of a hostile file bounded).
constexpr std::size_t kMaxNames = 4096;

inline unsigned digit_value(char c) noexcept { return static_cast<unsigned>(static_cast<unsigned char>(c)) - '0'; }
inline bool is_digit(char c) noexcept { return digit_value(c) < 10u; }

/// Appends the run of digits at p (up to end) to m (which wraps after 19
/// digits: callers reject that by the count) and adds their count. (A SWAR
/// version, 8 digits a step, measured 20 % slower on these short runs.)
inline const char* read_digits(const char* p, const char* end, std::uint64_t& m, std::size_t& count) noexcept {
  while (p != end && is_digit(*p)) {
    m = m * 10u + digit_value(*p);
    ++count;
    ++p;
  }
  return p;
}

/// The hand fast path: `-?digits(.digits)?` with at most 19 digits and a
/// mantissa <= 2^53 (so m and 10^k are exact doubles and one division is
/// correctly rounded: Clinger's exact case). Returns the end of the number,
/// or nullptr when the text in [p, end) does not start with that form (the
/// caller then falls back).
inline const char* parse_simple_decimal(const char* p, const char* end, double& out) noexcept {
  bool negative = false;
  if (p != end && *p == '-') {
    negative = true;
    ++p;
  }
  std::uint64_t m = 0;
  std::size_t int_digits = 0;
  p = read_digits(p, end, m, int_digits);
  if (int_digits == 0) return nullptr;
  std::size_t frac_digits = 0;
  if (p != end && *p == '.') {
    p = read_digits(p + 1, end, m, frac_digits);
    if (frac_digits == 0) return nullptr;
  }
  if (int_digits + frac_digits > 19 || m > kTwoTo53) return nullptr;
  const double v = static_cast<double>(m) / kPow10[frac_digits];
  out = negative ? -v : v;
  return p;
}

/// A whole field as a finite number, or nullopt.
std::optional<double> parse_number_field(std::string_view text) noexcept {
  const char* const b = text.data();
  const char* const e = b + text.size();
  double v = 0.0;
  if (const char* q = parse_simple_decimal(b, e, v); q == e && q != nullptr) return v;
  if (text.empty() || text.front() == '+') return std::nullopt;
  const auto r = fast_float::from_chars(b, e, v);
  if (r.ec != std::errc{} || r.ptr != e || !std::isfinite(v)) return std::nullopt;
  return v;
}

/// A whole field as an unsigned 64-bit integer (digits only), or nullopt.
std::optional<std::uint64_t> parse_uint_field(std::string_view text) noexcept {
  if (text.empty() || !is_digit(text.front())) return std::nullopt;
  std::uint64_t v = 0;
  const auto r = std::from_chars(text.data(), text.data() + text.size(), v);
  if (r.ec != std::errc{} || r.ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string_view trim_blanks(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

/// Text quoted for a message: printable ASCII as is, other bytes as \xNN,
/// cut after 60 bytes (gyro/text_escape.h).
std::string quote_text(std::string_view s) { return quoted_excerpt(s); }

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ',';
    out += n;
  }
  return out;
}

using detail::errno_text;

enum class Column : std::uint8_t { ignored, seq, t_s, yaw_deg };

}  // namespace

std::optional<double> parse_log_number(std::string_view text) noexcept { return parse_number_field(text); }

std::optional<std::string_view> LogInfo::get(std::string_view key) const {
  for (const auto& [k, v] : metadata) {
    if (k == key) return std::string_view(v);
  }
  return std::nullopt;
}

// --- reader -------------------------------------------------------------------

struct LogReader::Impl {
  LogInfo info;
  LogReadOptions options;
  int fd = -1;                // file logs only
  std::vector<char> storage;  // file logs: the block buffer
  const char* data = nullptr;
  std::size_t pos = 0;
  std::size_t complete_end = 0;
  std::size_t filled = 0;
  bool eof = false;        // nothing more to read into the buffer
  bool finished = false;   // the end of the log was reached (warnings made)
  std::uint64_t line = 0;  // lines consumed so far (the last one's number)
  std::uint64_t rows = 0;
  std::uint64_t blank_lines = 0;
  std::uint64_t first_blank_line = 0;
  bool truncated = false;  // the last line had no '\n' (warned)
  std::optional<Error> failure;
  std::vector<Column> kinds;
  bool standard_layout = false;  // the columns are exactly seq,t_s,yaw_deg
  std::vector<LogRow> batch;
  std::vector<std::string> warnings;

  Impl() = default;
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl() {
    if (fd >= 0) ::close(fd);
  }

  [[nodiscard]] std::string where(std::uint64_t line_no) const {
    return fmt::format("{}:{}", info.source, line_no);
  }

  Error fail(Errc code, std::string message) {
    failure = Error{code, std::move(message)};
    return *failure;
  }

  /// Sets complete_end after the last '\n' in [from, filled).
  void find_complete_end(std::size_t from) {
    if (filled > from) {
      const void* nl = ::memrchr(data + from, '\n', filled - from);
      if (nl != nullptr) complete_end = static_cast<std::size_t>(static_cast<const char*>(nl) - data) + 1;
    }
  }

  /// Called when pos == complete_end: brings in more whole lines. False at
  /// the end of the log (or on failure, which is then set).
  bool refill() {
    if (eof || failure) return false;
    const std::size_t tail = filled - pos;
    if (pos > 0 && tail > 0) std::memmove(storage.data(), storage.data() + pos, tail);
    filled = tail;
    pos = 0;
    complete_end = 0;
    for (;;) {
      if (filled == storage.size()) {
        if (storage.size() >= kMaxLineBytes) {
          fail(Errc::parse_error, fmt::format("{}: line longer than {} bytes", where(line + 1), kMaxLineBytes));
          return false;
        }
        storage.resize(std::min(storage.size() * 2, kMaxLineBytes));
        data = storage.data();
      }
      const ssize_t n = ::read(fd, storage.data() + filled, storage.size() - filled);
      if (n < 0) {
        if (errno == EINTR) continue;
        fail(Errc::io_error, fmt::format("{}: read failed: {}", info.source, errno_text(errno)));
        return false;
      }
      if (n == 0) {
        eof = true;
        return false;
      }
      const std::size_t from = filled;
      filled += static_cast<std::size_t>(n);
      find_complete_end(from);
      if (complete_end > 0) return true;
    }
  }

  /// At the end of the input: warn about a last line without '\n' and about
  /// skipped blank lines (once).
  void finish() {
    if (finished) return;
    finished = true;
    if (filled > complete_end && !truncated) {
      truncated = true;
      warnings.push_back(
          fmt::format("{}: last line has no line end (capture cut short?): dropped", where(line + 1)));
    }
    if (blank_lines > 0) {
      warnings.push_back(fmt::format("{}: {} blank line{} skipped (this is the first)",
                                     where(first_blank_line), blank_lines, blank_lines == 1 ? "" : "s"));
    }
  }

  void note_blank() {
    if (blank_lines++ == 0) first_blank_line = line;
  }

  enum class LineStatus { ok, end, failed };

  /// The next whole line without its "\n" or "\r\n" (slow path: metadata and
  /// header). The view is valid until the next call.
  LineStatus next_line(std::string_view& out) {
    while (pos == complete_end) {
      if (!refill()) {
        if (failure) return LineStatus::failed;
        finish();
        return LineStatus::end;
      }
    }
    const char* s = data + pos;
    const auto* nl = static_cast<const char*>(std::memchr(s, '\n', complete_end - pos));
    std::string_view text(s, static_cast<std::size_t>(nl - s));
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
    pos = static_cast<std::size_t>(nl - data) + 1;
    ++line;
    out = text;
    return LineStatus::ok;
  }

  Result<void> read_head();
  Result<void> parse_metadata_line(std::string_view line_text, std::string_view body,
                                   std::vector<std::uint64_t>& key_lines);
  Result<void> parse_header(std::string_view text);

  bool parse_row_fast(const char*& p, const char* end, LogRow& row) const noexcept;
  Result<void> parse_row_slow(LogRow& row);
  Result<std::span<const LogRow>> next_batch();
};

Result<void> LogReader::Impl::parse_metadata_line(std::string_view line_text, std::string_view body,
                                                  std::vector<std::uint64_t>& key_lines) {
  const std::string_view trimmed = trim_blanks(body);
  if (trimmed == kLogMagic.substr(2)) return {};
  const std::size_t colon = body.find(':');
  if (colon == std::string_view::npos) {
    if (trimmed.starts_with("gyro-drift log v")) {
      return fail(Errc::parse_error, fmt::format("{}: unsupported log version {} (this reader reads '{}')",
                                                 where(line), quote_text(line_text), kLogMagic));
    }
    return fail(Errc::parse_error,
                fmt::format("{}: expected a '# key: value' metadata line or the header row, got {}", where(line),
                            quote_text(line_text)));
  }
  const std::string_view key = trim_blanks(body.substr(0, colon));
  const std::string_view value = trim_blanks(body.substr(colon + 1));
  if (key.empty()) {
    return fail(Errc::parse_error, fmt::format("{}: metadata line with an empty key: {}", where(line), quote_text(line_text)));
  }
  for (std::size_t i = 0; i < info.metadata.size(); ++i) {
    if (info.metadata[i].first == key) {
      return fail(Errc::parse_error, fmt::format("{}: duplicate metadata key {} (first given on line {})",
                                                 where(line), quote_text(key), key_lines[i]));
    }
  }
  if (info.metadata.size() == kMaxNames) {
    return fail(Errc::parse_error, fmt::format("{}: more than {} metadata lines", where(line), kMaxNames));
  }
  info.metadata.emplace_back(std::string(key), std::string(value));
  key_lines.push_back(line);
  return {};
}

Result<void> LogReader::Impl::parse_header(std::string_view text) {
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = text.find(',', start);
    const std::string_view name = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    if (name.empty()) {
      return fail(Errc::parse_error, fmt::format("{}: header row: column {} has an empty name (row: {})", where(line),
                                                 info.columns.size() + 1, quote_text(text)));
    }
    if (std::find(info.columns.begin(), info.columns.end(), name) != info.columns.end()) {
      return fail(Errc::parse_error,
                  fmt::format("{}: header row: column {} named twice", where(line), quote_text(name)));
    }
    if (info.columns.size() == kMaxNames) {
      return fail(Errc::parse_error, fmt::format("{}: header row: more than {} columns", where(line), kMaxNames));
    }
    info.columns.emplace_back(name);
    Column kind = Column::ignored;
    if (name == "t_s") kind = Column::t_s;
    if (name == "yaw_deg") kind = Column::yaw_deg;
    if (name == "seq") kind = Column::seq;
    kinds.push_back(kind);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  standard_layout = kinds == std::vector<Column>{Column::seq, Column::t_s, Column::yaw_deg};
  return {};
}

Result<void> LogReader::Impl::read_head() {
  std::vector<std::uint64_t> key_lines;
  std::string_view text;
  for (;;) {
    const LineStatus status = next_line(text);
    if (status == LineStatus::failed) return *failure;
    if (status == LineStatus::end) {
      return fail(Errc::parse_error,
                  fmt::format("{}: expected the header row naming the columns (t_s, yaw_deg, ...), got the end "
                              "of the file{}",
                              where(line + 1), truncated ? " (the last line has no line end)" : ""));
    }
    if (line == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    if (text.empty()) {
      note_blank();
      continue;
    }
    if (text.front() == '#') {
      if (auto r = parse_metadata_line(text, text.substr(1), key_lines); !r) return r;
      continue;
    }
    if (auto r = parse_header(text); !r) return r;
    break;
  }
  const std::uint64_t header_line = line;

  // The required keys, then their values.
  for (const std::string_view key : {std::string_view("samples"), std::string_view("round")}) {
    std::size_t i = 0;
    while (i < info.metadata.size() && info.metadata[i].first != key) ++i;
    if (i == info.metadata.size()) {
      return fail(Errc::missing_metadata,
                  fmt::format("{}: header row reached without the required metadata '# {}: N' (an integer >= 1)",
                              where(header_line), key));
    }
    const std::string& value = info.metadata[i].second;
    int v = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || !is_digit(value.front()) || r.ec != std::errc{} || r.ptr != value.data() + value.size() ||
        v < 1) {
      return fail(Errc::parse_error, fmt::format("{}: metadata '{}': expected an integer >= 1, got {}",
                                                 where(key_lines[i]), key, quote_text(value)));
    }
    (key == "samples" ? info.samples : info.round) = v;
  }
  for (const auto& [name, kind] : {std::pair{"t_s", Column::t_s}, std::pair{"yaw_deg", Column::yaw_deg}}) {
    if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
      return fail(Errc::missing_metadata, fmt::format("{}: header row has no column '{}' (its columns: {})",
                                                      where(header_line), name, join_names(info.columns)));
    }
  }
  return {};
}

// The common row: every field in its simplest form. False when anything
// differs (the slow parser then decides). `p` is at a line start inside the
// complete region [.., end), which ends with '\n', and the line is not blank.
bool LogReader::Impl::parse_row_fast(const char*& p_io, const char* end, LogRow& row) const noexcept {
  const char* p = p_io;
  if (standard_layout) {  // `seq,t_s,yaw_deg`, what LogWriter writes: straight-line code
    std::uint64_t seq = 0;
    std::size_t seq_digits = 0;
    p = read_digits(p, end, seq, seq_digits);
    if (seq_digits == 0 || seq_digits > 19 || *p != ',') return false;
    p = parse_simple_decimal(p + 1, end, row.t_s);
    if (p == nullptr || *p != ',') return false;
    p = parse_simple_decimal(p + 1, end, row.yaw_deg);
    if (p == nullptr) return false;
    if (*p == '\r') ++p;  // a '\r' is never the last byte of the region
    if (*p != '\n') return false;
    p_io = p + 1;
    return true;
  }
  const std::size_t n = kinds.size();
  for (std::size_t i = 0; i < n; ++i) {
    switch (kinds[i]) {
      case Column::t_s:
        p = parse_simple_decimal(p, end, row.t_s);
        if (p == nullptr) return false;
        break;
      case Column::yaw_deg:
        p = parse_simple_decimal(p, end, row.yaw_deg);
        if (p == nullptr) return false;
        break;
      case Column::seq: {
        std::uint64_t seq = 0;
        std::size_t digits = 0;
        p = read_digits(p, end, seq, digits);
        if (digits == 0 || digits > 19) return false;
        break;
      }
      case Column::ignored: {
        const char* start = p;
        while (*p != ',' && *p != '\n') ++p;
        if (p != start && p[-1] == '\r' && *p == '\n') --p;
        break;
      }
    }
    if (i + 1 < n) {
      if (*p != ',') return false;
    } else {
      if (*p == '\r') ++p;
      if (*p != '\n') return false;
    }
    ++p;
  }
  p_io = p;
  return true;
}

// The careful row parser: accepts every valid row, or says what is wrong.
Result<void> LogReader::Impl::parse_row_slow(LogRow& row) {
  const char* s = data + pos;
  const auto* nl = static_cast<const char*>(std::memchr(s, '\n', complete_end - pos));
  std::string_view text(s, static_cast<std::size_t>(nl - s));
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  const std::uint64_t line_no = line + 1;

  const std::size_t n = kinds.size();
  const std::size_t fields = static_cast<std::size_t>(std::count(text.begin(), text.end(), ',')) + 1;
  if (fields != n) {
    return fail(Errc::parse_error, fmt::format("{}: expected {} fields ({}), got {}: {}", where(line_no), n,
                                               join_names(info.columns), fields, quote_text(text)));
  }
  std::size_t start = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t comma = text.find(',', start);
    const std::string_view field = text.substr(start, comma == std::string_view::npos ? text.npos : comma - start);
    start = comma + 1;
    switch (kinds[i]) {
      case Column::t_s:
      case Column::yaw_deg: {
        const auto v = parse_number_field(field);
        if (!v) {
          return fail(Errc::parse_error, fmt::format("{}: column {}: expected a number, got {}", where(line_no),
                                                     info.columns[i], quote_text(field)));
        }
        (kinds[i] == Column::t_s ? row.t_s : row.yaw_deg) = *v;
        break;
      }
      case Column::seq:
        if (!parse_uint_field(field)) {
          return fail(Errc::parse_error,
                      fmt::format("{}: column seq: expected an unsigned integer, got {}", where(line_no), quote_text(field)));
        }
        break;
      case Column::ignored:
        break;
    }
  }
  pos = static_cast<std::size_t>(nl - data) + 1;
  line = line_no;
  return {};
}

Result<std::span<const LogRow>> LogReader::Impl::next_batch() {
  if (failure) return *failure;
  batch.clear();
  const std::size_t want = options.batch_rows;
  while (batch.size() < want) {
    if (pos == complete_end) {
      if (!refill()) {
        if (failure) return *failure;
        finish();
        break;
      }
      continue;
    }
    // Rows of the complete region, as many as fit in the batch.
    const char* p = data + pos;
    const char* const region_end = data + complete_end;
    while (p != region_end && batch.size() < want) {
      if (*p == '\n' || (*p == '\r' && p[1] == '\n')) {  // a blank line
        ++line;
        note_blank();
        p += *p == '\n' ? 1 : 2;
        continue;
      }
      LogRow row{};
      if (parse_row_fast(p, region_end, row)) {
        ++line;
        batch.push_back(row);
        continue;
      }
      pos = static_cast<std::size_t>(p - data);
      if (auto r = parse_row_slow(row); !r) return r.error();
      batch.push_back(row);
      p = data + pos;
    }
    pos = static_cast<std::size_t>(p - data);
  }
  rows += batch.size();
  return std::span<const LogRow>(batch.data(), batch.size());
}

LogReader::LogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogReader::LogReader(LogReader&&) noexcept = default;
LogReader& LogReader::operator=(LogReader&&) noexcept = default;
LogReader::~LogReader() = default;

Result<LogReader> LogReader::open(const std::filesystem::path& path) { return open(path, LogReadOptions{}); }

Result<LogReader> LogReader::open(const std::filesystem::path& path, const LogReadOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->info.source = path.string();
  impl->options = options;
  impl->options.batch_rows = std::max<std::size_t>(options.batch_rows, 1);
  impl->fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (impl->fd < 0) {
    const int err = errno;
    return make_error(Errc::io_error, fmt::format("{}: cannot open: {}", impl->info.source, errno_text(err)));
  }
  ::posix_fadvise(impl->fd, 0, 0, POSIX_FADV_SEQUENTIAL);
  impl->storage.resize(std::clamp<std::size_t>(options.block_bytes, 64, kMaxLineBytes));
  impl->data = impl->storage.data();
  impl->batch.reserve(impl->options.batch_rows);
  if (auto r = impl->read_head(); !r) return r.error();
  return LogReader(std::move(impl));
}

Result<LogReader> LogReader::from_text(std::string source, std::string_view text) {
  return from_text(std::move(source), text, LogReadOptions{});
}

Result<LogReader> LogReader::from_text(std::string source, std::string_view text, const LogReadOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->info.source = std::move(source);
  impl->options = options;
  impl->options.batch_rows = std::max<std::size_t>(options.batch_rows, 1);
  impl->data = text.data();
  impl->filled = text.size();
  impl->eof = true;
  impl->find_complete_end(0);
  impl->batch.reserve(std::min<std::size_t>(impl->options.batch_rows, 1u << 16));
  if (auto r = impl->read_head(); !r) return r.error();
  return LogReader(std::move(impl));
}

const LogInfo& LogReader::info() const noexcept { return impl_->info; }
Result<std::span<const LogRow>> LogReader::next_batch() { return impl_->next_batch(); }
std::uint64_t LogReader::rows_read() const noexcept { return impl_->rows; }
const std::vector<std::string>& LogReader::warnings() const noexcept { return impl_->warnings; }

// --- writer -------------------------------------------------------------------

namespace {
bool has_line_end(std::string_view s) noexcept {
  return s.find('\n') != std::string_view::npos || s.find('\r') != std::string_view::npos;
}
bool has_surrounding_blanks(std::string_view s) noexcept { return trim_blanks(s).size() != s.size(); }
}  // namespace

struct LogWriter::Impl {
  explicit Impl(detail::TextFileWriter f) : file(std::move(f)) {}
  detail::TextFileWriter file;
  std::size_t extra_columns = 0;
};

LogWriter::LogWriter(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogWriter::LogWriter(LogWriter&&) noexcept = default;
LogWriter& LogWriter::operator=(LogWriter&&) noexcept = default;
LogWriter::~LogWriter() = default;

Result<LogWriter> LogWriter::create(const std::filesystem::path& path, int samples, int round,
                                    const std::vector<std::pair<std::string, std::string>>& extra_metadata,
                                    const std::vector<std::string>& extra_columns, CreateMode mode) {
  const auto invalid = [](std::string message) { return make_error(Errc::invalid_argument, std::move(message)); };
  if (samples < 1) return invalid(fmt::format("samples must be >= 1, got {}", samples));
  if (round < 1) return invalid(fmt::format("round must be >= 1, got {}", round));
  for (std::size_t i = 0; i < extra_metadata.size(); ++i) {
    const auto& [key, value] = extra_metadata[i];
    if (key.empty() || key.find(':') != std::string::npos || has_line_end(key) || has_surrounding_blanks(key) ||
        key == "samples" || key == "round") {
      return invalid(fmt::format("metadata key {} is not allowed (empty, ':', a line end, surrounding blanks, "
                                 "or samples/round)",
                                 quote_text(key)));
    }
    if (has_line_end(value) || has_surrounding_blanks(value)) {
      return invalid(fmt::format("metadata value of '{}' has a line end or surrounding blanks: {}", key,
                                 quote_text(value)));
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (extra_metadata[j].first == key) return invalid(fmt::format("metadata key '{}' given twice", key));
    }
  }
  for (std::size_t i = 0; i < extra_columns.size(); ++i) {
    const std::string& name = extra_columns[i];
    if (name.empty() || name.find_first_of(",#\"\n\r") != std::string::npos || name == "seq" || name == "t_s" ||
        name == "yaw_deg" ||
        std::find(extra_columns.begin(), extra_columns.begin() + static_cast<std::ptrdiff_t>(i), name) !=
            extra_columns.begin() + static_cast<std::ptrdiff_t>(i)) {
      return invalid(fmt::format("column name {} is not allowed (empty, repeated, seq/t_s/yaw_deg, or one of "
                                 ",#\" or a line end)",
                                 quote_text(name)));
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
  buffer += "seq,t_s,yaw_deg";
  for (const auto& name : extra_columns) fmt::format_to(out, ",{}", name);
  buffer += '\n';
  return LogWriter(std::move(impl));
}

Result<void> LogWriter::write_row(std::uint64_t seq, double t_s, double yaw_deg, std::span<const double> extra) {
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

Result<void> LogWriter::flush(bool durable) { return impl_->file.flush(durable); }

Result<void> LogWriter::close() { return impl_->file.close(); }

const std::filesystem::path& LogWriter::path() const noexcept { return impl_->file.path(); }

}  // namespace gyro
