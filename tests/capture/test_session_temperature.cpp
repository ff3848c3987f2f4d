// test_session_temperature.cpp: the die temperature of each run of a
// campaign (session.h, step 3): the 'T' after the last reading fills the
// log's reserved temp_c_start / temp_c_end; a firmware without 'T', a 'T'
// never answered, a stop or a lost port while waiting; the paper firmware
// and a replay ask nothing.
#include <gtest/gtest.h>

#include <algorithm>

#include "session.h"
#include "sim.h"

namespace gyro::capture {
namespace {

using namespace std::chrono_literals;
using sim::FakeDevice;
using sim::FakeHost;

SessionConfig two_runs() {
  SessionConfig c;
  c.samples = {10};
  c.rounds = 2;
  c.readings = 20;
  return c;
}

std::size_t temperature_requests(const FakeHost& host) {
  return static_cast<std::size_t>(std::count_if(host.sends.begin(), host.sends.end(), [](const auto& s) {
    return s.second == std::vector<std::uint8_t>{wire::kCommandTemperature};
  }));
}

using Filled = std::vector<std::pair<std::string, std::string>>;

TEST(SessionTemperature, EachRunEndsWithATAndItsLogGetsBothTemperatures) {
  FakeHost host;
  FakeDevice dev;
  Session s(two_runs(), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u);
  EXPECT_EQ(temperature_requests(host), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const auto& run = host.runs[i];
    ASSERT_EQ(run.start.reserved.size(), 2u);
    EXPECT_EQ(run.start.reserved[0].key, "temp_c_start");
    EXPECT_EQ(run.start.reserved[1].key, "temp_c_end");
    EXPECT_EQ(run.start.reserved[0].initial, "unknown");
    EXPECT_EQ(run.readings.size(), 20u);
    EXPECT_EQ(run.completed, std::optional<bool>(true));
  }
  // Calibration k at -1700 - k LSB (31.53 deg C, 31.53 - 1/340), the 'T's
  // at -1360 (32.53) and -1361.
  EXPECT_EQ(host.runs[0].filled, (Filled{{"temp_c_start", "31.53"}, {"temp_c_end", "32.53"}}));
  EXPECT_EQ(host.runs[1].filled, (Filled{{"temp_c_start", "31.53"}, {"temp_c_end", "32.53"}}));
  // The 'T' goes after the run's last poll, before the next calibration.
  std::vector<std::uint8_t> order;
  for (const auto& [t, b] : host.sends)
    if (b[0] == wire::kCommandTemperature || b[0] == wire::kCommandCalibrate) order.push_back(b[0]);
  EXPECT_EQ(order, (std::vector<std::uint8_t>{'C', 'T', 'C', 'T'}));
}

TEST(SessionTemperature, AFirmwareWithoutTIsAskedOnceAndItsLogsSayUnknown) {
  FakeHost host;
  FakeDevice dev;
  dev.knows_temperature = false;
  Session s(two_runs(), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  EXPECT_EQ(temperature_requests(host), 1u) << "not asked again after the unknown-command answer";
  for (const auto& run : host.runs) {
    EXPECT_TRUE(run.filled.empty());
    EXPECT_EQ(run.completed, std::optional<bool>(true));
  }
  EXPECT_EQ(
      std::count_if(host.notes.begin(), host.notes.end(),
                    [](const std::string& n) { return n.find("does not know 'T'") != std::string::npos; }),
      1);
}

TEST(SessionTemperature, AnUnansweredTLeavesThemUnknownAndTheRunComplete) {
  FakeHost host;
  FakeDevice dev;
  dev.temp_silent = true;
  Session s(two_runs(), host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  EXPECT_EQ(temperature_requests(host), 2u);
  for (const auto& run : host.runs) {
    EXPECT_TRUE(run.filled.empty());
    EXPECT_EQ(run.completed, std::optional<bool>(true));
  }
  EXPECT_TRUE(std::any_of(host.notes.begin(), host.notes.end(), [](const std::string& n) {
    return n.find("no answer to 'T'") != std::string::npos;
  }));
}

// Runs the campaign until it waits for the first run's temperature.
void run_to_temperature(Session& s, FakeHost& host, FakeDevice& dev) {
  dev.temp_silent = true;
  host.device = [&](std::span<const std::uint8_t> b) { dev.on_receive(b, host.now); };
  s.start(host.now);
  while (s.phase() != Phase::temperature && s.phase() != Phase::finished) {
    const auto next = s.next_deadline();
    if (!dev.pending.empty() && (!next || dev.pending.begin()->first <= *next)) {
      auto it = dev.pending.begin();
      host.now = std::max(host.now, it->first);
      const auto bytes = it->second;
      dev.pending.erase(it);
      s.on_bytes(bytes, host.now);
    } else {
      ASSERT_TRUE(next);
      host.now = std::max(host.now, *next);
      s.on_timer(host.now);
    }
  }
  ASSERT_EQ(s.phase(), Phase::temperature);
  EXPECT_TRUE(s.awaiting_bytes());
}

TEST(SessionTemperature, AStopWhileWaitingForTheTemperatureKeepsTheRunComplete) {
  FakeHost host;
  FakeDevice dev;
  Session s(two_runs(), host);
  run_to_temperature(s, host, dev);
  s.stop("SIGTERM");
  EXPECT_EQ(s.outcome(), Outcome::stopped);
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(true)) << "all its readings are in";
}

TEST(SessionTemperature, APortLostWhileWaitingKeepsTheRunAndGoesOnWithTheNext) {
  FakeHost host;
  FakeDevice dev;
  Session s(two_runs(), host);
  run_to_temperature(s, host, dev);
  s.link_lost("the port is gone");
  ASSERT_EQ(host.runs.size(), 1u);
  EXPECT_EQ(host.runs[0].completed, std::optional<bool>(true));
  EXPECT_EQ(s.stats().runs_done, 1);
  dev.temp_silent = false;
  host.now += 1s;
  s.link_restored(host.now);
  while (s.phase() != Phase::finished && host.now < Time{120s}) {
    const auto next = s.next_deadline();
    if (!dev.pending.empty() && (!next || dev.pending.begin()->first <= *next)) {
      auto it = dev.pending.begin();
      host.now = std::max(host.now, it->first);
      const auto bytes = it->second;
      dev.pending.erase(it);
      s.on_bytes(bytes, host.now);
    } else if (next) {
      host.now = std::max(host.now, *next);
      s.on_timer(host.now);
    } else {
      break;
    }
  }
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  ASSERT_EQ(host.runs.size(), 2u) << "round 2 next, round 1 not done again";
  EXPECT_EQ(host.runs[1].start.round, 2);
}

TEST(SessionTemperature, ThePaperFirmwareIsNotAskedAndItsLogsHaveNoTemperature) {
  FakeHost host;
  FakeDevice dev;
  dev.paper_only = true;
  auto c = two_runs();
  c.paper_firmware = true;
  c.frame = FrameChoice::paper;
  Session s(c, host);
  sim::run(s, host, dev, Time{60s});
  ASSERT_EQ(s.outcome(), Outcome::completed) << s.message();
  EXPECT_EQ(temperature_requests(host), 0u);
  for (const auto& run : host.runs) EXPECT_TRUE(run.start.reserved.empty());
}

}  // namespace
}  // namespace gyro::capture
