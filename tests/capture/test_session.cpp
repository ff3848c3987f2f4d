// Session (the campaign state machine) and PollSchedule, with a fake clock
// and a fake device (sim.h).
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <cmath>

#include "live_view.h"
#include "options.h"
#include "schedule.h"
#include "session.h"
#include "sim.h"
#include "stillness.h"

namespace gyro::capture {
namespace {

using namespace std::chrono_literals;
using sim::FakeDevice;
using sim::FakeHost;

SessionConfig small_config() {
  SessionConfig c;
  c.samples = {10, 100};
  c.rounds = 2;
  c.readings = 20;
  return c;
}

// One run of N = 10 (one round) of `readings` readings, the rest as small_config().
SessionConfig one_run(int readings) {
  auto c = small_config();
  c.samples = {10};
  c.rounds = 1;
  c.readings = readings;
  return c;
}

// The yaw of every reading of a recorded run, in order.
std::vector<double> logged_yaw(const sim::RecordedRun& run) {
  std::vector<double> logged;
  for (const auto& r : run.readings) logged.push_back(r.yaw_deg);
  return logged;
}

TEST(PollSchedule, DeadlinesAreT0PlusKIntervalsWhateverTheWakeUps) {
  // Setup: a 15 ms schedule woken up late by varying amounts.
  PollSchedule s(Time{1'000'000}, 15ms);
  // Act / check: after each late advance the deadline is still t0 + k*15ms.
  for (int k = 1; k <= 100; ++k) {
    const Time woke = s.deadline() + std::chrono::microseconds((k * 37) % 900);
    EXPECT_EQ(s.advance(woke), 0u);
    EXPECT_EQ(s.deadline(), Time{1'000'000} + 15ms * k) << "slot " << k;
  }
}

TEST(PollSchedule, SkipsSlotsMoreThanAnIntervalOverdue) {
  PollSchedule s(Time{0}, 10ms);
  // Woken 35 ms after slot 0: slots 1, 2 are more than an interval overdue
  // (35-10 = 25, 35-20 = 15 >= 10), slot 3 (30 ms) is 5 ms late: sent.
  EXPECT_EQ(s.advance(Time{35ms}), 2u);
  EXPECT_EQ(s.slot(), 3u);
  EXPECT_EQ(s.deadline(), Time{30ms});
  EXPECT_EQ(s.skipped(), 2u);
}

TEST(Session, OurFirmwareCampaignCalibratesEachNAndPollsOnTheSchedule) {
  // Setup
  FakeHost host;
  FakeDevice dev;
  Session s(small_config(), host);
  // Act: wake-ups 300 us late, like a loaded machine.
  sim::run(s, host, dev, Time{60s}, 300us);
  // Check
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 4u);
  const std::vector<std::pair<int, int>> expected{{10, 1}, {10, 2}, {100, 1}, {100, 2}};
  std::vector<double> logged;
  for (std::size_t i = 0; i < host.runs.size(); ++i) {
    const auto& run = host.runs[i];
    EXPECT_EQ(run.start.samples, expected[i].first);
    EXPECT_EQ(run.start.round, expected[i].second);
    EXPECT_TRUE(run.start.extended);
    ASSERT_EQ(run.readings.size(), 20u);
    EXPECT_EQ(run.completed, std::optional<bool>(true));
    for (std::size_t k = 0; k < run.readings.size(); ++k) {
      EXPECT_EQ(run.readings[k].seq, k);
      // t_s: request times on the drift-free schedule, the first at 0.
      // (each wake-up 300 us late; request 0 goes out on the calibration report)
      EXPECT_NEAR(run.readings[k].t_s, 0.015 * static_cast<double>(k) + (k > 0 ? 0.0003 : 0.0), 1e-9)
          << "run " << i << " k " << k;
      ASSERT_TRUE(run.readings[k].t_dev_s.has_value());
      // The fake device ticks 15000 us per poll, across the u32 wrap.
      EXPECT_NEAR(*run.readings[k].t_dev_s, 0.015 * static_cast<double>(k), 1e-9);
      logged.push_back(run.readings[k].yaw_deg);
    }
    // Metadata from the identify and the calibration frames.
    auto find = [&](const std::string& key) -> std::string {
      for (const auto& [k, v] : run.start.metadata)
        if (k == key) return v;
      return "<absent>";
    };
    EXPECT_EQ(find("interval_ms"), "15");
    EXPECT_EQ(find("firmware"), "gyro-drift 1.0.0");
    EXPECT_EQ(find("frame"), "extended");
    EXPECT_EQ(find("bias_lsb"), "150.000000");
    EXPECT_EQ(find("stillness_sd_lsb"), "9.000");
    EXPECT_EQ(find("bias_dps"), fmt::format("{:.6f}", 150.0 / 131.0));
  }
  EXPECT_EQ(logged, dev.sent_yaw);
  // The recalibrate commands carried each run's N.
  std::vector<int> calibrated;
  for (const auto& [t, bytes] : host.sends)
    if (bytes.size() == wire::kCalibrateCommandSize) calibrated.push_back(wire::get_u16(bytes.data() + 1));
  EXPECT_EQ(calibrated, (std::vector<int>{10, 10, 100, 100}));
  // Input flushed right before every request.
  EXPECT_GE(host.flushes.size(), host.sends.size());
  EXPECT_EQ(s.stats().timeouts, 0u);
  EXPECT_EQ(s.stats().readings, 80u);
}

TEST(Session, RequestTimesStayOnTheScheduleWhenWakeUpsAreLate) {
  FakeHost host;
  FakeDevice dev;
  auto c = one_run(200);
  Session s(c, host);
  sim::run(s, host, dev, Time{60s}, 700us);
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto t = host.poll_times(wire::kRequestExtended);
  ASSERT_EQ(t.size(), 200u);
  // The session's own measure of it: |actual - planned| is 700 us (0 for
  // request 0, sent at once).
  ASSERT_TRUE(s.schedule_error(0.5).has_value());
  EXPECT_EQ(*s.schedule_error(0.5), Duration{700us});
  EXPECT_EQ(*s.schedule_error(0.0), Duration{0});
  EXPECT_EQ(*s.schedule_error(1.0), Duration{700us});
  EXPECT_FALSE(s.schedule_error(1.5).has_value());
  // Each request is 700 us after its planned slot: the error never grows.
  for (std::size_t k = 0; k < t.size(); ++k) {
    // (request 0 goes out at once when the calibration report arrives.)
    const auto planned = t[0] + 15ms * static_cast<std::int64_t>(k) + (k > 0 ? Duration{700us} : Duration{0});
    EXPECT_EQ(t[k], planned) << "request " << k;
  }
}

TEST(Session, PaperFrameIsConfirmedByTheQuietGap) {
  FakeHost host;
  FakeDevice dev;
  auto c = one_run(30);
  c.frame = FrameChoice::paper;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_FALSE(host.runs[0].start.extended);
  std::vector<double> logged;
  for (const auto& r : host.runs[0].readings) {
    EXPECT_FALSE(r.t_dev_s.has_value());
    logged.push_back(r.yaw_deg);
  }
  EXPECT_EQ(logged, dev.sent_yaw);
  EXPECT_EQ(host.poll_times(wire::kRequestPaper).size(), 30u);
}

TEST(Session, MissingRepliesAreTimeoutsAndNeverShiftValues) {
  FakeHost host;
  FakeDevice dev;
  dev.silent = [](int k) { return k % 7 == 3; };
  auto c = one_run(50);
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto& run = host.runs.at(0);
  ASSERT_EQ(run.readings.size(), 50u);
  EXPECT_EQ(logged_yaw(run), dev.sent_yaw);
  const auto requests = host.poll_times(wire::kRequestExtended).size();
  EXPECT_EQ(s.stats().timeouts, requests - 50u);
  EXPECT_GT(s.stats().timeouts, 5u);
  // A timed-out slot shows as a gap in t_s: never two readings 15 ms apart
  // when a reply between them was missing.
  double max_gap = 0;
  for (std::size_t k = 1; k < run.readings.size(); ++k)
    max_gap = std::max(max_gap, run.readings[k].t_s - run.readings[k - 1].t_s);
  EXPECT_NEAR(max_gap, 0.030, 1e-9);
}

TEST(Session, LateRepliesAreStaleAndNeverTakenForTheNextRequest) {
  // Setup: every 4th reply arrives after its window (12 ms after the
  // request, the window is 10 ms) and before the next request at 15 ms.
  FakeHost host;
  FakeDevice dev;
  dev.late = [](int k) { return k % 4 == 1; };
  dev.late_by = 11ms;
  auto c = one_run(40);
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  // Check: the late values are not in the log; everything in it was answered
  // to its own request, in order.
  std::vector<double> on_time;
  for (std::size_t k = 0; k < dev.sent_yaw.size(); ++k)
    if (k % 4 != 1) on_time.push_back(dev.sent_yaw[k]);
  const std::vector<double> logged = logged_yaw(host.runs.at(0));
  ASSERT_EQ(logged.size(), 40u);
  EXPECT_TRUE(std::equal(logged.begin(), logged.end(), on_time.begin()));
  EXPECT_GT(s.stats().stale_bytes, 0u);
  EXPECT_EQ(s.stats().stale_bytes % wire::kExtendedFrameSize, 0u);
  EXPECT_GE(s.stats().timeouts, 10u);
}

// Every reading of `run` is the answer to the request sent at its t_s: the
// request of reading k went out at first + t_s(k), where first is the
// request whose answer reading 0 holds.
void expect_values_at_their_times(const sim::RecordedRun& run, const FakeDevice& dev) {
  ASSERT_FALSE(run.readings.empty());
  std::optional<Time> first;
  for (const auto& [t, yaw] : dev.yaw_by_request)
    if (yaw == run.readings[0].yaw_deg) first = t;
  ASSERT_TRUE(first.has_value()) << "reading 0 was never sent";
  for (const auto& r : run.readings) {
    const Time sent = *first + Duration{std::llround(r.t_s * 1e9)};
    const auto it = dev.yaw_by_request.find(sent);
    ASSERT_NE(it, dev.yaw_by_request.end())
        << "reading " << r.seq << ": no request answered at t_s " << r.t_s;
    EXPECT_EQ(it->second, r.yaw_deg) << "reading " << r.seq << " at t_s " << r.t_s
                                     << " holds another request's value";
  }
}

TEST(Session, LateExtendedReplyInTheNextWindowIsAStaleReplyByItsSeq) {
  // Setup: replies 3, 13, 23 arrive 15.5 ms after their request: 0.5 ms
  // into the next request's window, before that request's own reply (1 ms).
  FakeHost host;
  FakeDevice dev;
  dev.late = [](int k) { return k % 10 == 3; };
  dev.late_by = 14500us;
  Session s(one_run(40), host);
  // Act
  sim::run(s, host, dev, Time{60s});
  // Check: the late values are in no row, every row holds the answer to its
  // own request, each late reply was counted once, and the run went on.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto& run = host.runs.at(0);
  ASSERT_EQ(run.readings.size(), 40u);
  expect_values_at_their_times(run, dev);
  const auto st = s.stats();
  const std::uint64_t late = 5;  // polls 3, 13, 23, 33, 43 of 45 requests
  EXPECT_EQ(st.requests, 40u + late);
  EXPECT_EQ(st.timeouts, late);
  EXPECT_EQ(st.stale_replies, late);
  EXPECT_EQ(st.out_of_step, 0u);
}

TEST(Session, SeqWrapAtSixtyFiveThousandFiveHundredThirtySixIsNoStep) {
  // Setup: the device's seq wraps during the run, and the reply with seq
  // 65535 is the late one (the window after it expects 0).
  FakeHost host;
  FakeDevice dev;
  dev.seq = 65530;
  dev.late = [](int k) { return k == 5 || k == 12; };
  dev.late_by = 14500us;
  Session s(one_run(30), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  expect_values_at_their_times(host.runs.at(0), dev);
  EXPECT_EQ(host.runs.at(0).readings.size(), 30u);
  EXPECT_EQ(s.stats().stale_replies, 2u);
  EXPECT_EQ(s.stats().timeouts, 2u);
}

TEST(Session, ExtendedReplyAfterLostRepliesIsTakenWithItsNewerSeq) {
  // Setup: replies lost on the line (the device counted them): the next
  // reply's seq jumps ahead; it is taken, not dropped.
  FakeHost host;
  FakeDevice dev;
  dev.silent = [](int k) { return k % 9 == 4 || k % 9 == 5; };
  Session s(one_run(40), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  expect_values_at_their_times(host.runs.at(0), dev);
  EXPECT_EQ(s.stats().stale_replies, 0u);
  EXPECT_GT(s.stats().timeouts, 5u);
}

TEST(Session, DeviceSeqBehindForGoodCutsTheRunAndDoesItAgain) {
  // Setup: request 6 never reaches the device, so from then on its replies
  // carry the seq the session expected one window earlier: indistinguishable
  // from replies one interval late.
  FakeHost host;
  FakeDevice dev;
  dev.deaf = [](int k) { return k == 6; };
  Session s(one_run(30), host);
  sim::run(s, host, dev, Time{60s});
  // Check: the first attempt is cut after kOutOfStepWindows stale-only
  // windows, with its 6 good rows; the second attempt is whole; no row of
  // either holds a value at the wrong time.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(false));
  EXPECT_NE(host.runs[0].reason.find("behind the requests"), std::string::npos) << host.runs[0].reason;
  EXPECT_EQ(host.runs[0].readings.size(), 6u);
  expect_values_at_their_times(host.runs[0], dev);
  EXPECT_EQ(host.runs[1].completed, std::optional<bool>(true));
  EXPECT_EQ(host.runs[1].readings.size(), 30u);
  expect_values_at_their_times(host.runs[1], dev);
  const auto st = s.stats();
  EXPECT_EQ(st.out_of_step, 1u);
  EXPECT_EQ(st.stale_replies, static_cast<std::uint64_t>(kOutOfStepWindows));
}

TEST(Session, SensorFaultInARunIsReportedAndTheRunDoneAgain) {
  // Setup: poll 5 answers with the sensor-fault flag (an I2C fault: a
  // sensor holding SDA low). The `C` of the run's next attempt frees the bus
  // and re-initialises the sensor in the firmware.
  FakeHost host;
  FakeDevice dev;
  dev.extended_flags = [](int k) { return k == 5 ? wire::kFlagSensorFault : std::uint8_t{0}; };
  Session s(one_run(30), host);
  sim::run(s, host, dev, Time{60s});
  // Check: reported, the attempt cut with its 5 good rows, the run done again.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(false));
  EXPECT_NE(host.runs[0].reason.find("sensor fault"), std::string::npos) << host.runs[0].reason;
  EXPECT_EQ(host.runs[0].readings.size(), 5u);
  EXPECT_EQ(host.runs[1].completed, std::optional<bool>(true));
  EXPECT_EQ(host.runs[1].readings.size(), 30u);
  bool noted = false;
  for (const auto& n : host.notes) noted = noted || n.find("sensor fault") != std::string::npos;
  EXPECT_TRUE(noted) << "a line in the output";
}

TEST(Session, WatchdogResetIsReportedInTheOutputAndTheMetadata) {
  for (const bool watchdog : {true, false}) {
    SCOPED_TRACE(watchdog);
    FakeHost host;
    FakeDevice dev;
    dev.identity_flags = watchdog ? wire::kFlagWatchdogReset : std::uint8_t{0};
    Session s(one_run(5), host);
    sim::run(s, host, dev, Time{60s});
    ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
    ASSERT_EQ(host.runs.size(), 1u);
    std::string last_reset = "<absent>";
    for (const auto& [k, v] : host.runs[0].start.metadata)
      if (k == "last_reset") last_reset = v;
    EXPECT_EQ(last_reset, watchdog ? "watchdog" : "not the watchdog");
    bool noted = false;
    for (const auto& n : host.notes) noted = noted || n.find("watchdog reset") != std::string::npos;
    EXPECT_EQ(noted, watchdog);
  }
}

TEST(Session, RestartByTheWatchdogSaysSo) {
  FakeHost host;
  FakeDevice dev;
  dev.extended_flags = [](int k) {
    return k == 4 ? static_cast<std::uint8_t>(wire::kFlagUncalibrated | wire::kFlagWatchdogReset)
                  : std::uint8_t{0};
  };
  Session s(one_run(20), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u);
  EXPECT_NE(host.runs[0].reason.find("watchdog"), std::string::npos) << host.runs[0].reason;
}

TEST(Session, SecondPaperFrameInAWindowShowsTheFirstWasLate) {
  // Setup: paper replies 3, 13, 23 arrive 0.5 ms into the next window, before
  // that request's own reply: two frames in one window.
  FakeHost host;
  FakeDevice dev;
  dev.late = [](int k) { return k % 10 == 3; };
  dev.late_by = 14500us;
  auto c = one_run(30);
  c.frame = FrameChoice::paper;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  // Check: the window takes the later frame (its own reply); the late one
  // is a stale reply.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.at(0).readings.size(), 30u);
  expect_values_at_their_times(host.runs.at(0), dev);
  EXPECT_EQ(s.stats().stale_replies, 3u);
  EXPECT_EQ(s.stats().timeouts, 3u);
}

TEST(Session, PollRequestTimeIsTheHostClockWhenItHasOne) {
  // Setup: a host whose clock runs 2 ms ahead of the times the session is
  // called with (as if writing the previous row took 2 ms), and a device
  // answering 11 ms after the call: outside a 10 ms window counted from the
  // call, inside one counted from the real send.
  struct LateClockHost : FakeHost {
    std::optional<Time> clock() override { return now + 2ms; }
  } host;
  FakeDevice dev;
  dev.latency = 11ms;
  Session s(one_run(20), host);
  sim::run(s, host, dev, Time{60s});
  // Check: no timeout; the schedule error is the clock's 2 ms (the first
  // request, sent at once when the calibration report arrives, too).
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  EXPECT_EQ(s.stats().timeouts, 0u);
  EXPECT_EQ(*s.schedule_error(0.5), Duration{2ms});
  EXPECT_EQ(host.runs.at(0).readings.size(), 20u);
}

TEST(Session, ASlowLogOpenDoesNotShiftTheRunsSchedule) {
  // Setup: opening the run's log takes 3 ms (the host's clock runs 3 ms
  // ahead from begin_run until the first request has left), as a slow disk
  // or a sanitizer build does; every later call is on time.
  struct SlowOpenHost : FakeHost {
    Duration lag{0};
    Result<void> begin_run(const RunStart& run) override {
      lag = 3ms;
      return FakeHost::begin_run(run);
    }
    void send(std::span<const std::uint8_t> bytes) override {
      FakeHost::send(bytes);
      lag = Duration{0};
    }
    std::optional<Time> clock() override { return now + lag; }
  } host;
  FakeDevice dev;
  Session s(one_run(20), host);
  sim::run(s, host, dev, Time{60s});
  // Check: slot 0 is the first request's real send time, so every reading
  // is k intervals after the first and no request is off its slot.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto& readings = host.runs.at(0).readings;
  ASSERT_EQ(readings.size(), 20u);
  for (std::size_t k = 0; k < readings.size(); ++k)
    EXPECT_NEAR(readings[k].t_s, 0.015 * static_cast<double>(k), 1e-9) << "reading " << k;
  EXPECT_EQ(*s.schedule_error(1.0), Duration{0});
}

void noisy_line_case(FrameChoice frame, std::uint8_t garbage) {
  // Setup: a line that corrupts every other reply in one of three ways.
  FakeHost host;
  FakeDevice dev;
  dev.garbage = garbage;
  dev.corrupt = [](int k) { return k % 2 == 0 ? (k / 2) % 4 : 0; };
  auto c = one_run(120);
  c.frame = frame;
  Session s(c, host);
  // Act
  sim::run(s, host, dev, Time{60s});
  // Check: every logged value was sent whole, in order; lost replies are
  // timeouts; the glitches are counted.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const std::vector<double> logged = logged_yaw(host.runs.at(0));
  std::size_t j = 0;
  for (double v : logged) {
    while (j < dev.sent_yaw.size() && dev.sent_yaw[j] != v) ++j;
    ASSERT_LT(j, dev.sent_yaw.size()) << "logged " << v << " was never sent whole";
    ++j;
  }
  const auto st = s.stats();
  EXPECT_GT(st.timeouts, 0u);
  EXPECT_GT(st.decoder.skipped_bytes + st.decoder.dropped_bytes + st.stale_bytes, 0u);
  // Garbage before a reply is skipped and the reply still taken: at most the
  // lost-byte and garbage-after replies are missed.
  EXPECT_LE(st.timeouts, st.requests / 4 + 2);
}

TEST(Session, NoisyLineNeverYieldsAWrongPaperValue) {
  noisy_line_case(FrameChoice::paper, 0xA5);
  noisy_line_case(FrameChoice::paper, 0x17);
}
TEST(Session, NoisyLineNeverYieldsAWrongExtendedValue) {
  noisy_line_case(FrameChoice::extended, 0xA6);
  noisy_line_case(FrameChoice::extended, 0x00);
}

TEST(Session, DuplicateRepliesAreCountedNotLogged) {
  FakeHost host;
  FakeDevice dev;
  dev.twice = [](int k) { return k % 3 == 0; };
  auto c = one_run(30);
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const std::vector<double> logged = logged_yaw(host.runs.at(0));
  EXPECT_EQ(logged, dev.sent_yaw);
  EXPECT_EQ(s.stats().stale_bytes, 10u * wire::kExtendedFrameSize);
}

TEST(Session, DeviceThatStopsAnsweringFailsTheRunWithAClearMessage) {
  FakeHost host;
  FakeDevice dev;
  dev.silent = [](int k) { return k >= 25; };
  auto c = one_run(100);
  c.max_consecutive_timeouts = 12;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  EXPECT_EQ(s.outcome(), Outcome::failed);
  EXPECT_NE(s.message().find("stopped answering (12 requests in a row"), std::string::npos) << s.message();
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].readings.size(), 25u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(false));
  EXPECT_EQ(s.stats().timeouts, 12u);
}

TEST(Session, NoIdentifyAnswerFailsAndSuggestsPaperFirmware) {
  FakeHost host;
  FakeDevice dev;
  dev.paper_only = true;
  Session s(small_config(), host);
  sim::run(s, host, dev, Time{60s});
  EXPECT_EQ(s.outcome(), Outcome::failed);
  EXPECT_NE(s.message().find("--paper-firmware"), std::string::npos) << s.message();
  EXPECT_EQ(host.sends.size(), 8u);  // eight identify attempts
  EXPECT_TRUE(host.runs.empty());
}

TEST(Session, PaperFirmwarePromptsPerRunAndSkipsNanWhileCalibrating) {
  FakeDevice dev;
  dev.paper_only = true;
  dev.nan_polls = 9;
  dev.header = 0x5B;
  auto c = small_config();
  c.paper_firmware = true;
  c.header_byte = 0x5B;
  c.request_byte = 0x72;  // 'r'
  c.samples = {10};
  c.rounds = 2;
  c.readings = 15;
  // The fake device knows 0x52 only: translate the configured 'r' for it.
  FakeHost host2;
  FakeDevice dev2 = dev;
  Session s2(c, host2);
  host2.device = [&](std::span<const std::uint8_t> b) {
    const std::uint8_t r = b[0] == 0x72 ? wire::kRequestPaper : 0x00;
    dev2.on_receive(std::span<const std::uint8_t>(&r, 1), host2.now);
  };
  sim::run(s2, host2, dev2, Time{60s});
  ASSERT_EQ(s2.outcome(), Outcome::completed) << s2.message();
  ASSERT_EQ(host2.prompts.size(), 2u);
  EXPECT_NE(host2.prompts[0].find("N = 10"), std::string::npos);
  ASSERT_EQ(host2.runs.size(), 2u);
  std::vector<double> logged;
  for (const auto& run : host2.runs) {
    ASSERT_EQ(run.readings.size(), 15u);
    EXPECT_DOUBLE_EQ(run.readings[0].t_s, 0.0);  // t from the first real reading
    for (const auto& r : run.readings) logged.push_back(r.yaw_deg);
  }
  EXPECT_EQ(logged, dev2.sent_yaw);
  EXPECT_EQ(s2.stats().invalid_replies, 18u);
  for (const auto& [t, b] : host2.sends) EXPECT_EQ(b, std::vector<std::uint8_t>{0x72});
}

TEST(Session, BusyDeviceIsAskedAgain) {
  FakeHost host;
  FakeDevice dev;
  dev.busy_answers = 2;
  auto c = small_config();
  c.samples = {50};
  c.rounds = 1;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  int calibrates = 0;
  for (const auto& [t, b] : host.sends) calibrates += b.size() == wire::kCalibrateCommandSize;
  EXPECT_EQ(calibrates, 3);
}

TEST(Session, CalibrationWithAnotherNFails) {
  FakeHost host;
  FakeDevice dev;
  dev.report_samples = 11;
  Session s(small_config(), host);
  sim::run(s, host, dev, Time{60s});
  EXPECT_EQ(s.outcome(), Outcome::failed);
  EXPECT_NE(s.message().find("calibrated with N=11"), std::string::npos) << s.message();
  EXPECT_TRUE(host.runs.empty());
}

// The value of `key` in a recorded run's metadata ("<absent>" if none).
std::string meta(const sim::RecordedRun& run, const std::string& key) {
  for (const auto& [k, v] : run.start.metadata)
    if (k == key) return v;
  return "<absent>";
}

// The N of every recalibrate command sent.
std::vector<int> calibrate_commands(const FakeHost& host) {
  std::vector<int> n;
  for (const auto& [t, b] : host.sends)
    if (b.size() == wire::kCalibrateCommandSize) n.push_back(wire::get_u16(b.data() + 1));
  return n;
}

// 130 LSB: the sd of a calibration during which the sensor turned at 5 deg/s
// for a few per cent of the samples (0.99 deg/s at 131 LSB per deg/s).
constexpr std::uint32_t kMovingSpreadMlsb = 130000;

TEST(Session, MovingCalibrationIsRejectedAndRetried) {
  // Setup: the first calibration moved, the second was still.
  FakeHost host;
  FakeDevice dev;
  dev.spread_mlsb = [](int k) { return k == 0 ? kMovingSpreadMlsb : 9000u; };
  Session s(one_run(20), host);
  // Act
  sim::run(s, host, dev, Time{60s});
  // Check: calibrated twice, one run, logged with the still calibration.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  EXPECT_EQ(calibrate_commands(host), (std::vector<int>{10, 10}));
  ASSERT_EQ(host.runs.size(), 1u);
  const auto& run = host.runs[0];
  EXPECT_EQ(run.readings.size(), 20u);
  EXPECT_EQ(meta(run, "stillness_sd_lsb"), "9.000");
  EXPECT_EQ(meta(run, "calibration_rejections"), "1");
  // The sim's identity says DLPF_CFG 1 (188 Hz): 4 x 0.005 x sqrt(376).
  EXPECT_EQ(meta(run, "max_stillness_sd_dps"), fmt::format("{:.6f}", 4 * 0.005 * std::sqrt(376.0)));
  const bool noted = std::any_of(host.notes.begin(), host.notes.end(), [](const std::string& n) {
    return n.find("calibration rejected") != std::string::npos && n.find("0.992") != std::string::npos;
  });
  EXPECT_TRUE(noted);
}

TEST(Session, SensorThatNeverHoldsStillFailsTheRun) {
  // Setup: every calibration moves.
  FakeHost host;
  FakeDevice dev;
  dev.spread_mlsb = [](int) { return kMovingSpreadMlsb; };
  Session s(one_run(20), host);
  // Act
  sim::run(s, host, dev, Time{60s});
  // Check: the first calibration and 3 retries, then a clear failure, no log.
  EXPECT_EQ(s.outcome(), Outcome::failed);
  EXPECT_EQ(calibrate_commands(host), (std::vector<int>{10, 10, 10, 10}));
  EXPECT_NE(s.message().find("never held still"), std::string::npos) << s.message();
  EXPECT_NE(s.message().find("--max-stillness-sd-dps"), std::string::npos) << s.message();
  EXPECT_TRUE(host.runs.empty());
}

TEST(Session, StillnessLimitCanBeSetOrTurnedOff) {
  // 130 LSB = 0.992 deg/s: over a limit of 0.5, under one of 2, unchecked with 0.
  for (const auto& [limit, rejected] :
       std::vector<std::pair<double, bool>>{{0.5, true}, {2.0, false}, {0.0, false}}) {
    FakeHost host;
    FakeDevice dev;
    dev.spread_mlsb = [](int k) { return k == 0 ? kMovingSpreadMlsb : 9000u; };
    auto c = one_run(5);
    c.max_stillness_sd_dps = limit;
    Session s(c, host);
    sim::run(s, host, dev, Time{60s});
    ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
    EXPECT_EQ(calibrate_commands(host).size(), rejected ? 2u : 1u) << "limit " << limit;
    EXPECT_EQ(s.stats().calibrations_rejected, rejected ? 1u : 0u) << "limit " << limit;
    ASSERT_EQ(host.runs.size(), 1u);
    EXPECT_EQ(meta(host.runs[0], "stillness_sd_lsb"), rejected ? "9.000" : "130.000");
    EXPECT_EQ(meta(host.runs[0], "max_stillness_sd_dps"),
              limit == 0.0 ? "off" : fmt::format("{:.6f}", limit));
  }
}

TEST(Session, RetriesAreCountedPerRunAndZeroRetriesFailsAtOnce) {
  // Two runs, the first calibration of each moves: each run's log counts its own.
  FakeHost host;
  FakeDevice dev;
  dev.spread_mlsb = [](int k) { return k % 2 == 0 ? kMovingSpreadMlsb : 9000u; };
  auto c = one_run(5);
  c.rounds = 2;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u);
  EXPECT_EQ(meta(host.runs[0], "calibration_rejections"), "1");
  EXPECT_EQ(meta(host.runs[1], "calibration_rejections"), "1");
  EXPECT_EQ(s.stats().calibrations_rejected, 2u);
  // --calibration-retries 0: the first moving calibration fails the run.
  FakeHost host0;
  FakeDevice dev0;
  dev0.spread_mlsb = [](int) { return kMovingSpreadMlsb; };
  auto c0 = one_run(5);
  c0.calibration_retries = 0;
  Session s0(c0, host0);
  sim::run(s0, host0, dev0, Time{60s});
  EXPECT_EQ(s0.outcome(), Outcome::failed);
  EXPECT_EQ(calibrate_commands(host0).size(), 1u);
  EXPECT_NE(s0.message().find("1 calibration in a row"), std::string::npos) << s0.message();
}

