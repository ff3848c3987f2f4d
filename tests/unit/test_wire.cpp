// Tests of gyro/wire.h: checksums, byte order, every frame's bytes, command
// tables. Expected bytes are written out by hand from the layout tables in
// wire.h's comments, never produced by the encoder under test.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "gyro/wire.h"

namespace w = gyro::wire;

namespace {

const std::uint8_t kCheck[] = {'1', '2', '3', '4', '5', '6', '7', '8', '9'};

// A bit-serial CRC written from the catalogue definitions (a different loop
// shape from wire.h's: over a message bit by bit, MSB first).
std::uint32_t crc_reference(const std::uint8_t* data, std::size_t n, int width, std::uint32_t poly,
                            std::uint32_t init) {
  const std::uint32_t top = 1u << (width - 1);
  const std::uint32_t mask = (width == 32) ? 0xFFFFFFFFu : ((1u << width) - 1u);
  std::uint32_t reg = init;
  for (std::size_t i = 0; i < n; ++i) {
    for (int b = 7; b >= 0; --b) {
      const bool in = ((data[i] >> b) & 1u) != 0;
      const bool out = (reg & top) != 0;
      reg = (reg << 1) & mask;
      if (in != out) reg ^= poly;
    }
  }
  return reg;
}

TEST(Wire, CrcCheckValues) {
  EXPECT_EQ(w::crc8(kCheck, sizeof kCheck), 0xF4u);
  EXPECT_EQ(w::crc16(kCheck, sizeof kCheck), 0x29B1u);
  EXPECT_EQ(w::crc8(kCheck, 0), 0x00u);
  EXPECT_EQ(w::crc16(kCheck, 0), 0xFFFFu);
}

TEST(Wire, CrcsMatchABitSerialReferenceOnManyMessages) {
  std::vector<std::uint8_t> msg;
  std::uint32_t x = 12345;
  for (int len = 0; len < 64; ++len) {
    for (int rep = 0; rep < 20; ++rep) {
      msg.resize(static_cast<std::size_t>(len));
      for (auto& b : msg) {
        x = x * 1664525u + 1013904223u;
        b = static_cast<std::uint8_t>(x >> 24);
      }
      ASSERT_EQ(w::crc8(msg.data(), msg.size()), crc_reference(msg.data(), msg.size(), 8, 0x07, 0x00));
      ASSERT_EQ(w::crc16(msg.data(), msg.size()), crc_reference(msg.data(), msg.size(), 16, 0x1021, 0xFFFF));
    }
  }
}

TEST(Wire, ByteOrderHelpers) {
  std::uint8_t b[4] = {};
  w::put_u16(b, 0xBEEF);
  EXPECT_EQ(b[0], 0xEF);
  EXPECT_EQ(b[1], 0xBE);
  EXPECT_EQ(w::get_u16(b), 0xBEEFu);
  w::put_u32(b, 0x12345678u);
  EXPECT_EQ(b[0], 0x78);
  EXPECT_EQ(b[1], 0x56);
  EXPECT_EQ(b[2], 0x34);
  EXPECT_EQ(b[3], 0x12);
  EXPECT_EQ(w::get_u32(b), 0x12345678u);

  const std::uint8_t min[4] = {0x00, 0x00, 0x00, 0x80};
  EXPECT_EQ(w::get_i32(min), std::numeric_limits<std::int32_t>::min());
  const std::uint8_t max[4] = {0xFF, 0xFF, 0xFF, 0x7F};
  EXPECT_EQ(w::get_i32(max), std::numeric_limits<std::int32_t>::max());
  const std::uint8_t minus1[4] = {0xFF, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(w::get_i32(minus1), -1);
  const std::uint8_t minus2[4] = {0xFE, 0xFF, 0xFF, 0xFF};
  EXPECT_EQ(w::get_i32(minus2), -2);
  w::put_i32(b, std::numeric_limits<std::int32_t>::min());
  EXPECT_EQ(b[0], 0x00);
  EXPECT_EQ(b[3], 0x80);
  w::put_i32(b, -123456789);
  EXPECT_EQ(w::get_i32(b), -123456789);
  EXPECT_EQ(w::get_u32(b), 0xF8A432EBu);
}

TEST(Wire, FrameSizeTable) {
  EXPECT_EQ(w::frame_size(0xA5), 3u);
  EXPECT_EQ(w::frame_size(0xA6), 14u);
  EXPECT_EQ(w::frame_size(0xA7), 14u);
  EXPECT_EQ(w::frame_size(0xA8), 16u);
  EXPECT_EQ(w::frame_size(0xA9), 5u);
  EXPECT_EQ(w::frame_size(0xAA), 7u);
  EXPECT_EQ(w::frame_size(0xAB), 9u);
  EXPECT_EQ(w::frame_size(0xAC), 19u);
  int known = 0;
  std::size_t largest = 0;
  for (int b = 0; b < 256; ++b) {
    const std::size_t n = w::frame_size(static_cast<std::uint8_t>(b));
    if (n != 0) ++known;
    if (n > largest) largest = n;
  }
  EXPECT_EQ(known, 8);
  EXPECT_EQ(largest, w::kMaxFrameSize);
}

TEST(Wire, CommandSizeTable) {
  EXPECT_EQ(w::command_size('R'), 1u);
  EXPECT_EQ(w::command_size('X'), 1u);
  EXPECT_EQ(w::command_size('I'), 1u);
  EXPECT_EQ(w::command_size('Z'), 2u);  // 'Z' + CRC-8: a stray 'Z' zeroes nothing
  EXPECT_EQ(w::command_size('C'), 6u);
  EXPECT_EQ(w::command_size('S'), 4u);
  EXPECT_EQ(w::command_size('T'), 1u);
  EXPECT_EQ(w::command_size('M'), 4u);
  EXPECT_EQ(w::command_size('B'), 6u);
  int known = 0;
  std::size_t longest = 0;
  for (int b = 0; b < 256; ++b) {
    const std::size_t n = w::command_size(static_cast<std::uint8_t>(b));
    if (n != 0) ++known;
    if (n > longest) longest = n;
  }
  EXPECT_EQ(known, 9);
  EXPECT_EQ(longest, w::kMaxCommandSize);
  EXPECT_EQ(w::kRequestPaper, 0x52);
  EXPECT_EQ(w::kHeaderPaper, 0xA5);
}

TEST(Wire, SensitivityTable) {
  EXPECT_EQ(w::sensitivity_x10(0), 1310u);
  EXPECT_EQ(w::sensitivity_x10(1), 655u);
  EXPECT_EQ(w::sensitivity_x10(2), 328u);
  EXPECT_EQ(w::sensitivity_x10(3), 164u);
  EXPECT_EQ(w::sensitivity_x10(4), 1310u);  // only the two FS_SEL bits count
}

TEST(Wire, CalibrateCommandBytes) {
  std::uint8_t c[w::kCalibrateCommandSize] = {};
  w::encode_calibrate_command(1000, 5000, c);
  EXPECT_EQ(c[0], 0x43);
  EXPECT_EQ(c[1], 0xE8);  // 1000 = 0x03E8
  EXPECT_EQ(c[2], 0x03);
  EXPECT_EQ(c[3], 0x88);  // 5000 = 0x1388
  EXPECT_EQ(c[4], 0x13);
  EXPECT_EQ(c[5], crc_reference(c, 5, 8, 0x07, 0x00));
  EXPECT_EQ(w::crc8(c, 6), 0x00u);  // a CRC without final XOR leaves 0 over data + CRC
  w::encode_calibrate_command(0xFFFF, 0xFFFF, c);
  EXPECT_EQ(c[1], 0xFF);
  EXPECT_EQ(c[4], 0xFF);
  EXPECT_EQ(w::crc8(c, 6), 0x00u);
}

TEST(Wire, StreamCommandBytes) {
  std::uint8_t c[w::kStreamCommandSize] = {};
  w::encode_stream_command(5000, c);
  EXPECT_EQ(c[0], 0x53);
  EXPECT_EQ(c[1], 0x88);  // 5000 = 0x1388
  EXPECT_EQ(c[2], 0x13);
  EXPECT_EQ(c[3], crc_reference(c, 3, 8, 0x07, 0x00));
  w::encode_stream_command(0, c);
  EXPECT_EQ(c[1], 0x00);
  EXPECT_EQ(c[2], 0x00);
  EXPECT_EQ(w::crc8(c, 4), 0x00u);
}

TEST(Wire, ZeroCommandBytes) {
  std::uint8_t c[w::kZeroCommandSize] = {};
  w::encode_zero_command(c);
  EXPECT_EQ(c[0], 0x5A);
  EXPECT_EQ(c[1], crc_reference(c, 1, 8, 0x07, 0x00));
  EXPECT_EQ(c[1], 0x81);  // docs/protocol.md's `5A 81`
}

TEST(Wire, Int16ByteOrder) {
  std::uint8_t b[2];
  for (int v : {0, 1, -1, 147, -12, 32767, -32768, 256, -256}) {
    w::put_i16(b, static_cast<std::int16_t>(v));
    EXPECT_EQ(w::get_i16(b), v);
    EXPECT_EQ(w::get_u16(b), static_cast<std::uint16_t>(static_cast<std::int16_t>(v)));
  }
  b[0] = 0xF4;
  b[1] = 0xFF;
  EXPECT_EQ(w::get_i16(b), -12);
}

TEST(Wire, PaperFrameBytes) {
  std::uint8_t b[3] = {};
  w::encode(w::PaperFrame{0x3C01}, b);
  EXPECT_EQ(b[0], 0xA5);
  EXPECT_EQ(b[1], 0x01);
  EXPECT_EQ(b[2], 0x3C);
  w::PaperFrame f{0};
  ASSERT_TRUE(w::decode(b, f));
  EXPECT_EQ(f.yaw_binary16, 0x3C01u);
  EXPECT_TRUE(w::crc_ok(b));
  for (std::uint32_t v : {0x0000u, 0xFFFFu, 0x7E00u, 0x8000u, 0xA5A5u}) {
    w::encode(w::PaperFrame{static_cast<std::uint16_t>(v)}, b);
    w::PaperFrame g{1};
    ASSERT_TRUE(w::decode(b, g));
    EXPECT_EQ(g.yaw_binary16, v);
  }
  b[0] = 0xA6;
  w::PaperFrame g{7};
  EXPECT_FALSE(w::decode(b, g));
  EXPECT_EQ(g.yaw_binary16, 7u);  // left alone
}

TEST(Wire, ExtendedFrameBytes) {
  std::uint8_t b[w::kExtendedFrameSize] = {};
  w::encode(w::ExtendedFrame{0x1234, 0x89ABCDEFu, -2, 0x0F}, b);
  const std::uint8_t want[12] = {0xA6, 0x34, 0x12, 0xEF, 0xCD, 0xAB, 0x89, 0xFE, 0xFF, 0xFF, 0xFF, 0x0F};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  const auto crc = static_cast<std::uint16_t>(crc_reference(want, 12, 16, 0x1021, 0xFFFF));
  EXPECT_EQ(b[12], crc & 0xFF);
  EXPECT_EQ(b[13], crc >> 8);

  for (std::int32_t yaw :
       {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(), 0, -1, 1}) {
    for (std::uint32_t t : {0u, 0xFFFFFFFFu, 0x80000000u}) {
      const w::ExtendedFrame in{0xFFFF, t, yaw, 0xFF};
      w::encode(in, b);
      w::ExtendedFrame out{};
      ASSERT_TRUE(w::decode(b, out));
      EXPECT_EQ(out.seq, in.seq);
      EXPECT_EQ(out.t_us, in.t_us);
      EXPECT_EQ(out.yaw_udeg, in.yaw_udeg);
      EXPECT_EQ(out.flags, in.flags);
    }
  }
}

TEST(Wire, IdentityFrameBytes) {
  std::uint8_t b[w::kIdentityFrameSize] = {};
  w::encode(w::IdentityFrame{1, 2, 3, 1000, 5000, 3, 6, 0x68, 0x09}, b);
  const std::uint8_t want[12] = {0xA7, 1, 2, 3, 0xE8, 0x03, 0x88, 0x13, 3, 6, 0x68, 0x09};
  for (int i = 0; i < 12; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  const auto crc = static_cast<std::uint16_t>(crc_reference(want, 12, 16, 0x1021, 0xFFFF));
  EXPECT_EQ(w::get_u16(b + 12), crc);

  const w::IdentityFrame in{0xFF, 0xFF, 0xFF, 0xFFFF, 0xFFFF, 0xFF, 0xFF, 0xFF, 0xFF};
  w::encode(in, b);
  w::IdentityFrame out{};
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.fw_major, 0xFF);
  EXPECT_EQ(out.fw_minor, 0xFF);
  EXPECT_EQ(out.fw_patch, 0xFF);
  EXPECT_EQ(out.samples, 0xFFFF);
  EXPECT_EQ(out.interval_us, 0xFFFF);
  EXPECT_EQ(out.fs_sel, 0xFF);
  EXPECT_EQ(out.dlpf_cfg, 0xFF);
  EXPECT_EQ(out.who_am_i, 0xFF);
  EXPECT_EQ(out.flags, 0xFF);
}

TEST(Wire, CalibrationFrameBytes) {
  std::uint8_t b[w::kCalibrationFrameSize] = {};
  w::encode(w::CalibrationFrame{w::kStatusSensorFault, 10, 5000, std::numeric_limits<std::int32_t>::min(),
                                0xDEADBEEFu},
            b);
  const std::uint8_t want[14] = {0xA8, 6, 10, 0, 0x88, 0x13, 0, 0, 0, 0x80, 0xEF, 0xBE, 0xAD, 0xDE};
  for (int i = 0; i < 14; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  EXPECT_EQ(w::get_u16(b + 14), crc_reference(want, 14, 16, 0x1021, 0xFFFF));

  for (std::int32_t sum :
       {std::numeric_limits<std::int32_t>::min(), std::numeric_limits<std::int32_t>::max(), -32768 * 1000}) {
    const w::CalibrationFrame in{w::kStatusOk, 0xFFFF, 0xFFFF, sum, 0xFFFFFFFFu};
    w::encode(in, b);
    w::CalibrationFrame out{};
    ASSERT_TRUE(w::decode(b, out));
    EXPECT_EQ(out.status, in.status);
    EXPECT_EQ(out.samples, in.samples);
    EXPECT_EQ(out.interval_us, in.interval_us);
    EXPECT_EQ(out.bias_sum, in.bias_sum);
    EXPECT_EQ(out.spread_mlsb, in.spread_mlsb);
  }
}

TEST(Wire, AckFrameBytes) {
  std::uint8_t b[w::kAckFrameSize] = {};
  w::encode(w::AckFrame{w::kCommandCalibrate, w::kStatusBusy}, b);
  const std::uint8_t want[3] = {0xA9, 0x43, 5};
  for (int i = 0; i < 3; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  EXPECT_EQ(w::get_u16(b + 3), crc_reference(want, 3, 16, 0x1021, 0xFFFF));
  w::encode(w::AckFrame{0xFF, 0xFF}, b);
  w::AckFrame out{};
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.command, 0xFF);
  EXPECT_EQ(out.status, 0xFF);
}

TEST(Wire, RateFrameBytes) {
  std::uint8_t b[w::kRateFrameSize] = {};
  w::encode(w::RateFrame{258, -12}, b);
  const std::uint8_t want[5] = {0xAA, 0x02, 0x01, 0xF4, 0xFF};
  for (int i = 0; i < 5; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  EXPECT_EQ(w::get_u16(b + 5), crc_reference(want, 5, 16, 0x1021, 0xFFFF));
  w::RateFrame out{};
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.seq, 258);
  EXPECT_EQ(out.raw_z, -12);
  w::encode(w::RateFrame{65535, -32768}, b);
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.seq, 65535);
  EXPECT_EQ(out.raw_z, -32768);
}

TEST(Wire, TemperatureFrameBytes) {
  std::uint8_t b[w::kTemperatureFrameSize] = {};
  w::encode(w::TemperatureFrame{-1700, -1360, 2, 0}, b);
  const std::uint8_t want[7] = {0xAB, 0x5C, 0xF9, 0xB0, 0xFA, 0x02, 0x00};
  for (int i = 0; i < 7; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  EXPECT_EQ(w::get_u16(b + 7), crc_reference(want, 7, 16, 0x1021, 0xFFFF));
  w::TemperatureFrame out{};
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.cal_temp_raw, -1700);
  EXPECT_EQ(out.temp_raw, -1360);
  EXPECT_EQ(out.calibrations, 2);
  EXPECT_EQ(out.flags, 0);
}

TEST(Wire, TemperatureInCentiDegrees) {
  // deg C = raw / 340 + 36.53, rounded to 0.01 (half away from zero).
  for (const int raw : {-32768, -12420, -1700, -1, 0, 1, 340, 17000, 32767}) {
    const double c = raw / 340.0 + 36.53;
    EXPECT_NEAR(w::temp_centi_c(static_cast<std::int16_t>(raw)), c * 100.0, 0.501) << raw;
  }
  EXPECT_EQ(w::temp_centi_c(0), 3653);
  EXPECT_EQ(w::temp_centi_c(-1700), 3153);
}

TEST(Wire, ImuFrameBytes) {
  std::uint8_t b[w::kImuFrameSize] = {};
  w::encode(w::ImuFrame{5, {-120, 64, 16390}, -1700, {594, 6, 147}}, b);
  const std::uint8_t want[17] = {0xAC, 0x05, 0x00, 0x88, 0xFF, 0x40, 0x00, 0x06, 0x40,
                                 0x5C, 0xF9, 0x52, 0x02, 0x06, 0x00, 0x93, 0x00};
  for (int i = 0; i < 17; ++i) EXPECT_EQ(b[i], want[i]) << "byte " << i;
  EXPECT_EQ(w::get_u16(b + 17), crc_reference(want, 17, 16, 0x1021, 0xFFFF));
  w::ImuFrame out{};
  ASSERT_TRUE(w::decode(b, out));
  EXPECT_EQ(out.seq, 5);
  EXPECT_EQ(out.accel[2], 16390);
  EXPECT_EQ(out.temp_raw, -1700);
  EXPECT_EQ(out.gyro[0], 594);
}

TEST(Wire, ImuStreamAndBaudCommandBytes) {
  std::uint8_t m[w::kImuStreamCommandSize];
  w::encode_imu_stream_command(1000, m);
  const std::uint8_t want_m[4] = {0x4D, 0xE8, 0x03, 0xF5};
  for (int i = 0; i < 4; ++i) EXPECT_EQ(m[i], want_m[i]) << "byte " << i;
  std::uint8_t b[w::kBaudCommandSize];
  w::encode_baud_command(500000, b);
  const std::uint8_t want_b[6] = {0x42, 0x20, 0xA1, 0x07, 0x00, 0x8A};
  for (int i = 0; i < 6; ++i) EXPECT_EQ(b[i], want_b[i]) << "byte " << i;
  EXPECT_EQ(w::crc8(b, 5), crc_reference(b, 5, 8, 0x07, 0x00));
}

// Every single-bit flip of every CRC frame is caught, and the decoder leaves
// its output alone.
template <typename Frame>
void expect_every_bit_flip_fails(const Frame& frame, std::size_t size) {
  std::uint8_t good[w::kMaxFrameSize] = {};
  w::encode(frame, good);
  ASSERT_TRUE(w::crc_ok(good));
  for (std::size_t byte = 1; byte < size; ++byte) {  // byte 0 flips change the header itself
    for (int bit = 0; bit < 8; ++bit) {
      std::uint8_t bad[w::kMaxFrameSize];
      std::memcpy(bad, good, sizeof bad);
      bad[byte] = static_cast<std::uint8_t>(bad[byte] ^ (1u << bit));
      EXPECT_FALSE(w::crc_ok(bad)) << "byte " << byte << " bit " << bit;
      Frame out{};
      std::memset(&out, 0x5A, sizeof out);
      Frame before = out;
      EXPECT_FALSE(w::decode(bad, out));
      EXPECT_EQ(std::memcmp(&out, &before, sizeof out), 0);
    }
  }
  // A header changed into another known header is refused by the decoder.
  std::uint8_t other[w::kMaxFrameSize];
  std::memcpy(other, good, sizeof other);
  other[0] = other[0] == w::kHeaderAck ? w::kHeaderExtended : w::kHeaderAck;
  Frame out{};
  EXPECT_FALSE(w::decode(other, out));
}

TEST(Wire, FlippedBitFailsTheCrc) {
  expect_every_bit_flip_fails(w::ExtendedFrame{7, 123456, -99, 1}, w::kExtendedFrameSize);
  expect_every_bit_flip_fails(w::IdentityFrame{1, 0, 0, 10, 5000, 0, 3, 0x68, 0}, w::kIdentityFrameSize);
  expect_every_bit_flip_fails(w::CalibrationFrame{0, 10, 5000, -1234, 5678}, w::kCalibrationFrameSize);
  expect_every_bit_flip_fails(w::AckFrame{'Z', 0}, w::kAckFrameSize);
  expect_every_bit_flip_fails(w::RateFrame{9, -300}, w::kRateFrameSize);
  expect_every_bit_flip_fails(w::TemperatureFrame{-1700, 12, 3, 0x10}, w::kTemperatureFrameSize);
  expect_every_bit_flip_fails(w::ImuFrame{9, {-1, 2, 16384}, -1700, {100, -200, 300}}, w::kImuFrameSize);
}

TEST(Wire, CrcOkRefusesUnknownHeaders) {
  std::uint8_t b[w::kMaxFrameSize] = {0x00};
  EXPECT_FALSE(w::crc_ok(b));
  b[0] = 0xAD;
  EXPECT_FALSE(w::crc_ok(b));
}

}  // namespace
