// test_rig_adapter_model.cpp: gyro-rig's USB adapter timing model
// (apps/gyro-rig/usb_adapter_model.h): known bursts through each chip, byte
// by byte against the model's rules, with a clock the test drives.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "usb_adapter_model.h"

namespace gyro::rig {
namespace {

constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kByteNs = 86'806;  // one 10-bit UART byte at 115200 baud

// Feeds `n` bytes (0, 1, 2, ...) back to back from `start_ns`, then steps a
// 10 us clock to `end_ns`; returns when each byte reached the PC.
std::vector<std::int64_t> arrival_times(UsbAdapterModel& m, std::int64_t start_ns, int n, std::int64_t end_ns) {
  std::vector<std::int64_t> at;
  int next = 0;
  for (std::int64_t t = 0; t <= end_ns; t += 10'000) {
    while (next < n && start_ns + next * kByteNs <= t) {
      m.from_device(static_cast<std::uint8_t>(next), start_ns + next * kByteNs);
      ++next;
    }
    const std::string got = m.take_for_pc(t);
    for (const char c : got) {
      EXPECT_EQ(static_cast<std::uint8_t>(c), static_cast<std::uint8_t>(at.size())) << "order";
      at.push_back(t);
    }
  }
  return at;
}

TEST(AdapterParse, AcceptsTheThreeChips) {
  EXPECT_EQ(parse_adapter("ideal")->kind, AdapterKind::ideal);
  EXPECT_EQ(parse_adapter("ch340")->kind, AdapterKind::ch340);
  EXPECT_EQ(parse_adapter("ftdi")->latency_ms, 16);
  EXPECT_EQ(parse_adapter("ftdi:1")->latency_ms, 1);
  EXPECT_EQ(parse_adapter("ftdi:255")->latency_ms, 255);
  EXPECT_EQ(adapter_name(*parse_adapter("ftdi")), "ftdi:16");
  EXPECT_EQ(adapter_name(*parse_adapter("ch340")), "ch340");
  for (const char* bad : {"", "ftdi:", "ftdi:0", "ftdi:256", "ftdi:1x", "ftdi16", "pl2303", "CH340"}) {
    const auto r = parse_adapter(bad);
    ASSERT_FALSE(r.ok()) << bad;
    EXPECT_NE(r.error().message.find("expected ideal, ch340, ftdi or ftdi:LATENCY_MS"), std::string::npos);
  }
}

TEST(AdapterModel, IdealPassesEverythingAtOnce) {
  UsbAdapterModel m;
  m.from_device(0xA5, 5);
  EXPECT_EQ(m.take_for_pc(5), "\xA5");
  const std::uint8_t req[] = {'R'};
  m.from_pc(req, 7);
  EXPECT_EQ(m.take_for_device(7), std::vector<std::uint8_t>{'R'});
  EXPECT_FALSE(m.next_for_pc().has_value());
}

// The paper's 3-byte reply through an FTDI at 16 ms: held until the timer,
// which runs from the last packet (status packets every 16 ms while idle).
TEST(AdapterModel, FtdiHoldsAShortReplyUntilTheLatencyTimer) {
  UsbAdapterModel m(*parse_adapter("ftdi:16"));
  const auto at = arrival_times(m, 20 * kMs + 300'000, 3, 60 * kMs);
  ASSERT_EQ(at.size(), 3u);
  // Ticks at 16, 32, 48 ms: the reply (20.3 .. 20.47 ms) goes at 32 ms.
  for (const auto t : at) EXPECT_EQ(t, 32 * kMs);
  EXPECT_EQ(m.held_for_pc(), 0u);
}

TEST(AdapterModel, FtdiSendsA62BytePacketAtOnceAndTheRestAtTheTimer) {
  UsbAdapterModel m(*parse_adapter("ftdi:16"));
  const std::int64_t start = 1 * kMs;
  const auto at = arrival_times(m, start, 100, 60 * kMs);
  ASSERT_EQ(at.size(), 100u);
  // Byte 61 (the 62nd) completes a packet: all 62 go when it arrives (the
  // 10 us clock's next step).
  const std::int64_t full = start + 61 * kByteNs;
  for (int i = 0; i < 62; ++i) {
    EXPECT_GE(at[static_cast<std::size_t>(i)], full) << i;
    EXPECT_LT(at[static_cast<std::size_t>(i)], full + 10'000) << i;
  }
  // The full packet restarted the timer: the other 38 go 16 ms after it.
  for (int i = 62; i < 100; ++i) {
    EXPECT_GE(at[static_cast<std::size_t>(i)], full + 16 * kMs) << i;
    EXPECT_LT(at[static_cast<std::size_t>(i)], full + 16 * kMs + 10'000) << i;
  }
}

TEST(AdapterModel, FtdiAt1MsDeliversWithinAMillisecond) {
  UsbAdapterModel m(*parse_adapter("ftdi:1"));
  const std::int64_t start = 7 * kMs + 400'000;
  const auto at = arrival_times(m, start, 3, 20 * kMs);
  ASSERT_EQ(at.size(), 3u);
  EXPECT_EQ(at[0], 8 * kMs);  // 7.4 .. 7.57 ms: the 8 ms tick takes all three
  EXPECT_EQ(at[2], 8 * kMs);
  EXPECT_FALSE(m.next_for_pc().has_value());
}

TEST(AdapterModel, FtdiTellsWhenItWillSend) {
  UsbAdapterModel m(*parse_adapter("ftdi:16"));
  m.from_device(1, 40 * kMs);  // ticks at 32, 48: the timer restarted at 32
  EXPECT_EQ(m.next_for_pc(), 48 * kMs);
  EXPECT_EQ(m.take_for_pc(48 * kMs - 1), "");
  EXPECT_EQ(m.take_for_pc(48 * kMs), "\x01");
  EXPECT_FALSE(m.next_for_pc().has_value());
}

// A CH340 delivers in the next 1 ms frame what arrived before it began, at
// most 32 bytes a frame.
TEST(AdapterModel, Ch340DeliversPerUsbFrame) {
  UsbAdapterModel m(*parse_adapter("ch340"));
  const std::int64_t start = 20 * kMs + 300'000;
  const auto at = arrival_times(m, start, 40, 30 * kMs);
  ASSERT_EQ(at.size(), 40u);
  for (std::size_t i = 0; i < at.size(); ++i) {
    const std::int64_t got = start + static_cast<std::int64_t>(i) * kByteNs;
    EXPECT_EQ(at[i], (got / kMs + 1) * kMs) << i;  // the frame after it arrived
  }
}

TEST(AdapterModel, Ch340Sends32BytesAFrame) {
  UsbAdapterModel m(*parse_adapter("ch340"));
  for (int i = 0; i < 70; ++i) m.from_device(static_cast<std::uint8_t>(i), 500'000);  // a burst in one instant
  EXPECT_EQ(m.next_for_pc(), 1 * kMs);
  EXPECT_EQ(m.take_for_pc(1 * kMs).size(), 32u);
  EXPECT_EQ(m.take_for_pc(2 * kMs - 1).size(), 0u);
  EXPECT_EQ(m.take_for_pc(2 * kMs).size(), 32u);
  EXPECT_EQ(m.next_for_pc(), 3 * kMs);
  EXPECT_EQ(m.take_for_pc(10 * kMs).size(), 6u);
}

TEST(AdapterModel, PcBytesWaitForTheNextFrame) {
  for (const char* chip : {"ftdi:16", "ftdi:1", "ch340"}) {
    UsbAdapterModel m(*parse_adapter(chip));
    const std::uint8_t req[] = {'X'};
    m.from_pc(req, 2 * kMs + 300'000);
    EXPECT_EQ(m.next_for_device(), 3 * kMs) << chip;
    EXPECT_TRUE(m.take_for_device(3 * kMs - 1).empty()) << chip;
    EXPECT_EQ(m.take_for_device(3 * kMs), std::vector<std::uint8_t>{'X'}) << chip;
    // A command written on a frame boundary goes in the frame after it.
    const std::uint8_t cmd[] = {'C', 10, 0};
    m.from_pc(cmd, 5 * kMs);
    EXPECT_TRUE(m.take_for_device(5 * kMs).empty()) << chip;
    EXPECT_EQ(m.take_for_device(6 * kMs).size(), 3u) << chip;
  }
}

TEST(AdapterModel, DiscardDropsWhatIsHeld) {
  UsbAdapterModel m(*parse_adapter("ftdi:16"));
  m.from_device(1, 1 * kMs);
  const std::uint8_t req[] = {'R'};
  m.from_pc(req, 1 * kMs);
  EXPECT_EQ(m.discard(), 2u);
  EXPECT_EQ(m.take_for_pc(100 * kMs), "");
  EXPECT_TRUE(m.take_for_device(100 * kMs).empty());
}

}  // namespace
}  // namespace gyro::rig