TEST(Session, PaperFirmwareSaysOnceThatNoCalibrationIsChecked) {
  FakeHost host;
  FakeDevice dev;
  dev.paper_only = true;
  auto c = one_run(5);
  c.paper_firmware = true;
  c.rounds = 3;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto said = std::count_if(host.notes.begin(), host.notes.end(), [](const std::string& n) {
    return n.find("reports no calibration stillness") != std::string::npos;
  });
  EXPECT_EQ(said, 1);
  ASSERT_EQ(host.runs.size(), 3u);
  EXPECT_EQ(meta(host.runs[2], "max_stillness_sd_dps"),
            "unchecked (the paper firmware reports no stillness)");
  EXPECT_EQ(meta(host.runs[2], "calibration_rejections"), "<absent>");
}

TEST(Stillness, DefaultLimitIsFourTimesTheNoiseAtTheDlpf) {
  // DLPF_CFG 2 (98 Hz, the firmware's): 0.005 x sqrt(196) = 0.070 deg/s still.
  EXPECT_NEAR(expected_still_sd_dps(2), 0.07, 1e-12);
  EXPECT_NEAR(default_max_stillness_sd_dps(2), 0.28, 1e-12);
  EXPECT_NEAR(default_max_stillness_sd_dps(0), 4 * 0.005 * std::sqrt(512.0), 1e-12);
  // The fs_sel sensitivity converts the firmware's milli-LSB.
  wire::CalibrationFrame cal{};
  cal.spread_mlsb = 131000;
  EXPECT_NEAR(stillness_sd_dps(cal, 0), 1.0, 1e-12);
  EXPECT_NEAR(stillness_sd_dps(cal, 1), 2.0, 1e-12);
}

