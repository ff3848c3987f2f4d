// Time-step statistics of a series of timestamps (see gyro/sampling.h).
#include "gyro/sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "parallel_for.h"

// The tally's per-step call: GCC kept it out of line, and the call then
// spilled the loop's state on every step.
#if defined(__GNUC__)
#define GYRO_SAMPLING_INLINE [[gnu::always_inline]] inline
#else
#define GYRO_SAMPLING_INLINE inline
#endif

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

  /// Counts `v` `n` times; false when it is new and the table is full.
  GYRO_SAMPLING_INLINE bool add(double v, std::size_t n = 1) {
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
        counts_.emplace_back(v, n);
        keys_.push_back(bits);
        slots_[i] = static_cast<std::uint32_t>(counts_.size());
        return true;
      }
      if (keys_[slot - 1] == bits) {
        counts_[slot - 1].second += n;
        return true;
      }
      i = (i + 1) & (kSlots - 1);
    }
  }

  /// Adds every count of `other`; false when the values do not fit.
  bool merge(const StepCounts& other) {
    for (const auto& [v, n] : other.counts_) {
      if (!add(v, n)) return false;
    }
    return true;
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

/// The counts of SamplingStats that a walk over t_s[begin, end) makes (a
/// step belongs to the walk of its later timestamp, so that walks over
/// adjacent ranges add up); `complete` false when `take` refused an
/// increasing step (the walk stops there, its counts incomplete).
struct StepWalk {
  std::size_t timestamps = 0, non_finite = 0, steps = 0, non_increasing = 0;
  bool complete = true;
};

/// Walks t_s[begin, end), handing each increasing step to `take` (which
/// returns false to stop the walk).
template <typename Take>
StepWalk walk_steps(std::span<const double> t_s, std::size_t begin, std::size_t end, Take&& take) {
  StepWalk out;
  // Counters in locals: as members they were stored on every sample.
  std::size_t timestamps = 0, non_finite = 0, steps = 0, non_increasing = 0;
  bool have_prev = begin > 0 && std::isfinite(t_s[begin - 1]);
  double prev = begin > 0 ? t_s[begin - 1] : 0;
  for (std::size_t i = begin; i < end; ++i) {
    const double t = t_s[i];
    if (!std::isfinite(t)) {
      ++non_finite;
      have_prev = false;
      continue;
    }
    ++timestamps;
    if (have_prev) {
      ++steps;
      if (t > prev) {
        if (!take(t - prev)) {
          out.complete = false;
          return out;
        }
      } else {
        ++non_increasing;
      }
    }
    prev = t;
    have_prev = true;
  }
  out.timestamps = timestamps;
  out.non_finite = non_finite;
  out.steps = steps;
  out.non_increasing = non_increasing;
  return out;
}

/// The first pass over a chunk of t_s: its walk, its increasing steps
/// counted by value (the walk incomplete when they take too many values).
struct StepTally {
  StepWalk walk;
  StepCounts counts;

  /// Adds a later chunk's tally; false when the steps no longer fit.
  bool merge(const StepTally& later) {
    walk.timestamps += later.walk.timestamps;
    walk.non_finite += later.walk.non_finite;
    walk.steps += later.walk.steps;
    walk.non_increasing += later.walk.non_increasing;
    walk.complete = walk.complete && later.walk.complete && counts.merge(later.counts);
    return walk.complete;
  }
};

StepTally tally_steps(std::span<const double> t_s, std::size_t begin, std::size_t end) {
  StepTally out;
  out.walk = walk_steps(t_s, begin, end, [&](double dt) { return out.counts.add(dt); });
  return out;
}

/// Timestamps per chunk of the first pass, which the hardware threads share.
constexpr std::size_t kTallyChunk = std::size_t{1} << 20;

/// The first pass over all of t_s, in chunks on the hardware threads (the
/// counts do not depend on how it is cut).
StepTally tally_all_steps(std::span<const double> t_s) {
  const std::size_t chunks = std::max<std::size_t>(1, (t_s.size() + kTallyChunk - 1) / kTallyChunk);
  if (chunks == 1) return tally_steps(t_s, 0, t_s.size());
  std::vector<StepTally> tallies(chunks);
  detail::parallel_for(chunks, detail::thread_count(0, chunks), [&](std::size_t c) {
    tallies[c] = tally_steps(t_s, c * kTallyChunk, std::min(t_s.size(), (c + 1) * kTallyChunk));
  });
  for (std::size_t c = 1; c < chunks; ++c) {
    if (!tallies[0].merge(tallies[c])) break;
  }
  return std::move(tallies[0]);
}

}  // namespace

SamplingStats measure_sampling(std::span<const double> t_s, double gap_factor) {
  SamplingStats s;
  s.gap_factor = gap_factor;
  // First pass: the increasing steps, for the median and the percentiles:
  // counted while they take few distinct values (tally_all_steps), else
  // every one kept (a serial walk).
  StepTally tally = tally_all_steps(t_s);
  const bool counted = tally.walk.complete;
  std::vector<double> increasing;
  std::vector<std::pair<double, std::size_t>> counts;
  if (counted) {
    counts = tally.counts.sorted();
  } else {
    tally.walk = walk_steps(t_s, 0, t_s.size(), [&](double dt) {
      increasing.push_back(dt);
      return true;
    });
  }
  s.timestamps = tally.walk.timestamps;
  s.non_finite = tally.walk.non_finite;
  s.steps = tally.walk.steps;
  s.non_increasing = tally.walk.non_increasing;
  std::size_t n_increasing = increasing.size();
  for (const auto& vc : counts) n_increasing += vc.second;
  if (n_increasing > 0) {
    // The median is the upper one (index n/2, as gyro/allan.h's tau0), not
    // floor(0.5 (n - 1)): take it by its own rank.
    if (counted) {
      s.min_step_s = counts.front().first;
      s.max_step_s = counts.back().first;
      s.median_step_s = value_at(counts, n_increasing / 2);
      s.p01_step_s = percentile(counts, n_increasing, 0.01);
      s.p99_step_s = percentile(counts, n_increasing, 0.99);
    } else {
      const auto [lowest, highest] = std::minmax_element(increasing.begin(), increasing.end());
      s.min_step_s = *lowest;
      s.max_step_s = *highest;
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
  // In locals, not in `s`: see tally_steps.
  const double low = s.window_low_s, high = s.window_high_s;
  std::size_t outside = 0, segments = 0, longest = 0;
  double longest_s = 0;
  auto close_run = [&] {
    if (run == 0) return;
    ++segments;
    if (run > longest) {
      longest = run;
      longest_s = prev - first;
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
      if (dt >= low && dt <= high) {
        if (!counted) accepted.push_back(dt);
      } else {
        ++outside;
        close_run();
      }
    }
    if (run == 0) first = t;
    ++run;
    prev = t;
    have_prev = true;
  }
  close_run();
  s.outside_window = outside;
  s.segments = segments;
  s.longest_segment_samples = longest;
  s.longest_segment_s = longest_s;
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
