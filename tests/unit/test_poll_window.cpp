// Tests of gyro/poll_window.h: the poll path's reply window. Each test drives
// one window by hand (open, the replies, close) and checks the exact outcome
// and counters: the extended frame's seq rules (stale by seq across the wrap
// at 65536, a newer seq taken, timeouts counted by the device too, out of
// step), the first-reply probe, the live paper frame held until the window
// closes, the device clock unwrapped across 2^32 us, and what is no reading.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdint>
#include <string>

#include "gyro/poll_window.h"

namespace w = gyro::wire;

namespace {

using gyro::PollEvent;
using gyro::PollSlot;
using gyro::PollWindow;
using std::chrono::milliseconds;
using std::chrono::nanoseconds;

constexpr std::uint16_t kHalfNaN = 0x7E00;    // binary16 quiet NaN (the device calibrating)
constexpr std::uint16_t kHalfInf = 0x7C00;    // binary16 +infinity
constexpr std::uint16_t kHalfOne = 0x3C00;    // 1.0
constexpr std::uint16_t kHalfThird = 0x3555;  // 0.333251953125 exactly

gyro::Frame ext(std::uint16_t seq, std::uint32_t t_us = 0, std::int32_t yaw_udeg = 0,
                std::uint8_t flags = 0) {
  return w::ExtendedFrame{seq, t_us, yaw_udeg, flags};
}
gyro::Frame paper(std::uint16_t yaw_binary16) { return w::PaperFrame{yaw_binary16}; }

// Slot k of a 15 ms schedule that starts at 1 s.
nanoseconds slot(int k) { return milliseconds(1000) + milliseconds(15) * k; }

PollWindow extended_run(bool live = true, int max_timeouts = 40) {
  PollWindow win({.live = live, .max_consecutive_timeouts = max_timeouts});
  win.begin_run(true);
  return win;
}

PollWindow paper_run(bool live) {
  PollWindow win({.live = live, .max_consecutive_timeouts = 40});
  win.begin_run(false);
  return win;
}

// Opens slot k (a request) and feeds one reply; returns its outcome.
gyro::PollOutcome exchange(PollWindow& win, int k, const gyro::Frame& reply) {
  EXPECT_EQ(win.open(slot(k)), PollSlot::request);
  return win.on_reply(reply);
}

TEST(PollWindow, ExtendedReplyIsAReadingWithItsTimes) {
  PollWindow win = extended_run();
  EXPECT_FALSE(win.is_open());
  auto r = exchange(win, 0, ext(100, 5'000'000, -2'500'000));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(r.reading.seq, 0u);
  EXPECT_EQ(r.reading.t_s, 0.0);
  EXPECT_DOUBLE_EQ(r.reading.yaw_deg, -2.5);
  ASSERT_TRUE(r.reading.t_dev_s.has_value());
  EXPECT_EQ(*r.reading.t_dev_s, 0.0);

  r = exchange(win, 1, ext(101, 5'015'250, 1));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.seq, 1u);
  EXPECT_DOUBLE_EQ(r.reading.t_s, 0.015);         // the request's time, not the reply's
  EXPECT_DOUBLE_EQ(*r.reading.t_dev_s, 0.01525);  // the device's own clock
  EXPECT_DOUBLE_EQ(r.reading.yaw_deg, 1e-6);
  EXPECT_EQ(win.counts().stale_replies, 0u);
  EXPECT_EQ(win.counts().timeouts, 0u);
}

TEST(PollWindow, OlderSeqIsStaleAndTheWindowStaysOpen) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(100)).event, PollEvent::reading);
  EXPECT_EQ(exchange(win, 1, ext(100)).event, PollEvent::stale);  // expected 101
  EXPECT_TRUE(win.is_open());
  EXPECT_EQ(win.on_reply(ext(99)).event, PollEvent::stale);
  EXPECT_EQ(win.counts().stale_replies, 2u);
  const auto r = win.on_reply(ext(101, 0, 7'000'000));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.seq, 1u);
  EXPECT_DOUBLE_EQ(r.reading.yaw_deg, 7.0);
  EXPECT_DOUBLE_EQ(r.reading.t_s, 0.015);
}