TEST(Session, WriteErrorFailsTheCampaignAndClosesTheRunAsCutShort) {
  FakeHost host;
  FakeDevice dev;
  host.fail_write_after = 5;
  Session s(small_config(), host);
  sim::run(s, host, dev, Time{60s});
  EXPECT_EQ(s.outcome(), Outcome::failed);
  EXPECT_NE(s.message().find("No space left"), std::string::npos);
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(false));
}

TEST(Session, StopClosesTheCurrentRunAsCutShort) {
  FakeHost host;
  FakeDevice dev;
  auto c = small_config();
  c.readings = 1000;
  Session s(c, host);
  sim::run(s, host, dev, Time{3s});
  ASSERT_EQ(s.phase(), Phase::polling);
  s.stop("SIGTERM");
  EXPECT_EQ(s.outcome(), Outcome::stopped);
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(false));
  EXPECT_EQ(host.runs[0].reason, "SIGTERM");
  EXPECT_GT(host.runs[0].readings.size(), 100u);
}

TEST(Session, LostLinkCutsTheRunAndRestartsItFromItsCalibration) {
  // Setup: a run in progress.
  FakeHost host;
  FakeDevice dev;
  auto c = small_config();
  c.samples = {10, 50};
  c.rounds = 1;
  c.readings = 100;
  Session s(c, host);
  sim::run(s, host, dev, Time{1s});
  ASSERT_EQ(s.phase(), Phase::polling);
  const auto before = host.runs.at(0).readings.size();
  ASSERT_GT(before, 10u);
  // Act: the port vanishes (what was in flight is lost) and comes back.
  s.link_lost("port lost");
  dev.pending.clear();
  EXPECT_EQ(s.phase(), Phase::disconnected);
  EXPECT_FALSE(s.next_deadline().has_value());
  EXPECT_EQ(host.runs.at(0).completed, std::optional<bool>(false));
  const auto sends_before = host.sends.size();
  host.now += 5s;
  s.link_restored(host.now);
  ASSERT_GT(host.sends.size(), sends_before);
  EXPECT_EQ(host.sends[sends_before].second, std::vector<std::uint8_t>{wire::kCommandIdentify});
  sim::run(s, host, dev, Time{120s});
  // Check: the same run again from its calibration, in a log of its own; never
  // readings from both sides of the gap in one log.
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 3u);
  EXPECT_EQ(host.runs[1].start.samples, 10);
  EXPECT_EQ(host.runs[1].start.round, 1);
  EXPECT_EQ(host.runs[1].completed, std::optional<bool>(true));
  EXPECT_EQ(host.runs[1].readings.size(), 100u);
  EXPECT_DOUBLE_EQ(host.runs[1].readings[0].t_s, 0.0);
  EXPECT_EQ(host.runs[2].start.samples, 50);
  EXPECT_EQ(s.stats().disconnects, 1u);
  EXPECT_EQ(s.stats().runs_done, 2);
  int calibrations_n10 = 0;
  for (const auto& [t, b] : host.sends)
    if (b.size() == wire::kCalibrateCommandSize && wire::get_u16(b.data() + 1) == 10) ++calibrations_n10;
  EXPECT_EQ(calibrations_n10, 2);
}

