// gyro/log.h: the run log (docs/formats.md, "The run log"), read and
// written as a stream. LogReader hands out rows in batches, never holding
// the whole file; a last line without '\n' (a capture cut short) is dropped
// with a warning, anything else malformed is an Error naming file:line and
// what was expected there (the reader's exact rules: docs/formats.md, "What
// the run log reader accepts"). LogWriter writes that form and refuses what
// a reader would misread.
//
//   auto reader = gyro::LogReader::open("runs/n10_r1.csv");
//   if (!reader) return fail(reader.error());
//   for (;;) {
//     auto batch = reader->next_batch();
//     if (!batch) return fail(batch.error());
//     if (batch->empty()) break;
//     for (const gyro::LogRow& row : *batch) use(row.t_s, row.yaw_deg);
//   }
//   for (const std::string& w : reader->warnings()) warn(w);
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyro/create_mode.h"
#include "gyro/result.h"

namespace gyro {

/// The first line of every log this version writes.
inline constexpr std::string_view kLogMagic = "# gyro-drift log v1";

/// What a log says about itself: its metadata and its columns.
struct LogInfo {
  std::string source;   ///< the file name as given (or a label for in-memory text)
  int samples = 0;      ///< N used for the bias estimate (>= 1), from `# samples:`
  int round = 0;        ///< round number (>= 1), from `# round:`
  /// Every metadata entry in file order, `samples` and `round` included
  /// (keys and values with surrounding blanks trimmed).
  std::vector<std::pair<std::string, std::string>> metadata;
  /// The header row's column names, in order.
  std::vector<std::string> columns;

  /// The value of a metadata key, if present.
  [[nodiscard]] std::optional<std::string_view> get(std::string_view key) const;
};

/// One reading of a run.
struct LogRow {
  double t_s;      ///< seconds since the run's first reading
  double yaw_deg;  ///< integrated yaw, degrees
};

/// Rows per batch a LogReader hands out by default.
inline constexpr std::size_t kLogBatchRows = 4096;

/// How a LogReader reads (defaults suit every real log; tests use tiny
/// values to exercise the edges of blocks and batches).
struct LogReadOptions {
  /// Bytes read per read(2) call (file logs only). A line longer than the
  /// block grows it, up to 64 MiB; a longer line is a parse_error. Values
  /// below 64 are taken as 64.
  std::size_t block_bytes = std::size_t{1} << 20;
  /// Most rows per next_batch() (values below 1 are taken as 1).
  std::size_t batch_rows = kLogBatchRows;
  /// Threads that parse the rows (0: one per hardware thread). The text read
  /// is cut at line ends into parts (up to 4 a thread, at most 4 MiB a
  /// thread ahead of the rows handed out), parsed side by side and handed
  /// out in order: rows, errors (the first bad line) and warnings are the
  /// same for every count.
  unsigned threads = 0;
  /// Fewest bytes of rows a part gets: text shorter than twice this is
  /// parsed on one thread (starting one costs more). Values below 1 are
  /// taken as 1 (tests: every line or so its own part).
  std::size_t part_min_bytes = std::size_t{64} << 10;
};

/// Parses the whole of `text` as a finite decimal number the way the log
/// reader does: `[-]digits[.digits][(e|E)[+-]digits]` (also `.5` and `5.`),
/// correctly rounded to the nearest double, as strtod would. Nothing else
/// is accepted: no blanks, no leading '+', no hexadecimal, no nan or inf,
/// no value that overflows a double. Returns nullopt for anything else.
[[nodiscard]] std::optional<double> parse_log_number(std::string_view text) noexcept;

/// Streams the rows of one log. Move-only.
class LogReader {
 public:
  /// Opens `path` and reads its metadata and header row. Fails with
  /// io_error (cannot open/read), parse_error (malformed metadata or header,
  /// with file:line), missing_metadata (`samples` or `round` absent, or a
  /// required column absent; the message names which).
  static Result<LogReader> open(const std::filesystem::path& path);

  /// The same over text already in memory (tests, fuzzing); `source` names it
  /// in messages. The text must outlive the reader.
  static Result<LogReader> from_text(std::string source, std::string_view text);

  /// open() with explicit read options.
  static Result<LogReader> open(const std::filesystem::path& path, const LogReadOptions& options);

  /// from_text() with explicit read options (block_bytes is unused: the
  /// text is already in memory).
  static Result<LogReader> from_text(std::string source, std::string_view text,
                                     const LogReadOptions& options);

  LogReader(LogReader&&) noexcept;
  LogReader& operator=(LogReader&&) noexcept;
  ~LogReader();

  /// The metadata and columns.
  [[nodiscard]] const LogInfo& info() const noexcept;

