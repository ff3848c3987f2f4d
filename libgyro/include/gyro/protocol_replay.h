// gyro/protocol_replay.h: the paper's campaign replayed on one still
// recording of the raw rate (gyro-report replay-protocol). Each window of the
// recording is one virtual run, calibrated, integrated with the firmware's
// own integrator, read and fitted as the firmware and gyro-capture do live.
// What a run does, how the windows tile the recording and the maximum over
// the rounds: docs/replay-protocol.md.
//
//   gyro::RateSeriesBuilder b("still.csv", 1000, 131.0);
//   for (row : rows) if (auto r = b.add(row.t_s, row.rate_dps); !r) return fail(r.error());
//   std::vector<gyro::RateSeries> series{b.finish()};
//   auto r = gyro::replay_protocol(series, gyro::ReplayProtocol{});
//   for (const gyro::ReplayCondition& c : r->conditions) use(c.samples, c.runs, c.skipped_windows);
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "gyro/campaign.h"
#include "gyro/result.h"

namespace gyro {

/// A regular series of raw Z samples (int16 LSB, one slot every step_us),
/// some slots missing (a lost frame, a NaN row, a gap in the timestamps).
struct RateSeries {
  std::string source;                 ///< the file it came from, for run sources and messages
  std::uint32_t step_us = 0;          ///< spacing of the slots, us (> 0)
  double t0_s = 0;                    ///< the recording's time of slot 0, s
  std::vector<std::int16_t> raw_lsb;  ///< one value per slot (0 where missing)
  std::vector<std::uint8_t> missing;  ///< 1 where the slot holds no sample; raw_lsb's size
  std::uint64_t lost_slots = 0;       ///< slots whose row was there with a NaN rate
  std::uint64_t gap_slots = 0;        ///< slots no row fell on (gaps in the timestamps)
};

/// The most slots one series holds (3 bytes each: 805 MB, 74 h at 1 kHz).
inline constexpr std::uint64_t kMaxRateSeriesSlots = std::uint64_t{1} << 28;

/// Builds a RateSeries from rows (t_s, rate_dps) in recording order. A row
/// belongs to the slot round((t - t_first) / step); the slots between two
/// rows are gap slots; a NaN rate is a lost slot.
class RateSeriesBuilder {
 public:
  /// A series named `source`, slots `step_us` (> 0) apart, rates turned
  /// into LSB as round(rate_dps * lsb_per_dps) (lsb_per_dps > 0: 131 at
  /// FS_SEL 0).
  RateSeriesBuilder(std::string source, std::uint32_t step_us, double lsb_per_dps);

  /// Adds the next row. Fails with invalid_argument naming the source, the
  /// row and what to do when t_s is not finite, lies more than a quarter
  /// step off the slot grid (irregular timestamps: resample the recording),
  /// is not after the previous row's slot, falls at or beyond
  /// kMaxRateSeriesSlots (a clock jump), or when the rate is infinite or
  /// beyond the int16 range at this sensitivity.
  Result<void> add(double t_s, double rate_dps);

  /// Rows added so far.
  [[nodiscard]] std::uint64_t rows() const noexcept { return rows_; }
  /// The series (the builder is left empty).
  RateSeries finish();

