// gyro/recording_reader.h: still recordings written by other loggers
// (Arduino serial loggers, phone apps, ROS topic dumps, flight-controller
// logs): a time column and one or more rate columns of a CSV file, named by
// the caller, in the units the caller states. The file's rules (comments,
// the delimiter, timestamps from any epoch, units): docs/allan.md,
// "Recordings of other loggers".
//
//   gyro::RecordingLayout layout;
//   layout.time_column = "timestamp";
//   layout.time_unit = gyro::TimeUnit::ns;
//   layout.rate_columns = {"gx", "gy", "gz"};
//   layout.rate_unit = *gyro::parse_rate_unit("lsb:131");
//   auto r = gyro::RecordingReader::open("imu.csv", layout);
//   if (!r) return fail(r.error());
//   for (auto b = r->next_batch(); b && b->rows() > 0; b = r->next_batch())
//     for (std::size_t i = 0; i < b->rows(); ++i) use(b->t_s[i], b->rate_dps(i, 0));
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/log.h"
#include "gyro/result.h"

namespace gyro {

/// The unit of a time column.
enum class TimeUnit : std::uint8_t { s, ms, us, ns };

/// "s", "ms", "us" or "ns"; invalid_argument naming the choices otherwise.
Result<TimeUnit> parse_time_unit(std::string_view text);
/// The unit's name as parse_time_unit() reads it.
std::string_view time_unit_name(TimeUnit unit) noexcept;

/// The unit of the rate columns.
struct RateUnit {
  enum class Kind : std::uint8_t { deg_per_s, rad_per_s, lsb };
  Kind kind = Kind::deg_per_s;
  double lsb_per_dps = 0;  ///< Kind::lsb only: LSB per deg/s, > 0 and finite
};

/// "deg/s", "rad/s" or "lsb:SCALE" (SCALE a positive number of LSB per
/// deg/s, e.g. "lsb:131"); invalid_argument saying what is accepted
/// otherwise.
Result<RateUnit> parse_rate_unit(std::string_view text);
/// The unit as parse_rate_unit() reads it ("deg/s", "rad/s", "lsb:131").
std::string rate_unit_name(const RateUnit& unit);

/// Which columns to read and in what units. The defaults are the columns of
/// our rate stream (gyro/rate_log.h).
struct RecordingLayout {
  std::string time_column = "t_s";
  /// The time column counts in this unit from any epoch: the first timestamp
  /// is subtracted before anything is rounded, so a Unix time in ns (~1.7e18,
  /// more digits than a double holds) gives steps exact to the ns, and
  /// `1700000000.123456` s keeps its microseconds.
  TimeUnit time_unit = TimeUnit::s;
  std::vector<std::string> rate_columns{"rate_dps"};  ///< at least one, each once, not the time column
  /// The rate columns' unit (converted to deg/s); `nan` (any case) in a rate
  /// column is a lost sample (NaN out).
  RateUnit rate_unit{};
  /// Columns read as they are, not in rate_unit (an IMU stream's die
  /// temperature beside its rates): after the rate columns in each row of a
  /// batch; none of them a rate or the time column, each once.
  std::vector<std::string> plain_columns;
};

/// One batch of rows. The spans are valid until the next next_batch().
struct RecordingBatch {
  std::span<const double> t_s;  ///< seconds since the file's first timestamp, never decreasing
  /// Row-major: rows() x columns values, deg/s (a plain column's as read);
  /// NaN for a lost sample.
  std::span<const double> rates_dps;
  std::size_t columns = 0;  ///< the layout's rate columns, in its order, then its plain columns

  [[nodiscard]] std::size_t rows() const noexcept { return t_s.size(); }
  /// Row `row` (< rows()), column `column` (< columns).
  [[nodiscard]] double rate_dps(std::size_t row, std::size_t column) const noexcept {
    return rates_dps[row * columns + column];
  }
};

/// Streams the rows of one recording with the project's CSV reader (the one
/// LogReader and RateLogReader use: block reads, never the whole file, the
/// same exact number parser). `#` lines anywhere are comments, blank lines
/// are skipped (one warning); a header row is required. Move-only.
class RecordingReader {
 public:
  /// Opens `path` and reads up to its header row. Fails with
  /// invalid_argument (a layout without rate columns, a name given twice,
  /// the time column among the rate columns), io_error (cannot open/read),
  /// parse_error (no header row, an empty or duplicate name; file:line) or
  /// missing_metadata (a column of the layout is not in the header row: the
  /// message, at file:line, names the columns that are).
  static Result<RecordingReader> open(const std::filesystem::path& path, const RecordingLayout& layout,
                                      const LogReadOptions& options = {});
  /// The same over text in memory (which must outlive the reader); `source`
  /// names it in messages.
  static Result<RecordingReader> from_text(std::string source, std::string_view text,
                                           const RecordingLayout& layout, const LogReadOptions& options = {});

  RecordingReader(RecordingReader&&) noexcept;
  RecordingReader& operator=(RecordingReader&&) noexcept;
  ~RecordingReader();

  /// The header row's names (info().columns) and the source; no metadata
  /// (every '#' line is a comment).
  [[nodiscard]] const LogInfo& info() const noexcept;
  /// The delimiter found in the header row: ',', ';', '\t', or ' ' for runs
  /// of blanks.
  [[nodiscard]] char delimiter() const noexcept;
  /// The next rows; rows() == 0 at the end. A malformed row is a parse_error
  /// naming file:line and what was expected: a field count other than the
  /// header's, a field of the time or a rate column that is not a number, a
  /// timestamp earlier than the row before's (saying what to do). Every
  /// later call returns the same error. io_error if the file cannot be read.
  Result<RecordingBatch> next_batch();
  /// Rows handed out so far.
  [[nodiscard]] std::uint64_t rows_read() const noexcept;
  /// Warnings so far (a last line without its line end, blank lines).
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept;

 private:
  struct Impl;
  explicit RecordingReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// What a CSV file is, told by its first line and its header row.
enum class RecordingKind : std::uint8_t {
  run_log,      ///< has a yaw_deg column (gyro/log.h)
  rate_stream,  ///< has a rate_dps column (gyro/rate_log.h; checked first)
  other,        ///< neither: another logger's recording (read it with a RecordingReader)
  /// Opens with the IMU stream's magic line (gyro/imu_log.h, kImuLogMagic;
  /// checked before the columns): its channel columns (gx_dps, ..., ax_g,
  /// ..., temp_c) and t_s are read with a RecordingReader.
  imu_stream,
};

/// A file's kind and the names of its header row.
struct RecordingHead {
  RecordingKind kind = RecordingKind::other;
  std::vector<std::string> columns;  ///< the header row's names, in order
  /// An IMU stream's `# interval_us` (> 0), the device's exact slot period;
  /// unset for other kinds (a rate stream's reader reads its own).
  std::optional<double> interval_us;
};

/// Reads `path` up to its header row (the delimiter detected, '#' lines
/// skipped) and tells its kind. io_error (cannot open/read) or parse_error
/// (no header row, a malformed one; file:line; a first line naming another
/// version of the IMU stream, "# gyro-drift imu stream v2": file:1 and the
/// version this reader reads; an IMU stream's interval_us that is not a
/// positive integer).
Result<RecordingHead> read_recording_head(const std::filesystem::path& path);

/// read_recording_head(path)'s kind.
Result<RecordingKind> recording_kind(const std::filesystem::path& path);

}  // namespace gyro
