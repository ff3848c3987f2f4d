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

/// Pass 1 of a block: sums of the offsets from its first point (t0, y0).
struct OffsetSums {
  double t0 = 0, y0 = 0;        ///< the block's first point
  double off_t = 0, off_y = 0;  ///< sums of t - t0 and y - y0
};

/// Pass 2 of a block: sums about its centre (ct, cy) = first point + mean
/// offset, which is close to the block's mean.
struct CentredSums {
  double c_t = 0, c_y = 0;              ///< sums of t - ct and y - cy (~0: the correction)
  double c_tt = 0, c_yy = 0, c_ty = 0;  ///< sums of their squares and products
};

/// How far ahead of pass 1 the sweep asks for data (points: 2 KB of each
/// of t and y). With the hardware prefetcher alone (which stops at 4 KB
/// page boundaries, while the sweep's arithmetic keeps fewer loads in
/// flight than a bare loop would) the sweep took ~30 % longer than a bare
/// sum of the same arrays; with it, 5-10 % (10^7 points, measured here).
constexpr std::size_t kPrefetchAhead = 256;

/// One sweep that runs pass 2 of block A (na points, centre ct, cy: read
/// from cache, since its pass 1 has just read it) side by side with pass 1
/// of the next block B (nb points, read from memory), so that B's loads
/// overlap A's arithmetic. Either count may be 0; tb and yb may be read
/// (prefetched) up to `readable` >= nb points. An all-equal t (or y) gives
/// offsets of exactly 0, so the centre is the value itself and every
/// centred sum is exactly 0.
GYRO_FIT_CLONES
void sweep(const double* ta, const double* ya, std::size_t na, double ct, double cy, const double* tb,
           const double* yb, std::size_t nb, std::size_t readable, CentredSums& a, OffsetSums& b) noexcept {
  const double t0 = nb != 0 ? tb[0] : 0.0;
  const double y0 = nb != 0 ? yb[0] : 0.0;
  // Vectors are taken and filled by reference: passing or returning one by
  // value changes the ABI between the clones (GCC's -Wpsabi). Accumulators
  // are named variables, not an array (an array is kept in memory and every
  // add waits on a store; see allan.cpp).
  const v4d vt0 = {t0, t0, t0, t0}, vy0 = {y0, y0, y0, y0};
  const v4d vct = {ct, ct, ct, ct}, vcy = {cy, cy, cy, cy};
  v4d st = {0, 0, 0, 0}, sy = st;                      // pass 1
  v4d at = st, ay = st, att = st, ayy = st, aty = st;  // pass 2
  auto pass1 = [&](std::size_t k) {
    v4d x, z;
    std::memcpy(&x, tb + k, sizeof x);
    std::memcpy(&z, yb + k, sizeof z);
    st += x - vt0;
    sy += z - vy0;
  };
  auto pass2 = [&](std::size_t k) {
    v4d x, z;
    std::memcpy(&x, ta + k, sizeof x);
    std::memcpy(&z, ya + k, sizeof z);
    x -= vct;
    z -= vcy;
    at += x;
    ay += z;
    att += x * x;
    ayy += z * z;
    aty += x * z;
  };
  const std::size_t va = na & ~std::size_t{3}, vb = nb & ~std::size_t{3};
  const std::size_t both = std::min(va, vb) & ~std::size_t{7};
  for (std::size_t k = 0; k < both; k += 8) {  // 8 doubles: one cache line of t and one of y
    if (k + kPrefetchAhead < readable) {
      __builtin_prefetch(tb + k + kPrefetchAhead);
      __builtin_prefetch(yb + k + kPrefetchAhead);
    }
    pass1(k);
    pass2(k);
    pass1(k + 4);
    pass2(k + 4);
  }
  for (std::size_t k = both; k < va; k += 4) pass2(k);
  for (std::size_t k = both; k < vb; k += 4) pass1(k);
  auto hsum = [](const v4d& v) { return (v[0] + v[1]) + (v[2] + v[3]); };
  b = OffsetSums{t0, y0, hsum(st), hsum(sy)};
  for (std::size_t i = vb; i < nb; ++i) {
    b.off_t += tb[i] - t0;
    b.off_y += yb[i] - y0;
  }
  a = CentredSums{hsum(at), hsum(ay), hsum(att), hsum(ayy), hsum(aty)};
  for (std::size_t i = va; i < na; ++i) {
    const double dt = ta[i] - ct;
    const double dy = ya[i] - cy;
    a.c_t += dt;
    a.c_y += dy;
    a.c_tt += dt * dt;
    a.c_yy += dy * dy;
    a.c_ty += dt * dy;
  }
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
    fit.r2 = 1.0;  // every y equal: the flat line leaves no residual (LinearFit::r2's contract)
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
  if (n == 0) return;
  // Block j is [j * kFitLineBlock, ...), the last one possibly shorter. Its
  // pass 1 runs in the sweep of block j - 1 (block 0's in a sweep of its own).
  auto length = [&](std::size_t start) { return std::min(kFitLineBlock, n - start); };
  CentredSums centred;
  OffsetSums offsets;
  sweep(nullptr, nullptr, 0, 0.0, 0.0, t, y, length(0), n, centred, offsets);
  for (std::size_t i = 0; i < n;) {
    const std::size_t len = length(i);
    const std::size_t next = i + len;
    const double nb = static_cast<double>(len);
    const double ct = offsets.t0 + offsets.off_t / nb;
    const double cy = offsets.y0 + offsets.off_y / nb;
    sweep(t + i, y + i, len, ct, cy, t + next, y + next, next < n ? length(next) : 0, n - next, centred,
          offsets);
    if (!has_origin_) {
      // The first block's centre, not its first point: the means are then
      // kept relative to a point near the data even when the first point is
      // an outlier (and an all-equal series is still at exactly 0 from it).
      has_origin_ = true;
      origin_t_ = ct;
      origin_y_ = cy;
    }
    Moments m;
    m.n = len;
    m.mean_t = (ct - origin_t_) + centred.c_t / nb;
    m.mean_y = (cy - origin_y_) + centred.c_y / nb;
    // The corrected two-pass form: exact for any centre, and the
    // correction is tiny because the centre is close to the mean.
    m.m_tt = non_negative(centred.c_tt - centred.c_t * (centred.c_t / nb));
    m.m_yy = non_negative(centred.c_yy - centred.c_y * (centred.c_y / nb));
    m.m_ty = centred.c_ty - centred.c_t * (centred.c_y / nb);
    carry_in(m, len == kFitLineBlock ? kSeriesLevel : 0);
    flushed_n_ += len;
    i = next;
  }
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

// add() (inline in gyro/fit.h) is a handful of multiply-adds with no
// division; the merges come here, once every kBlockSize points, so a
// streamed point costs little next to parsing a CSV row.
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
