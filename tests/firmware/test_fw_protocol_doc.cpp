// Tests that docs/protocol.md matches gyro/wire.h: every example byte string
// in it is a well-formed frame or command (right length for its first byte,
// right CRC), every frame layout table adds up to the frame size wire.h
// gives for its header, and the status and flag tables carry wire.h's
// values. A change to either side without the other fails here.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "fw_device.h"
#include "gyro/wire.h"

namespace {

namespace w = gyro::wire;

std::string read_doc() {
  std::ifstream in(GYRO_DOCS_DIR "/protocol.md");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The text of the section that starts with `heading` (up to the next
// heading of the same or a higher level).
std::string section(const std::string& doc, const std::string& heading) {
  const auto start = doc.find(heading);
  if (start == std::string::npos) return {};
  const std::string level = heading.substr(0, heading.find(' ') + 1);  // "## " or "### "
  auto end = doc.find("\n#", start + heading.size());
  while (end != std::string::npos) {
    const auto hashes = doc.find_first_not_of('#', end + 1) - (end + 1);
    if (hashes <= level.size() - 1) break;
    end = doc.find("\n#", end + 1);
  }
  return doc.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

std::vector<std::uint8_t> parse_hex(const std::string& s) {
  std::vector<std::uint8_t> out;
  std::istringstream in(s);
  std::string tok;
  while (in >> tok) out.push_back(static_cast<std::uint8_t>(std::stoul(tok, nullptr, 16)));
  return out;
}

TEST(FwProtocolDoc, DocumentExists) {
  const std::string doc = read_doc();
  ASSERT_FALSE(doc.empty()) << GYRO_DOCS_DIR "/protocol.md";
}

TEST(FwProtocolDoc, EveryExampleIsAWellFormedFrameOrCommand) {
  const std::string doc = read_doc();
  const std::regex example("`((?:[0-9A-F]{2} ){2,}[0-9A-F]{2})`");
  int checked = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), example); it != std::sregex_iterator(); ++it) {
    const std::string text = (*it)[1];
    const auto bytes = parse_hex(text);
    SCOPED_TRACE(text);
    if (bytes[0] == w::kCommandCalibrate || bytes[0] == w::kCommandStream ||
        bytes[0] == w::kCommandImuStream || bytes[0] == w::kCommandBaud) {
      ASSERT_EQ(bytes.size(), w::command_size(bytes[0]));
      EXPECT_EQ(w::crc8(bytes.data(), bytes.size() - 1), bytes.back()) << "CRC-8";
    } else {
      ASSERT_NE(w::frame_size(bytes[0]), 0u) << "first byte is no header";
      ASSERT_EQ(bytes.size(), w::frame_size(bytes[0])) << "length for this header";
      EXPECT_TRUE(w::crc_ok(bytes.data())) << "CRC-16";
    }
    ++checked;
  }
  EXPECT_GE(checked, 10) << "the examples were found";
}

TEST(FwProtocolDoc, PaperExamplesDecodeToTheirValues) {
  const std::string doc = read_doc();
  // "0.25 deg = `A5 00 34`, -1.5 deg = `A5 00 BE`"
  const std::regex example("(-?[0-9.]+) deg = `(A5 [0-9A-F]{2} [0-9A-F]{2})`");
  int checked = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), example); it != std::sregex_iterator(); ++it) {
    const auto bytes = parse_hex((*it)[2]);
    w::PaperFrame p{};
    ASSERT_TRUE(w::decode(bytes.data(), p));
    EXPECT_EQ(w::float_from_binary16(p.yaw_binary16), std::stof((*it)[1])) << (*it)[0];
    ++checked;
  }
  EXPECT_EQ(checked, 2);
  EXPECT_NE(doc.find("`A5 00 7E`"), std::string::npos) << "the NaN reply";
  EXPECT_EQ(w::kBinary16QuietNaN, 0x7E00);
}

