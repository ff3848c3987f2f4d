// parallel_for.h (internal): work items shared among threads, with results
// that do not depend on the thread count (each item writes only its own
// outputs; the caller combines them in item order). Used by the Allan
// deviation's kernel and its rate integration.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <system_error>
#include <thread>
#include <vector>

namespace gyro::detail {

/// The number of threads `requested` means (0: one per hardware thread),
/// never more than `items` (work items) and never 0.
inline unsigned thread_count(unsigned requested, std::size_t items) {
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

}  // namespace gyro::detail
