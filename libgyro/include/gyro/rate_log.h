// gyro/rate_log.h: the firmware's raw rate stream ('S'), from frames to a
// file that `gyro-report allan` reads: RateStreamAssembler (frames ->
// samples, lost slots kept), RateLogWriter (samples -> CSV), RateLogReader
// (such a CSV, or another logger's with t_s and rate_dps, back in batches).
// The file format: docs/formats.md, "The rate stream".
//
//   gyro::RateStreamAssembler a(5000, 131.0);
//   auto w = gyro::RateLogWriter::create("still.csv", 5000, 131.0, {{"port", port}});
//   decoder.feed(bytes, [&](const gyro::DecodedFrame& f) {
//     if (auto* r = std::get_if<gyro::wire::RateFrame>(&f.frame))
//       for (const auto& s : a.add(*r)) w->write(s);
//   });
//
//   auto r = gyro::RateLogReader::open("still.csv");
//   for (auto b = r->next_batch(); b && !b->empty(); b = r->next_batch())
//     for (const gyro::RateRow& row : *b) use(row.t_s, row.rate_dps);
#pragma once

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "gyro/create_mode.h"
#include "gyro/log.h"
#include "gyro/result.h"
#include "gyro/wire.h"

namespace gyro {

/// The first line of a rate stream file.
inline constexpr std::string_view kRateLogMagic = "# gyro-drift rate stream v1";

/// One slot of the stream.
struct RateSample {
  std::uint64_t seq = 0;     ///< slot number since the stream started (unwrapped)
  double t_s = 0;            ///< seq * interval, seconds (device time base)
  double rate_dps = 0;       ///< raw_lsb / sensitivity, deg/s; NaN when lost
  std::int16_t raw_lsb = 0;  ///< GYRO_ZOUT, LSB (0 when lost)
  bool lost = false;         ///< the slot's frame never arrived
};

/// Frames -> samples on the device's time base: seq is unwrapped (mod
/// 2^16), so slot k is at t_s = k * interval (seconds since the first slot),
/// and every slot that did not arrive (skipped by the device, or its frame
/// lost on the line) becomes a lost sample with a NaN rate, so that no gap
/// is hidden and the Allan deviation splits there. Not thread-safe.
class RateStreamAssembler {
 public:
  /// A stream of `interval_us` (> 0) slots at `lsb_per_dps` (> 0, e.g. 131
  /// at FS_SEL 0).
  RateStreamAssembler(std::uint32_t interval_us, double lsb_per_dps);

  /// The samples one frame brings, in order: a lost sample for each slot
  /// skipped before it, then its own. Empty for a frame behind the expected
  /// seq (a duplicate, or a stray frame of a restarted stream; counted in
  /// stale()). A jump forward of 2^15 slots or more cannot be told from
  /// that, so restart a stream that has been silent that long (at 1 ms,
  /// 33 s).
  std::vector<RateSample> add(const wire::RateFrame& frame);

  /// Frames taken.
  [[nodiscard]] std::uint64_t received() const noexcept { return received_; }
  /// Slots that never arrived, before the last frame taken.
  [[nodiscard]] std::uint64_t lost() const noexcept { return lost_; }
  /// Frames dropped because their seq was behind the expected one.
  [[nodiscard]] std::uint64_t stale() const noexcept { return stale_; }
  /// The next slot expected (the number of slots accounted for).
  [[nodiscard]] std::uint64_t next_slot() const noexcept { return next_; }

 private:
  double interval_s_;
  double lsb_per_dps_;
  std::uint64_t next_ = 0;
  std::uint64_t received_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t stale_ = 0;
};

/// Writes a rate stream file (docs/formats.md, "The rate stream"), buffered.
class RateLogWriter {
 public:
  /// Creates `path` (truncating it, or with CreateMode::exclusive failing
  /// when anything is there, gyro/create_mode.h) and writes the magic line, interval_us,
  /// sensitivity_lsb_per_dps, then `extra_metadata` in order, and the header
  /// row. Fails with invalid_argument (interval_us 0, lsb_per_dps not > 0,
  /// a metadata key that is empty, repeated, interval_us or
  /// sensitivity_lsb_per_dps, or has ':'; a key or value with a line end)
  /// or io_error (cannot create the file).
  static Result<RateLogWriter> create(
      const std::filesystem::path& path, std::uint32_t interval_us, double lsb_per_dps,
      const std::vector<std::pair<std::string, std::string>>& extra_metadata = {},
      CreateMode mode = CreateMode::truncate);