TEST(Session, PauseSendsNothingAndLeavesAGapInTime) {
  FakeHost host;
  FakeDevice dev;
  auto c = one_run(100);
  Session s(c, host);
  sim::run(s, host, dev, Time{1s});
  ASSERT_EQ(s.phase(), Phase::polling);
  const auto before = host.runs.at(0).readings.size();
  const auto requests = s.stats().requests;
  s.set_paused(true);
  sim::run(s, host, dev, host.now + 300ms);
  EXPECT_EQ(s.stats().requests, requests);
  // (the reply to a request already sent may still arrive)
  const auto during = host.runs.at(0).readings.size();
  EXPECT_LE(during, before + 1);
  EXPECT_GE(s.stats().paused_slots, 19u);
  s.set_paused(false);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  const auto& r = host.runs.at(0).readings;
  ASSERT_EQ(r.size(), 100u);
  EXPECT_GT(r[during].t_s - r[during - 1].t_s, 0.28);  // the pause, visible in t_s
  EXPECT_EQ(s.stats().timeouts, 0u);
}

TEST(Session, ValidateNamesTheOption) {
  SessionConfig c;
  c.readings = 0;
  auto r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--readings"), std::string::npos);
  c = SessionConfig{};
  c.header_byte = 0x5B;
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--paper-firmware"), std::string::npos);
  c = SessionConfig{};
  c.samples = {0};
  EXPECT_FALSE(validate(c));
  c = SessionConfig{};
  c.max_stillness_sd_dps = -0.1;
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--max-stillness-sd-dps"), std::string::npos);
  c.max_stillness_sd_dps = std::nan("");
  EXPECT_FALSE(validate(c));
  c = SessionConfig{};
  c.calibration_retries = -1;
  r = validate(c);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("--calibration-retries"), std::string::npos);
}

