// Ordinary least squares of y on t: the batch form (Eigen) and the streaming
// form (blocks merged with Chan-Golub-LeVeque updates). See gyro/fit.h.
#include "gyro/fit.h"

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fmt/format.h>

namespace gyro {
namespace {

/// Neumaier's compensated sum of a sequence of partial sums.
class CompensatedSum {
 public:
  void add(double x) noexcept {
    const double t = sum_ + x;
    if (std::fabs(sum_) >= std::fabs(x)) {
      comp_ += (sum_ - t) + x;
    } else {
      comp_ += (x - t) + sum_;
    }
    sum_ = t;
  }
  [[nodiscard]] double value() const noexcept { return sum_ + comp_; }

 private:
  double sum_ = 0.0;
  double comp_ = 0.0;
};

/// Sums `block(offset, length)` (an Eigen array expression reduced with
/// .sum()) over [0, n) in blocks, adding the block sums with compensation:
/// the rounding error grows with the block length, not with n.
template <typename BlockSum>
double blocked_sum(Eigen::Index n, BlockSum block) {
  constexpr Eigen::Index kBlock = 4096;
  CompensatedSum total;
  for (Eigen::Index i = 0; i < n; i += kBlock) total.add(block(i, std::min(kBlock, n - i)));
  return total.value();
}

/// The fit from centred moments, with every failure case checked.
Result<LinearFit> fit_from_moments(std::uint64_t n, double mean_t, double mean_y, double m_tt, double m_yy,
                                   double m_ty) {
  if (n < 2) {
    return make_error(Errc::too_few_points,
                      fmt::format("a line fit needs at least 2 points, got {}", n));
  }
  if (!std::isfinite(mean_t) || !std::isfinite(mean_y) || !std::isfinite(m_tt) || !std::isfinite(m_yy) ||
      !std::isfinite(m_ty)) {
    return make_error(Errc::invalid_argument,
                      "a line fit got a NaN or infinite value (or values so large that their squares overflow)");
  }
  if (!(m_tt > 0.0)) {
    return make_error(Errc::rank_deficient,
                      fmt::format("a line fit needs at least two different t values; all {} points have t = {}", n,
                                  mean_t));
  }
  LinearFit fit{};
  fit.points = n;
  fit.slope = m_ty / m_tt;
  fit.intercept = mean_y - fit.slope * mean_t;
  if (m_yy <= 0.0) {
    fit.r2 = 1.0;  // every y equal: the flat line leaves no residual (documented in fit.h)
  } else {
    // R^2 = 1 - SS_res/SS_tot = m_ty^2 / (m_tt m_yy), written so nothing overflows.
    fit.r2 = std::clamp((m_ty / m_tt) * (m_ty / m_yy), 0.0, 1.0);
  }
  return fit;
}

}  // namespace

Result<LinearFit> fit_line(std::span<const double> t, std::span<const double> y) {
  if (t.size() != y.size()) {
    return make_error(Errc::invalid_argument,
                      fmt::format("a line fit needs as many t as y values, got {} and {}", t.size(), y.size()));
  }
  const auto n = static_cast<Eigen::Index>(t.size());
  if (n < 2) return fit_from_moments(static_cast<std::uint64_t>(n), 0, 0, 0, 0, 0);
  const Eigen::Map<const Eigen::ArrayXd> tv(t.data(), n);
  const Eigen::Map<const Eigen::ArrayXd> yv(y.data(), n);
  const auto dn = static_cast<double>(n);

  // Means by the corrected two-pass method: mean, then the mean of the
  // deviations from it (which removes most of the first pass's rounding).
  // A constant series keeps its exact value, so all-equal t is detected
  // exactly as a zero spread.
  auto mean_of = [&](const Eigen::Map<const Eigen::ArrayXd>& v) {
    if ((v == v(0)).all()) return v(0);
    const double m0 = blocked_sum(n, [&](Eigen::Index i, Eigen::Index len) { return v.segment(i, len).sum(); }) / dn;
    const double corr =
        blocked_sum(n, [&](Eigen::Index i, Eigen::Index len) { return (v.segment(i, len) - m0).sum(); }) / dn;
    return m0 + corr;
  };
  const double mean_t = mean_of(tv);
  const double mean_y = mean_of(yv);

  // Centred second moments. The centred design [1, t - mean t] has
  // orthogonal columns, so the least-squares normal equations decouple:
  // slope = m_ty / m_tt and intercept = mean y - slope * mean t.
  const double m_tt = blocked_sum(
      n, [&](Eigen::Index i, Eigen::Index len) { return (tv.segment(i, len) - mean_t).square().sum(); });
  const double m_yy = blocked_sum(
      n, [&](Eigen::Index i, Eigen::Index len) { return (yv.segment(i, len) - mean_y).square().sum(); });
  const double m_ty = blocked_sum(n, [&](Eigen::Index i, Eigen::Index len) {
    return ((tv.segment(i, len) - mean_t) * (yv.segment(i, len) - mean_y)).sum();
  });
  return fit_from_moments(static_cast<std::uint64_t>(n), mean_t, mean_y, m_tt, m_yy, m_ty);
}

void StreamingLineFit::Moments::merge(const Moments& b) noexcept {
  if (b.n == 0) return;
  if (n == 0) {
    *this = b;
    return;
  }
  const double na = static_cast<double>(n);
  const double nb = static_cast<double>(b.n);
  const double nt = na + nb;
  const double d_t = b.mean_t - mean_t;
  const double d_y = b.mean_y - mean_y;
  const double w = na * nb / nt;
  mean_t += d_t * (nb / nt);
  mean_y += d_y * (nb / nt);
  m_tt += b.m_tt + d_t * d_t * w;
  m_yy += b.m_yy + d_y * d_y * w;
  m_ty += b.m_ty + d_t * d_y * w;
  n += b.n;
}

void StreamingLineFit::start_block(double t, double y) noexcept {
  if (!has_origin_) {
    has_origin_ = true;
    origin_t_ = t;
    origin_y_ = y;
  }
  block_t0_ = t;
  block_y0_ = y;
}

StreamingLineFit::Moments StreamingLineFit::block_moments() const noexcept {
  Moments m;
  if (block_n_ == 0) return m;
  const double nb = static_cast<double>(block_n_);
  m.n = block_n_;
  // Offsets from the block's first point keep these sums small; the
  // one-pass formulas are then safe for a block of kBlockSize points.
  m.mean_t = (block_t0_ - origin_t_) + s_t_ / nb;
  m.mean_y = (block_y0_ - origin_y_) + s_y_ / nb;
  // Clamped at 0 (rounding); written so that a NaN stays a NaN.
  const double m_tt = s_tt_ - s_t_ * (s_t_ / nb);
  const double m_yy = s_yy_ - s_y_ * (s_y_ / nb);
  m.m_tt = m_tt < 0.0 ? 0.0 : m_tt;
  m.m_yy = m_yy < 0.0 ? 0.0 : m_yy;
  m.m_ty = s_ty_ - s_t_ * (s_y_ / nb);
  return m;
}

void StreamingLineFit::carry_in(Moments m, int level) noexcept {
  for (int k = level; k < kLevels; ++k) {
    Moments& slot = levels_[k];
    if (slot.n == 0) {
      slot = m;
      return;
    }
    if (k == kLevels - 1) {  // beyond 2^47 blocks: the top level just accumulates
      slot.merge(m);
      return;
    }
    slot.merge(m);
    m = slot;
    slot = Moments{};
  }
}

void StreamingLineFit::flush_block() noexcept {
  flushed_n_ += block_n_;
  carry_in(block_moments(), 0);
  block_n_ = 0;
  s_t_ = s_y_ = s_tt_ = s_yy_ = s_ty_ = 0.0;
}

void StreamingLineFit::merge(const StreamingLineFit& other) noexcept {
  if (other.points() == 0) return;
  if (!has_origin_) {
    has_origin_ = true;
    origin_t_ = other.origin_t_;
    origin_y_ = other.origin_y_;
  }
  // The other fit's means are relative to its own origin.
  const double shift_t = other.origin_t_ - origin_t_;
  const double shift_y = other.origin_y_ - origin_y_;
  auto shifted = [&](Moments m) {
    m.mean_t += shift_t;
    m.mean_y += shift_y;
    return m;
  };
  for (int k = 0; k < kLevels; ++k) {
    if (other.levels_[k].n != 0) carry_in(shifted(other.levels_[k]), k);
  }
  if (other.block_n_ != 0) carry_in(shifted(other.block_moments()), 0);
  flushed_n_ += other.points();
}

StreamingLineFit::Moments StreamingLineFit::total() const noexcept {
  Moments m;
  for (const Moments& level : levels_) m.merge(level);  // smallest (latest) first
  m.merge(block_moments());
  return m;
}

Result<LinearFit> StreamingLineFit::result() const {
  const Moments m = total();
  return fit_from_moments(m.n, m.mean_t + origin_t_, m.mean_y + origin_y_, m.m_tt, m.m_yy, m.m_ty);
}

}  // namespace gyro