TEST(PollWindow, SeqComparesModulo65536) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(65535)).event, PollEvent::reading);
  // Expected 0 now: 65535 is one behind it, not 65535 ahead.
  EXPECT_EQ(exchange(win, 1, ext(65535)).event, PollEvent::stale);
  EXPECT_EQ(win.on_reply(ext(65000)).event, PollEvent::stale);
  EXPECT_EQ(win.on_reply(ext(0)).event, PollEvent::reading);
  // Expected 1: 32768 behind reads as older (int16 -32768), 32767 ahead as newer.
  EXPECT_EQ(exchange(win, 2, ext(32769)).event, PollEvent::stale);
  EXPECT_EQ(win.on_reply(ext(32768)).event, PollEvent::reading);
  EXPECT_EQ(win.counts().stale_replies, 3u);
}

TEST(PollWindow, NewerSeqIsTakenAndBecomesTheReference) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(65534)).event, PollEvent::reading);
  // Replies 65535 and 0 were lost on the line: 1 is taken, across the wrap.
  ASSERT_EQ(exchange(win, 1, ext(1)).event, PollEvent::reading);
  EXPECT_EQ(exchange(win, 2, ext(0)).event, PollEvent::stale);
  EXPECT_EQ(win.on_reply(ext(1)).event, PollEvent::stale);
  EXPECT_EQ(win.on_reply(ext(2)).event, PollEvent::reading);
}

TEST(PollWindow, TimeoutCountsTheReplyTheDeviceSent) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(10)).event, PollEvent::reading);
  ASSERT_EQ(win.open(slot(1)), PollSlot::request);
  EXPECT_EQ(win.close().event, PollEvent::timeout);
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(win.counts().timeouts, 1u);
  EXPECT_EQ(win.counts().consecutive_timeouts, 1);
  // The reply to slot 1 (seq 11) arrives in slot 2's window: stale.
  EXPECT_EQ(exchange(win, 2, ext(11)).event, PollEvent::stale);
  const auto r = win.on_reply(ext(12));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.seq, 1u);
  EXPECT_DOUBLE_EQ(r.reading.t_s, 0.030);
  EXPECT_EQ(win.counts().consecutive_timeouts, 0);
  EXPECT_EQ(win.counts().timeouts, 1u);
}

TEST(PollWindow, OutOfStepAfterKOutOfStepWindowsOfOneLag) {
  ASSERT_EQ(gyro::kOutOfStepWindows, 8);
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(100)).event, PollEvent::reading);
  // The device never got one request: every reply is one behind.
  std::uint16_t expected = 101;
  for (int k = 1; k <= gyro::kOutOfStepWindows; ++k) {
    ASSERT_EQ(exchange(win, k, ext(static_cast<std::uint16_t>(expected - 1))).event, PollEvent::stale) << k;
    const auto out = win.close();
    ++expected;
    if (k < gyro::kOutOfStepWindows) {
      EXPECT_EQ(out.event, PollEvent::timeout) << k;
      EXPECT_EQ(win.counts().out_of_step, 0u);
    } else {
      EXPECT_EQ(out.event, PollEvent::out_of_step);
      EXPECT_EQ(
          out.reason,
          "the device's replies stay 1 behind the requests (8 windows in a row with only stale replies: "
          "a request it never got, or replies slower than the interval)");
    }
  }
  EXPECT_EQ(win.counts().out_of_step, 1u);
  EXPECT_EQ(win.counts().stale_replies, 8u);
  EXPECT_EQ(win.counts().timeouts, 8u);
}

TEST(PollWindow, MixedLagsOrAQuietWindowRestartTheStreak) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(100)).event, PollEvent::reading);
  std::uint16_t expected = 101;
  int k = 1;
  auto stale_only_window = [&](int lags) {
    ASSERT_EQ(win.open(slot(k++)), PollSlot::request);
    for (int lag = 1; lag <= lags; ++lag) {
      ASSERT_EQ(win.on_reply(ext(static_cast<std::uint16_t>(expected - lag))).event, PollEvent::stale);
    }
    ASSERT_EQ(win.close().event, PollEvent::timeout);
    ++expected;
  };
  for (int i = 0; i < gyro::kOutOfStepWindows - 1; ++i) stale_only_window(1);
  stale_only_window(2);  // lags 1 and 2: mixed, the streak starts over
  for (int i = 0; i < gyro::kOutOfStepWindows - 1; ++i) stale_only_window(1);
  ASSERT_EQ(win.open(slot(k++)), PollSlot::request);
  EXPECT_EQ(win.close().event, PollEvent::timeout);  // quiet: the streak starts over too
  for (int i = 0; i < gyro::kOutOfStepWindows - 1; ++i) stale_only_window(1);
  EXPECT_EQ(win.counts().out_of_step, 0u);
  ASSERT_EQ(win.open(slot(k++)), PollSlot::request);
  ASSERT_EQ(win.on_reply(ext(static_cast<std::uint16_t>(expected - 1))).event, PollEvent::stale);
  EXPECT_EQ(win.close().event, PollEvent::out_of_step);
}