TEST(FwProtocolDoc, FrameTablesAddUpToTheFrameSizes) {
  const std::string doc = read_doc();
  const std::regex heading("### ([A-Za-z]+Frame) `([0-9A-F]{2})` \\(([0-9]+) bytes\\)");
  const std::regex row("\\n\\| ([0-9]+) \\| ([0-9]+) \\|");
  int frames = 0;
  for (auto it = std::sregex_iterator(doc.begin(), doc.end(), heading); it != std::sregex_iterator(); ++it) {
    const std::string name = (*it)[1];
    SCOPED_TRACE(name);
    const auto header = static_cast<std::uint8_t>(std::stoul((*it)[2], nullptr, 16));
    const auto size = std::stoul((*it)[3]);
    EXPECT_EQ(w::frame_size(header), size);
    const std::string body = section(doc, (*it)[0]);
    std::size_t next_offset = 0;
    for (auto r = std::sregex_iterator(body.begin(), body.end(), row); r != std::sregex_iterator(); ++r) {
      EXPECT_EQ(std::stoul((*r)[1]), next_offset) << "offsets are contiguous";
      next_offset = std::stoul((*r)[1]) + std::stoul((*r)[2]);
    }
    EXPECT_EQ(next_offset, size) << "the rows cover the frame";
    ++frames;
  }
  EXPECT_EQ(frames, 8) << "paper, extended, identity, calibration, ack, rate, temperature, imu";
  // The tables of the commands with a payload.
  for (const auto& [title, size] :
       {std::pair<std::string, std::size_t>{"### Recalibrate `C`", w::kCalibrateCommandSize},
        {"### Rate stream `S`", w::kStreamCommandSize},
        {"### IMU stream `M`", w::kImuStreamCommandSize},
        {"### Baud `B`", w::kBaudCommandSize}}) {
    SCOPED_TRACE(title);
    const std::string cmd = section(doc, title);
    ASSERT_FALSE(cmd.empty());
    std::size_t end = 0;
    for (auto r = std::sregex_iterator(cmd.begin(), cmd.end(), row); r != std::sregex_iterator(); ++r) {
      end = std::stoul((*r)[1]) + std::stoul((*r)[2]);
    }
    EXPECT_EQ(end, size);
  }
}

TEST(FwProtocolDoc, StatusAndFlagTablesCarryTheHeadersValues) {
  const std::string doc = read_doc();
  const std::map<std::string, int> statuses = {{"ok", w::kStatusOk},
                                               {"unknown command", w::kStatusUnknownCommand},
                                               {"bad CRC", w::kStatusBadCrc},
                                               {"truncated", w::kStatusTruncated},
                                               {"out of range", w::kStatusOutOfRange},
                                               {"busy", w::kStatusBusy},
                                               {"sensor fault", w::kStatusSensorFault}};
  const std::string status_section = section(doc, "## Status codes");
  const std::regex status_row("\\n\\| ([0-9]+) \\| ([a-zA-Z ]+) \\|");
  int found = 0;
  for (auto r = std::sregex_iterator(status_section.begin(), status_section.end(), status_row);
       r != std::sregex_iterator(); ++r) {
    const auto it = statuses.find((*r)[2]);
    ASSERT_NE(it, statuses.end()) << "unknown status name " << (*r)[2];
    EXPECT_EQ(std::stoi((*r)[1]), it->second) << it->first;
    ++found;
  }
  EXPECT_EQ(found, static_cast<int>(statuses.size()));

  const std::map<std::string, int> flags = {
      {"calibrating", w::kFlagCalibrating},    {"sensor fault", w::kFlagSensorFault},
      {"yaw saturated", w::kFlagYawSaturated}, {"uncalibrated", w::kFlagUncalibrated},
      {"streaming", w::kFlagStreaming},        {"watchdog reset", w::kFlagWatchdogReset}};
  const std::string flag_section = section(doc, "## Flags");
  const std::regex flag_row("\\n\\| 0x([0-9A-F]{2}) \\| ([a-z ]+) \\|");
  found = 0;
  for (auto r = std::sregex_iterator(flag_section.begin(), flag_section.end(), flag_row);
       r != std::sregex_iterator(); ++r) {
    const auto it = flags.find((*r)[2]);
    ASSERT_NE(it, flags.end()) << "unknown flag name " << (*r)[2];
    EXPECT_EQ(std::stoi((*r)[1], nullptr, 16), it->second) << it->first;
    ++found;
  }
  EXPECT_EQ(found, static_cast<int>(flags.size()));
}