  /// The next rows (a batch of up to a few thousand); an empty span at the end
  /// of the log. The span is valid until the next call. A malformed row is a
  /// parse_error naming file:line, the column and what was found (the rows
  /// of that batch before it are not handed out; every later call returns
  /// the same error). io_error if the file cannot be read.
  Result<std::span<const LogRow>> next_batch();

  /// Number of rows handed out so far.
  [[nodiscard]] std::uint64_t rows_read() const noexcept;

  /// Warnings so far (e.g. "runs/a.csv:4003: last line has no line end
  /// (capture cut short?): dropped"), each naming file:line.
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept;

 private:
  struct Impl;
  explicit LogReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// A metadata entry whose value is known only when the log is finished (the
/// die temperature at the end of a run): written with `initial` (e.g.
/// "unknown") and blanks up to `width`, and overwritten in place by
/// LogWriter::fill_reserved() before the log is published. The reader trims
/// the blanks, so every reader sees `initial` or the value filled in.
struct ReservedMetadata {
  std::string key;        ///< the rules of a metadata key
  std::string initial;    ///< non-empty, no line end or surrounding blanks, at most `width` bytes
  std::size_t width = 0;  ///< 1..64 bytes
};

/// Writes one log, row by row, with buffered I/O. Move-only; the destructor
/// closes the file (errors at that point are lost: call close()).
/// It writes exactly the form of docs/formats.md (the magic line first,
/// then samples, round, the extra keys in order, the header row and one row
/// per reading with 6 decimals), buffered, and refuses what its own reader
/// or pandas `read_csv(comment='#')` would misread: keys or values with line
/// ends or surrounding blanks, column names with ',' '#' '"', NaN or
/// infinite values. A full disk is an io_error from write_row (when the
/// buffer goes out), flush or close.
/// A value known only at the end (ReservedMetadata: the run's die
/// temperatures) is written with an initial value and blanks to a fixed
/// width, then overwritten in place (fill_reserved): the log keeps its
/// leading metadata, and a log cut short keeps the initial value.
class LogWriter {
 public:
  /// Creates `path` (truncating it, or with CreateMode::exclusive failing
  /// when anything is there, gyro/create_mode.h) and writes the magic line, the metadata
  /// (`samples` and `round` first, then `extra_metadata` in order) and the
  /// header row `seq,t_s,yaw_deg` followed by `extra_columns`. Nothing is
  /// written to the file before the first flush (rows are buffered, 64 KiB).
  /// Fails with invalid_argument (samples or round < 1; a metadata key that
  /// is empty, `samples`, `round`, repeated, or has ':'; a key or value with
  /// a line end or surrounding blanks, which the reader would trim; a column
  /// name that is empty, repeated, one of seq/t_s/yaw_deg, or has one of
  /// `,#"` or a line end) or io_error (cannot create the file).
  /// `reserved` entries follow `extra_metadata` (same key rules, no key
  /// twice across both; invalid_argument for a bad initial or width).
  static Result<LogWriter> create(const std::filesystem::path& path, int samples, int round,
                                  const std::vector<std::pair<std::string, std::string>>& extra_metadata = {},
                                  const std::vector<std::string>& extra_columns = {},
                                  CreateMode mode = CreateMode::truncate,
                                  const std::vector<ReservedMetadata>& reserved = {});

  /// Overwrites the value of the reserved entry `key` in the file with
  /// `value` (blank-padded to its width; rows written so far are pushed out
  /// first). invalid_argument: no such reserved key, or a value that is
  /// empty, longer than the width, or has a line end or surrounding blanks.
  /// io_error as write_row, after which every call fails the same way.
  Result<void> fill_reserved(std::string_view key, std::string_view value);

  LogWriter(LogWriter&&) noexcept;
  LogWriter& operator=(LogWriter&&) noexcept;
  ~LogWriter();

  /// Appends a row: seq, t_s and yaw_deg with 6 decimals, then the extra
  /// values (as many as extra_columns, 6 decimals). io_error on a failed
  /// write (disk full; only seen when the buffer is pushed out), after which
  /// every call fails the same way; invalid_argument on a wrong count of
  /// extras or a NaN/infinite value (nothing is written then).
  Result<void> write_row(std::uint64_t seq, double t_s, double yaw_deg, std::span<const double> extra = {});

  /// Pushes buffered rows to the operating system (and fsync when `durable`).
  Result<void> flush(bool durable = false);

  /// Flushes and closes; io_error if anything failed (now or before).
  /// Calling it again returns the same outcome; write_row then fails.
  Result<void> close();

  /// The path being written.
  [[nodiscard]] const std::filesystem::path& path() const noexcept;

 private:
  struct Impl;
  explicit LogWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gyro