TEST(PollWindow, StoppedAnsweringAfterMaxConsecutiveTimeouts) {
  PollWindow win = extended_run(true, 3);
  ASSERT_EQ(exchange(win, 0, ext(1)).event, PollEvent::reading);
  for (int k = 1; k <= 2; ++k) {
    ASSERT_EQ(win.open(slot(k)), PollSlot::request);
    EXPECT_EQ(win.close().event, PollEvent::timeout);
  }
  ASSERT_EQ(win.open(slot(3)), PollSlot::request);
  const auto out = win.close();
  EXPECT_EQ(out.event, PollEvent::stopped_answering);
  EXPECT_EQ(out.reason, "the device stopped answering (3 requests in a row without a reply)");
  EXPECT_EQ(win.counts().consecutive_timeouts, 3);
}

// The run's first reply after timed-out windows: not taken, the next slot is
// a probe with no request.
PollWindow probed_run() {
  PollWindow win = extended_run();
  EXPECT_EQ(win.open(slot(0)), PollSlot::request);
  EXPECT_EQ(win.close().event, PollEvent::timeout);
  EXPECT_EQ(exchange(win, 1, ext(50)).event, PollEvent::probe_next);
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(win.counts().consecutive_timeouts, 0);
  return win;
}

TEST(PollWindow, FirstReplyAfterTimeoutsIsProbedAndAReplyInTheProbeIsLate) {
  PollWindow win = probed_run();
  ASSERT_EQ(win.open(slot(2)), PollSlot::probe);
  const auto out = win.on_reply(ext(51));
  EXPECT_EQ(out.event, PollEvent::replies_late);
  EXPECT_EQ(out.reason,
            "a reply came in a window with no request: the device's replies arrive later than the reply "
            "window (a USB adapter's latency timer, or a slow link)");
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(win.counts().stale_replies, 1u);
  EXPECT_EQ(win.counts().out_of_step, 1u);
  EXPECT_EQ(win.counts().invalid_replies, 0u);
}

TEST(PollWindow, QuietProbeKeepsTheRunAndTheNextReplyIsItsFirstReading) {
  PollWindow win = probed_run();
  ASSERT_EQ(win.open(slot(2)), PollSlot::probe);
  EXPECT_EQ(win.close().event, PollEvent::probe_quiet);
  EXPECT_EQ(win.counts().timeouts, 1u);  // the probe slot is no timeout
  EXPECT_EQ(win.counts().out_of_step, 0u);
  const auto r = exchange(win, 3, ext(51, 777));
  ASSERT_EQ(r.event, PollEvent::reading);  // seq 50 was on time: 51 is expected
  EXPECT_EQ(r.reading.seq, 0u);
  EXPECT_EQ(r.reading.t_s, 0.0);
  EXPECT_EQ(*r.reading.t_dev_s, 0.0);
}

TEST(PollWindow, StaleBytesAfterTheProbeWasDecidedProveTheRepliesLate) {
  PollWindow win = extended_run();
  win.on_stale_bytes(11);  // before the decision: no proof of anything
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  ASSERT_EQ(win.close().event, PollEvent::timeout);
  ASSERT_EQ(exchange(win, 1, ext(50)).event, PollEvent::probe_next);
  win.on_stale_bytes(0);  // nothing flushed: still no proof
  PollWindow quiet = win;
  ASSERT_EQ(quiet.open(slot(2)), PollSlot::probe);
  EXPECT_EQ(quiet.close().event, PollEvent::probe_quiet);

  win.on_stale_bytes(11);  // the late reply, flushed before the probe slot's turn
  ASSERT_EQ(win.open(slot(2)), PollSlot::probe);
  EXPECT_EQ(win.close().event, PollEvent::replies_late);
  EXPECT_EQ(win.counts().out_of_step, 1u);
  EXPECT_EQ(win.counts().stale_replies, 0u);
}