TEST(FwProtocolDoc, CommandTableCarriesTheHeadersBytes) {
  const std::string doc = read_doc();
  const std::string commands = section(doc, "## Commands (PC -> device)");
  const std::map<std::uint8_t, std::size_t> expected = {{w::kRequestPaper, 1},
                                                        {w::kRequestExtended, 1},
                                                        {w::kCommandIdentify, 1},
                                                        {w::kCommandZero, w::kZeroCommandSize},
                                                        {w::kCommandCalibrate, w::kCalibrateCommandSize},
                                                        {w::kCommandStream, w::kStreamCommandSize},
                                                        {w::kCommandTemperature, 1},
                                                        {w::kCommandImuStream, w::kImuStreamCommandSize},
                                                        {w::kCommandBaud, w::kBaudCommandSize}};
  const std::regex row("\\n\\| `([0-9A-F]{2})` `'(.)'` \\| [a-z ]+ \\| ([0-9]+) \\|");
  int found = 0;
  for (auto r = std::sregex_iterator(commands.begin(), commands.end(), row); r != std::sregex_iterator();
       ++r) {
    const auto byte = static_cast<std::uint8_t>(std::stoul((*r)[1], nullptr, 16));
    EXPECT_EQ(byte, static_cast<std::uint8_t>(std::string((*r)[2])[0])) << "hex and character agree";
    const auto it = expected.find(byte);
    ASSERT_NE(it, expected.end()) << (*r)[0];
    EXPECT_EQ(std::stoul((*r)[3]), it->second);
    EXPECT_EQ(w::command_size(byte), it->second);
    ++found;
  }
  EXPECT_EQ(found, 9);
}

// The temperature examples decode to the values the text gives, with the
// datasheet's formula; the ImuFrame example's fields are the text's.
TEST(FwProtocolDoc, TemperatureAndImuExamplesDecodeToTheirValues) {
  const std::string doc = read_doc();
  const std::string temp = section(doc, "### TemperatureFrame `AB`");
  ASSERT_FALSE(temp.empty());
  EXPECT_NE(temp.find("deg C = raw / 340 + 36.53"), std::string::npos);
  const auto t = parse_hex("AB 5C F9 B0 FA 02 00 93 20");
  ASSERT_NE(temp.find("`AB 5C F9 B0 FA 02 00 93 20`"), std::string::npos);
  w::TemperatureFrame tf{};
  ASSERT_TRUE(w::decode(t.data(), tf));
  EXPECT_EQ(tf.cal_temp_raw, -1700);
  EXPECT_EQ(w::temp_centi_c(tf.cal_temp_raw), 3153) << "31.53 deg C";
  EXPECT_NE(temp.find("31.53 deg C"), std::string::npos);
  EXPECT_EQ(w::temp_centi_c(tf.temp_raw), 3253) << "32.53 deg C";
  EXPECT_NE(temp.find("32.53 deg C"), std::string::npos);
  EXPECT_EQ(tf.calibrations, 2);
  EXPECT_EQ(tf.flags, 0);
  const auto none = parse_hex("AB 00 80 B0 FA 00 09 55 19");
  ASSERT_NE(temp.find("`AB 00 80 B0 FA 00 09 55 19`"), std::string::npos);
  ASSERT_TRUE(w::decode(none.data(), tf));
  EXPECT_EQ(tf.cal_temp_raw, w::kTempNotRead);
  EXPECT_EQ(tf.flags, w::kFlagCalibrating | w::kFlagUncalibrated);

  const std::string imu = section(doc, "### ImuFrame `AC`");
  const std::string bytes = "AC 05 00 88 FF 40 00 06 40 5C F9 52 02 06 00 93 00 B4 B4";
  ASSERT_NE(imu.find("`" + bytes + "`"), std::string::npos);
  const auto b = parse_hex(bytes);
  w::ImuFrame f{};
  ASSERT_TRUE(w::decode(b.data(), f));
  EXPECT_EQ(f.seq, 5);
  EXPECT_EQ(f.accel[0], -120);
  EXPECT_EQ(f.accel[1], 64);
  EXPECT_EQ(f.accel[2], 16390);
  EXPECT_EQ(f.temp_raw, -1700);
  EXPECT_EQ(f.gyro[0], 594);
  EXPECT_EQ(f.gyro[1], 6);
  EXPECT_EQ(f.gyro[2], 147);
  EXPECT_NE(imu.find("accel (-120, 64, 16390)"), std::string::npos);
  EXPECT_NE(imu.find("gyro (594, 6, 147)"), std::string::npos);
}

