// gyro/fit.h: ordinary least squares of y on t (a straight line), in one
// batch (fit_line) or streamed one point at a time (StreamingLineFit). The
// paper fits, per run, the drift error (deg) against time (s). Rounding grows
// with log(n), so the fit stays accurate for a large t (1e9 s) and for many
// points (1e8); how: docs/design.md, "How the line fit computes it".
//
//   gyro::StreamingLineFit f;
//   for (auto [t_s, e_deg] : points) f.add(t_s, e_deg);
//   gyro::Result<gyro::LinearFit> r = f.result();
//   if (r) use(r->slope);  // deg/s when t is in s and y in deg
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>

#include "gyro/result.h"

namespace gyro {

/// A fitted line y = intercept + slope * t.
struct LinearFit {
  double intercept;      ///< y at t = 0 (units of y; deg for drift error)
  double slope;          ///< dy/dt (units of y per unit of t; deg/s for drift error)
  double r2;             ///< coefficient of determination 1 - SS_res/SS_tot, in [0, 1]; 1 when SS_tot = 0
  std::uint64_t points;  ///< number of (t, y) points fitted
};

/// Points per block of fit_line (32 KB of t and y): each block is read from
/// memory once and centred on its own mean in cache. Public so that tests can aim
/// at its boundaries.
inline constexpr std::size_t kFitLineBlock = 2048;

/// Fits y on t by ordinary least squares, minimising sum (y - fit)^2. `t`
/// and `y` are the same length. Fails with too_few_points (< 2 points),
/// rank_deficient (all t equal: a vertical line, detected exactly),
/// invalid_argument (lengths differ, a value is NaN/infinite, or the sums
/// overflow); never returns a garbage number.
[[nodiscard]] Result<LinearFit> fit_line(std::span<const double> t, std::span<const double> y);

/// The same fit with the points pushed one at a time, in O(1) memory
/// (about 2.5 KB whatever the count). Copyable.
class StreamingLineFit {
 public:
  /// Adds one point (t, y). Never fails here: a NaN or infinite value is
  /// remembered and reported by result().
  void add(double t, double y) noexcept {
    if (block_n_ == 0) start_block(t, y);
    const double dt = t - block_t0_;
    const double dy = y - block_y0_;
    s_t_ += dt;
    s_y_ += dy;
    s_tt_ += dt * dt;
    s_yy_ += dy * dy;
    s_ty_ += dt * dy;
    if (++block_n_ == kBlockSize) flush_block();
  }

  /// Adds every point of another streaming fit (as if its points had been
  /// added here, in any order), e.g. to join one fit per thread.
  void merge(const StreamingLineFit& other) noexcept;

  /// Number of points added so far.
  [[nodiscard]] std::uint64_t points() const noexcept { return flushed_n_ + block_n_; }

  /// Forgets every point.
  void reset() noexcept { *this = StreamingLineFit{}; }

  /// The fit of the points added so far. Fails like fit_line: too_few_points
  /// (< 2 points), rank_deficient (all t equal), invalid_argument (a NaN or
  /// infinite value was added, or the sums overflowed).
  [[nodiscard]] Result<LinearFit> result() const;

 private:
  /// Centred moments of a set of points: count, means (relative to the
  /// fit's origin, its first point) and sums of centred squares and products.
  struct Moments {
    std::uint64_t n = 0;
    double mean_t = 0.0, mean_y = 0.0;
    double m_tt = 0.0, m_yy = 0.0, m_ty = 0.0;
    void merge(const Moments& b) noexcept;
  };
  static constexpr std::uint64_t kBlockSize = 256;
  /// Full blocks are combined like a binary counter: level k holds 2^k
  /// blocks (or nothing), so every point passes through at most ~log2(n)
  /// merges and rounding grows with log n, not with n.
  static constexpr int kLevels = 48;
  /// fit_line's blocks are 2^kSeriesLevel streaming blocks long, so they
  /// enter the counter at that level.
  static constexpr int kSeriesLevel = 3;
  static_assert(kFitLineBlock == std::size_t{kBlockSize} << kSeriesLevel);

  friend Result<LinearFit> fit_line(std::span<const double> t, std::span<const double> y);
  /// Adds the n points (t[i], y[i]) in blocks of kFitLineBlock, each by two
  /// passes centred on its own mean (fit_line's fast path).
  void add_series(const double* t, const double* y, std::size_t n) noexcept;

  void start_block(double t, double y) noexcept;
  void flush_block() noexcept;
  void carry_in(Moments m, int level) noexcept;
  [[nodiscard]] Moments block_moments() const noexcept;
  [[nodiscard]] Moments total() const noexcept;

  Moments levels_[kLevels];
  std::uint64_t flushed_n_ = 0;
  bool has_origin_ = false;
  double origin_t_ = 0.0, origin_y_ = 0.0;
  std::uint64_t block_n_ = 0;
  double block_t0_ = 0.0, block_y0_ = 0.0;
  double s_t_ = 0.0, s_y_ = 0.0, s_tt_ = 0.0, s_yy_ = 0.0, s_ty_ = 0.0;
};

}  // namespace gyro