TEST(PollWindow, ReplayTakesTheFirstReplyAfterTimeouts) {
  PollWindow win = extended_run(/*live=*/false);
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  ASSERT_EQ(win.close().event, PollEvent::timeout);
  const auto r = exchange(win, 1, ext(50));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(win.open(slot(2)), PollSlot::request);
}

TEST(PollWindow, BeginRunForgetsTheSeqAndTheFirstReading) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(100, 1000)).event, PollEvent::reading);
  ASSERT_EQ(exchange(win, 1, ext(101, 2000)).event, PollEvent::reading);
  win.begin_run(true);  // the device restarted: it counts from 0 again
  const auto r = exchange(win, 7, ext(0, 5));
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.seq, 0u);
  EXPECT_EQ(r.reading.t_s, 0.0);
  EXPECT_EQ(*r.reading.t_dev_s, 0.0);
}

TEST(PollWindow, DeviceClockUnwrapsAcross2To32Microseconds) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(1, 0xFFFF0000u)).event, PollEvent::reading);
  auto r = exchange(win, 1, ext(2, 0x00010000u));  // micros() wrapped
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_DOUBLE_EQ(*r.reading.t_dev_s, 0.131072);
  // Steps of 3e9 us: the total passes 2^32 us (71.6 minutes) twice.
  std::uint32_t t = 0x00010000u;
  for (int k = 2; k <= 4; ++k) {
    t += 3'000'000'000u;
    r = exchange(win, k, ext(static_cast<std::uint16_t>(k + 1), t));
    ASSERT_EQ(r.event, PollEvent::reading);
  }
  EXPECT_DOUBLE_EQ(*r.reading.t_dev_s, 0.131072 + 9000.0);
}

TEST(PollWindow, PaperReplyIsHeldUntilTheWindowCloses) {
  PollWindow win = paper_run(true);
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  EXPECT_EQ(win.on_reply(paper(kHalfOne)).event, PollEvent::held);
  EXPECT_TRUE(win.is_open());
  auto r = win.close();
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.yaw_deg, 1.0);
  EXPECT_FALSE(r.reading.t_dev_s.has_value());
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(win.counts().timeouts, 0u);

  // A second paper frame in one window: the first was a late reply.
  ASSERT_EQ(win.open(slot(1)), PollSlot::request);
  EXPECT_EQ(win.on_reply(paper(kHalfOne)).event, PollEvent::held);
  EXPECT_EQ(win.on_reply(paper(kHalfThird)).event, PollEvent::held);
  EXPECT_EQ(win.counts().stale_replies, 1u);
  r = win.close();
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.yaw_deg, 0.333251953125);
  EXPECT_EQ(r.reading.seq, 1u);
  EXPECT_DOUBLE_EQ(r.reading.t_s, 0.015);

  // A quiet paper window is a timeout.
  ASSERT_EQ(win.open(slot(2)), PollSlot::request);
  EXPECT_EQ(win.close().event, PollEvent::timeout);
  EXPECT_EQ(win.counts().timeouts, 1u);
}

TEST(PollWindow, ReplayedPaperReplyIsTakenAtOnce) {
  PollWindow win = paper_run(false);
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  const auto r = win.on_reply(paper(0xBC00));  // -1.0
  ASSERT_EQ(r.event, PollEvent::reading);
  EXPECT_EQ(r.reading.yaw_deg, -1.0);
  EXPECT_FALSE(win.is_open());
}

TEST(PollWindow, PaperNaNIsInvalidUntilTheFirstReadingThenARestart) {
  PollWindow win = paper_run(false);
  EXPECT_EQ(exchange(win, 0, paper(kHalfNaN)).event, PollEvent::invalid);  // still calibrating
  EXPECT_FALSE(win.is_open());
  EXPECT_EQ(exchange(win, 1, paper(kHalfInf)).event, PollEvent::invalid);  // out of binary16's range
  EXPECT_EQ(win.counts().invalid_replies, 2u);
  ASSERT_EQ(exchange(win, 2, paper(kHalfOne)).event, PollEvent::reading);
  EXPECT_EQ(exchange(win, 3, paper(kHalfInf)).event, PollEvent::invalid);
  const auto out = exchange(win, 4, paper(kHalfNaN));
  EXPECT_EQ(out.event, PollEvent::device_restarted);
  EXPECT_EQ(out.reason, "the device restarted (NaN replies: calibrating)");
  EXPECT_EQ(win.counts().invalid_replies, 4u);
}