TEST(LiveView, SlopeRatesAndFinishedRuns) {
  // Setup: a run whose |yaw| grows 0.02 deg/s exactly, 66 readings a second.
  LiveView v;
  v.run_started(100, 2);
  Time now{0};
  for (int k = 0; k < 200; ++k) {
    Reading r;
    r.seq = static_cast<std::uint64_t>(k);
    r.t_s = 0.015 * k;
    r.yaw_deg = -0.02 * r.t_s;  // negative yaw: the slope is of |yaw|
    now = Time{15ms * k};
    v.reading(r, now);
  }
  // Check
  ASSERT_TRUE(v.slope_dps().has_value());
  EXPECT_NEAR(*v.slope_dps(), 0.02, 1e-12);
  EXPECT_EQ(v.replies_per_s(now), 67u);  // readings within the last second, both ends included
  EXPECT_EQ(v.points().size(), 200u);
  v.run_ended(true);
  ASSERT_EQ(v.finished().size(), 1u);
  EXPECT_EQ(v.finished()[0].samples, 100);
  EXPECT_EQ(v.finished()[0].round, 2);
  EXPECT_EQ(v.finished()[0].readings, 200u);
  EXPECT_NEAR(*v.finished()[0].slope_dps, 0.02, 1e-12);
  EXPECT_TRUE(v.finished()[0].completed);
  v.run_started(100, 3);
  EXPECT_FALSE(v.slope_dps().has_value());
  for (int i = 0; i < 10; ++i) v.note(std::to_string(i));
  EXPECT_EQ(v.notes().size(), LiveView::kNotes);
  EXPECT_EQ(v.notes().back(), "9");
}

