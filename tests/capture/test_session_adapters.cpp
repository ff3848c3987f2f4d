// test_session_adapters.cpp: the Session against a device behind a USB
// adapter's timing (docs/rig.md, "USB adapters"): an FTDI chip at its 16 ms
// latency timer hands every reply to the PC only at its next timer tick, so
// most replies of the paper's 15 ms / 10 ms protocol arrive after their
// window. No late paper reply may ever be taken for a later request's.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>
#include <vector>

#include "session.h"
#include "sim.h"

namespace gyro::capture {
namespace {

using namespace std::chrono_literals;
using sim::FakeDevice;
using sim::FakeHost;

// Moves every pending delivery to the next tick of a latency timer of
// `period` (ticking at multiples of it), keeping their order.
void hold_until_tick(FakeDevice& dev, Duration period) {
  std::multimap<Time, std::vector<std::uint8_t>> held;
  for (auto& [t, bytes] : dev.pending) {
    // Ticks at phase + k * period; a phase off the 1 ms grid of the requests.
    const auto phase = std::chrono::nanoseconds(500us).count();
    const auto ticks = (t.count() - phase + period.count() - 1) / period.count();
    held.emplace(Time{phase + ticks * period.count()}, std::move(bytes));
  }
  dev.pending = std::move(held);
}

SessionConfig run_of(int readings, FrameChoice frame) {
  SessionConfig c;
  c.samples = {10};
  c.rounds = 1;
  c.readings = readings;
  c.frame = frame;
  c.max_consecutive_timeouts = 1000;
  return c;
}

// Every reading holds the value the device answered to the request sent at
// the reading's t_s (counted from the request reading 0 answers).
int readings_at_the_wrong_time(const sim::RecordedRun& run, const FakeDevice& dev) {
  if (run.readings.empty()) return 0;
  std::optional<Time> first;
  for (const auto& [t, yaw] : dev.yaw_by_request)
    if (yaw == run.readings[0].yaw_deg) first = t;
  if (!first) return static_cast<int>(run.readings.size());
  int wrong = 0;
  for (const auto& r : run.readings) {
    const auto it =
        dev.yaw_by_request.find(*first + Duration{std::llround((r.t_s - run.readings[0].t_s) * 1e9)});
    if (it == dev.yaw_by_request.end() || it->second != r.yaw_deg) ++wrong;
  }
  return wrong;
}

void ftdi_case(FrameChoice frame, int& wrong, SessionStats& st, std::size_t& rows) {
  FakeHost host;
  FakeDevice dev;
  dev.latency = 1ms;  // the request's USB frame, the UART both ways, the firmware
  host.device = [&](std::span<const std::uint8_t> b) {
    dev.on_receive(b, host.now);
    hold_until_tick(dev, 16ms);
  };
  Session s(run_of(100, frame), host);
  sim::run(s, host, dev, Time{120s});
  st = s.stats();
  wrong = 0;
  rows = 0;
  for (const auto& run : host.runs) {
    wrong += readings_at_the_wrong_time(run, dev);
    rows += run.readings.size();
  }
}

TEST(SessionOnFtdi16, PaperFrameNeverTakesALateReply) {
  int wrong = 0;
  SessionStats st;
  std::size_t rows = 0;
  ftdi_case(FrameChoice::paper, wrong, st, rows);
  // Most replies miss their window; the late ones the window rules catch
  // (flushed before the next request, or a second frame in one window).
  EXPECT_GT(st.timeouts, 30u);
  EXPECT_GT(st.stale_replies, 0u);
  EXPECT_EQ(rows, 100u);
  std::printf("paper on ftdi:16: %zu rows, %llu requests, %llu timeouts, %llu stale replies\n", rows,
              static_cast<unsigned long long>(st.requests), static_cast<unsigned long long>(st.timeouts),
              static_cast<unsigned long long>(st.stale_replies));
  EXPECT_EQ(wrong, 0) << rows << " rows, " << st.timeouts << " timeouts, " << st.stale_replies
                      << " stale replies";
}

// The extended frame's seq is learned from the run's first reply. Behind a
// 16 ms FTDI that reply answers the request before it: learned from it, the
// seq would accept every later reply one window late, a whole run of rows
// one interval off. A window with no request tells a late reply from a lost
// one; late, the run is cut (and the campaign gives up), never written at
// the wrong time.
TEST(SessionOnFtdi16, ExtendedFrameNeverTakesALateReply) {
  int wrong = 0;
  SessionStats st;
  std::size_t rows = 0;
  ftdi_case(FrameChoice::extended, wrong, st, rows);
  EXPECT_GT(st.out_of_step, 0u);  // the late replies were seen, and the runs cut
  EXPECT_EQ(wrong, 0) << rows << " rows, " << st.timeouts << " timeouts, " << st.stale_replies
                      << " stale replies, " << st.out_of_step << " runs out of step";
}

// A lost first reply on an ideal link: the window without a request stays
// quiet, the seq learned stands, and the run goes on with every later row.
TEST(SessionOnIdealLink, LostFirstReplyCostsOneRowNotTheRun) {
  FakeHost host;
  FakeDevice dev;
  dev.latency = 1ms;
  int requests = 0;
  host.device = [&](std::span<const std::uint8_t> b) {
    dev.on_receive(b, host.now);
    if (b.size() == 1 && b[0] == wire::kRequestExtended && ++requests == 1) dev.pending.clear();  // lost
  };
  Session s(run_of(50, FrameChoice::extended), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].readings.size(), 50u);
  EXPECT_EQ(readings_at_the_wrong_time(host.runs[0], dev), 0);
  EXPECT_EQ(s.stats().out_of_step, 0u);
}

}  // namespace
}  // namespace gyro::capture