TEST(PollWindow, ExtendedFlagsAreNoReading) {
  PollWindow win = extended_run();
  EXPECT_EQ(exchange(win, 0, ext(1, 0, 0, w::kFlagCalibrating)).event, PollEvent::invalid);
  EXPECT_EQ(exchange(win, 1, ext(2, 0, 0, w::kFlagUncalibrated)).event, PollEvent::invalid);
  EXPECT_EQ(exchange(win, 2, ext(3, 0, 0, w::kFlagYawSaturated)).event, PollEvent::invalid);
  EXPECT_EQ(win.counts().invalid_replies, 3u);
  ASSERT_EQ(exchange(win, 3, ext(4)).event, PollEvent::reading);
  EXPECT_EQ(exchange(win, 4, ext(5, 0, 0, w::kFlagYawSaturated)).event, PollEvent::invalid);

  auto out = exchange(win, 5, ext(6, 0, 0, w::kFlagUncalibrated));
  EXPECT_EQ(out.event, PollEvent::device_restarted);
  EXPECT_EQ(out.reason, "the device restarted (calibrating / uncalibrated flag)");
  out = exchange(win, 6, ext(7, 0, 0, w::kFlagCalibrating | w::kFlagWatchdogReset));
  EXPECT_EQ(out.event, PollEvent::device_restarted);
  EXPECT_EQ(out.reason, "the device restarted after a watchdog reset (its firmware hung)");
  EXPECT_EQ(win.counts().invalid_replies, 6u);
}

TEST(PollWindow, SensorFaultEvenBeforeTheFirstReading) {
  PollWindow win = extended_run();
  const auto out = exchange(win, 0, ext(1, 0, 0, w::kFlagSensorFault | w::kFlagCalibrating));
  EXPECT_EQ(out.event, PollEvent::sensor_fault);
  EXPECT_EQ(out.reason, "the device reports a sensor fault (I2C)");
  EXPECT_EQ(win.counts().invalid_replies, 1u);
}

TEST(PollWindow, AFlaggedReplyIsNeverStale) {
  PollWindow win = extended_run();
  ASSERT_EQ(exchange(win, 0, ext(100)).event, PollEvent::reading);
  // The device restarted and counts from 0: seq 0 is "older" than 101, but a
  // restart flag is never a late reply of this run.
  EXPECT_EQ(exchange(win, 1, ext(0, 0, 0, w::kFlagCalibrating)).event, PollEvent::device_restarted);
  EXPECT_EQ(win.counts().stale_replies, 0u);
  // A saturated reply carries no alarm: judged by its seq.
  win.begin_run(true);
  ASSERT_EQ(exchange(win, 0, ext(100)).event, PollEvent::reading);
  EXPECT_EQ(exchange(win, 1, ext(99, 0, 0, w::kFlagYawSaturated)).event, PollEvent::stale);
}

TEST(PollWindow, OtherFramesAreNotReplies) {
  PollWindow win = extended_run();
  EXPECT_EQ(win.on_reply(ext(1)).event, PollEvent::not_a_reply);  // no window open
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  EXPECT_EQ(win.on_reply(paper(kHalfOne)).event, PollEvent::not_a_reply);  // an extended run
  EXPECT_EQ(win.on_reply(w::AckFrame{}).event, PollEvent::not_a_reply);
  EXPECT_TRUE(win.is_open());
  EXPECT_EQ(win.on_reply(ext(1)).event, PollEvent::reading);

  PollWindow paper_win = paper_run(true);
  ASSERT_EQ(paper_win.open(slot(0)), PollSlot::request);
  EXPECT_EQ(paper_win.on_reply(ext(1)).event, PollEvent::not_a_reply);
  EXPECT_TRUE(paper_win.is_open());
}

TEST(PollWindow, AbandonDropsTheHeldReply) {
  PollWindow win = paper_run(true);
  ASSERT_EQ(win.open(slot(0)), PollSlot::request);
  ASSERT_EQ(win.on_reply(paper(kHalfOne)).event, PollEvent::held);
  win.abandon();
  EXPECT_FALSE(win.is_open());
  ASSERT_EQ(win.open(slot(1)), PollSlot::request);
  EXPECT_EQ(win.close().event, PollEvent::timeout);  // nothing held over
}

}  // namespace
