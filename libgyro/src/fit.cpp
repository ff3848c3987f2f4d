// Ordinary least squares of y on t: centred moments of blocks merged with
// the Chan-Golub-LeVeque update in a binary carry tree, filled either one
// point at a time (StreamingLineFit::add) or a whole series at once in
// cache-sized blocks (fit_line). See gyro/fit.h.
#include "gyro/fit.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>

namespace gyro {
namespace {

// The block kernel is written in 4-wide vectors (GCC/Clang vector
// extension). On x86-64 it is also compiled for AVX2 and picked at load time
// (ifunc), since the project's flags target baseline x86-64; not under ASan,
// whose instrumentation and ifunc resolvers do not mix. AVX2 alone brings no
// fused multiply-add, so both versions round every operation alike and give
// the same bits.
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define GYRO_FIT_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#endif
#ifndef GYRO_FIT_CLONES
#define GYRO_FIT_CLONES
#endif

typedef double v4d __attribute__((vector_size(32)));  // NOLINT: GNU vector extension

/// Sums of one block of points about a centre close to the block's mean.
struct CentredSums {
  double centre_t = 0, centre_y = 0;    ///< the centre: first point + mean offset from it
  double c_t = 0, c_y = 0;              ///< sums of t - centre_t and y - centre_y (~0: the correction)
  double c_tt = 0, c_yy = 0, c_ty = 0;  ///< sums of their squares and products
};

/// Two passes over one block of n >= 1 points (small enough to stay in L1,
/// so the second pass reads no memory): the mean offset from the block's
/// first point, then the sums about the centre first point + that offset.
/// An all-equal t (or y) gives offsets of exactly 0, the centre is the value
/// itself and every centred sum is exactly 0.
GYRO_FIT_CLONES
void centred_sums(const double* t, const double* y, std::size_t n, CentredSums& out) noexcept {
  const double t0 = t[0];
  const double y0 = y[0];
  // Helpers take and fill vectors by reference: passing or returning one by
  // value changes the ABI between the clones (GCC's -Wpsabi).
  v4d a, b, c, d;
  auto load = [](v4d& v, const double* p) { std::memcpy(&v, p, sizeof v); };
  // Pass 1: the offsets' sums. Named accumulators, not an array (an array
  // is kept in memory and every add waits on a store; see allan.cpp).
  const v4d vt0 = {t0, t0, t0, t0};
  const v4d vy0 = {y0, y0, y0, y0};
  v4d st0 = {0, 0, 0, 0}, st1 = st0, sy0 = st0, sy1 = st0;
  std::size_t k = 0;
  for (; k + 8 <= n; k += 8) {
    load(a, t + k);
    load(b, t + k + 4);
    load(c, y + k);
    load(d, y + k + 4);
    st0 += a - vt0;
    st1 += b - vt0;
    sy0 += c - vy0;
    sy1 += d - vy0;
  }
  a = st0 + st1;
  c = sy0 + sy1;
  double off_t = (a[0] + a[1]) + (a[2] + a[3]);
  double off_y = (c[0] + c[1]) + (c[2] + c[3]);
  for (std::size_t i = k; i < n; ++i) {
    off_t += t[i] - t0;
    off_y += y[i] - y0;
  }
  const double nb = static_cast<double>(n);
  const double ct = t0 + off_t / nb;
  const double cy = y0 + off_y / nb;

  // Pass 2: centred sums, two sets of accumulators to hide the add latency.
  const v4d vct = {ct, ct, ct, ct};
  const v4d vcy = {cy, cy, cy, cy};
  v4d at0 = {0, 0, 0, 0}, at1 = at0, ay0 = at0, ay1 = at0;
  v4d att0 = at0, att1 = at0, ayy0 = at0, ayy1 = at0, aty0 = at0, aty1 = at0;
  for (k = 0; k + 8 <= n; k += 8) {
    load(a, t + k);
    load(b, t + k + 4);
    load(c, y + k);
    load(d, y + k + 4);
    const v4d dt0 = a - vct;
    const v4d dt1 = b - vct;
    const v4d dy0 = c - vcy;
    const v4d dy1 = d - vcy;
    at0 += dt0;
    ay0 += dy0;
    att0 += dt0 * dt0;
    ayy0 += dy0 * dy0;
    aty0 += dt0 * dy0;
    at1 += dt1;
    ay1 += dy1;
    att1 += dt1 * dt1;
    ayy1 += dy1 * dy1;
    aty1 += dt1 * dy1;
  }
  auto hsum = [](const v4d& x, const v4d& z) {
    const v4d s = x + z;
    return (s[0] + s[1]) + (s[2] + s[3]);
  };
  double c_t = hsum(at0, at1), c_y = hsum(ay0, ay1);
  double c_tt = hsum(att0, att1), c_yy = hsum(ayy0, ayy1), c_ty = hsum(aty0, aty1);
  for (std::size_t i = k; i < n; ++i) {
    const double dt = t[i] - ct;
    const double dy = y[i] - cy;
    c_t += dt;
    c_y += dy;
    c_tt += dt * dt;
    c_yy += dy * dy;
    c_ty += dt * dy;
  }
  out = CentredSums{ct, cy, c_t, c_y, c_tt, c_yy, c_ty};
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

/// x clamped at 0 from below (rounding), written so that a NaN stays a NaN.
double non_negative(double x) noexcept { return x < 0.0 ? 0.0 : x; }

}  // namespace

Result<LinearFit> fit_line(std::span<const double> t, std::span<const double> y) {
  if (t.size() != y.size()) {
    return make_error(Errc::invalid_argument,
                      fmt::format("a line fit needs as many t as y values, got {} and {}", t.size(), y.size()));
  }
  StreamingLineFit fit;
  fit.add_series(t.data(), y.data(), t.size());
  return fit.result();
}

void StreamingLineFit::add_series(const double* t, const double* y, std::size_t n) noexcept {
  // Complete a block that add() has started, so that blocks stay whole.
  for (; n > 0 && block_n_ != 0; --n) add(*t++, *y++);
  auto carry = [&](const double* bt, const double* by, std::size_t len, int level) {
    CentredSums s;
    centred_sums(bt, by, len, s);
    if (!has_origin_) {
      // The first block's centre, not its first point: the means are then
      // kept relative to a point near the data even when the first point is
      // an outlier (and an all-equal series is still at exactly 0 from it).
      has_origin_ = true;
      origin_t_ = s.centre_t;
      origin_y_ = s.centre_y;
    }
    const double nb = static_cast<double>(len);
    Moments m;
    m.n = len;
    m.mean_t = (s.centre_t - origin_t_) + s.c_t / nb;
    m.mean_y = (s.centre_y - origin_y_) + s.c_y / nb;
    // The corrected two-pass form: exact for any centre, and the
    // correction is tiny because the centre is close to the mean.
    m.m_tt = non_negative(s.c_tt - s.c_t * (s.c_t / nb));
    m.m_yy = non_negative(s.c_yy - s.c_y * (s.c_y / nb));
    m.m_ty = s.c_ty - s.c_t * (s.c_y / nb);
    carry_in(m, level);
    flushed_n_ += len;
  };
  std::size_t i = 0;
  for (; i + kFitLineBlock <= n; i += kFitLineBlock) carry(t + i, y + i, kFitLineBlock, kSeriesLevel);
  if (i < n) carry(t + i, y + i, n - i, 0);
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
  m.m_tt = non_negative(s_tt_ - s_t_ * (s_t_ / nb));
  m.m_yy = non_negative(s_yy_ - s_y_ * (s_y_ / nb));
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
