// The Allan deviation's kernel (adev_kernel.h): 4-wide vectors, blocks that
// stay in cache across the factors, chunks shared among threads.
#include "adev_kernel.h"

#include <algorithm>
#include <cstring>

#include "adev_simd.h"
#include "parallel_for.h"

namespace gyro::detail {
namespace {

// The kernel sum_{k=0}^{count-1} (p[k+2m] - 2 p[k+m] + p[k])^2, 16 terms a
// step in four 4-wide accumulators (and the clones of adev_simd.h). Term k
// goes to partial sum k mod 16, and the partial sums are added as
// ((T0 + T1) + (T2 + T3)) + ((T4 + T5) + (T6 + T7)) with T_j = s_j + s_{j+8}:
// the sums of the 8-wide version this replaces, bit for bit. (GCC kept
// that version's 8-wide vectors on the stack on AVX2 machines, at twice
// the time.)
GYRO_ALLAN_CLONES
double second_difference_sum(const double* p, std::size_t count, std::size_t m) {
  const double* p1 = p + m;
  const double* p2 = p + 2 * m;
  // Named accumulators, not an array: an array indexed in an inner loop was
  // kept in memory, and every add then waited on a store.
  v4d acc0 = {0, 0, 0, 0}, acc1 = acc0, acc2 = acc0, acc3 = acc0;
  const v4d two = {2, 2, 2, 2};
  // One vector of terms into `acc` (a lambda by reference, inlined: a vector
  // argument or result would change the baseline's ABI).
  auto add = [&](v4d& acc, std::size_t k) {
    v4d x0, x1, x2;
    std::memcpy(&x0, p + k, sizeof x0);
    std::memcpy(&x1, p1 + k, sizeof x1);
    std::memcpy(&x2, p2 + k, sizeof x2);
    const v4d d = (x2 + x0) - two * x1;
    acc += d * d;
  };
  std::size_t k = 0;
  for (; k + 16 <= count; k += 16) {
    add(acc0, k);
    add(acc1, k + 4);
    add(acc2, k + 8);
    add(acc3, k + 12);
  }
  const v4d low = acc0 + acc2, high = acc1 + acc3;  // T0..T3, T4..T7
  double sum = ((low[0] + low[1]) + (low[2] + low[3])) + ((high[0] + high[1]) + (high[2] + high[3]));
  for (; k < count; ++k) {
    const double d = (p2[k] + p[k]) - 2.0 * p1[k];
    sum += d * d;
  }
  return sum;
}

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
  const double* p = nullptr;       ///< the segment's first stored value
  std::vector<std::size_t> count;  ///< per factor
  std::size_t longest = 0;         ///< max of count
};

}  // namespace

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

}  // namespace gyro::detail
