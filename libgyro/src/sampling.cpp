// Time-step statistics of a series of timestamps (see gyro/sampling.h).
#include "gyro/sampling.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace gyro {
namespace {

/// Nearest rank: the value at index floor(q * (n - 1)) of the sorted values.
double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return kNoStep;
  const auto k = static_cast<std::size_t>(std::floor(q * static_cast<double>(v.size() - 1)));
  auto it = v.begin() + static_cast<std::ptrdiff_t>(k);
  std::nth_element(v.begin(), it, v.end());
  return *it;
}

}  // namespace

SamplingStats measure_sampling(std::span<const double> t_s, double gap_factor) {
  SamplingStats s;
  s.gap_factor = gap_factor;
  // First pass: the increasing steps, for the median and the percentiles.
  std::vector<double> increasing;
  bool have_prev = false;
  double prev = 0;
  for (const double t : t_s) {
    if (!std::isfinite(t)) {
      ++s.non_finite;
      have_prev = false;
      continue;
    }
    ++s.timestamps;
    if (have_prev) {
      ++s.steps;
      if (t > prev) {
        increasing.push_back(t - prev);
      } else {
        ++s.non_increasing;
      }
    }
    prev = t;
    have_prev = true;
  }
  if (!increasing.empty()) {
    // The median is the upper one (index n/2, as gyro/allan.h's tau0), not
    // floor(0.5 (n - 1)): take it by its own rank.
    auto mid = increasing.begin() + static_cast<std::ptrdiff_t>(increasing.size() / 2);
    std::nth_element(increasing.begin(), mid, increasing.end());
    s.median_step_s = *mid;
    s.p01_step_s = percentile(increasing, 0.01);
    s.p99_step_s = percentile(increasing, 0.99);
    if (gap_factor > 1.0) {
      s.window_low_s = s.median_step_s / gap_factor;
      s.window_high_s = s.median_step_s * gap_factor;
    }
  }

  // Second pass: the window's verdict on every step, and the segments.
  std::vector<double> accepted;
  have_prev = false;
  double first = 0;
  std::size_t run = 0;
  auto close_run = [&] {
    if (run == 0) return;
    ++s.segments;
    if (run > s.longest_segment_samples) {
      s.longest_segment_samples = run;
      s.longest_segment_s = prev - first;
    }
    run = 0;
  };
  for (const double t : t_s) {
    if (!std::isfinite(t)) {
      close_run();
      have_prev = false;
      continue;
    }
    if (have_prev) {
      const double dt = t - prev;
      // NaN bounds (no median, or G <= 1) leave every step outside.
      if (dt >= s.window_low_s && dt <= s.window_high_s) {
        accepted.push_back(dt);
      } else {
        ++s.outside_window;
        close_run();
      }
    }
    if (run == 0) first = t;
    ++run;
    prev = t;
    have_prev = true;
  }
  close_run();
  if (s.steps > 0) s.outside_share = static_cast<double>(s.outside_window) / static_cast<double>(s.steps);
  s.accepted_p01_step_s = percentile(accepted, 0.01);
  s.accepted_p99_step_s = percentile(accepted, 0.99);
  return s;
}

bool steps_keep_tau(const SamplingStats& s) noexcept {
  const double lo = s.median_step_s / kTauStepBound, hi = s.median_step_s * kTauStepBound;
  return s.accepted_p01_step_s >= lo && s.accepted_p99_step_s <= hi;
}

}  // namespace gyro
