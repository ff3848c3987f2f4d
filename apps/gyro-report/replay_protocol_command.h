// gyro-report replay-protocol: the paper's campaign run on one still
// recording of the raw rate, many times over (gyro/protocol_replay.h).
//
// Each recording (the firmware's rate stream, a CSV with t_s and rate_dps,
// or another logger's recording, on a regular grid or resampled onto one)
// becomes a RateSeries (load_rate_series); the
// protocol is replayed on every window; the runs go into the campaign's
// tables (format_text / format_json, as the main report prints them: each
// run's source names the file and the window) with the replay's own part
// beside them: windows, skipped windows, the maximum over groups of R runs,
// N too long for the record.
//
//   ReplayRequest req;  req.paths = {"still.csv"};
//   auto text = run_replay_protocol(req, notes);  // the tables, or an error
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "gyro/protocol_replay.h"
#include "gyro/recording_reader.h"
#include "gyro/result.h"
#include "gyro_apps/subcommand.h"
#include "rate_noise_fit.h"

namespace gyro::report {

/// Adds `replay-protocol` to `parent` with its options and --help; run()
/// returns exit_code::ok, failed (bad input, the message on stderr) or usage.
apps::Subcommand add_replay_protocol_command(CLI::App& parent);

/// How the recordings are read.
struct RateInput {
  /// Another logger's recording (gyro/recording_reader.h): its time column
  /// and unit, exactly one rate column and its unit. nullopt: the
  /// firmware's rate stream or a CSV with t_s and rate_dps (gyro/rate_log.h).
  std::optional<RecordingLayout> layout;
  /// --resample: the rates averaged into bins of this many us (> 0) on a
  /// grid from the file's first timestamp (gyro/resample.h), the bins the
  /// slots; an empty bin is a gap slot. nullopt: the rows are the slots.
  std::optional<std::uint32_t> resample_us;
};

/// Reads the rate recording at `path` into a series. Without resampling the
/// step is its `# interval_us` when given, else the median step of its
/// timestamps (rounded to 1 us). The sensitivity is its
/// `# sensitivity_lsb_per_dps` (our formats) or the SCALE of `--rate-unit
/// lsb:SCALE` (another logger's), else 131 (FS_SEL 0). Fails with the
/// reader's errors (file:line), or invalid_argument naming the file: no
/// rows, irregular timestamps (resample first), a sensitivity that is none
/// of FS_SEL 0..3's (131, 65.5, 32.8, 16.4), timestamps that restart a
/// resampling grid. `fs_sel` receives the FS_SEL of the sensitivity; `rows`,
/// when not null, the rows as read (for the noise fit).
Result<RateSeries> load_rate_series(const std::filesystem::path& path, const RateInput& input,
                                    std::uint8_t& fs_sel, RateRecording* rows = nullptr);

/// What the command was asked.
struct ReplayRequest {
  std::vector<std::string> paths;  ///< recordings, in order
  RateInput input;                 ///< how they are read
  ReplayProtocol protocol;         ///< samples, readings, intervals, overlap, frame, rounds
  std::string json_path;           ///< --json FILE|- (empty: none)
  std::string markdown_path;       ///< --markdown FILE|- (empty: none)
  int decimals = 4;                ///< decimals of the text tables
  /// --predict: the prediction of `gyro-report predict` for the same
  /// protocol beside the replayed slopes (text, JSON "prediction", figures).
  bool predict = false;
  /// Its noise terms from `gyro-report allan --json` (empty: not used).
  std::string allan_json;
  /// The virtual rig's sensor model. Without it and allan_json: the terms
  /// allan fits to the recordings themselves (rate_noise_fit.h), read as
  /// `input` says (resampled alike).
  bool rig_model = false;
  std::uint64_t seed = 1;  ///< its Monte Carlo seed
  /// --plots DIR: Fig. 8 (replayed mean +- SE against N) and Fig. 9 (the
  /// mean maximum over groups of R runs), with the prediction's bands;
  /// implies predict. Empty: no figures.
  std::string plots_dir;
  std::string plot_formats = "png,svg,pdf";  ///< --plot-format LIST
};

/// Loads, replays and formats. Returns the text for stdout (the tables, or
/// the JSON / Markdown where its path is '-'); writes the files asked for.
/// `note` receives lines for stderr (the N too long for the record). Fails
/// as load_rate_series and replay_protocol, or when no N has a run.
Result<std::string> run_replay_protocol(const ReplayRequest& req,
                                        const std::function<void(const std::string&)>& note);

}  // namespace gyro::report
