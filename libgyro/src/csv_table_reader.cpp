// The project's CSV reader (csv_table_reader.h).
#include "csv_table_reader.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstring>
#include <exception>
#include <functional>
#include <limits>
#include <system_error>

#include "decimal_parse.h"
#include "gyro/text_escape.h"
#include "gyro/text_lines.h"   // kMaxLineBytes, the cap every line reader shares
#include "parallel_for.h"      // thread_count
#include "text_file_writer.h"  // errno_text

namespace gyro::detail {

const CsvSchema kRunLogSchema{.kind = "log",
                              .magic = "gyro-drift log v1",
                              .magic_family = "gyro-drift log v",
                              .value_column = "yaw_deg",
                              .value_may_be_nan = false,
                              .strict_metadata = true,
                              .required_keys = {"samples", "round"}};
const CsvSchema kRateStreamSchema{.kind = "rate stream",
                                  .magic = "gyro-drift rate stream v1",
                                  .magic_family = "gyro-drift rate stream v",
                                  .value_column = "rate_dps",
                                  .value_may_be_nan = true,
                                  .strict_metadata = false,
                                  .required_keys = {}};
const CsvSchema kForeignSchema{.kind = "recording",
                               .magic = "",
                               .magic_family = "",
                               .value_column = "",
                               .value_may_be_nan = true,
                               .strict_metadata = false,
                               .required_keys = {},
                               .foreign = true};

std::string_view trim_blanks(std::string_view s) noexcept {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

namespace {

/// Most metadata lines and most columns (keeps the duplicate checks, which
/// are linear searches, and the memory of a hostile file bounded).
constexpr std::size_t kMaxNames = 4096;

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

/// The delimiter of another logger's header row: the most frequent of ','
/// ';' '\t' (the first of them on a tie), else ' ' (runs of blanks) when the
/// row has a blank between names, else ',' (a single column).
char detect_delimiter(std::string_view header) noexcept {
  char best = 0;
  std::ptrdiff_t best_count = 0;
  for (const char c : {',', ';', '\t'}) {
    const auto n = std::count(header.begin(), header.end(), c);
    if (n > best_count) {
      best = c;
      best_count = n;
    }
  }
  if (best != 0) return best;
  const std::string_view t = trim_blanks(header);
  return t.find_first_of(" \t") != std::string_view::npos ? ' ' : ',';
}

}  // namespace

void split_csv_fields(std::string_view text, char delimiter, bool trim, std::vector<std::string_view>& out) {
  out.clear();
  if (delimiter == ' ') {
    std::size_t i = 0;
    for (;;) {
      while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
      if (i == text.size()) break;
      const std::size_t start = i;
      while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
      out.push_back(text.substr(start, i - start));
    }
    if (out.empty()) out.emplace_back();  // a line of blanks: one empty field
    return;
  }
  std::size_t start = 0;
  for (;;) {
    const std::size_t at = text.find(delimiter, start);
    std::string_view field = text.substr(start, at == std::string_view::npos ? text.npos : at - start);
    out.push_back(trim ? trim_blanks(field) : field);
    if (at == std::string_view::npos) break;
    start = at + 1;
  }
}

void CsvTableReader::split_fields(std::string_view text, std::vector<std::string_view>& out) const {
  split_csv_fields(text, delimiter, schema->foreign, out);
}

CsvTableReader::~CsvTableReader() {
  if (fd >= 0) ::close(fd);
}

std::string CsvTableReader::where(std::uint64_t line_no) const {
  return fmt::format("{}:{}", info.source, line_no);
}

Error CsvTableReader::fail(Errc code, std::string message) {
  failure = Error{code, std::move(message)};
  return *failure;
}

void CsvTableReader::find_complete_end(std::size_t from) {
  if (filled > from) {
    const void* nl = ::memrchr(data + from, '\n', filled - from);
    if (nl != nullptr) complete_end = static_cast<std::size_t>(static_cast<const char*>(nl) - data) + 1;
  }
}

void CsvTableReader::read_ahead(std::size_t round_end) {
  const std::size_t tail = filled - complete_end;
  // Only when the round takes every whole line, and the rest is short: the
  // other cases take refill()'s own path.
  if (fd < 0 || eof || failure || ahead.ready || round_end != complete_end || tail > storage.size() / 2)
    return;
  if (ahead.bytes.size() != storage.size()) ahead.bytes.resize(storage.size());
  std::memcpy(ahead.bytes.data(), data + complete_end, tail);
  ahead.tail = ahead.filled = tail;
  ahead.error = 0;
  ahead.ready = true;
  for (;;) {
    const ssize_t n = ::read(fd, ahead.bytes.data() + tail, ahead.bytes.size() - tail);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) ahead.error = errno;
    if (n > 0) ahead.filled += static_cast<std::size_t>(n);
    return;
  }
}

bool CsvTableReader::refill() {
  if (eof || failure) return false;
  if (ahead.ready) {  // read beside the last round: its tail, then one read's bytes
    ahead.ready = false;
    dropped += pos;  // pos == complete_end: the tail read_ahead copied starts there
    storage.swap(ahead.bytes);
    data = storage.data();
    filled = ahead.filled;
    pos = 0;
    complete_end = 0;
    if (ahead.error != 0) {
      fail(Errc::io_error, fmt::format("{}: read failed: {}", info.source, errno_text(ahead.error)));
      return false;
    }
    if (filled == ahead.tail) {  // the read returned 0
      eof = true;
      return false;
    }
    find_complete_end(ahead.tail);
    if (complete_end > 0) return true;
  } else {
    const std::size_t tail = filled - pos;
    if (pos > 0 && tail > 0) std::memmove(storage.data(), storage.data() + pos, tail);
    dropped += pos;
    filled = tail;
    pos = 0;
    complete_end = 0;
  }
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

void CsvTableReader::finish() {
  if (finished) return;
  finished = true;
  if (filled > complete_end && !truncated) {
    truncated = true;
    warnings.push_back(
        fmt::format("{}: last line has no line end (capture cut short?): dropped", where(line + 1)));
  }
  if (blank_lines > 0) {
    warnings.push_back(fmt::format("{}: {} blank line{} skipped (this is the first)", where(first_blank_line),
                                   blank_lines, blank_lines == 1 ? "" : "s"));
  }
}

void CsvTableReader::note_blank() {
  if (blank_lines++ == 0) first_blank_line = line;
}

CsvTableReader::LineStatus CsvTableReader::next_line(std::string_view& out) {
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

Result<void> CsvTableReader::parse_metadata_line(std::string_view line_text, std::string_view body,
                                                 std::vector<std::uint64_t>& key_lines) {
  if (schema->foreign) return {};  // another logger's '#' lines are comments
  const std::string_view trimmed = trim_blanks(body);
  if (trimmed == schema->magic) return {};
  const std::size_t colon = body.find(':');
  if (colon == std::string_view::npos) {
    if (trimmed.starts_with(schema->magic_family)) {
      return fail(Errc::parse_error,
                  fmt::format("{}: unsupported {} version {} (this reader reads '# {}')", where(line),
                              schema->kind, quote_text(line_text), schema->magic));
    }
    if (!schema->strict_metadata) return {};  // a comment
    return fail(Errc::parse_error,
                fmt::format("{}: expected a '# key: value' metadata line or the header row, got {}",
                            where(line), quote_text(line_text)));
  }
  const std::string_view key = trim_blanks(body.substr(0, colon));
  const std::string_view value = trim_blanks(body.substr(colon + 1));
  if (key.empty()) {
    return fail(Errc::parse_error,
                fmt::format("{}: metadata line with an empty key: {}", where(line), quote_text(line_text)));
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

Result<void> CsvTableReader::parse_header(std::string_view text) {
  if (schema->foreign) delimiter = detect_delimiter(text);
  split_fields(text, fields);
  for (const std::string_view name : fields) {
    if (name.empty()) {
      return fail(Errc::parse_error, fmt::format("{}: header row: column {} has an empty name (row: {})",
                                                 where(line), info.columns.size() + 1, quote_text(text)));
    }
    if (std::find(info.columns.begin(), info.columns.end(), name) != info.columns.end()) {
      return fail(Errc::parse_error,
                  fmt::format("{}: header row: column {} named twice", where(line), quote_text(name)));
    }
    if (info.columns.size() == kMaxNames) {
      return fail(Errc::parse_error,
                  fmt::format("{}: header row: more than {} columns", where(line), kMaxNames));
    }
    info.columns.emplace_back(name);
    Column kind = Column::ignored;
    if (!schema->foreign) {
      if (name == "t_s") kind = Column::t_s;
      if (name == schema->value_column) kind = Column::value;
      if (name == "seq") kind = Column::seq;
    }
    kinds.push_back(kind);
  }
  standard_layout = kinds == std::vector<Column>{Column::seq, Column::t_s, Column::value};
  rate_layout = !schema->foreign && schema->value_may_be_nan && info.columns.size() == 4 &&
                kinds == std::vector<Column>{Column::seq, Column::t_s, Column::value, Column::ignored} &&
                info.columns[3] == "raw_lsb";
  return {};
}

Result<void> CsvTableReader::read_head() {
  std::vector<std::uint64_t> key_lines;
  std::string_view text;
  for (;;) {
    const LineStatus status = next_line(text);
    if (status == LineStatus::failed) return *failure;
    if (status == LineStatus::end && schema->foreign) {
      return fail(Errc::parse_error,
                  fmt::format("{}: expected the header row naming the columns, got the end of the file{}",
                              where(line + 1), truncated ? " (the last line has no line end)" : ""));
    }
    if (status == LineStatus::end) {
      return fail(Errc::parse_error,
                  fmt::format("{}: expected the header row naming the columns (t_s, {}, ...), got the end "
                              "of the file{}",
                              where(line + 1), schema->value_column,
                              truncated ? " (the last line has no line end)" : ""));
    }
    if (line == 1 && text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
    if (schema->foreign) text = trim_blanks(text);  // " # note" is a comment, "  " a blank line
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
  for (std::size_t k = 0; k < schema->required_keys.size(); ++k) {
    const std::string_view key = schema->required_keys[k];
    if (key.empty()) continue;
    std::size_t i = 0;
    while (i < info.metadata.size() && info.metadata[i].first != key) ++i;
    if (i == info.metadata.size()) {
      return fail(
          Errc::missing_metadata,
          fmt::format("{}: header row reached without the required metadata '# {}: N' (an integer >= 1)",
                      where(header_line), key));
    }
    const std::string& value = info.metadata[i].second;
    int v = 0;
    const auto r = std::from_chars(value.data(), value.data() + value.size(), v);
    if (value.empty() || !is_digit(value.front()) || r.ec != std::errc{} ||
        r.ptr != value.data() + value.size() || v < 1) {
      return fail(Errc::parse_error, fmt::format("{}: metadata '{}': expected an integer >= 1, got {}",
                                                 where(key_lines[i]), key, quote_text(value)));
    }
    (k == 0 ? info.samples : info.round) = v;
  }
  if (schema->foreign) return {};  // the caller checks the columns it asked for
  for (const auto& [name, kind] :
       {std::pair{std::string_view("t_s"), Column::t_s}, std::pair{schema->value_column, Column::value}}) {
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
bool CsvTableReader::parse_row_fast(const char*& p_io, const char* end, LogRow& row) const noexcept {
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
  if (rate_layout) {  // `seq,t_s,rate_dps,raw_lsb`, what RateLogWriter writes
    // seq is only checked (digits), and raw_lsb skipped: 8 bytes at a time
    // where 8 are left before the part's end, since their lengths change
    // from row to row.
    if (end - p >= 8 && leading_digits8(p) < 8) {
      p += leading_digits8(p);
      if (p == p_io || *p != ',') return false;
    } else {
      std::uint64_t seq = 0;
      std::size_t seq_digits = 0;
      p = read_digits(p, end, seq, seq_digits);
      if (seq_digits == 0 || seq_digits > 19 || *p != ',') return false;
    }
    p = parse_simple_decimal(p + 1, end, row.t_s);
    if (p == nullptr || *p != ',') return false;
    ++p;
    if (p[0] == 'n' && p[1] == 'a' && p[2] == 'n' && p[3] == ',') {  // a lost slot, as the writer puts it
      row.yaw_deg = std::numeric_limits<double>::quiet_NaN();
      p += 3;
    } else {
      p = parse_simple_decimal(p, end, row.yaw_deg);
      if (p == nullptr || *p != ',') return false;
    }
    // raw_lsb is not read: any text up to the line end, as the generic path
    // takes an ignored column (no ',' in it).
    ++p;
    if (end - p >= 8 && find_byte8(p, '\n') < 8) {
      const unsigned nl = find_byte8(p, '\n');
      if (find_byte8(p, ',') < nl) return false;
      p += nl;
    } else {
      while (*p != ',' && *p != '\n') ++p;
      if (*p != '\n') return false;
    }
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
      case Column::value:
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

// "nan" (any case, as writers print it) where the schema allows a NaN value.
bool CsvTableReader::parse_nan_value(std::string_view field) const noexcept {
  return schema->value_may_be_nan && field.size() == 3 && (field[0] == 'n' || field[0] == 'N') &&
         (field[1] == 'a' || field[1] == 'A') && (field[2] == 'n' || field[2] == 'N');
}

// The careful row parser: accepts every valid row, or says what is wrong.
bool CsvTableReader::parse_row_text(std::string_view text, std::vector<std::string_view>& fields_out,
                                    LogRow& row, std::uint64_t line_no, std::string* message) const {
  const std::size_t n = kinds.size();
  split_fields(text, fields_out);
  if (fields_out.size() != n) {
    if (message != nullptr) {
      *message = fmt::format("{}: expected {} fields ({}), got {}: {}", where(line_no), n,
                             join_names(info.columns), fields_out.size(), quote_text(text));
    }
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::string_view field = fields_out[i];
    switch (kinds[i]) {
      case Column::t_s:
      case Column::value: {
        if (kinds[i] == Column::value && parse_nan_value(field)) {
          row.yaw_deg = std::numeric_limits<double>::quiet_NaN();
          break;
        }
        const auto v = parse_number_field(field);
        if (!v) {
          if (message != nullptr) {
            *message = fmt::format("{}: column {}: expected a number, got {}", where(line_no),
                                   info.columns[i], quote_text(field));
          }
          return false;
        }
        (kinds[i] == Column::t_s ? row.t_s : row.yaw_deg) = *v;
        break;
      }
      case Column::seq:
        if (!parse_uint_field(field)) {
          if (message != nullptr) {
            *message = fmt::format("{}: column seq: expected an unsigned integer, got {}", where(line_no),
                                   quote_text(field));
          }
          return false;
        }
        break;
      case Column::ignored:
        break;
    }
  }
  return true;
}

namespace {

/// The line at p (inside a region of whole lines) without its line end, and
/// the start of the next line.
std::string_view line_at(const char* p, const char* end, const char*& next) noexcept {
  const auto* nl = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
  std::string_view text(p, static_cast<std::size_t>(nl - p));
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  next = nl + 1;
  return text;
}

/// Bytes of whole lines a round takes at most per thread (bounds the rows
/// parsed ahead, and keeps a part's row ends within 32 bits).
constexpr std::size_t kRoundBytesPerThread = std::size_t{4} << 20;
/// Parts per thread in a round: a thread that the machine's other work
/// holds up leaves its later parts to the others.
constexpr std::size_t kPartsPerThread = 4;

}  // namespace

std::vector<std::size_t> cut_at_line_ends(std::string_view text, std::size_t parts) {
  std::vector<std::size_t> cuts;
  std::size_t prev = 0;
  for (std::size_t k = 1; k < parts; ++k) {
    // The line end at or after the even share's last byte.
    const std::size_t target = std::max(prev, text.size() / parts * k + text.size() % parts * k / parts);
    const std::size_t from = target > prev ? target - 1 : prev;
    const std::size_t nl = text.find('\n', from);
    if (nl == std::string_view::npos || nl + 1 >= text.size()) break;
    prev = nl + 1;
    cuts.push_back(prev);
  }
  return cuts;
}

void CsvTableReader::parse_part(RowPart& part) const {
  const char* const base = data + part.begin;
  const char* const end = data + part.end;
  const char* p = base;
  // The line count in a local: as a member it was stored on every row.
  std::uint64_t lines = 0;
  const char* last_row_end = base;
  while (p != end) {
    if (*p == '\n' || (*p == '\r' && p[1] == '\n')) {  // a blank line
      ++lines;
      if (part.blank_lines++ == 0) part.first_blank = lines;
      p += *p == '\n' ? 1 : 2;
      continue;
    }
    LogRow row{};
    if (!parse_row_fast(p, end, row)) {
      const char* next = nullptr;
      const std::string_view text = line_at(p, end, next);
      if (!parse_row_text(text, part.fields, row, 0, nullptr)) {
        part.failed = true;
        part.fail_at = static_cast<std::size_t>(p - data);
        break;
      }
      p = next;
    }
    ++lines;
    part.rows.push_back(row);
    if (keep_row_ends) part.row_ends.push_back(static_cast<std::uint32_t>(p - base));
    last_row_end = p;
  }
  part.lines = lines;
  part.last_row_end = static_cast<std::uint32_t>(last_row_end - base);
}

bool CsvTableReader::parse_round(const std::function<void()>& beside) {
  if (pos == complete_end && !refill()) return false;
  // Whole lines from pos, at most kRoundBytesPerThread per thread.
  std::size_t end = complete_end;
  const std::size_t most = kRoundBytesPerThread * threads;
  if (end - pos > most) {
    const auto* nl = static_cast<const char*>(std::memchr(data + pos + most - 1, '\n', end - pos - most + 1));
    end = static_cast<std::size_t>(nl - data) + 1;
  }
  const std::string_view region(data + pos, end - pos);
  const std::size_t want_parts =
      std::clamp<std::size_t>(region.size() / std::max<std::size_t>(options.part_min_bytes, 1), 1,
                              threads == 1 ? 1 : threads * kPartsPerThread);
  const std::vector<std::size_t> cuts = cut_at_line_ends(region, want_parts);
  parts_used = cuts.size() + 1;
  if (parts.size() < parts_used) parts.resize(parts_used);
  for (std::size_t k = 0; k < parts_used; ++k) {
    RowPart& part = parts[k];
    part.begin = pos + (k == 0 ? 0 : cuts[k - 1]);
    part.end = pos + (k + 1 < parts_used ? cuts[k] : region.size());
    part.base = dropped + part.begin;
    part.rows.clear();
    part.row_ends.clear();
    part.lines = part.blank_lines = part.first_blank = 0;
    part.failed = false;
    // About the rows the part holds (rows of 16 bytes or more), so that it
    // seldom grows; the capacity is kept from round to round.
    const std::size_t guess = (part.end - part.begin) / 16 + 16;
    if (part.rows.capacity() < guess) {
      part.rows.reserve(guess);
      part.row_ends.reserve(guess);
    }
  }
  // Beside the parts: the next block read (the parts read only [pos, end)),
  // and the caller's own work.
  const std::function<void()> beside_parts = [&] {
    read_ahead(end);
    if (beside) beside();
  };
  if (parts_used == 1) {
    beside_parts();
    parse_part(parts[0]);
  } else {
    std::vector<std::exception_ptr> thrown(parts_used);
    if (!workers) workers = std::make_unique<PartWorkers>(threads - 1);
    workers->run(
        parts_used,
        [&](std::size_t k) noexcept {
          try {
            parse_part(parts[k]);
          } catch (...) {
            thrown[k] = std::current_exception();
          }
        },
        beside_parts);
    for (const auto& e : thrown) {
      if (e) std::rethrow_exception(e);
    }
  }
  // Folded in order: each part's line numbers follow the parts before it;
  // the first part with a bad row ends the round (later parts are dropped).
  for (std::size_t k = 0; k < parts_used; ++k) {
    RowPart& part = parts[k];
    if (part.blank_lines > 0) {
      if (blank_lines == 0) first_blank_line = line + part.first_blank;
      blank_lines += part.blank_lines;
    }
    line += part.lines;
    if (part.failed) {
      const char* next = nullptr;
      const std::string_view text = line_at(data + part.fail_at, data + part.end, next);
      std::string message;
      LogRow row{};
      parse_row_text(text, part.fields, row, line + 1, &message);
      pending = Error{Errc::parse_error, std::move(message)};
      parts_used = k + 1;
      break;
    }
  }
  pos = end;
  part_index = 0;
  part_row = 0;
  return true;
}

Result<std::span<const LogRow>> CsvTableReader::next_batch() {
  if (failure) return *failure;
  const std::size_t want = options.batch_rows;
  // A whole batch inside one part: handed out where it is.
  if (part_index < parts_used && parts[part_index].rows.size() - part_row >= want) {
    RowPart& part = parts[part_index];
    const std::span<const LogRow> out(part.rows.data() + part_row, want);
    part_row += want;
    consumed = part.base + part.row_ends[part_row - 1];
    if (part_row == part.rows.size()) {
      ++part_index;
      part_row = 0;
    }
    rows += want;
    return out;
  }
  batch.clear();
  for (;;) {
    while (part_index < parts_used && batch.size() < want) {
      RowPart& part = parts[part_index];
      const std::size_t n = std::min(want - batch.size(), part.rows.size() - part_row);
      if (n > 0) {
        batch.insert(batch.end(), part.rows.begin() + static_cast<std::ptrdiff_t>(part_row),
                     part.rows.begin() + static_cast<std::ptrdiff_t>(part_row + n));
        part_row += n;
        consumed = part.base + part.row_ends[part_row - 1];
      }
      if (part_row == part.rows.size()) {
        ++part_index;
        part_row = 0;
      }
    }
    if (batch.size() == want) break;
    // The rows before a bad one are not handed out in its batch.
    if (pending) {
      failure = std::move(pending);
      pending.reset();
      return *failure;
    }
    if (!parse_round()) {
      if (failure) return *failure;
      finish();
      consumed = dropped + pos;
      break;
    }
  }
  rows += batch.size();
  return std::span<const LogRow>(batch.data(), batch.size());
}

void CsvTableReader::append_part_rows(const RowPart& part, std::size_t from, std::vector<double>& t_s,
                                      std::vector<double>& values) {
  if (from == part.rows.size()) return;
  const auto rows_left = std::span(part.rows).subspan(from);
  // One pass per column, no zero fill first (the callers reserve what they
  // expect). Not ranges' transform views: Clang 14 rejects them with GCC
  // 12's library.
  for (const LogRow& r : rows_left) t_s.push_back(r.t_s);
  for (const LogRow& r : rows_left) values.push_back(r.yaw_deg);
  rows += rows_left.size();
  consumed = part.base + part.last_row_end;
}

Result<void> CsvTableReader::append_rest(std::vector<double>& t_s, std::vector<double>& values) {
  if (failure) return *failure;
  // The rows parsed but not handed out yet.
  for (; part_index < parts_used; ++part_index, part_row = 0)
    append_part_rows(parts[part_index], part_row, t_s, values);
  // Each round's rows are appended while the next round is parsed (they
  // are in `ready`, the parts move on to new text): the copy costs the
  // parsing helpers no time.
  std::vector<RowPart> ready;
  std::size_t ready_used = 0;
  keep_row_ends = false;  // each part's rows are handed out whole
  auto append_ready = [&] {
    for (std::size_t k = 0; k < ready_used; ++k) append_part_rows(ready[k], 0, t_s, values);
    ready_used = 0;
  };
  parts_used = 0;
  for (;;) {
    // The round just parsed (none the first time) becomes `ready`.
    std::swap(parts, ready);
    ready_used = parts_used;
    parts_used = 0;
    if (pending) {
      append_ready();
      failure = std::move(pending);
      pending.reset();
      return *failure;
    }
    const bool more = parse_round(append_ready);
    append_ready();  // when the round had no text to parse
    if (!more) break;
  }
  part_index = part_row = 0;
  if (failure) return *failure;
  finish();
  consumed = dropped + pos;
  return {};
}

Result<std::unique_ptr<CsvTableReader>> open_csv_table(const std::filesystem::path& path,
                                                       const LogReadOptions& options,
                                                       const CsvSchema& schema) {
  auto impl = std::make_unique<CsvTableReader>();
  impl->schema = &schema;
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
  impl->threads = thread_count(options.threads, std::numeric_limits<std::size_t>::max());
  if (auto r = impl->read_head(); !r) return r.error();
  impl->consumed = impl->dropped + impl->pos;
  return impl;
}

Result<std::unique_ptr<CsvTableReader>> csv_table_from_text(std::string source, std::string_view text,
                                                            const LogReadOptions& options,
                                                            const CsvSchema& schema) {
  auto impl = std::make_unique<CsvTableReader>();
  impl->schema = &schema;
  impl->info.source = std::move(source);
  impl->options = options;
  impl->options.batch_rows = std::max<std::size_t>(options.batch_rows, 1);
  impl->data = text.data();
  impl->filled = text.size();
  impl->eof = true;
  impl->find_complete_end(0);
  impl->batch.reserve(std::min<std::size_t>(impl->options.batch_rows, 1u << 16));
  impl->threads = thread_count(options.threads, std::numeric_limits<std::size_t>::max());
  if (auto r = impl->read_head(); !r) return r.error();
  impl->consumed = impl->dropped + impl->pos;
  return impl;
}

}  // namespace gyro::detail
