// part_workers.h (internal): helper threads that stay up for the whole read
// and take the parts of one round after another (the CSV reader's row
// parts, csv_table_reader.h). Unlike parallel_for, which starts and joins
// its threads on every call, a round here never waits for a helper the
// machine has not scheduled yet: the calling thread takes every part no
// helper has claimed, and waits only for parts in progress.
//
//   PartWorkers workers(1);                       // one helper beside the caller
//   workers.run(parts, [&](std::size_t k) noexcept { parse(part[k]); });
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace gyro::detail {

class PartWorkers {
 public:
  /// Starts up to `helpers` threads (fewer when the system cannot start
  /// them: the caller then does their share).
  explicit PartWorkers(unsigned helpers) {
    try {
      for (unsigned k = 0; k < helpers; ++k) threads_.emplace_back([this] { serve(); });
    } catch (const std::system_error&) {
      // Fewer helpers: the rounds are shared by those running.
    }
  }
  PartWorkers(const PartWorkers&) = delete;
  PartWorkers& operator=(const PartWorkers&) = delete;
  ~PartWorkers() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
  }  // the jthreads join here

  /// Calls work(k) for every k in [0, items), on this thread and the
  /// helpers; returns when every call has returned. `work` must not throw
  /// and writes only item k's outputs. `beside`, when given, runs first on
  /// this thread while the helpers take items (work that needs none of
  /// them, e.g. handing out the previous round's results); this thread
  /// then takes the items left. What `beside` throws is rethrown once every
  /// item is done (the helpers use `work` until then).
  void run(std::size_t items, const std::function<void(std::size_t)>& work,
           const std::function<void()>& beside = {}) {
    auto round = std::make_shared<Round>();
    round->items = items;
    round->work = &work;
    if (!threads_.empty()) {
      {
        std::lock_guard lock(mutex_);
        current_ = round;
        ++generation_;
      }
      start_.notify_all();
    }
    std::exception_ptr beside_failed;
    if (beside) {
      try {
        beside();
      } catch (...) {
        beside_failed = std::current_exception();
      }
    }
    drain(*round);
    {
      std::unique_lock lock(round->mutex);
      round->finished.wait(lock, [&] { return round->done.load(std::memory_order_acquire) == round->items; });
    }
    if (beside_failed) std::rethrow_exception(beside_failed);
  }

 private:
  struct Round {
    std::size_t items = 0;
    const std::function<void(std::size_t)>* work = nullptr;
    std::atomic<std::size_t> next{0};
    std::atomic<std::size_t> done{0};
    std::mutex mutex;
    std::condition_variable finished;
  };

  // Takes the round's next items until none is left. A helper that comes to
  // a round already over claims nothing (next is past items), so `work`,
  // which lives on the caller's stack during run(), is never called late.
  static void drain(Round& round) {
    for (std::size_t k = round.next.fetch_add(1, std::memory_order_relaxed); k < round.items;
         k = round.next.fetch_add(1, std::memory_order_relaxed)) {
      (*round.work)(k);
      if (round.done.fetch_add(1, std::memory_order_acq_rel) + 1 == round.items) {
        std::lock_guard lock(round.mutex);
        round.finished.notify_all();
      }
    }
  }

  void serve() {
    std::uint64_t seen = 0;
    for (;;) {
      std::shared_ptr<Round> round;
      {
        std::unique_lock lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
        round = current_;
      }
      drain(*round);
    }
  }

  std::mutex mutex_;
  std::condition_variable start_;
  std::shared_ptr<Round> current_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  std::vector<std::jthread> threads_;  // last: joined before the members they use go
};

}  // namespace gyro::detail
