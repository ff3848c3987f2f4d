// The Allan deviation's sums straight from the rate (adev_rate_kernel.h):
// window differences advanced sample by sample in four lanes of 8-wide
// vectors, restarted from checkpoints every block, chunks shared among
// threads.
#include "adev_rate_kernel.h"

#include <algorithm>
#include <cstring>

#include "adev_simd.h"
#include "parallel_for.h"

namespace gyro::detail {
namespace {

/// Samples between checkpoints of the running sum.
constexpr std::size_t kCheck = 128;
/// Terms computed from one start (taken from the checkpoints), the bound on
/// how far rounding can carry along D.
constexpr std::size_t kBlock = 2048;
/// The unit of work shared among threads: this many terms of one segment,
/// for every factor; their sums are added in order (same result for any
/// thread count).
constexpr std::size_t kChunk = 64 * kBlock;

/// sum_{i<n} (y_i - c), four partial sums.
double sum_minus(const double* y, std::size_t n, double c) {
  double a0 = 0, a1 = 0, a2 = 0, a3 = 0;
  // The whole quads, then the tail from n4: written with two bounds, since
  // GCC 12 at -O3 warns (-Waggressive-loop-optimizations) on a tail loop
  // that continues the quads' counter once n is a constant.
  const std::size_t n4 = n - n % 4;
  for (std::size_t i = 0; i < n4; i += 4) {
    a0 += y[i] - c;
    a1 += y[i + 1] - c;
    a2 += y[i + 2] - c;
    a3 += y[i + 3] - c;
  }
  for (std::size_t i = n4; i < n; ++i) a0 += y[i] - c;
  return (a0 + a1) + (a2 + a3);
}

/// One segment: its values, mean and checkpoints, and its term count per factor.
struct RatePlan {
  const double* y = nullptr;
  std::size_t size = 0;
  double mean = 0;
  std::vector<double> check;       ///< check[k] = sum_{i < k kCheck} (y_i - mean)
  std::vector<std::size_t> count;  ///< terms per factor (0: too short)
  std::size_t longest = 0;         ///< max of count
};

void build_checkpoints(RatePlan& p, unsigned threads) {
  const std::size_t blocks = p.size / kCheck;
  std::vector<double> sums(blocks);
  constexpr std::size_t kPer = 128;  // checkpoint blocks per work item
  const std::size_t items = (blocks + kPer - 1) / kPer;
  parallel_for(items, thread_count(threads, items / 4), [&](std::size_t w) {
    const std::size_t end = std::min(blocks, (w + 1) * kPer);
    for (std::size_t k = w * kPer; k < end; ++k) sums[k] = sum_minus(p.y + k * kCheck, kCheck, p.mean);
  });
  p.check.assign(blocks + 1, 0.0);
  for (std::size_t k = 0; k < blocks; ++k) p.check[k + 1] = p.check[k] + sums[k];
}

/// The mean-removed running sum P_j = sum_{i<j} (y_i - mean), from the nearer checkpoint.
double phase_at(const RatePlan& p, std::size_t j) {
  const std::size_t k = j / kCheck;
  const std::size_t lo = k * kCheck;
  if (j - lo <= kCheck / 2 || k + 1 >= p.check.size())
    return p.check[k] + sum_minus(p.y + lo, j - lo, p.mean);
  return p.check[k + 1] - sum_minus(p.y + j, lo + kCheck - j, p.mean);
}

// sum_{t=1}^{steps} D_t^2 with D_0 = d0 and D_{t+1} = D_t + u_t. The steps
// are cut into four contiguous lanes (four independent dependency chains);
// each lane's start is d0 plus the steps before it, summed first.
GYRO_ALLAN_CLONES
double window_difference_sum(const double* y, std::size_t steps, std::size_t m, double d0) {
  const double* y1 = y + m;
  const double* y2 = y + 2 * m;
  // u_k = (y_{k+2m} - y_{k+m}) - (y_{k+m} - y_k), eight at a time: the
  // differences of neighbours first, so that a large common offset cancels
  // exactly before anything small is added. (Lambdas with references, not
  // functions: a vector argument or result would change the baseline's ABI.)
  auto step_at = [&](v8d& u, std::size_t k) {
    v8d x0, x1, x2;
    std::memcpy(&x0, y + k, sizeof x0);
    std::memcpy(&x1, y1 + k, sizeof x1);
    std::memcpy(&x2, y2 + k, sizeof x2);
    u = (x2 - x1) - (x1 - x0);
  };
  auto lane_sum = [](const v8d& v) {
    return ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
  };
  // Eight steps of one lane: D_{k+1..k+8} = carry + the running sum of
  // u_k..u_{k+7} (an in-register prefix sum), their squares added to acc,
  // and carry becomes D_{k+8} in every element.
  const v8d zero = {0, 0, 0, 0, 0, 0, 0, 0};
  auto advance = [&](v8d& carry, v8d& acc, std::size_t k) {
    v8d u;
    step_at(u, k);
    u += __builtin_shufflevector(zero, u, 0, 8, 9, 10, 11, 12, 13, 14);
    u += __builtin_shufflevector(zero, u, 0, 1, 8, 9, 10, 11, 12, 13);
    u += __builtin_shufflevector(zero, u, 0, 1, 2, 3, 8, 9, 10, 11);
    const v8d d = carry + u;
    acc += d * d;
    carry = __builtin_shufflevector(d, d, 7, 7, 7, 7, 7, 7, 7, 7);
  };
  const std::size_t q = (steps / 32) * 8;  // steps per lane, a multiple of 8
  // The sums of the first three lanes' steps, side by side (three chains).
  v8d a0 = {0, 0, 0, 0, 0, 0, 0, 0}, a1 = a0, a2 = a0;
  for (std::size_t k = 0; k < q; k += 8) {
    v8d u;
    step_at(u, k);
    a0 += u;
    step_at(u, k + q);
    a1 += u;
    step_at(u, k + 2 * q);
    a2 += u;
  }
  double start[4] = {d0, 0, 0, 0};
  start[1] = start[0] + lane_sum(a0);
  start[2] = start[1] + lane_sum(a1);
  start[3] = start[2] + lane_sum(a2);
  v8d c0 = {0, 0, 0, 0, 0, 0, 0, 0}, c1 = c0, c2 = c0, c3 = c0;
  c0 += start[0];
  c1 += start[1];
  c2 += start[2];
  c3 += start[3];
  v8d s0 = {0, 0, 0, 0, 0, 0, 0, 0}, s1 = s0, s2 = s0, s3 = s0;
  for (std::size_t k = 0; k < q; k += 8) {
    advance(c0, s0, k);
    advance(c1, s1, k + q);
    advance(c2, s2, k + 2 * q);
    advance(c3, s3, k + 3 * q);
  }
  double sum = lane_sum((s0 + s1) + (s2 + s3));
  double d = q > 0 ? c3[0] : d0;
  for (std::size_t k = 4 * q; k < steps; ++k) {
    d += (y2[k] - y1[k]) - (y1[k] - y[k]);
    sum += d * d;
  }
  return sum;
}

// The same for four factors at once, over the same steps: one lane each
// (four independent chains, no sums to find the lanes' starts first), the
// values at k loaded once for all four. out[f] = the sum of factor m[f].
GYRO_ALLAN_CLONES
void window_difference_sums4(const double* y, std::size_t steps, const std::size_t* m, const double* d0,
                             double* out) {
  const double* p1[4] = {y + m[0], y + m[1], y + m[2], y + m[3]};
  const double* p2[4] = {y + 2 * m[0], y + 2 * m[1], y + 2 * m[2], y + 2 * m[3]};
  const v8d zero = {0, 0, 0, 0, 0, 0, 0, 0};
  // As advance() above, with u from this factor's pointers and the shared x0.
  auto advance = [&](v8d& carry, v8d& acc, const v8d& x0, const double* q1, const double* q2, std::size_t k) {
    v8d x1, x2;
    std::memcpy(&x1, q1 + k, sizeof x1);
    std::memcpy(&x2, q2 + k, sizeof x2);
    v8d u = (x2 - x1) - (x1 - x0);
    u += __builtin_shufflevector(zero, u, 0, 8, 9, 10, 11, 12, 13, 14);
    u += __builtin_shufflevector(zero, u, 0, 1, 8, 9, 10, 11, 12, 13);
    u += __builtin_shufflevector(zero, u, 0, 1, 2, 3, 8, 9, 10, 11);
    const v8d d = carry + u;
    acc += d * d;
    carry = __builtin_shufflevector(d, d, 7, 7, 7, 7, 7, 7, 7, 7);
  };
  v8d c0 = zero + d0[0], c1 = zero + d0[1], c2 = zero + d0[2], c3 = zero + d0[3];
  v8d s0 = zero, s1 = zero, s2 = zero, s3 = zero;
  const std::size_t whole = (steps / 8) * 8;
  for (std::size_t k = 0; k < whole; k += 8) {
    v8d x0;
    std::memcpy(&x0, y + k, sizeof x0);
    advance(c0, s0, x0, p1[0], p2[0], k);
    advance(c1, s1, x0, p1[1], p2[1], k);
    advance(c2, s2, x0, p1[2], p2[2], k);
    advance(c3, s3, x0, p1[3], p2[3], k);
  }
  const double last[4] = {c0[0], c1[0], c2[0], c3[0]};
  const v8d* sums[4] = {&s0, &s1, &s2, &s3};
  for (std::size_t f = 0; f < 4; ++f) {
    const v8d& v = *sums[f];
    double sum = ((v[0] + v[1]) + (v[2] + v[3])) + ((v[4] + v[5]) + (v[6] + v[7]));
    double d = last[f];
    for (std::size_t k = whole; k < steps; ++k) {
      d += (p2[f][k] - p1[f][k]) - (p1[f][k] - y[k]);
      sum += d * d;
    }
    out[f] = sum;
  }
}

/// D_b of factor m from the checkpoints.
double start_at(const RatePlan& p, std::size_t b, std::size_t m) {
  const double x0 = phase_at(p, b), x1 = phase_at(p, b + m), x2 = phase_at(p, b + 2 * m);
  return (x2 - x1) - (x1 - x0);
}

/// sum of D_t^2 for the terms [b, b + len) of factor m, D_b from the checkpoints.
double block_sum(const RatePlan& p, std::size_t b, std::size_t len, std::size_t m) {
  const double d0 = start_at(p, b, m);
  return d0 * d0 + window_difference_sum(p.y + b, len - 1, m, d0);
}

/// The same for the four factors m[0..3] over a whole block each, added to out[0..3].
void block_sums4(const RatePlan& p, std::size_t b, const std::size_t* m, double* out) {
  double d0[4], sums[4];
  for (std::size_t f = 0; f < 4; ++f) d0[f] = start_at(p, b, m[f]);
  window_difference_sums4(p.y + b, kBlock - 1, m, d0, sums);
  for (std::size_t f = 0; f < 4; ++f) out[f] += d0[f] * d0[f] + sums[f];
}

}  // namespace
void pool_rate_segments(const double* base, const std::vector<Segment>& segs,
                        const std::vector<std::uint64_t>& ms, double tau0_s, unsigned threads,
                        std::vector<Pooled>& pooled) {
  std::vector<RatePlan> plans(segs.size());
  struct Chunk {
    std::size_t segment = 0;
    std::size_t begin = 0;
  };
  std::vector<Chunk> chunks;
  for (std::size_t si = 0; si < segs.size(); ++si) {
    const Segment& s = segs[si];
    RatePlan& plan = plans[si];
    plan.y = base + s.begin;
    plan.size = s.size;
    plan.mean = s.size > 0 ? s.sum / static_cast<double>(s.size) : 0.0;
    plan.count.assign(ms.size(), 0);
    for (std::size_t j = 0; j < ms.size(); ++j) {
      const auto m = static_cast<std::size_t>(ms[j]);
      if (s.size < 2 * m) continue;  // n = size + 1 phase points < 2m + 1
      plan.count[j] = s.size - 2 * m + 1;
      pooled[j].terms += plan.count[j];
      plan.longest = std::max(plan.longest, plan.count[j]);
    }
    if (plan.longest == 0) continue;
    build_checkpoints(plan, threads);
    for (std::size_t b = 0; b < plan.longest; b += kChunk) chunks.push_back({si, b});
  }
  const std::size_t nf = ms.size();
  std::vector<double> partial(chunks.size() * nf, 0.0);
  parallel_for(chunks.size(), thread_count(threads, chunks.size()), [&](std::size_t c) {
    const RatePlan& plan = plans[chunks[c].segment];
    const std::size_t begin = chunks[c].begin;
    const std::size_t end = std::min(begin + kChunk, plan.longest);
    double* out = partial.data() + c * nf;
    for (std::size_t b = begin; b < end; b += kBlock) {
      // Four factors at a time while all four have a whole block here (the
      // counts fall as m grows), the rest one by one.
      std::size_t j = 0;
      while (j < nf && plan.count[j] > b) {
        if (j + 4 <= nf && plan.count[j + 3] >= b + kBlock) {
          const std::size_t m4[4] = {static_cast<std::size_t>(ms[j]), static_cast<std::size_t>(ms[j + 1]),
                                     static_cast<std::size_t>(ms[j + 2]),
                                     static_cast<std::size_t>(ms[j + 3])};
          block_sums4(plan, b, m4, out + j);
          j += 4;
          continue;
        }
        const std::size_t len = std::min(kBlock, plan.count[j] - b);
        out[j] += block_sum(plan, b, len, static_cast<std::size_t>(ms[j]));
        ++j;
      }
    }
  });
  const double scale = tau0_s * tau0_s;
  for (std::size_t j = 0; j < nf; ++j) {
    double sum = 0;
    for (std::size_t c = 0; c < chunks.size(); ++c) sum += partial[c * nf + j];
    pooled[j].sum += scale * sum;
  }
}

}  // namespace gyro::detail
