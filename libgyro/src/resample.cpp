// Irregular timestamps onto a uniform grid (see gyro/resample.h): one pass
// over the input, O(n), with no allocation per sample (the output is
// reserved from the first and last timestamps and otherwise grows
// geometrically).
#include "gyro/resample.h"

#include <fmt/format.h>

#include <cmath>
#include <cstdint>
#include <limits>

namespace gyro {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
/// Bin indices stay exact integers in a double (and in t0 + k S) below 2^52.
constexpr double kMaxBins = 4503599627370496.0;

Result<void> check_input(std::size_t times, std::size_t values, double bin_s, const char* what) {
  if (times != values) {
    return make_error(Errc::invalid_argument,
                      fmt::format("resample: {} timestamps but {} {} values", times, values, what));
  }
  if (!(std::isfinite(bin_s) && bin_s > 0.0)) {
    return make_error(Errc::invalid_argument,
                      fmt::format("resample: the bin length must be finite and > 0 s, got {}", bin_s));
  }
  return {};
}

/// The output under construction: bins, runs of empty bins merged into one
/// NaN entry, grid restarts; and the statistics.
class Builder {
 public:
  Builder(std::span<const double> t_s, double bin_s) {
    out_.stats.bin_s = bin_s;
    // Reserve from the span of the finite timestamps, at most one entry per
    // sample (pooled files whose clocks restart just grow geometrically).
    std::size_t first = 0, last = t_s.size();
    while (first < t_s.size() && !std::isfinite(t_s[first])) ++first;
    while (last > first && !std::isfinite(t_s[last - 1])) --last;
    if (first < last && t_s[last - 1] > t_s[first]) {
      const double span_bins = (t_s[last - 1] - t_s[first]) / bin_s + 2.0;
      const double cap = static_cast<double>(t_s.size()) + 2.0;
      reserve(static_cast<std::size_t>(span_bins < cap ? span_bins : cap));
    }
  }

  /// A bin at grid time `t`: its value (NaN: an empty bin) and the samples
  /// counted in it so far.
  void bin(double t, double value, std::size_t count) {
    if (!std::isfinite(value)) {
      empty(t, 1);
      return;
    }
    push(value, count, t);
    ++out_.stats.bins;
    if (count > 0) {
      ++nonempty_;
      inverse_counts_ += 1.0 / static_cast<double>(count);
    }
    run_open_ = false;
  }

  /// `n` >= 1 consecutive empty bins from grid time `t`: one NaN entry (or
  /// appended to the run just before).
  void empty(double t, std::size_t n) {
    if (!run_open_) {
      push(kNaN, 0, t);
      ++out_.stats.gaps;
      run_open_ = true;
    }
    out_.stats.bins += n;
    out_.stats.empty_bins += n;
  }

  /// `n` samples more in the last entry's bin (angle input: counted after
  /// the grid time was emitted).
  void add_count(std::size_t n) {
    if (out_.count.back() == 0) ++nonempty_;
    out_.count.back() += n;
  }

  /// A new grid starts: a NaN entry between it and the one before.
  void start_grid() {
    if (out_.stats.grids > 0) {
      push(kNaN, 0, kNaN);
    }
    ++out_.stats.grids;
    run_open_ = false;
  }

  void counted() { ++out_.stats.binned; }
  void dropped() { ++out_.stats.dropped; }

  /// The statistics' means; `rate`: the white-noise factor too (the angle
  /// entries' counts are added after the bins, so it would not hold).
  ResampledSeries finish(bool rate) && {
    if (nonempty_ > 0) {
      const double n = static_cast<double>(nonempty_);
      out_.stats.mean_samples_per_bin = static_cast<double>(out_.stats.binned) / n;
      if (rate)
        out_.stats.white_noise_factor = std::sqrt(inverse_counts_ / n * out_.stats.mean_samples_per_bin);
    }
    return std::move(out_);
  }

 private:
  void reserve(std::size_t n) {
    out_.value.reserve(n);
    out_.count.reserve(n);
    out_.t_s.reserve(n);
  }
  void push(double value, std::size_t count, double t) {
    out_.value.push_back(value);
    out_.count.push_back(count);
    out_.t_s.push_back(t);
  }

