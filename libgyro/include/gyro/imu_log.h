// gyro/imu_log.h: the firmware's IMU stream ('M': every channel of the
// MPU6050 in one wire::ImuFrame a slot), from frames to a file, beside the
// Z-only rate stream of gyro/rate_log.h: ImuStreamAssembler (frames ->
// samples), ImuLogWriter (the chosen channels as CSV, one column per channel
// named with its unit). The file format: docs/formats.md, "The IMU stream".
//
//   auto ch = gyro::ImuChannels::parse("gx,gy,gz,temp");
//   gyro::ImuStreamAssembler a(1000);
//   auto w = gyro::ImuLogWriter::create("imu.csv", 1000, *ch, gyro::ImuScale{}, {{"port", port}});
//   decoder.feed(bytes, [&](const gyro::DecodedFrame& f) {
//     if (auto* m = std::get_if<gyro::wire::ImuFrame>(&f.frame))
//       for (const auto& s : a.add(*m)) w->write(s);
//   });
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gyro/create_mode.h"
#include "gyro/rate_log.h"
#include "gyro/result.h"
#include "gyro/wire.h"

namespace gyro {

/// The first line of an IMU stream file.
inline constexpr std::string_view kImuLogMagic = "# gyro-drift imu stream v1";

/// One channel of the sensor, in the file's column order.
enum class ImuChannel : std::uint8_t { gx, gy, gz, ax, ay, az, temp };
inline constexpr std::size_t kImuChannelCount = 7;

/// "gx" ... "temp": the names --channels takes.
[[nodiscard]] std::string_view channel_name(ImuChannel c) noexcept;
/// "gx_dps", "ax_g", "temp_c": the column of channel `c`.
[[nodiscard]] std::string_view column_name(ImuChannel c) noexcept;

/// A set of channels; iterated in the fixed order gx..temp.
class ImuChannels {
 public:
  /// The empty set.
  constexpr ImuChannels() = default;
  /// Every channel.
  static constexpr ImuChannels all() noexcept { return ImuChannels((1u << kImuChannelCount) - 1u); }
  /// `list`: channel names separated by commas ("gx,gy,gz,ax,ay,az,temp",
  /// any order, no spaces). invalid_argument naming the bad item (empty,
  /// unknown, given twice) and the names allowed.
  static Result<ImuChannels> parse(std::string_view list);

  [[nodiscard]] constexpr bool has(ImuChannel c) const noexcept {
    return (bits_ >> static_cast<unsigned>(c)) & 1u;
  }
  [[nodiscard]] constexpr ImuChannels with(ImuChannel c) const noexcept {
    return ImuChannels(static_cast<std::uint8_t>(bits_ | (1u << static_cast<unsigned>(c))));
  }
  [[nodiscard]] constexpr bool empty() const noexcept { return bits_ == 0; }
  /// The channels in the set, in order gx..temp.
  [[nodiscard]] std::vector<ImuChannel> channels() const;
  /// "gx,gy,gz" (in order gx..temp; empty for the empty set).
  [[nodiscard]] std::string list() const;
  constexpr bool operator==(const ImuChannels&) const noexcept = default;

 private:
  constexpr explicit ImuChannels(std::uint8_t bits) noexcept : bits_(bits) {}
  std::uint8_t bits_ = 0;
};

/// The scale factors of the raw registers (the IdentityFrame's FS_SEL gives
/// the gyro's; the firmware keeps the accelerometer at AFS_SEL 0).
struct ImuScale {
  double lsb_per_dps = 131.0;  ///< gyro, LSB per deg/s (> 0)
  double lsb_per_g = 16384.0;  ///< accelerometer, LSB per g (> 0)
};
/// TEMP_OUT: deg C = raw / kTempLsbPerC + kTempOffsetC (the datasheet's).
inline constexpr double kTempLsbPerC = 340.0;
inline constexpr double kTempOffsetC = 36.53;

/// TEMP_OUT (LSB) in deg C.
[[nodiscard]] constexpr double temp_c(std::int16_t raw) noexcept {
  return static_cast<double>(raw) / kTempLsbPerC + kTempOffsetC;
}

/// One slot of the IMU stream.
struct ImuSample {
  std::uint64_t seq = 0;  ///< slot number since the stream started (unwrapped)
  double t_s = 0;         ///< seq * interval, seconds (device time base)
  /// The registers, LSB, indexed by ImuChannel (all 0 when lost).
  std::array<std::int16_t, kImuChannelCount> raw{};
  bool lost = false;  ///< the slot's frame never arrived

  /// Channel `c` in its unit (deg/s, g, deg C) with `scale`; NaN when lost.
  [[nodiscard]] double value(ImuChannel c, const ImuScale& scale) const noexcept;
};

/// Frames -> samples on the device's time base, with RateStreamAssembler's
/// rules (seq unwrapped, a slot that never arrived is a lost sample, a frame
/// behind the expected seq is stale and dropped). Not thread-safe.
class ImuStreamAssembler {
 public:
  /// A stream of `interval_us` (> 0) slots.
  explicit ImuStreamAssembler(std::uint32_t interval_us);

  /// The samples one frame brings, in order: a lost sample for each slot
  /// skipped before it, then its own. Empty for a stale frame.
  std::vector<ImuSample> add(const wire::ImuFrame& frame);

  [[nodiscard]] std::uint64_t received() const noexcept { return slots_.received(); }
  [[nodiscard]] std::uint64_t lost() const noexcept { return slots_.lost(); }
  [[nodiscard]] std::uint64_t stale() const noexcept { return slots_.stale(); }
  [[nodiscard]] std::uint64_t next_slot() const noexcept { return slots_.next_slot(); }

 private:
  RateStreamAssembler slots_;  // the seq bookkeeping (its rate is ignored)
};

/// Writes an IMU stream file (docs/formats.md, "The IMU stream"), buffered.
class ImuLogWriter {
 public:
  /// Creates `path` (truncating it, or with CreateMode::exclusive failing
  /// when anything is there) and writes the magic line, interval_us,
  /// channels, the four scale keys, then `extra_metadata` in order, and the
  /// header row. invalid_argument: interval_us 0, no channel, a scale not
  /// > 0 and finite, a metadata key that is empty, repeated, one the writer
  /// sets, or has ':'; a key or value with a line end. io_error: cannot
  /// create the file.
  static Result<ImuLogWriter> create(
      const std::filesystem::path& path, std::uint32_t interval_us, ImuChannels channels,
      const ImuScale& scale, const std::vector<std::pair<std::string, std::string>>& extra_metadata = {},
      CreateMode mode = CreateMode::truncate);

  ImuLogWriter(ImuLogWriter&&) noexcept;
  ImuLogWriter& operator=(ImuLogWriter&&) noexcept;
  ~ImuLogWriter();

  /// Appends a row: seq, t_s (6 decimals), then each chosen channel in its
  /// unit, no bias removed (ImuSample::value; 6 decimals, enough to give the
  /// raw value back by rounding; nan in every column for a lost slot). io_error on a failed
  /// write, after which every call fails the same way.
  Result<void> write(const ImuSample& sample);
  /// Pushes buffered rows to the operating system (and fsync when `durable`).
  Result<void> flush(bool durable = false);
  /// Flushes and closes; io_error if anything failed (now or before).
  Result<void> close();
  /// The path being written.
  [[nodiscard]] const std::filesystem::path& path() const noexcept;

 private:
  struct Impl;
  explicit ImuLogWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace gyro