// The baud section names the header's speeds and fallback time, and its
// examples are the encoder's bytes.
TEST(FwProtocolDoc, BaudSectionCarriesTheHeadersValues) {
  const std::string baud = section(read_doc(), "### Baud `B`");
  ASSERT_FALSE(baud.empty());
  EXPECT_NE(baud.find(std::to_string(w::kBaudFast)), std::string::npos);
  EXPECT_NE(baud.find(std::to_string(w::kBaudDefault)), std::string::npos);
  EXPECT_NE(baud.find(std::to_string(w::kBaudFallbackMs / 1000u) + " s (`kBaudFallbackMs`)"),
            std::string::npos);
  for (const std::uint32_t rate : {w::kBaudFast, w::kBaudDefault}) {
    std::uint8_t cmd[w::kBaudCommandSize];
    w::encode_baud_command(rate, cmd);
    char text[32];
    std::snprintf(text, sizeof text, "`%02X %02X %02X %02X %02X %02X`", cmd[0], cmd[1], cmd[2], cmd[3],
                  cmd[4], cmd[5]);
    EXPECT_NE(baud.find(text), std::string::npos) << text;
  }
  // U2X at 16 MHz: 16e6 / (8 * (UBRR + 1)) is exact for UBRR = 3.
  EXPECT_EQ(16000000u % (8u * w::kBaudFast), 0u);
  EXPECT_NE(baud.find("UBRR0 = " + std::to_string(16000000u / (8u * w::kBaudFast) - 1u)), std::string::npos);
}

// `Z` carries a CRC-8 like `C` and `S`: the doc's bytes are the encoder's.
TEST(FwProtocolDoc, ZeroCommandBytesAreTheEncoders) {
  const std::string zero = section(read_doc(), "### Zero `Z`");
  ASSERT_FALSE(zero.empty());
  std::uint8_t cmd[w::kZeroCommandSize] = {};
  w::encode_zero_command(cmd);
  char text[8];
  std::snprintf(text, sizeof text, "`%02X %02X`", cmd[0], cmd[1]);
  EXPECT_NE(zero.find(text), std::string::npos) << "the section shows " << text;
  EXPECT_EQ(w::crc8(cmd, 1), cmd[1]);
  EXPECT_NE(zero.find("bad CRC"), std::string::npos) << "says what a stray `Z` gets";
}

// What the device does with a flood of unknown bytes is documented, with
// the firmware's interval.
TEST(FwProtocolDoc, UnknownByteRateLimitIsDocumented) {
  const std::string doc = read_doc();
  const std::string rule = "at most one unknown-command AckFrame every " +
                           std::to_string(gyro::fw::Device::kUnknownAckIntervalUs / 1000u) + " ms";
  EXPECT_NE(doc.find(rule), std::string::npos) << rule;
}

}  // namespace
