// Time-step statistics of a series of timestamps (see gyro/sampling.h).
#include "gyro/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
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

/// The increasing steps as exact counts of their distinct values. A
/// recording's steps take few distinct doubles (a regular clock written with
/// fixed decimals: tens), so counting them replaces a copy of every step (the
/// series' size, twice) and its selections. Holds at most kMaxDistinct
/// values; add() returns false beyond that (the caller then keeps every step).
class StepCounts {
 public:
  static constexpr std::size_t kMaxDistinct = 4096;

  bool add(double v) {
    std::uint64_t bits = 0;
    std::memcpy(&bits, &v, sizeof bits);
    // No test for a repeat of the last step: a clock's steps alternate among
    // a few values, so that branch would mostly be mispredicted; the first
    // probe nearly always hits.
    std::size_t i = (bits * 0x9E3779B97F4A7C15ull) >> (64 - kSlotBits);
    for (;;) {
      const std::uint32_t slot = slots_[i];
      if (slot == 0) {
        if (counts_.size() == kMaxDistinct) return false;
        counts_.emplace_back(v, 1);
        keys_.push_back(bits);
        slots_[i] = static_cast<std::uint32_t>(counts_.size());
        return true;
      }
      if (keys_[slot - 1] == bits) {
        ++counts_[slot - 1].second;
        return true;
      }
      i = (i + 1) & (kSlots - 1);
    }
  }

  /// The (value, count) pairs in increasing value; the counts sum to n.
  std::vector<std::pair<double, std::size_t>> sorted() const {
    auto v = counts_;
    std::sort(v.begin(), v.end());
    return v;
  }

 private:
  static constexpr unsigned kSlotBits = 13;  // twice kMaxDistinct: short probes
  static constexpr std::size_t kSlots = std::size_t{1} << kSlotBits;
  std::vector<std::uint32_t> slots_ =
      std::vector<std::uint32_t>(kSlots, 0);  // index + 1 into counts_, 0: empty
  std::vector<std::pair<double, std::size_t>> counts_;
  std::vector<std::uint64_t> keys_;  // the bits of counts_[k].first
};

/// The value of rank `k` (0-based) among counted values (sorted by value).
double value_at(const std::vector<std::pair<double, std::size_t>>& counts, std::size_t k) {
  std::size_t below = 0;
  for (const auto& [v, c] : counts) {
    below += c;
    if (k < below) return v;
  }
  return kNoStep;  // k beyond the counts
}

/// Nearest rank over counted values (sorted, `n` = the sum of their counts):
/// the value percentile() gives over the values themselves.
double percentile(const std::vector<std::pair<double, std::size_t>>& counts, std::size_t n, double q) {
  if (n == 0) return kNoStep;
  return value_at(counts, static_cast<std::size_t>(std::floor(q * static_cast<double>(n - 1))));
}

}  // namespace

SamplingStats measure_sampling(std::span<const double> t_s, double gap_factor) {
  SamplingStats s;
  s.gap_factor = gap_factor;
  // First pass: the increasing steps, for the median and the percentiles:
  // counted while they take few distinct values, else every one kept.
  auto first_pass = [&](auto&& take) {
    s.timestamps = s.non_finite = s.steps = s.non_increasing = 0;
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
          if (!take(t - prev)) return false;
        } else {
          ++s.non_increasing;
        }
      }
      prev = t;
      have_prev = true;
    }
    return true;
  };
  StepCounts counter;
  const bool counted = first_pass([&](double dt) { return counter.add(dt); });
  std::vector<double> increasing;
  std::vector<std::pair<double, std::size_t>> counts;
  std::size_t n_increasing = 0;
  if (counted) {
    counts = counter.sorted();
    for (const auto& vc : counts) n_increasing += vc.second;
  } else {
    first_pass([&](double dt) {
      increasing.push_back(dt);
      return true;
    });
    n_increasing = increasing.size();
  }
  if (n_increasing > 0) {
    // The median is the upper one (index n/2, as gyro/allan.h's tau0), not
    // floor(0.5 (n - 1)): take it by its own rank.
    if (counted) {
      s.median_step_s = value_at(counts, n_increasing / 2);
      s.p01_step_s = percentile(counts, n_increasing, 0.01);
      s.p99_step_s = percentile(counts, n_increasing, 0.99);
    } else {
      auto mid = increasing.begin() + static_cast<std::ptrdiff_t>(increasing.size() / 2);
      std::nth_element(increasing.begin(), mid, increasing.end());
      s.median_step_s = *mid;
      s.p01_step_s = percentile(increasing, 0.01);
      s.p99_step_s = percentile(increasing, 0.99);
    }
    if (gap_factor > 1.0) {
      s.window_low_s = s.median_step_s / gap_factor;
      s.window_high_s = s.median_step_s * gap_factor;
    }
  }

  // Second pass: the window's verdict on every step, and the segments. The
  // accepted steps are increasing ones (the window is > 0), so counted steps
  // give their percentiles without keeping them.
  std::vector<double> accepted;
  bool have_prev = false;
  double prev = 0;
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
        if (!counted) accepted.push_back(dt);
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
  if (counted) {
    std::vector<std::pair<double, std::size_t>> inside;
    std::size_t n_inside = 0;
    for (const auto& [dt, c] : counts) {
      if (dt >= s.window_low_s && dt <= s.window_high_s) {
        inside.emplace_back(dt, c);
        n_inside += c;
      }
    }
    s.accepted_p01_step_s = percentile(inside, n_inside, 0.01);
    s.accepted_p99_step_s = percentile(inside, n_inside, 0.99);
  } else {
    s.accepted_p01_step_s = percentile(accepted, 0.01);
    s.accepted_p99_step_s = percentile(accepted, 0.99);
  }
  return s;
}

bool steps_keep_tau(const SamplingStats& s) noexcept {
  const double lo = s.median_step_s / kTauStepBound, hi = s.median_step_s * kTauStepBound;
  return s.accepted_p01_step_s >= lo && s.accepted_p99_step_s <= hi;
}

}  // namespace gyro