  RateLogWriter(RateLogWriter&&) noexcept;
  RateLogWriter& operator=(RateLogWriter&&) noexcept;
  ~RateLogWriter();

  /// Appends a row (seq, t_s with 6 decimals, rate_dps with 6 decimals or
  /// nan, raw_lsb or nan). io_error on a failed write, after which every
  /// call fails the same way.
  Result<void> write(const RateSample& sample);
  /// Pushes buffered rows to the operating system (and fsync when `durable`).
  Result<void> flush(bool durable = false);
  /// Flushes and closes; io_error if anything failed (now or before).
  Result<void> close();
  /// The path being written.
  [[nodiscard]] const std::filesystem::path& path() const noexcept;

 private:
  struct Impl;
  explicit RateLogWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One row of a rate stream file.
struct RateRow {
  double t_s;       ///< seconds, device time base
  double rate_dps;  ///< deg/s; NaN for a lost slot
};

/// Streams the rows of one rate stream file, with the run log's reader and
/// its rules (gyro/log.h) except where docs/formats.md, "The rate stream",
/// says otherwise. Move-only.
class RateLogReader {
 public:
  /// Opens `path` and reads its metadata and header row. Fails with
  /// io_error (cannot open/read), parse_error (malformed metadata or header,
  /// another version's magic line, an interval_us that is not a positive
  /// number; with file:line where there is one) or missing_metadata (no
  /// column t_s or rate_dps).
  static Result<RateLogReader> open(const std::filesystem::path& path, const LogReadOptions& options = {});
  /// The same over text in memory (which must outlive the reader); `source`
  /// names it in messages.
  static Result<RateLogReader> from_text(std::string source, std::string_view text,
                                         const LogReadOptions& options = {});

  RateLogReader(RateLogReader&&) noexcept;
  RateLogReader& operator=(RateLogReader&&) noexcept;
  ~RateLogReader();

  /// The metadata and columns (samples and round are 0: a stream has none).
  [[nodiscard]] const LogInfo& info() const noexcept;
  /// `# interval_us`, when the file gives it.
  [[nodiscard]] std::optional<double> interval_us() const noexcept { return interval_us_; }
  /// The next rows; an empty span at the end. The span is valid until the
  /// next call. Errors as LogReader::next_batch (file:line, the column).
  Result<std::span<const RateRow>> next_batch();
  /// Appends every row not handed out yet, to the end of the file: t_s to
  /// `t_s` and rate_dps to `rate_dps`, what next_batch() to the end would
  /// give, without the batches' copies (the faster way to read a whole
  /// stream). Errors as next_batch(); the rows before a bad one may have
  /// been appended. Afterwards next_batch() gives an empty span.
  Result<void> append_rest(std::vector<double>& t_s, std::vector<double>& rate_dps);
  /// Rows handed out so far.
  [[nodiscard]] std::uint64_t rows_read() const noexcept;
  /// Bytes of the input read so far (metadata, header and the rows handed
  /// out): with the file's size, an estimate of the rows still to come.
  [[nodiscard]] std::uint64_t bytes_read() const noexcept;
  /// Warnings so far (a last line without its line end, blank lines).
  [[nodiscard]] const std::vector<std::string>& warnings() const noexcept;

 private:
  struct Impl;
  explicit RateLogReader(std::unique_ptr<Impl> impl);
  static Result<RateLogReader> checked(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
  std::optional<double> interval_us_;
  std::vector<RateRow> rows_;
};

}  // namespace gyro
