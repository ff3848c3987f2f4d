// live_view.h: what the terminal UI shows, gathered from the session as it
// runs (sans-IO: fed readings and times, tested without a terminal).
//
// For the current run: its readings' yaw against t_s (for the plot), the
// running drift slope (OLS of |yaw| on t_s, gyro/fit.h, deg/s), replies
// per second over the last second of wall time. For finished runs: N,
// round, readings, slope and R^2. The last few notes of the session.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gyro/fit.h"
#include "schedule.h"
#include "session.h"

namespace gyro::capture {

/// One finished (or cut) run, for the table.
struct RunSummary {
  int samples = 0;
  int round = 0;
  std::uint64_t readings = 0;
  std::optional<double> slope_dps;  ///< drift slope, deg/s (nullopt: fewer than 2 points)
  std::optional<double> r2;
  bool completed = false;
};

/// The UI's model.
class LiveView {
 public:
  /// A run starts.
  void run_started(int samples, int round);
  /// A reading arrived at wall time `now`.
  void reading(const Reading& r, Time now);
  /// The run ended.
  void run_ended(bool completed);
  /// A message line (the last kNotes are kept).
  void note(std::string_view text);

  /// (t_s, yaw_deg) of the current run's readings (at most kMaxPoints, the
  /// oldest dropped: the plot shows the latest).
  [[nodiscard]] const std::deque<std::pair<double, double>>& points() const noexcept { return points_; }
  /// Drift slope of the current run so far, deg/s.
  [[nodiscard]] std::optional<double> slope_dps() const;
  /// Readings in the last second of wall time before `now`.
  [[nodiscard]] std::size_t replies_per_s(Time now) const;
  [[nodiscard]] const std::vector<RunSummary>& finished() const noexcept { return finished_; }
  [[nodiscard]] const std::deque<std::string>& notes() const noexcept { return notes_; }

  static constexpr std::size_t kMaxPoints = 8000;
  static constexpr std::size_t kNotes = 6;

 private:
  int samples_ = 0;
  int round_ = 0;
  bool open_ = false;
  std::deque<std::pair<double, double>> points_;
  std::deque<Time> recent_;
  StreamingLineFit fit_;
  std::uint64_t count_ = 0;
  std::vector<RunSummary> finished_;
  std::deque<std::string> notes_;
};

/// Everything one frame of the UI shows: made from the session and the
/// view (make_snapshot), drawn by the Tui, and sent as one JSON line to the
/// daemon's socket clients (`gyro-capture attach`).
struct UiSnapshot {
  std::string title;
  std::string phase;  ///< phase_name()
  bool paused = false;
  bool prompting = false;
  int run_index = -1, runs_total = 0, runs_done = 0, samples = 0, round = 0;
  std::uint64_t run_readings = 0;
  int readings = 0;  ///< readings per run
  double last_t_s = 0, last_yaw_deg = 0;
  std::optional<double> slope_dps;
  std::uint64_t replies_per_s = 0;
  std::uint64_t timeouts = 0, resyncs = 0, crc_failures = 0, invalid = 0, stale_bytes = 0, disconnects = 0;
  std::uint64_t stale_replies = 0;  ///< late replies to an earlier request, dropped (SessionStats)
  std::uint64_t calibrations_rejected = 0;  ///< calibrations too unsteady to use (SessionStats)
  double run_left_s = 0, campaign_left_s = 0, campaign_fraction = 0;
  std::vector<std::pair<double, double>> points;  ///< (t_s, yaw_deg), at most kSnapshotPoints
  std::vector<RunSummary> finished;
  std::vector<std::string> notes;
};

/// Points a snapshot keeps (the run's readings, evenly thinned).
inline constexpr std::size_t kSnapshotPoints = 240;

/// The snapshot of `session` + `view` at `now`; `config` gives the run
/// list for the time left.
UiSnapshot make_snapshot(const Session& session, const SessionConfig& config, const LiveView& view, Time now,
                         std::string title);

/// One JSON object, no line end (numbers with full precision, strings
/// escaped).
std::string to_json(const UiSnapshot& s);

/// Parses what to_json() wrote; io_error "the daemon refused: ..." for the
/// daemon's {"error": "..."} line (a client turned away), invalid_argument
/// naming what is wrong for anything else.
Result<UiSnapshot> snapshot_from_json(std::string_view text);

}  // namespace gyro::capture
