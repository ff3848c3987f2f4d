// Overlapping Allan deviation with pooled segments and chi-squared intervals
// (the definitions: docs/allan.md, "How the curve is computed").
//
// How it is fast: the taus are computed together in one blocked pass (each block of
// the series visited for every m while it is in cache), with a 4-wide
// kernel (and x86-64-v3 and -v4 clones: AVX2 + FMA, AVX-512), the series cut
// into fixed chunks that AllanOptions::threads threads share (the chunk sums
// are added in order: the same curve for any thread count on a machine; the
// FMA clones round differently from the baseline in the last bits). A
// NaN-free rate series is integrated in place the same way, in two parallel
// passes; one with NaNs is split at them and its segments integrated on the
// threads. A const rate series (allan_from_rate) is not integrated at all:
// each second difference is tau0 (W_{i+m} - W_i) with W the m-sample window
// sums of the rate, advanced one sample at a time (four factors side by side
// in 8-wide vectors) and restarted every 2048 terms from checkpoints of the
// running sum (one per 128 samples, under 1 % of the input), so no working
// copy of the input is made; it agrees with the in-place curve to rounding
// (~1e-12 relative, not bit for bit), and on a rate with a large offset it
// is the more exact of the two. Their speed is measured in bench/allan.md.
#include "gyro/allan.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "adev_kernel.h"
#include "adev_rate_kernel.h"
#include "allan_noise_id.h"
#include "gyro/chi_square.h"
#include "parallel_for.h"

