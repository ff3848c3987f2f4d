// Overlapping Allan deviation with pooled segments and chi-squared intervals
// (see gyro/allan.h for the definitions).
#include "gyro/allan.h"

#include <fmt/format.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <numbers>
#include <system_error>
#include <thread>
#include <vector>

namespace gyro {
namespace {

/// A run of consecutive usable values inside the caller's buffer.
struct Segment {
  std::size_t begin = 0;  ///< index of the first value
  std::size_t size = 0;   ///< number of values
  double sum = 0;         ///< sum of the values (split_finite only)
};

/// Phase points of a segment: an angle segment has `size` points; a rate
/// segment integrates to size + 1 points (x_0 = 0 implicit).
std::size_t phase_points(const Segment& s, bool implicit_zero) { return s.size + (implicit_zero ? 1 : 0); }

/// The number of threads `requested` means (0: one per hardware thread),
/// never more than `items` (work items) and never 0.
unsigned thread_count(unsigned requested, std::size_t items) {
  unsigned t = requested != 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
  if (items < t) t = static_cast<unsigned>(std::max<std::size_t>(1, items));
  return t;
}

/// Calls work(i) for every i in [0, items), on `threads` threads (this one
/// included) that take the next item from a shared counter. Every item
/// writes only its own outputs, so the caller combines them in item order
/// and the result does not depend on the thread count. When a thread cannot
/// be started, the threads already running (at least this one) do the work.
template <typename Work>
void parallel_for(std::size_t items, unsigned threads, const Work& work) {
  std::atomic<std::size_t> next{0};
  auto drain = [&] {
    for (std::size_t i = next.fetch_add(1, std::memory_order_relaxed); i < items;
         i = next.fetch_add(1, std::memory_order_relaxed))
      work(i);
  };
  std::vector<std::jthread> helpers;
  if (threads > 1) {
    helpers.reserve(threads - 1);
    try {
      for (unsigned k = 1; k < threads; ++k) helpers.emplace_back(drain);
    } catch (const std::system_error&) {
      // Fewer threads than asked: the rest of the work is shared by those running.
    }
  }
  drain();
}  // the jthreads join here

// The kernel sum_{k=0}^{count-1} (p[k+2m] - 2 p[k+m] + p[k])^2 in 8-wide
// vectors (GCC/Clang vector extension, two independent accumulators). On
// x86-64 it is also compiled for x86-64-v3 (AVX2 + FMA) and x86-64-v4
// (AVX-512) and picked at load time (ifunc), since the project's flags
// target baseline x86-64; allan.cpp is compiled with -ffp-contract=fast, so
// those clones fuse d * d + acc (the baseline has no FMA and is unchanged).
#if defined(__GNUC__) && defined(__x86_64__) && !defined(__SANITIZE_ADDRESS__) && defined(__has_attribute)
#if __has_attribute(target_clones)
#define GYRO_ALLAN_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#endif
#endif
#ifndef GYRO_ALLAN_CLONES
#define GYRO_ALLAN_CLONES
#endif

typedef double v8d __attribute__((vector_size(64)));  // NOLINT: GNU vector extension

GYRO_ALLAN_CLONES
double second_difference_sum(const double* p, std::size_t count, std::size_t m) {
  const double* p1 = p + m;
  const double* p2 = p + 2 * m;
  // Named accumulators, not an array: an array indexed in an inner loop was
  // kept in memory, and every add then waited on a store.
  v8d acc0 = {0, 0, 0, 0, 0, 0, 0, 0}, acc1 = acc0;
  const v8d two = {2, 2, 2, 2, 2, 2, 2, 2};
  auto add = [&](v8d& acc, std::size_t k) {
    v8d x0, x1, x2;
    std::memcpy(&x0, p + k, sizeof x0);
    std::memcpy(&x1, p1 + k, sizeof x1);
    std::memcpy(&x2, p2 + k, sizeof x2);
    const v8d d = (x2 + x0) - two * x1;
    acc += d * d;
  };
  std::size_t k = 0;
  for (; k + 16 <= count; k += 16) {
    add(acc0, k);
    add(acc1, k + 8);
  }
  const v8d total = acc0 + acc1;
  double sum = ((total[0] + total[1]) + (total[2] + total[3])) + ((total[4] + total[5]) + (total[6] + total[7]));
  for (; k < count; ++k) {
    const double d = (p2[k] + p[k]) - 2.0 * p1[k];
    sum += d * d;
  }
  return sum;
}

/// Sum of squared second differences of one segment's phase at factor m and
/// the number of terms (0 when the segment is too short).
struct Pooled {
  double sum = 0;
  std::uint64_t terms = 0;
};

/// Indices (into the phase of a segment) are visited in blocks of this many
/// points for every factor m in turn, so that the block and its neighbours
/// stay in cache across the factors: the small factors then cost no memory
/// traffic and close large factors share theirs.
constexpr std::size_t kBlock = 2048;

/// The unit of work shared among threads: a chunk of this many indices of
/// one segment, for every factor. Its sums are kept apart and added in chunk
/// order, so the result is the same for any number of threads.
constexpr std::size_t kChunk = 128 * kBlock;

/// What one segment needs of every factor: the kernel's term count on the
/// stored values (0 when the segment is too short for that m).
struct SegmentPlan {
  const double* p = nullptr;        ///< the segment's first stored value
  std::vector<std::size_t> count;   ///< per factor
  std::size_t longest = 0;          ///< max of count
};

/// Pools every segment's squared second differences for every factor into
/// `pooled` (same order as `ms`), the chunks shared among `threads` threads.
void pool_segments(const double* base, const std::vector<Segment>& segs, const std::vector<std::uint64_t>& ms,
                   bool implicit_zero, unsigned threads, std::vector<Pooled>& pooled) {
  std::vector<SegmentPlan> plans(segs.size());
  struct Chunk {
    std::size_t segment = 0;
    std::size_t begin = 0;
  };
  std::vector<Chunk> chunks;
  for (std::size_t si = 0; si < segs.size(); ++si) {
    const Segment& s = segs[si];
    SegmentPlan& plan = plans[si];
    const std::size_t n = phase_points(s, implicit_zero);
    plan.p = base + s.begin;
    plan.count.assign(ms.size(), 0);
    for (std::size_t j = 0; j < ms.size(); ++j) {
      const auto m = static_cast<std::size_t>(ms[j]);
      if (n < 2 * m + 1) continue;
      pooled[j].terms += n - 2 * m;
      plan.count[j] = implicit_zero ? s.size - 2 * m : n - 2 * m;
      if (implicit_zero) {
        // Logical phase [0, p0, p1, ...]: the i = 0 term involves x_0 = 0.
        const double d = plan.p[2 * m - 1] - 2.0 * plan.p[m - 1];
        pooled[j].sum += d * d;
      }
      plan.longest = std::max(plan.longest, plan.count[j]);
    }
    for (std::size_t b = 0; b < plan.longest; b += kChunk) chunks.push_back({si, b});
  }
  const std::size_t nf = ms.size();
  std::vector<double> partial(chunks.size() * nf, 0.0);
  parallel_for(chunks.size(), thread_count(threads, chunks.size()), [&](std::size_t c) {
    const SegmentPlan& plan = plans[chunks[c].segment];
    const std::size_t begin = chunks[c].begin;
    const std::size_t end = std::min(begin + kChunk, plan.longest);
    double* out = partial.data() + c * nf;
    for (std::size_t b = begin; b < end; b += kBlock) {
      for (std::size_t j = 0; j < nf; ++j) {
        if (plan.count[j] <= b) continue;
        const std::size_t len = std::min(kBlock, plan.count[j] - b);
        out[j] += second_difference_sum(plan.p + b, len, static_cast<std::size_t>(ms[j]));
      }
    }
  });
  for (std::size_t c = 0; c < chunks.size(); ++c)
    for (std::size_t j = 0; j < nf; ++j) pooled[j].sum += partial[c * nf + j];
}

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

/// Splits at non-finite values (counting them) and sums each segment, in
/// one pass: four values at a time while all four are finite (x - x is 0
/// exactly for finite x, NaN otherwise), four partial sums.
std::vector<Segment> split_finite(std::span<const double> v, std::size_t& non_finite) {
  std::vector<Segment> segs;
  const std::size_t n = v.size();
  const double* p = v.data();
  std::size_t i = 0;
  while (i < n) {
    if (!std::isfinite(p[i])) {
      ++non_finite;
      ++i;
      continue;
    }
    Segment cur;
    cur.begin = i;
    double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
    while (i + 4 <= n) {
      const double x0 = p[i], x1 = p[i + 1], x2 = p[i + 2], x3 = p[i + 3];
      if (!(((x0 - x0) + (x1 - x1)) + ((x2 - x2) + (x3 - x3)) == 0.0)) break;
      a0 += x0;
      a1 += x1;
      a2 += x2;
      a3 += x3;
      i += 4;
    }
    while (i < n && std::isfinite(p[i])) a0 += p[i++];
    cur.size = i - cur.begin;
    cur.sum = (a0 + a1) + (a2 + a3);
    segs.push_back(cur);
  }
  return segs;
}

/// Local log-log slope at point i: a weighted least-squares line through the
/// points within a factor kSlopeSpan of its tau on either side (at least one
/// neighbour each side where there is one), each weighted by its number of
/// independent tau-length intervals (terms / m), so that the few noisy
/// points at the longest taus move the slope little. -0.5 when the window
/// holds one tau only.
constexpr double kSlopeSpan = 4.0;

double local_slope(const std::vector<AllanPoint>& pts, std::size_t i) {
  const std::size_t np = pts.size();
  std::size_t lo = i, hi = i;
  while (lo > 0 && (lo == i || pts[lo - 1].tau_s >= pts[i].tau_s / kSlopeSpan)) --lo;
  while (hi + 1 < np && (hi == i || pts[hi + 1].tau_s <= pts[i].tau_s * kSlopeSpan)) ++hi;
  double sw = 0, sx = 0, sy = 0;
  for (std::size_t j = lo; j <= hi; ++j) {
    if (!(pts[j].adev_dps > 0.0)) continue;
    const double w = static_cast<double>(pts[j].terms) / static_cast<double>(pts[j].m);
    sw += w;
    sx += w * std::log(pts[j].tau_s);
    sy += w * std::log(pts[j].adev_dps);
  }
  if (!(sw > 0.0)) return -0.5;
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (std::size_t j = lo; j <= hi; ++j) {
    if (!(pts[j].adev_dps > 0.0)) continue;
    const double w = static_cast<double>(pts[j].terms) / static_cast<double>(pts[j].m);
    const double dx = std::log(pts[j].tau_s) - mx;
    sxx += w * dx * dx;
    sxy += w * dx * (std::log(pts[j].adev_dps) - my);
  }
  if (!(sxx > 0.0)) return -0.5;
  return sxy / sxx;
}

/// The noise type of every point from the curve itself (AllanOptions::auto_noise):
///  1. the type each smoothed local slope points to (local_slope);
///  2. a type that differs from both its neighbours while they agree takes
///     theirs (no lone jumps);
///  3. white phase noise only at the short end: the ADEV of a sum of
///     power-law noises has a log-log slope that never decreases with tau
///     (ln sigma^2 is a log-sum-exp of linear functions of ln tau, so
///     convex), and -1 is the steepest any of them has, so once a longer
///     noise type has shown, a later "white phase" is a chance slope of the
///     noisy long taus, read as white rate instead. (Its EDF, about n/2 at
///     every tau, would otherwise swamp a fit with a few such points.)
void identify_noise(std::vector<AllanPoint>& pts) {
  const std::size_t np = pts.size();
  std::vector<PowerLawNoise> raw(np);
  for (std::size_t i = 0; i < np; ++i) raw[i] = noise_from_adev_slope(local_slope(pts, i));
  for (std::size_t i = 0; i < np; ++i) {
    pts[i].noise = raw[i];
    if (i > 0 && i + 1 < np && raw[i - 1] == raw[i + 1]) pts[i].noise = raw[i - 1];
  }
  bool past_phase = false;
  for (AllanPoint& p : pts) {
    if (p.noise != PowerLawNoise::white_phase)
      past_phase = true;
    else if (past_phase)
      p.noise = PowerLawNoise::white_rate;
  }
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
/// implicit_zero) inside `base`.
Result<AllanCurve> compute(const double* base, std::vector<Segment> segs, bool implicit_zero, double tau0_s,
                           const AllanOptions& options, AllanCurve curve) {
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
  const std::size_t np = curve.points.size();
  if (options.auto_noise) identify_noise(curve.points);
  for (std::size_t i = 0; i < np; ++i) {
    AllanPoint& pt = curve.points[i];
    if (!options.auto_noise) pt.noise = options.noise;
    double edf = 0;
    for (const Segment& s : used) edf += allan_edf(phase_points(s, implicit_zero), pt.m, pt.noise);
    pt.edf = edf;
    const double tail = std::min(options.confidence, 1.0 - options.confidence) / 2.0;
    auto chi_lo = chi2_quantile(tail, edf);
    auto chi_hi = chi2_quantile(1.0 - tail, edf);
    if (!chi_lo || !chi_hi || !(*chi_lo > 0.0)) {
      pt.ci_low_dps = 0.0;
      pt.ci_high_dps = std::numeric_limits<double>::infinity();
    } else {
      pt.ci_low_dps = pt.adev_dps * std::sqrt(edf / *chi_hi);
      pt.ci_high_dps = pt.adev_dps * std::sqrt(edf / *chi_lo);
    }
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
/// double sums, about four times faster than one chain.
void integrate_in_place(std::span<double> v, const std::vector<Segment>& segs, double tau0_s) {
  for (const Segment& s : segs) {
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
  }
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
/// Returns false, with the buffer untouched, when a value is not finite
/// (the caller then splits the series into segments).
bool integrate_finite_in_place(std::span<double> v, double tau0_s, unsigned threads, Segment& whole) {
  double* p = v.data();
  const std::size_t n = v.size();
  const std::size_t pieces = (n + kPiece - 1) / kPiece;
  auto piece_len = [&](std::size_t q) { return std::min(kPiece, n - q * kPiece); };
  std::vector<PieceScan> scans(pieces);
  parallel_for(pieces, thread_count(threads, pieces / 4),
               [&](std::size_t q) { scans[q] = scan_piece(p + q * kPiece, piece_len(q)); });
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

// --- incomplete gamma ---------------------------------------------------------

/// x^a e^{-x} / Gamma(a), computed without the cancellation of
/// a ln x - x - lgamma(a) when a is large: with lambda = x / a it is
/// sqrt(a / 2 pi) e^{-a (lambda - 1 - ln lambda)} / Gamma*(a), Gamma*(a) =
/// e^{1/(12a) - 1/(360a^3) + 1/(1260a^5)} (Stirling, exact to 1e-16 for a >= 10).
double gamma_prefactor(double a, double x, double gln) {
  if (a < 10.0) return std::exp(-x + a * std::log(x) - gln);
  const double lm1 = x / a - 1.0;
  const double d = lm1 > -0.5 && lm1 < 1.0 ? lm1 - std::log1p(lm1) : x / a - 1.0 - std::log(x / a);
  const double a2 = a * a;
  const double stirling = 1.0 / (12.0 * a) - 1.0 / (360.0 * a * a2) + 1.0 / (1260.0 * a * a2 * a2);
  return std::sqrt(a / (2.0 * std::numbers::pi)) * std::exp(-a * d - stirling);
}

double gamma_p_series(double a, double x, double gln) {
  double ap = a, del = 1.0 / a, sum = del;
  const int max_iter = 1000 + static_cast<int>(20.0 * std::sqrt(a));
  for (int n = 0; n < max_iter; ++n) {
    ap += 1.0;
    del *= x / ap;
    sum += del;
    if (std::fabs(del) < std::fabs(sum) * 1e-16) break;
  }
  return sum * gamma_prefactor(a, x, gln);
}

double gamma_q_fraction(double a, double x, double gln) {
  // Modified Lentz evaluation of the continued fraction for Q(a, x).
  const double tiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / tiny, d = 1.0 / b, h = d;
  const int max_iter = 1000 + static_cast<int>(20.0 * std::sqrt(a));
  for (int i = 1; i < max_iter; ++i) {
    const double an = -static_cast<double>(i) * (static_cast<double>(i) - a);
    b += 2.0;
    d = an * d + b;
    if (std::fabs(d) < tiny) d = tiny;
    c = b + an / c;
    if (std::fabs(c) < tiny) c = tiny;
    d = 1.0 / d;
    const double del = d * c;
    h *= del;
    if (std::fabs(del - 1.0) < 1e-16) break;
  }
  return gamma_prefactor(a, x, gln) * h;
}

}  // namespace

namespace {

/// P(a, x) for large a by Temme's uniform asymptotic expansion (DLMF 8.12.3,
/// 8.12.9-10): P = erfc(-eta sqrt(a/2)) / 2 - R, R = e^{-a eta^2/2} /
/// sqrt(2 pi a) (c0 + c1 / a), lambda = x / a, eta^2 / 2 = lambda - 1 -
/// ln lambda. The next term is O(a^-2) relative to R: about 1e-13 of P for
/// a > 1e5. (The series and continued fraction need O(sqrt a) terms there.)
double gamma_p_temme(double a, double x) {
  const double lambda = x / a;
  const double lm1 = lambda - 1.0;
  // lambda - 1 - ln(lambda), accurate near lambda = 1.
  const double half_eta2 = lm1 - std::log1p(lm1);
  const double eta = std::copysign(std::sqrt(2.0 * std::max(0.0, half_eta2)), lm1);
  double c0 = 0, c1 = 0;
  if (std::fabs(lm1) < 1e-3) {
    c0 = -1.0 / 3.0 + eta / 12.0 - 2.0 * eta * eta / 135.0;
    c1 = -1.0 / 540.0 - eta / 288.0;
  } else {
    c0 = 1.0 / lm1 - 1.0 / eta;
    c1 = 1.0 / (eta * eta * eta) - 1.0 / (lm1 * lm1 * lm1) - 1.0 / (lm1 * lm1) - 1.0 / (12.0 * lm1);
  }
  const double r = std::exp(-a * half_eta2) / std::sqrt(2.0 * std::numbers::pi * a) * (c0 + c1 / a);
  return 0.5 * std::erfc(-eta * std::sqrt(a / 2.0)) - r;
}

}  // namespace

double regularized_gamma_p(double a, double x) noexcept {
  if (!(a > 0.0) || !(x >= 0.0) || !std::isfinite(a)) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0.0) return 0.0;
  if (std::isinf(x)) return 1.0;
  if (a > 1e5) return gamma_p_temme(a, x);
  const double gln = std::lgamma(a);
  if (x < a + 1.0) return gamma_p_series(a, x, gln);
  return 1.0 - gamma_q_fraction(a, x, gln);
}

Result<double> chi2_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0))
    return make_error(Errc::invalid_argument, fmt::format("chi2 quantile: p must be in (0, 1), got {}", p));
  if (!(dof > 0.0) || !std::isfinite(dof))
    return make_error(Errc::invalid_argument,
                      fmt::format("chi2 quantile: dof must be finite and > 0, got {}", dof));
  // Inverse of P(a, x) = p with a = dof/2, then chi2 = 2x: Halley iterations
  // from a Wilson-Hilferty start (Numerical Recipes 3rd ed., 6.2.1).
  const double a = dof / 2.0;
  const double a1 = a - 1.0;
  const double gln = std::lgamma(a);
  double lna1 = 0, afac = 0, x = 0;
  if (a > 1.0) {
    lna1 = std::log(a1);
    afac = std::exp(a1 * (lna1 - 1.0) - gln);
    const double pp = p < 0.5 ? p : 1.0 - p;
    const double t = std::sqrt(-2.0 * std::log(pp));
    double z = (2.30753 + t * 0.27061) / (1.0 + t * (0.99229 + t * 0.04481)) - t;
    if (p < 0.5) z = -z;
    x = std::max(1e-3, a * std::pow(1.0 - 1.0 / (9.0 * a) - z / (3.0 * std::sqrt(a)), 3));
  } else {
    const double t = 1.0 - a * (0.253 + a * 0.12);
    x = p < t ? std::pow(p / t, 1.0 / a) : 1.0 - std::log(1.0 - (p - t) / (1.0 - t));
  }
  for (int j = 0; j < 100; ++j) {
    if (x <= 0.0) break;
    const double err = regularized_gamma_p(a, x) - p;
    const double dens = a > 1.0 ? afac * std::exp(-(x - a1) + a1 * (std::log(x) - lna1))
                                : std::exp(-x + a1 * std::log(x) - gln);
    if (!(dens > 0.0) || !std::isfinite(dens)) break;
    const double u = err / dens;
    const double t = u / (1.0 - 0.5 * std::min(1.0, u * (a1 / x - 1.0)));
    x -= t;
    if (x <= 0.0) x = 0.5 * (x + t);
    if (std::fabs(t) < 1e-14 * x) break;
  }
  if (!(x > 0.0) || !std::isfinite(x))
    return make_error(Errc::invalid_argument,
                      fmt::format("chi2 quantile did not converge for p = {}, dof = {}", p, dof));
  return 2.0 * x;
}

PowerLawNoise noise_from_adev_slope(double slope) noexcept {
  if (slope <= -0.75) return PowerLawNoise::white_phase;
  if (slope < -0.25) return PowerLawNoise::white_rate;
  if (slope < 0.25) return PowerLawNoise::flicker_rate;
  return PowerLawNoise::random_walk_rate;
}

double allan_edf(std::size_t points, std::uint64_t m_int, PowerLawNoise noise) noexcept {
  if (m_int == 0 || points < 2 * m_int + 1) return 0.0;
  const double n = static_cast<double>(points);
  const double m = static_cast<double>(m_int);
  double edf = 0;
  switch (noise) {
    case PowerLawNoise::white_phase:
      edf = (n + 1.0) * (n - 2.0 * m) / (2.0 * (n - m));
      break;
    case PowerLawNoise::white_rate:
      edf = (3.0 * (n - 1.0) / (2.0 * m) - 2.0 * (n - 2.0) / n) * (4.0 * m * m / (4.0 * m * m + 5.0));
      break;
    case PowerLawNoise::flicker_phase: {
      const double a = (n - 1.0) / (2.0 * m);
      const double b = (2.0 * m + 1.0) * (n - 1.0) / 4.0;
      edf = std::exp(std::sqrt(std::log(a) * std::log(b)));
      break;
    }
    case PowerLawNoise::flicker_rate:
      edf = m_int == 1 ? 2.0 * (n - 2.0) / (2.3 * n - 4.9) : 5.0 * n * n / (4.0 * m * (n + 3.0 * m));
      break;
    case PowerLawNoise::random_walk_rate: {
      const double a = (n - 2.0) / (m * (n - 3.0) * (n - 3.0));
      edf = a * ((n - 1.0) * (n - 1.0) - 3.0 * m * (n - 1.0) + 4.0 * m * m);
      break;
    }
  }
  // The table's formulas break down for the shortest series (e.g. n = 3 for
  // random-walk noise divides by zero): fall back to one degree of freedom.
  if (!std::isfinite(edf) || edf <= 0.0) edf = 1.0;
  return edf;
}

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
  if (!integrate_finite_in_place(rate_dps, tau0_s, options.threads, segs[0])) {
    // NaN or inf inside: split into segments and integrate each (serially).
    // A rate segment of one sample still gives 2 phase points: too short.
    segs = split_finite(rate_dps, curve.non_finite);
    integrate_in_place(rate_dps, segs, tau0_s);
  }
  return compute(rate_dps.data(), std::move(segs), true, tau0_s, options, std::move(curve));
}

Result<AllanCurve> allan_from_rate(std::span<const double> rate_dps, double tau0_s,
                                   const AllanOptions& options) {
  if (auto r = check_tau0(tau0_s); !r) return r.error();
  if (auto r = check_options(options); !r) return r.error();
  std::vector<double> copy(rate_dps.begin(), rate_dps.end());
  return allan_from_rate_in_place(copy, tau0_s, options);
}

Result<AllanCurve> allan_from_angle(std::span<const double> angle_deg, double tau0_s,
                                    const AllanOptions& options) {
  if (auto r = check_tau0(tau0_s); !r) return r.error();
  if (auto r = check_options(options); !r) return r.error();
  AllanCurve curve;
  std::vector<Segment> segs = split_finite(angle_deg, curve.non_finite);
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
