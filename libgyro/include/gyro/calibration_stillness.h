// gyro/calibration_stillness.h: which runs calibrated while the sensor
// moved? gyro-capture logs each run's calibration stillness
// (`# stillness_sd_dps:`, the sd of the N bias samples). A run whose
// stillness is far above the other runs of its condition (same N) most
// likely had its bias estimated while the sensor moved, and its drift slope
// is then the motion, not the noise. gyro-report flags such a run in every
// output (and the Python module's campaign report in its keys); it never
// drops it.
//
//   std::vector<gyro::RunStillness> s = ...;    // samples, round, source, sd per log
//   gyro::StillnessReview review = gyro::review_stillness(s);
//   if (const gyro::StillnessVerdict* v = review.find(100, 3); v && v->flagged) ...
//
// The rule (docs/report.md, "Moving calibrations"): a run of N >=
// kStillnessMinSamples is flagged when its sd is at least kStillnessRatio
// times the median sd of the other runs of its N that have one.
#pragma once

#include <optional>
#include <string>
#include <vector>

namespace gyro {

/// What one log says about its calibration.
struct RunStillness {
  int samples = 0;                         ///< N
  int round = 0;                           ///< round
  std::string source;                      ///< the log file
  std::optional<double> stillness_sd_dps;  ///< `# stillness_sd_dps:` (absent, or not a number >= 0: none)
};

/// A run's stillness is flagged at this multiple of its condition's others'.
inline constexpr double kStillnessRatio = 3.0;
/// Below this N the sd of so few samples scatters too much to judge by.
inline constexpr int kStillnessMinSamples = 10;

/// The verdict on one run.
struct StillnessVerdict {
  int samples = 0;
  int round = 0;
  std::optional<double> sd_dps;             ///< the run's stillness, if its log has one
  std::optional<double> others_median_dps;  ///< median of the other runs of its N (none: no other)
  std::optional<double> ratio;              ///< sd / others_median (none when either is missing or 0)
  bool flagged = false;                     ///< ratio >= kStillnessRatio and N >= kStillnessMinSamples
  /// Why it is not judged, when it is not ("no stillness in the log", ...);
  /// empty when it is.
  std::string unjudged;
};

/// Every run's verdict. `any_stillness` is false when no log has a
/// stillness (older logs, the paper's firmware): the outputs then show no
/// stillness at all and are what they were.
struct StillnessReview {
  std::vector<StillnessVerdict> runs;
  bool any_stillness = false;

  /// The verdict of (samples, round); nullptr when the run is unknown.
  [[nodiscard]] const StillnessVerdict* find(int samples, int round) const;
  /// The flagged runs, in the order given.
  [[nodiscard]] std::vector<const StillnessVerdict*> flagged() const;
};

/// Judges every run against the other runs with the same N (see the file
/// comment). Runs without a stillness are kept, unjudged.
StillnessReview review_stillness(const std::vector<RunStillness>& runs);

/// One sentence about a flagged run for notes ("N = 100 round 3: ...").
std::string stillness_sentence(const StillnessVerdict& v);

/// How the flag is decided, in one sentence (for the outputs' notes).
std::string stillness_rule_text();

}  // namespace gyro