namespace gyro {
namespace {

using detail::identify_noise;
using detail::parallel_for;
using detail::phase_points;
using detail::Pooled;
using detail::Segment;
using detail::thread_count;

Result<void> check_options(const AllanOptions& o) {
  if (o.spacing == TauSpacing::per_decade && (o.per_decade < 1 || o.per_decade > 1000))
    return make_error(Errc::invalid_argument,
                      fmt::format("per_decade must be in 1..1000, got {}", o.per_decade));
  if (!(o.max_m_fraction > 0.0 && o.max_m_fraction <= 0.5))
    return make_error(Errc::invalid_argument,
                      fmt::format("max_m_fraction must be in (0, 0.5], got {}", o.max_m_fraction));
  if (!(o.confidence > 0.0 && o.confidence < 1.0))
    return make_error(Errc::invalid_argument,
                      fmt::format("confidence must be in (0, 1), got {}", o.confidence));
  if (!(o.gap_factor > 1.0) || !std::isfinite(o.gap_factor))
    return make_error(Errc::invalid_argument, fmt::format("gap_factor must be > 1, got {}", o.gap_factor));
  return {};
}

Result<void> check_tau0(double tau0_s) {
  if (!(std::isfinite(tau0_s) && tau0_s > 0.0))
    return make_error(Errc::invalid_argument, fmt::format("tau0_s must be finite and > 0, got {}", tau0_s));
  return {};
}

std::string split_note(const AllanCurve& c) {
  std::string why;
  if (c.non_finite > 0) why += fmt::format("{} non-finite value(s)", c.non_finite);
  if (c.time_gaps > 0) {
    if (!why.empty()) why += " and ";
    why += fmt::format("{} time gap(s)", c.time_gaps);
  }
  if (why.empty()) why = "nothing";
  return fmt::format("split into {} segment(s) at {}", c.segments, why);
}

/// The shared core: segments of phase (or rate already integrated in place,
/// implicit_zero) inside `base`; with rate_direct, segments of rate taken as
/// they are (adev_rate_kernel.h; implicit_zero must be set too).
Result<AllanCurve> compute(const double* base, std::vector<Segment> segs, bool implicit_zero, double tau0_s,
                           const AllanOptions& options, AllanCurve curve, bool rate_direct = false) {
  curve.tau0_s = tau0_s;
  const std::size_t min_points = 3;
  std::vector<Segment> used;
  for (const Segment& s : segs) {
    if (phase_points(s, implicit_zero) >= min_points) {
      used.push_back(s);
      curve.samples_used += s.size;
    } else {
      ++curve.short_segments;
    }
  }
  if (used.empty())
    return make_error(
        Errc::too_few_points,
        fmt::format("no stretch of at least {} usable {} (got {} segment(s), {} non-finite value(s))",
                    implicit_zero ? 2 : 3, implicit_zero ? "rate samples" : "angle points", segs.size(),
                    curve.non_finite));
  curve.segments = used.size();
  std::size_t longest = 0;
  for (const Segment& s : used) longest = std::max(longest, phase_points(s, implicit_zero));

  const std::vector<std::uint64_t> factors = allan_factors(longest, options);
  if (factors.empty())
    return make_error(Errc::too_few_points, fmt::format("{} points allow no averaging time", longest));

  std::vector<Pooled> pooled(factors.size());
  if (rate_direct)
    detail::pool_rate_segments(base, used, factors, tau0_s, options.threads, pooled);
  else
    pool_segments(base, used, factors, implicit_zero, options.threads, pooled);
  curve.points.reserve(factors.size());
  for (std::size_t j = 0; j < factors.size(); ++j) {
    if (pooled[j].terms == 0) continue;
    AllanPoint pt;
    pt.m = factors[j];
    pt.tau_s = static_cast<double>(factors[j]) * tau0_s;
    pt.terms = pooled[j].terms;
    pt.adev_dps = std::sqrt(pooled[j].sum / (2.0 * static_cast<double>(pt.terms))) / pt.tau_s;
    curve.points.push_back(pt);
  }

  // Noise type per tau (given, or from the local slope), EDF, interval.
  for (const Segment& s : used) curve.segment_points.push_back(phase_points(s, implicit_zero));
  curve.confidence = options.confidence;
  if (options.auto_noise) identify_noise(curve.points);
  for (AllanPoint& pt : curve.points) {
    if (!options.auto_noise) pt.noise = options.noise;
    detail::set_edf_and_interval(pt, curve.segment_points, curve.confidence);
  }
  if (curve.split()) curve.notes.push_back(split_note(curve));
  if (curve.short_segments > 0)
    curve.notes.push_back(fmt::format("{} segment(s) too short to use were ignored", curve.short_segments));
  return curve;
}

/// Integrates each rate segment in place: mean removed, x_k = tau0 * sum.
/// (allantools' frequency2phase, less its leading 0.) The running sum is cut
/// into four stretches summed side by side (four independent dependency
/// chains), then each stretch gets the totals before it: the same plain
/// double sums, about four times faster than one chain. The segments are
/// shared among `threads` threads (each is integrated on its own, so the
/// result does not depend on their number).
void integrate_in_place(std::span<double> v, const std::vector<Segment>& segs, double tau0_s,
                        unsigned threads) {
  parallel_for(segs.size(), thread_count(threads, segs.size()), [&](std::size_t i) {
    const Segment& s = segs[i];
    double* p = v.data() + s.begin;
    const std::size_t n = s.size;
    const double mean = s.sum / static_cast<double>(n);
    const std::size_t q = n / 4;
    const std::size_t start[5] = {0, q, 2 * q, 3 * q, n};
    double run[4] = {0, 0, 0, 0};
    for (std::size_t k = 0; k < q; ++k)
      for (std::size_t c = 0; c < 4; ++c) {
        run[c] += p[start[c] + k] - mean;
        p[start[c] + k] = run[c];
      }
    for (std::size_t k = start[3] + q; k < n; ++k) {
      run[3] += p[k] - mean;
      p[k] = run[3];
    }
    double offset = 0;
    for (std::size_t c = 0; c < 4; ++c) {
      for (std::size_t k = start[c]; k < start[c + 1]; ++k) p[k] = (p[k] + offset) * tau0_s;
      offset += run[c];
    }
  });
}

/// The rate series is integrated in pieces of this many samples, shared
/// among threads (see integrate_finite_in_place).
constexpr std::size_t kPiece = 16384;

/// Sum of a piece and whether all its values are finite (x - x is 0 exactly
/// for a finite x, NaN for NaN and inf, and a NaN stays a NaN in a sum).
struct PieceScan {
  double sum = 0;
  bool finite = true;
};

PieceScan scan_piece(const double* p, std::size_t n) {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0, check = 0;
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const double x0 = p[i], x1 = p[i + 1], x2 = p[i + 2], x3 = p[i + 3];
    a0 += x0;
    a1 += x1;
    a2 += x2;
    a3 += x3;
    check += ((x0 - x0) + (x1 - x1)) + ((x2 - x2) + (x3 - x3));
  }
  for (; i < n; ++i) {
    a0 += p[i];
    check += p[i] - p[i];
  }
  return {(a0 + a1) + (a2 + a3), check == 0.0};
}

/// Every piece's scan (scan_piece), the pieces shared among `threads`
/// threads: what the split and the in-place integration both start from.
std::vector<PieceScan> scan_pieces(std::span<const double> v, unsigned threads) {
  const std::size_t n = v.size();
  const std::size_t pieces = (n + kPiece - 1) / kPiece;
  std::vector<PieceScan> scans(pieces);
  parallel_for(pieces, thread_count(threads, pieces / 4), [&](std::size_t q) {
    scans[q] = scan_piece(v.data() + q * kPiece, std::min(kPiece, n - q * kPiece));
  });
  return scans;
}

/// Splits at non-finite values (counting them) and sums each segment, on
/// `threads` threads: the pieces `scans` (scan_pieces of `v`) found not
/// finite are searched for their non-finite values side by side, then the
/// segments between them summed side by side. Each sum is scan_piece's over
/// the segment alone (the order a serial walk used to add them in), so
/// nothing depends on the thread count.
std::vector<Segment> split_finite(std::span<const double> v, const std::vector<PieceScan>& scans,
                                  std::size_t& non_finite, unsigned threads) {
  const double* p = v.data();
  const std::size_t n = v.size();
  const std::size_t pieces = scans.size();
  std::vector<std::vector<std::size_t>> bad(pieces);  // per piece: where its non-finite values are
  parallel_for(pieces, thread_count(threads, pieces / 4), [&](std::size_t q) {
    if (scans[q].finite) return;
    for (std::size_t i = q * kPiece; i < std::min(n, (q + 1) * kPiece); ++i) {
      if (!std::isfinite(p[i])) bad[q].push_back(i);
    }
  });
  std::vector<Segment> segs;
  std::size_t begin = 0;
  for (const auto& places : bad) {
    for (const std::size_t i : places) {
      ++non_finite;
      if (i > begin) segs.push_back(Segment{begin, i - begin, 0});
      begin = i + 1;
    }
  }
  if (n > begin) segs.push_back(Segment{begin, n - begin, 0});
  parallel_for(segs.size(), thread_count(threads, segs.size()),
               [&](std::size_t k) { segs[k].sum = scan_piece(p + segs[k].begin, segs[k].size).sum; });
  return segs;
}

/// One chain of the running sum: x_k = tau0 * (run + sum_{j<=k} (y_j - mean)).
void integrate_run(double* p, std::size_t n, double run, double mean, double tau0_s) {
  for (std::size_t k = 0; k < n; ++k) {
    run += p[k] - mean;
    p[k] = run * tau0_s;
  }
}

/// The common case, a rate series with no NaN/inf, integrated in place in
/// two parallel passes: each piece's sum (read only), then, with the sums of
/// the pieces before it as its start, each piece's running sum, four pieces
/// side by side (four independent dependency chains). Pieces and their
/// order are fixed, so the result does not depend on the thread count.
/// `scans` are scan_pieces of `v`. Returns false, with the buffer
/// untouched, when a value is not finite (the caller then splits the series
/// into segments).
bool integrate_finite_in_place(std::span<double> v, const std::vector<PieceScan>& scans, double tau0_s,
                               unsigned threads, Segment& whole) {
  double* p = v.data();
  const std::size_t n = v.size();
  const std::size_t pieces = scans.size();
  auto piece_len = [&](std::size_t q) { return std::min(kPiece, n - q * kPiece); };
  double total = 0;
  for (const PieceScan& sc : scans) {
    if (!sc.finite) return false;
    total += sc.sum;
  }
  if (n == 0) return false;
  const double mean = total / static_cast<double>(n);
  std::vector<double> start(pieces);
  double run = 0;
  for (std::size_t q = 0; q < pieces; ++q) {
    start[q] = run;
    run += scans[q].sum - mean * static_cast<double>(piece_len(q));
  }
  const std::size_t groups = (pieces + 3) / 4;
  parallel_for(groups, thread_count(threads, groups), [&](std::size_t g) {
    const std::size_t q0 = 4 * g;
    if (q0 + 4 > pieces || piece_len(q0 + 3) != kPiece) {
      for (std::size_t q = q0; q < std::min(q0 + 4, pieces); ++q)
        integrate_run(p + q * kPiece, piece_len(q), start[q], mean, tau0_s);
      return;
    }
    double* c0 = p + q0 * kPiece;
    double* c1 = c0 + kPiece;
    double* c2 = c1 + kPiece;
    double* c3 = c2 + kPiece;
    double r0 = start[q0], r1 = start[q0 + 1], r2 = start[q0 + 2], r3 = start[q0 + 3];
    for (std::size_t k = 0; k < kPiece; ++k) {
      r0 += c0[k] - mean;
      r1 += c1[k] - mean;
      r2 += c2[k] - mean;
      r3 += c3[k] - mean;
      c0[k] = r0 * tau0_s;
      c1[k] = r1 * tau0_s;
      c2[k] = r2 * tau0_s;
      c3[k] = r3 * tau0_s;
    }
  });
  whole = Segment{0, n, total};
  return true;
}

/// The finite segments of a rate series, read only: one parallel pass of
/// piece sums when every value is finite (the common case), else the split
/// at each non-finite value (split_finite).
std::vector<Segment> finite_segments(std::span<const double> v, unsigned threads, std::size_t& non_finite) {
  const std::vector<PieceScan> scans = scan_pieces(v, threads);
  double total = 0;
  for (const PieceScan& sc : scans) {
    if (!sc.finite) return split_finite(v, scans, non_finite, threads);
    total += sc.sum;
  }
  if (v.empty()) return {};
  return {Segment{0, v.size(), total}};
}

}  // namespace