 private:
  RateSeries series_;
  double lsb_per_dps_;
  double step_s_;
  std::uint64_t rows_ = 0;
};

/// How windows follow each other.
enum class ReplayOverlap {
  none,  ///< each window starts where the previous one ended: independent runs
  half,  ///< half a window apart (twice the runs, neighbours share half their samples)
};

/// How a reading's yaw is converted, as the frame the live run used.
enum class ReplayYaw {
  micro_degrees,  ///< the extended frame: yaw_udeg, rounded to nearest (gyro-capture with this firmware)
  binary16,       ///< the paper frame: binary32 then binary16 (ties to even)
};

/// The protocol to replay; the defaults are the paper's.
struct ReplayProtocol {
  std::vector<int> samples{10, 50, 100, 500, 1000};  ///< the N, each 1..65535
  int readings = 4000;                               ///< readings per run (>= 2)
  std::uint32_t reading_interval_us = 15000;         ///< their spacing, us (> 0)
  std::uint32_t calibration_interval_us = 5000;      ///< spacing of the N samples, us: a multiple of the step
  ReplayOverlap overlap = ReplayOverlap::none;
  ReplayYaw yaw = ReplayYaw::micro_degrees;
  std::uint8_t fs_sel = 0;  ///< GYRO_CONFIG.FS_SEL of the recording (0..3: the integrator's divisor)
  int rounds = 5;           ///< R of the maximum over R rounds (>= 1)
  double target_deg = 0;    ///< the yaw a still sensor should read
};

/// One group of `rounds` consecutive runs and its largest slope.
struct ReplayRoundGroup {
  int first_round = 0;       ///< round of its first run (1-based)
  double max_slope_dps = 0;  ///< the largest slope of its runs, deg/s
};

/// Everything the replay found for one N.
struct ReplayCondition {
  int samples = 0;                    ///< N
  std::uint64_t window_slots = 0;     ///< slots one run takes
  double window_s = 0;                ///< window_slots * step, s (the first series')
  std::uint64_t windows = 0;          ///< windows that fit in the series
  std::uint64_t skipped_windows = 0;  ///< of those, holding a missing slot
  std::vector<RunFit> runs;           ///< one per window replayed, rounds 1..n
  /// For each run: the series (index into the input) and the recording's
  /// time of its window's first slot, s.
  std::vector<std::size_t> run_series;
  std::vector<double> run_start_s;
  std::vector<ReplayRoundGroup> groups;  ///< groups of `rounds` runs (a last incomplete one dropped)
  /// Mean and standard error of the groups' maxima (se absent with < 2 groups).
  std::optional<double> max_over_rounds_mean_dps, max_over_rounds_se_dps;
  /// Set when no window fits at this N: "N = 1000: ... shorter than one run".
  std::string too_short;
};

/// The replay of every N.
struct ReplayResult {
  std::uint32_t step_us = 0;                ///< the series' step
  std::uint32_t calibration_stride = 0;     ///< M: slots between calibration samples
  std::vector<ReplayCondition> conditions;  ///< in the order of protocol.samples
};

/// The calibration intervals a series of `step_us` allows: every multiple
/// of the step within the firmware's 1000..60000 us (wire::kMinIntervalUs..
/// kMaxIntervalUs), ascending; empty for step 0 or a step above 60000 us.
std::vector<std::uint32_t> possible_calibration_intervals_us(std::uint32_t step_us);

/// Replays `protocol` on every series, each window a run as the firmware and
/// gyro-capture do it live: calibration on every M-th slot (M =
/// calibration_interval_us / step_us), every slot from the N-th sample on one
/// step of gyro/yaw_integrator.h, readings k = 0..K-1 at k *
/// reading_interval_us after the calibration's end, |yaw - target_deg|
/// fitted against t_s = k * reading_interval (gyro/fit.h). Windows tile each
/// series from its first slot (`protocol.overlap`) and never span two series;
/// a window holding a missing slot is skipped and counted, never bridged.
/// The runs of one N, in series then time order, are rounds 1, 2, ...;
/// groups of `rounds` consecutive runs give the maximum over the rounds
/// (docs/replay-protocol.md). Fails with
/// invalid_argument: no series, series of different steps, a protocol out
/// of its domain (N outside 1..65535 or repeated, readings < 2, rounds < 1,
/// fs_sel > 3, a zero interval), or a calibration interval that is not a
/// multiple of the step (the message lists the possible ones). A record too
/// short for one run at some N is no error: that condition has no runs and
/// says so in too_short.
Result<ReplayResult> replay_protocol(std::span<const RateSeries> series, const ReplayProtocol& protocol);

}  // namespace gyro
