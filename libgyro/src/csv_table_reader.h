// csv_table_reader.h (internal): the one reader of the project's CSV files.
//
// The run log (gyro/log.h, LogReader) and the rate stream (gyro/rate_log.h,
// RateLogReader) are the same kind of file: `# key: value` metadata, a
// header row, one row per sample with t_s and a value column. This reader
// streams them in blocks (read(2), never the whole file), finds whole lines
// in the block, takes the common row shape on a fast path and hands anything
// unusual to a careful parser that accepts the row or names file:line and
// what is wrong. A CsvSchema says what differs between the two files.
//
// Rows (next_batch) are parsed in rounds: the whole lines of a block cut at
// line ends into parts (RowPart), parsed side by side by PartWorkers, then
// folded in order, so that line numbers, blank lines and the first bad row
// are those of one thread; the batches are handed out of the parts' rows
// (or, by append_rest, whole parts into the caller's columns). Beside the
// parts, the reading thread reads the next block into a second buffer.
//
// Buffer layout: the bytes live in one buffer (the caller's text, or a block
// read from the file). [pos, complete_end) holds whole lines only (it ends
// just after a '\n'), [complete_end, filled) is the start of a line whose
// end has not been read yet. Because every line of the complete region ends
// with '\n', the row scanner stops at a '\n' at the latest and needs no bound
// checks.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/log.h"
#include "gyro/result.h"
#include "part_workers.h"

namespace gyro::detail {

/// What one kind of file requires.
struct CsvSchema {
  std::string_view kind;          ///< in messages: "log", "rate stream"
  std::string_view magic;         ///< its first line without "# ", e.g. "gyro-drift log v1"
  std::string_view magic_family;  ///< the magic without its version: another version is refused
  std::string_view value_column;  ///< the column that becomes LogRow::yaw_deg (yaw_deg, rate_dps)
  bool value_may_be_nan = false;  ///< "nan" in the value column is a NaN (a lost rate slot)
  /// Every '#' line before the header is `key: value` (the run log); false:
  /// other '#' lines are comments (rate streams of other loggers have them).
  bool strict_metadata = true;
  /// Integer keys (>= 1) the file must have; their values go to info.samples
  /// and info.round in this order (the run log); empty names: none.
  std::array<std::string_view, 2> required_keys{};
  /// Another logger's recording (gyro/recording_reader.h): the delimiter is
  /// detected from the header row, every '#' line is a comment, names and
  /// fields are trimmed of blanks, and no column is required here (the
  /// caller checks the ones it was asked for). value_column is then empty.
  bool foreign = false;
};

/// The blanks the reader trims around metadata keys and values (' ', '\t'):
/// what LogWriter refuses to write, since it would not read back.
std::string_view trim_blanks(std::string_view s) noexcept;

/// The project's one CSV field splitter: `text` (a line without its line
/// end) into `out` (cleared first; views into `text`) at `delimiter` (no
/// quoting: no file we read has any); with ' ', at runs of blanks, leading
/// and trailing ones ignored. `trim`: every field trimmed of blanks. Used by
/// CsvTableReader and by the rounds table (gyro/rounds_reader.h).
void split_csv_fields(std::string_view text, char delimiter, bool trim, std::vector<std::string_view>& out);

/// The run log's schema (gyro/log.h).
extern const CsvSchema kRunLogSchema;
/// The rate stream's schema (gyro/rate_log.h).
extern const CsvSchema kRateStreamSchema;
/// Another logger's recording (gyro/recording_reader.h); also what
/// recording_kind() reads the header row with.
extern const CsvSchema kForeignSchema;

enum class Column : std::uint8_t { ignored, seq, t_s, value };

/// One part of the buffered text, whole lines [begin, end), parsed on its
/// own thread (CsvTableReader::parse_part): its rows, and what the reader
/// folds into its counts once the parts before it are known.
struct RowPart {
  std::size_t begin = 0;  ///< offsets in the buffer; end is just after a '\n'
  std::size_t end = 0;
  std::uint64_t base = 0;               ///< the input offset of begin (bytes_consumed's measure)
  std::vector<LogRow> rows;             ///< in order
  std::vector<std::uint32_t> row_ends;  ///< per row: the end of its line, from begin (keep_row_ends)
  std::uint32_t last_row_end = 0;       ///< the end of the last row's line, from begin
  std::uint64_t lines = 0;              ///< lines parsed (the failing one not counted)
  std::uint64_t blank_lines = 0;
  std::uint64_t first_blank = 0;  ///< its line number within the part (1-based)
  bool failed = false;            ///< a row no parser accepts, at fail_at (buffer offset)
  std::size_t fail_at = 0;
  std::vector<std::string_view> fields;  ///< the careful parser's scratch
};

/// Where to cut [0, text.size()) into at most `parts` parts of whole lines:
/// the ends of every part but the last (each just after a '\n', a cut that
/// falls inside a line moved to its end, every part non-empty). `text` ends
/// with '\n'. Fewer cuts when the lines run out.
std::vector<std::size_t> cut_at_line_ends(std::string_view text, std::size_t parts);

struct CsvTableReader {
  const CsvSchema* schema = nullptr;
  LogInfo info;
  LogReadOptions options;
  int fd = -1;                // file logs only
  std::vector<char> storage;  // file logs: the block buffer
  const char* data = nullptr;
  std::size_t pos = 0;
  std::size_t complete_end = 0;
  std::size_t filled = 0;
  std::uint64_t dropped = 0;  // bytes moved out of the buffer by refill (before data)
  bool eof = false;           // nothing more to read into the buffer
  bool finished = false;      // the end of the log was reached (warnings made)
  std::uint64_t line = 0;     // lines consumed so far (the last one's number)
  std::uint64_t rows = 0;
  std::uint64_t blank_lines = 0;
  std::uint64_t first_blank_line = 0;
  bool truncated = false;  // the last line had no '\n' (warned)
  std::optional<Error> failure;
  std::vector<Column> kinds;             // per column: what it holds for this schema
  bool standard_layout = false;          // the columns are exactly seq,t_s,<value>
  bool rate_layout = false;              // exactly seq,t_s,rate_dps,raw_lsb (what RateLogWriter writes)
  char delimiter = ',';                  // ',' ';' '\t', or ' ' for runs of blanks (foreign only)
  std::vector<std::string_view> fields;  // split_fields' output, reused (slow paths only)
  std::vector<LogRow> batch;             // a batch put together from the end of one part and the next
  std::vector<std::string> warnings;
  unsigned threads = 1;        // the parts per round (options.threads resolved)
  std::vector<RowPart> parts;  // the round's parts, parts_used of them valid
  std::size_t parts_used = 0;
  std::size_t part_index = 0;  // the next rows to hand out: parts[part_index].rows[part_row]
  std::size_t part_row = 0;
  std::optional<Error> pending;          // the round's first bad row: returned when its batch is due
  std::uint64_t consumed = 0;            // bytes_consumed(): up to the last row handed out
  std::unique_ptr<PartWorkers> workers;  // started at the first round of more than one part
  bool keep_row_ends = true;             // false once append_rest hands out whole parts
  /// File logs: the next block, read beside a round's parsing (read_ahead),
  /// taken by the next refill().
  struct ReadAhead {
    std::vector<char> bytes;  // the tail of the buffer, then what one read returned
    std::size_t tail = 0;     // the tail's length
    std::size_t filled = 0;   // bytes in `bytes`: tail == filled after a read of 0 (the end)
    int error = 0;            // the read's errno (reported by refill(), where the read was due)
    bool ready = false;
  } ahead;