std::vector<std::uint64_t> allan_factors(std::size_t points, const AllanOptions& options) {
  std::vector<std::uint64_t> out;
  if (points < 3) return out;
  const std::uint64_t limit = (points - 1) / 2;  // n >= 2m + 1
  auto max_m =
      static_cast<std::uint64_t>(std::floor(options.max_m_fraction * static_cast<double>(points - 1)));
  max_m = std::clamp<std::uint64_t>(max_m, 1, limit);
  switch (options.spacing) {
    case TauSpacing::all:
      for (std::uint64_t m = 1; m <= max_m; ++m) out.push_back(m);
      break;
    case TauSpacing::octave:
      for (std::uint64_t m = 1; m <= max_m; m *= 2) out.push_back(m);
      break;
    case TauSpacing::per_decade: {
      const double pd = static_cast<double>(std::max(1, options.per_decade));
      for (int k = 0;; ++k) {
        const double mv = std::round(std::pow(10.0, static_cast<double>(k) / pd));
        if (mv > static_cast<double>(max_m)) break;
        const auto m = static_cast<std::uint64_t>(mv);
        if (out.empty() || out.back() != m) out.push_back(m);
      }
      break;
    }
  }
  return out;
}

Result<AllanCurve> allan_from_rate_in_place(std::span<double> rate_dps, double tau0_s,
                                            const AllanOptions& options) {
  if (auto r = check_tau0(tau0_s); !r) return r.error();
  if (auto r = check_options(options); !r) return r.error();
  AllanCurve curve;
  std::vector<Segment> segs(1);
  const std::vector<PieceScan> scans = scan_pieces(rate_dps, options.threads);
  if (!integrate_finite_in_place(rate_dps, scans, tau0_s, options.threads, segs[0])) {
    // NaN or inf inside: split into segments and integrate each.
    // A rate segment of one sample still gives 2 phase points: too short.
    segs = split_finite(rate_dps, scans, curve.non_finite, options.threads);
    integrate_in_place(rate_dps, segs, tau0_s, options.threads);
  }
  return compute(rate_dps.data(), std::move(segs), true, tau0_s, options, std::move(curve));
}