  ResampledSeries out_;
  std::size_t nonempty_ = 0;   // entries holding at least one sample
  double inverse_counts_ = 0;  // sum of 1/k over the bins binned with k >= 1 (rate input)
  bool run_open_ = false;      // the last entry is a run of empty bins
};

/// How near an edge (in bins) a time counts as on it: decimal timestamps and
/// S rarely divide exactly (0.3 / 0.1 is 2.9999999999999996), and a sample
/// written on an edge belongs to the bin the edge starts. A billionth of a
/// bin, or the rounding of t, t0 and (t - t0) / S when that is more (large
/// timestamps), is far below any real timing.
constexpr double kEdgeTolerance = 1e-9;
constexpr double kEps = std::numeric_limits<double>::epsilon();

/// Where a time falls on a grid.
struct GridPos {
  std::int64_t k = 0;    ///< its bin: t0 + k S <= t < t0 + (k+1) S, up to the tolerance
  bool on_edge = false;  ///< t is t0 + k S, up to the tolerance
};

/// The grid of one piece: t0 and S.
struct Grid {
  double t0 = 0, s = 1;
  [[nodiscard]] double at(std::int64_t k) const { return t0 + static_cast<double>(k) * s; }
  /// The bin of t >= t0; fails when it would pass kMaxBins.
  [[nodiscard]] Result<GridPos> locate(double t) const {
    const double q = (t - t0) / s;
    if (!(q < kMaxBins)) {
      return make_error(
          Errc::invalid_argument,
          fmt::format("resample: t = {} s is more than 2^52 bins of {} s after the grid's start "
                      "{} s: give a longer bin length",
                      t, s, t0));
    }
    const double tol = kEdgeTolerance + 4.0 * kEps * ((std::fabs(t) + std::fabs(t0)) / s + std::fabs(q));
    const double k = std::floor(q + tol);
    return GridPos{static_cast<std::int64_t>(k < 0.0 ? 0.0 : k), q - k <= tol};
  }
};

}  // namespace

Result<ResampledSeries> resample_rate(std::span<const double> t_s, std::span<const double> rate_dps,
                                      double bin_s) {
  if (auto ok = check_input(t_s.size(), rate_dps.size(), bin_s, "rate"); !ok) return std::move(ok).error();
  Builder b(t_s, bin_s);
  Grid g{0.0, bin_s};
  bool in_grid = false;
  double prev = 0, sum = 0;
  std::int64_t cur = 0;
  std::size_t count = 0;
  auto close_bin = [&] { b.bin(g.at(cur), count > 0 ? sum / static_cast<double>(count) : kNaN, count); };
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const double t = t_s[i];
    if (!std::isfinite(t)) {
      b.dropped();
      if (in_grid) close_bin();
      in_grid = false;
      continue;
    }
    if (in_grid && t < prev) {  // the clock went back: a new grid from here
      close_bin();
      in_grid = false;
    }
    if (!in_grid) {
      b.start_grid();
      g.t0 = t;
      cur = 0;
      sum = 0;
      count = 0;
      in_grid = true;
    }
    prev = t;
    const double v = rate_dps[i];
    if (!std::isfinite(v)) {  // a lost slot: not counted
      b.dropped();
      continue;
    }
    auto pos = g.locate(t);
    if (!pos) return std::move(pos).error();
    const std::int64_t k = pos->k;
    if (k != cur) {
      close_bin();
      if (k > cur + 1) b.empty(g.at(cur + 1), static_cast<std::size_t>(k - cur - 1));
      cur = k;
      sum = 0;
      count = 0;
    }
    sum += v;
    ++count;
    b.counted();
  }
  if (in_grid) close_bin();
  return std::move(b).finish(true);
}

Result<ResampledSeries> resample_angle(std::span<const double> t_s, std::span<const double> angle_deg,
                                       double bin_s) {
  if (auto ok = check_input(t_s.size(), angle_deg.size(), bin_s, "angle"); !ok) return std::move(ok).error();
  Builder b(t_s, bin_s);
  Grid g{0.0, bin_s};
  bool in_grid = false, have_left = false;
  double prev = 0, left_t = 0, left_x = 0;
  std::int64_t next = 0;  // the next grid time to emit
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const double t = t_s[i];
    if (!std::isfinite(t)) {
      b.dropped();
      in_grid = false;
      continue;
    }
    if (in_grid && t <= prev) in_grid = false;  // not increasing: a new grid from here
    if (!in_grid) {
      b.start_grid();
      g.t0 = t;
      next = 0;
      have_left = false;
      in_grid = true;
    }
    prev = t;
    const double x = angle_deg[i];
    if (!std::isfinite(x)) {  // no line across a NaN angle
      b.dropped();
      have_left = false;
      continue;
    }
    auto pos = g.locate(t);
    if (!pos) return std::move(pos).error();
    const std::int64_t k = pos->k;
    if (k >= next) {
      // Grid times next..k lie in (left_t, t]: on the line from the left
      // sample when the step is at most S (then at most two of them), else
      // a gap; grid time k on t takes the sample.
      const bool line = have_left && t - left_t <= bin_s * (1.0 + kEdgeTolerance);
      auto on_line = [&](double gt) { return left_x + (x - left_x) * ((gt - left_t) / (t - left_t)); };
      if (line) {
        for (std::int64_t j = next; j < k; ++j) b.bin(g.at(j), on_line(g.at(j)), 0);
      } else if (k > next) {
        b.empty(g.at(next), static_cast<std::size_t>(k - next));
      }
      if (pos->on_edge) {
        b.bin(g.at(k), x, 0);
      } else if (line) {
        b.bin(g.at(k), on_line(g.at(k)), 0);
      } else {
        b.empty(g.at(k), 1);
      }
      next = k + 1;
    }
    b.add_count(1);  // the last entry is grid time k's (t is in its bin)
    b.counted();
    left_t = t;
    left_x = x;
    have_left = true;
  }
  return std::move(b).finish(false);
}

}  // namespace gyro