TEST(LiveView, SnapshotJsonRoundTrip) {
  // Setup: a snapshot from a real session mid-run.
  FakeHost host;
  FakeDevice dev;
  dev.late = [](int k) { return k == 4; };  // one stale reply, to see it counted
  dev.late_by = 14500us;
  dev.spread_mlsb = [](int k) { return k == 0 ? kMovingSpreadMlsb : 9000u; };  // one calibration rejected
  auto c = small_config();
  c.samples = {10, 50};
  c.rounds = 1;
  c.readings = 100;
  LiveView view;
  Session s(c, host);
  sim::run(s, host, dev, Time{1200ms});
  ASSERT_EQ(s.phase(), Phase::polling);
  view.run_started(10, 1);
  for (const auto& r : host.runs.at(0).readings) view.reading(r, host.now);
  view.note("a \"quoted\" note\twith a tab");
  UiSnapshot a = make_snapshot(s, c, view, host.now, "port -> runs");
  a.finished.push_back(RunSummary{10, 1, 100, 0.0125, std::nullopt, false});
  // Act
  const std::string text = to_json(a);
  auto b = snapshot_from_json(text);
  // Check
  ASSERT_TRUE(b) << b.error().message << "\n" << text;
  EXPECT_EQ(b->title, a.title);
  EXPECT_EQ(b->phase, "polling");
  EXPECT_EQ(b->samples, 10);
  EXPECT_EQ(b->runs_total, 2);
  EXPECT_EQ(b->run_readings, a.run_readings);
  EXPECT_GT(b->run_readings, 10u);
  EXPECT_EQ(b->last_yaw_deg, a.last_yaw_deg);  // full precision
  EXPECT_EQ(b->slope_dps, a.slope_dps);
  EXPECT_EQ(b->points, a.points);
  EXPECT_LE(a.points.size(), kSnapshotPoints + 1);
  ASSERT_EQ(b->finished.size(), 1u);
  EXPECT_EQ(b->finished[0].slope_dps, std::optional<double>(0.0125));
  EXPECT_FALSE(b->finished[0].r2.has_value());
  EXPECT_EQ(b->notes, a.notes);
  EXPECT_EQ(a.stale_replies, 1u);
  EXPECT_EQ(b->stale_replies, 1u);
  EXPECT_EQ(a.calibrations_rejected, 1u);
  EXPECT_EQ(b->calibrations_rejected, 1u);
  EXPECT_NE(text.find("\"calibrations_rejected\":1"), std::string::npos);
  EXPECT_EQ(b->timeouts, a.timeouts);
  // The time left: the rest of this run plus the whole next one.
  EXPECT_NEAR(a.campaign_left_s - a.run_left_s, 100 * 0.015 + 50 * 0.005 + 0.1, 1e-9);
  EXPECT_FALSE(snapshot_from_json("{\"phase\": 3"));
  EXPECT_FALSE(snapshot_from_json("[1,2]"));
  EXPECT_FALSE(snapshot_from_json("{\"phase\":\"x\"} trailing"));
}

