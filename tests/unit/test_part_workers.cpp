// test_part_workers.cpp: the CSV reader's helper threads (libgyro/src/
// part_workers.h): every item once per round, and a task beside the items.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "part_workers.h"

namespace {

using gyro::detail::PartWorkers;

TEST(PartWorkers, EveryItemOfEveryRoundRunsOnceWithTheTaskBeside) {
  for (const unsigned helpers : {0u, 1u, 3u}) {
    PartWorkers workers(helpers);
    for (int round = 0; round < 50; ++round) {
      std::vector<int> done(37, 0);
      int beside = 0;
      workers.run(
          done.size(), [&](std::size_t k) noexcept { ++done[k]; }, [&] { ++beside; });
      EXPECT_EQ(done, std::vector<int>(done.size(), 1)) << helpers << " " << round;
      EXPECT_EQ(beside, 1);
    }
  }
}

TEST(PartWorkers, WhatTheTaskBesideThrowsComesAfterEveryItemIsDone) {
  // The helpers call `work` until the round is over: run() must not leave
  // (and `work` go out of scope) before, even when the task beside throws.
  PartWorkers workers(1);
  std::vector<std::atomic<int>> done(200);
  bool thrown = false;
  try {
    workers.run(
        done.size(),
        [&](std::size_t k) noexcept {
          std::this_thread::sleep_for(std::chrono::microseconds(20));  // still busy when beside throws
          done[k].fetch_add(1);
        },
        [] { throw std::runtime_error("beside"); });
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_STREQ(e.what(), "beside");
  }
  EXPECT_TRUE(thrown);
  for (std::size_t k = 0; k < done.size(); ++k) EXPECT_EQ(done[k].load(), 1) << k;
  // And the workers still serve the next round.
  std::vector<int> again(10, 0);
  workers.run(again.size(), [&](std::size_t k) noexcept { ++again[k]; });
  EXPECT_EQ(again, std::vector<int>(again.size(), 1));
}

}  // namespace
