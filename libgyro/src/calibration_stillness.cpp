// Calibration stillness per run against its condition (gyro/calibration_stillness.h).
#include "gyro/calibration_stillness.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace gyro {

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

const StillnessVerdict* StillnessReview::find(int samples, int round) const {
  for (const StillnessVerdict& v : runs) {
    if (v.samples == samples && v.round == round) return &v;
  }
  return nullptr;
}

std::vector<const StillnessVerdict*> StillnessReview::flagged() const {
  std::vector<const StillnessVerdict*> out;
  for (const StillnessVerdict& v : runs) {
    if (v.flagged) out.push_back(&v);
  }
  return out;
}

StillnessReview review_stillness(const std::vector<RunStillness>& runs) {
  StillnessReview review;
  for (const RunStillness& r : runs) {
    StillnessVerdict v;
    v.samples = r.samples;
    v.round = r.round;
    if (r.stillness_sd_dps && std::isfinite(*r.stillness_sd_dps) && *r.stillness_sd_dps >= 0.0) {
      v.sd_dps = r.stillness_sd_dps;
      review.any_stillness = true;
    }
    // The median of the others, not of all: with two runs the moving one
    // would otherwise pull the reference half-way up to itself.
    std::vector<double> others;
    for (const RunStillness& o : runs) {
      if (&o == &r || o.samples != r.samples) continue;
      if (o.stillness_sd_dps && std::isfinite(*o.stillness_sd_dps) && *o.stillness_sd_dps >= 0.0) {
        others.push_back(*o.stillness_sd_dps);
      }
    }
    if (!others.empty()) v.others_median_dps = median(std::move(others));
    if (!v.sd_dps) {
      v.unjudged = "no stillness in the log";
    } else if (!v.others_median_dps) {
      v.unjudged = "no other run of this N has a stillness";
    } else if (r.samples < kStillnessMinSamples) {
      v.unjudged = fmt::format("N < {}: the sd of so few samples scatters too much", kStillnessMinSamples);
    } else if (*v.others_median_dps > 0.0) {
      v.ratio = *v.sd_dps / *v.others_median_dps;
      v.flagged = *v.ratio >= kStillnessRatio;
    } else {
      v.unjudged = "the other runs' stillness is 0";
    }
    review.runs.push_back(std::move(v));
  }
  return review;
}

std::string stillness_sentence(const StillnessVerdict& v) {
  return fmt::format(
      "N = {} round {}: calibration stillness sd {:.4f} deg/s is {} the median of the other runs of this N "
      "({:.4f} deg/s): the sensor probably moved while it calibrated, so this run's slope may be the motion; "
      "it is kept in every average",
      v.samples, v.round, v.sd_dps.value_or(0.0), fmt::format("{:.1f} x", v.ratio.value_or(0.0)),
      v.others_median_dps.value_or(0.0));
}

std::string stillness_rule_text() {
  return fmt::format(
      "A run is flagged (moving calibration) when its calibration stillness sd is at least {:g} x the "
      "median of the other runs with the same N (N >= {}); flagged runs are kept in the averages.",
      kStillnessRatio, kStillnessMinSamples);
}

}  // namespace gyro
