// Streaming M4 decimation (see gyro/decimate.h).
#include "gyro/decimate.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace gyro {

MinMaxDecimator::MinMaxDecimator(std::size_t max_points) noexcept
    : max_buckets_(std::max<std::size_t>(2, (std::max<std::size_t>(max_points, 8) / 4) & ~std::size_t{1})) {
  buckets_.reserve(max_buckets_);
}

void MinMaxDecimator::add(double x, double y) {
  if (!std::isfinite(x) || !std::isfinite(y)) {
    ++skipped_;
    return;
  }
  const Kept k{count_++, {x, y}};
  // A full last bucket opens a new one; at the limit the buckets merge in
  // pairs first (compact), so the width doubles only when the count would
  // pass max_buckets_, and each add() is O(1) amortised.
  if (buckets_.empty() || buckets_.back().size == width_) {
    if (buckets_.size() == max_buckets_) compact();
    buckets_.push_back(Bucket{k, k, k, k, 1});
    return;
  }
  Bucket& b = buckets_.back();
  b.last = k;
  ++b.size;
  if (y < b.min.p.y) b.min = k;  // strict: ties keep the earliest
  if (y > b.max.p.y) b.max = k;
}

void MinMaxDecimator::compact() {
  // Called only when every bucket is full and their count (even) is at the
  // limit: pairs merge into full buckets of twice the width. The merge is
  // exact (the first of the pair's first, the last of its last, the min of
  // the two minima, the max of the two maxima), so after n points the
  // buckets are those of M4 at width_ whatever the order of the doublings.
  std::size_t out = 0;
  for (std::size_t i = 0; i + 1 < buckets_.size(); i += 2) {
    const Bucket& a = buckets_[i];
    const Bucket& b = buckets_[i + 1];
    Bucket m{a.first, b.last, b.min.p.y < a.min.p.y ? b.min : a.min, b.max.p.y > a.max.p.y ? b.max : a.max,
             a.size + b.size};
    buckets_[out++] = m;
  }
  buckets_.resize(out);
  width_ *= 2;
}

std::vector<XYPoint> MinMaxDecimator::points() const {
  std::vector<XYPoint> out;
  out.reserve(buckets_.size() * 4);
  for (const Bucket& b : buckets_) {
    std::array<const Kept*, 4> roles{&b.first, &b.min, &b.max, &b.last};
    std::sort(roles.begin(), roles.end(), [](const Kept* l, const Kept* r) { return l->index < r->index; });
    for (std::size_t i = 0; i < roles.size(); ++i) {
      if (i > 0 && roles[i]->index == roles[i - 1]->index) continue;
      out.push_back(roles[i]->p);
    }
  }
  return out;
}

}  // namespace gyro