TEST(LiveView, SnapshotJsonMissingOrMistypedKeyIsNamed) {
  // Setup: a valid line, then the same line with one key removed or retyped.
  UiSnapshot a;
  a.title = "t";
  a.phase = "polling";
  a.slope_dps = 0.25;
  a.points = {
      {0.1, 1.0 / 3.0}, {5e-324, -1.7976931348623157e308}, {-0.0, 2.225073858507201e-308}, {600.0, 1e16}};
  a.finished.push_back(RunSummary{10, 1, 100, 0.0125, std::nullopt, true});
  const std::string good = to_json(a);
  auto ok = snapshot_from_json(good);
  ASSERT_TRUE(ok) << ok.error().message << "\n" << good;
  ASSERT_EQ(ok->points.size(), a.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {  // bit for bit (-0.0 included), awkward values all
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ok->points[i].first),
              std::bit_cast<std::uint64_t>(a.points[i].first));
    EXPECT_EQ(std::bit_cast<std::uint64_t>(ok->points[i].second),
              std::bit_cast<std::uint64_t>(a.points[i].second));
  }
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    const auto at = t.find(from);
    EXPECT_NE(at, std::string::npos) << from << " not in " << good;
    if (at != std::string::npos) t.replace(at, from.size(), to);
    return snapshot_from_json(t);
  };
  // Act / Check: a missing key is named, not read as 0.
  auto missing = replaced("\"timeouts\":0,", "");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, Errc::invalid_argument);
  EXPECT_NE(missing.error().message.find("/timeouts"), std::string::npos) << missing.error().message;
  EXPECT_NE(missing.error().message.find("missing"), std::string::npos) << missing.error().message;
  auto text_count = replaced("\"resyncs\":0", "\"resyncs\":\"0\"");
  ASSERT_FALSE(text_count);
  EXPECT_NE(text_count.error().message.find("/resyncs"), std::string::npos) << text_count.error().message;
  auto fraction_count = replaced("\"runs_done\":0", "\"runs_done\":0.5");
  ASSERT_FALSE(fraction_count);
  EXPECT_NE(fraction_count.error().message.find("/runs_done"), std::string::npos)
      << fraction_count.error().message;
  auto in_finished = replaced("\"completed\":true", "\"completed\":1");
  ASSERT_FALSE(in_finished);
  EXPECT_NE(in_finished.error().message.find("/finished/0/completed"), std::string::npos)
      << in_finished.error().message;
  auto no_slope = replaced("\"slope_dps\":0.25,", "");
  ASSERT_FALSE(no_slope);
  EXPECT_NE(no_slope.error().message.find("/slope_dps"), std::string::npos) << no_slope.error().message;
  // null stays the "no value yet" of an optional number.
  auto null_slope = replaced("\"slope_dps\":0.25", "\"slope_dps\":null");
  ASSERT_TRUE(null_slope) << null_slope.error().message;
  EXPECT_FALSE(null_slope->slope_dps.has_value());
  // The daemon's refusal line is still told apart from a bad line.
  auto refused = snapshot_from_json("{\"error\":\"too many clients\"}");
  ASSERT_FALSE(refused);
  EXPECT_EQ(refused.error().code, Errc::io_error);
  EXPECT_EQ(refused.error().message, "the daemon refused: too many clients");
}

TEST(Options, ParseByte) {
  EXPECT_EQ(parse_byte("0x52"), std::optional<std::uint8_t>(0x52));
  EXPECT_EQ(parse_byte("0XA5"), std::optional<std::uint8_t>(0xA5));
  EXPECT_EQ(parse_byte("82"), std::optional<std::uint8_t>(82));
  EXPECT_EQ(parse_byte("R"), std::optional<std::uint8_t>('R'));
  EXPECT_EQ(parse_byte("7"), std::optional<std::uint8_t>(7));
  EXPECT_FALSE(parse_byte("256"));
  EXPECT_FALSE(parse_byte("0x1FF"));
  EXPECT_FALSE(parse_byte("RR"));
  EXPECT_FALSE(parse_byte(""));
}

}  // namespace
}  // namespace gyro::capture