  CsvTableReader() = default;
  CsvTableReader(const CsvTableReader&) = delete;
  CsvTableReader& operator=(const CsvTableReader&) = delete;
  ~CsvTableReader();

  [[nodiscard]] std::string where(std::uint64_t line_no) const;

  /// split_csv_fields at this file's delimiter; foreign files: every field
  /// trimmed of blanks.
  void split_fields(std::string_view text, std::vector<std::string_view>& out) const;

  Error fail(Errc code, std::string message);

  /// Sets complete_end after the last '\n' in [from, filled).
  void find_complete_end(std::size_t from);

  /// Called when pos == complete_end: brings in more whole lines. False at
  /// the end of the log (or on failure, which is then set).
  bool refill();
  /// Beside a round that ends at `round_end`: when that is complete_end,
  /// reads the next block into `ahead` (after a copy of the tail), so that
  /// refill() finds it there. Reads nothing the round's parts read.
  void read_ahead(std::size_t round_end);

  /// At the end of the input: warn about a last line without '\n' and about
  /// skipped blank lines (once).
  void finish();

  void note_blank();

  enum class LineStatus { ok, end, failed };

  /// The next whole line without its "\n" or "\r\n" (slow path: metadata and
  /// header). The view is valid until the next call.
  LineStatus next_line(std::string_view& out);

  Result<void> read_head();
  Result<void> parse_metadata_line(std::string_view line_text, std::string_view body,
                                   std::vector<std::uint64_t>& key_lines);
  Result<void> parse_header(std::string_view text);

  bool parse_row_fast(const char*& p, const char* end, LogRow& row) const noexcept;
  bool parse_nan_value(std::string_view field) const noexcept;
  /// The careful row parser over one line `text` (without its line end):
  /// true and `row`, or false and, when `message` is given, what is wrong
  /// at `line_no`. Thread-safe (`fields` is the caller's scratch).
  bool parse_row_text(std::string_view text, std::vector<std::string_view>& fields, LogRow& row,
                      std::uint64_t line_no, std::string* message) const;
  /// Parses the part's lines into its rows, up to the first bad one.
  /// Thread-safe: reads the buffer and the schema only.
  void parse_part(RowPart& part) const;
  /// The next round: whole lines from pos (refilled when needed), cut into
  /// parts, parsed side by side, folded in order (lines, blank lines, the
  /// first bad row into `pending`). False at the end of the input or on a
  /// read failure (then set).
  bool parse_round(const std::function<void()>& beside = {});
  Result<std::span<const LogRow>> next_batch();
  /// Appends every row not handed out yet, to the end of the input: t_s to
  /// `t_s`, the value column to `values`. The same rows, counts, warnings
  /// and errors as next_batch() to the end; on an error the rows before the
  /// bad one are appended. Each round's rows are copied while the next one
  /// is parsed.
  Result<void> append_rest(std::vector<double>& t_s, std::vector<double>& values);
  /// Appends part.rows[from...] (see append_rest) and counts them handed out.
  void append_part_rows(const RowPart& part, std::size_t from, std::vector<double>& t_s,
                        std::vector<double>& values);
  /// Bytes consumed so far: the lines read (metadata, header, the rows
  /// handed out), not those still buffered or parsed ahead.
  [[nodiscard]] std::uint64_t bytes_consumed() const noexcept { return consumed; }
};

/// Opens `path` with `schema` and reads the metadata and header row.
Result<std::unique_ptr<CsvTableReader>> open_csv_table(const std::filesystem::path& path,
                                                       const LogReadOptions& options,
                                                       const CsvSchema& schema);
/// The same over text in memory (which must outlive the reader).
Result<std::unique_ptr<CsvTableReader>> csv_table_from_text(std::string source, std::string_view text,
                                                            const LogReadOptions& options,
                                                            const CsvSchema& schema);

}  // namespace gyro::detail