Result<AllanCurve> allan_from_rate(std::span<const double> rate_dps, double tau0_s,
                                   const AllanOptions& options) {
  if (auto r = check_tau0(tau0_s); !r) return r.error();
  if (auto r = check_options(options); !r) return r.error();
  // Straight from the rate (adev_rate_kernel.h): no working copy of the input.
  AllanCurve curve;
  std::vector<Segment> segs = finite_segments(rate_dps, options.threads, curve.non_finite);
  return compute(rate_dps.data(), std::move(segs), true, tau0_s, options, std::move(curve), true);
}

Result<AllanCurve> allan_from_angle(std::span<const double> angle_deg, double tau0_s,
                                    const AllanOptions& options) {
  if (auto r = check_tau0(tau0_s); !r) return r.error();
  if (auto r = check_options(options); !r) return r.error();
  AllanCurve curve;
  std::vector<Segment> segs =
      split_finite(angle_deg, scan_pieces(angle_deg, options.threads), curve.non_finite, options.threads);
  return compute(angle_deg.data(), std::move(segs), false, tau0_s, options, std::move(curve));
}

Result<AllanCurve> allan_from_timed_angle(std::span<const double> t_s, std::span<const double> yaw_deg,
                                          const AllanOptions& options) {
  if (t_s.size() != yaw_deg.size())
    return make_error(Errc::invalid_argument,
                      fmt::format("t_s has {} values but yaw_deg has {}", t_s.size(), yaw_deg.size()));
  if (auto r = check_options(options); !r) return r.error();
  // Nominal step: the median of the positive finite steps.
  std::vector<double> steps;
  steps.reserve(t_s.size());
  for (std::size_t i = 1; i < t_s.size(); ++i) {
    const double dt = t_s[i] - t_s[i - 1];
    if (std::isfinite(dt) && dt > 0.0) steps.push_back(dt);
  }
  if (steps.size() < 2)
    return make_error(Errc::too_few_points,
                      fmt::format("need at least 3 increasing timestamps, got {} value(s)", t_s.size()));
  auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  const double tau0 = *mid;
  steps.clear();
  steps.shrink_to_fit();

  AllanCurve curve;
  std::vector<Segment> segs;
  Segment cur;
  bool open = false;
  for (std::size_t i = 0; i < t_s.size(); ++i) {
    const bool finite = std::isfinite(t_s[i]) && std::isfinite(yaw_deg[i]);
    if (!finite) {
      ++curve.non_finite;
      if (open) segs.push_back(cur);
      open = false;
      continue;
    }
    if (open) {
      const double dt = t_s[i] - t_s[cur.begin + cur.size - 1];
      if (!(dt >= tau0 / options.gap_factor && dt <= tau0 * options.gap_factor)) {
        ++curve.time_gaps;
        segs.push_back(cur);
        open = false;
      }
    }
    if (!open) {
      cur = Segment{i, 0};
      open = true;
    }
    ++cur.size;
  }
  if (open) segs.push_back(cur);
  return compute(yaw_deg.data(), std::move(segs), false, tau0, options, std::move(curve));
}

}  // namespace gyro
