// The replay path end to end in-process: a generated device stream ->
// run_replay -> Session -> RunFiles -> logs read back with gyro::LogReader.
// Noise and lost bytes must never yield a value that was not sent.
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "capture_host.h"
#include "gyro/log.h"
#include "replay.h"
#include "run_files.h"
#include "session.h"
#include "stream_gen.h"

namespace gyro::capture {
namespace {

namespace fs = std::filesystem;
using testgen::make_stream;
using testgen::StreamSpec;

struct TempDir {
  fs::path path;
  TempDir() {
    std::string t = (fs::temp_directory_path() / "gyro-capture-test-XXXXXX").string();
    path = ::mkdtemp(t.data());
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
};

struct LogData {
  LogInfo info;
  std::vector<LogRow> rows;
  std::vector<double> t_dev_s;  // read by hand: LogReader hands out t_s and yaw_deg only
  std::vector<std::string> warnings;
};

LogData read_log(const fs::path& p) {
  LogData d;
  auto reader = LogReader::open(p);
  EXPECT_TRUE(reader) << (reader ? "" : reader.error().message);
  if (!reader) return d;
  d.info = reader->info();
  for (;;) {
    auto batch = reader->next_batch();
    EXPECT_TRUE(batch) << (batch ? "" : batch.error().message);
    if (!batch || batch->empty()) break;
    d.rows.insert(d.rows.end(), batch->begin(), batch->end());
  }
  d.warnings = reader->warnings();
  // t_dev_s, if the log has it, is the 4th column.
  std::ifstream in(p);
  std::string line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (!header) {
      header = true;
      continue;
    }
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (std::size_t comma; (comma = line.find(',', start)) != std::string::npos; start = comma + 1)
      fields.push_back(line.substr(start, comma - start));
    fields.push_back(line.substr(start));
    if (fields.size() == 4) d.t_dev_s.push_back(std::stod(fields[3]));
  }
  return d;
}

std::string meta(const LogData& d, std::string_view key) {
  const auto v = d.info.get(key);
  return v ? std::string(*v) : std::string("<absent>");
}

struct ReplayResult {
  Outcome outcome;
  std::string message;
  SessionStats stats;
  std::size_t fed;
};

ReplayResult replay(const fs::path& dir, const std::vector<std::uint8_t>& bytes, SessionConfig c) {
  c.flush_before_request = false;
  RunFiles files(dir, {{"port", "replay:test"}, {"baud", "115200"}});
  CaptureHost host(files);
  Session s(c, host);
  const std::size_t fed = run_replay(s, bytes);
  return {s.outcome(), s.message(), s.stats(), fed};
}

SessionConfig config_for(const StreamSpec& spec) {
  SessionConfig c;
  c.runs = spec.runs;
  c.readings = spec.readings;
  c.paper_firmware = !spec.our_firmware;
  c.header_byte = spec.header;
  c.frame = spec.extended ? FrameChoice::extended : FrameChoice::paper;
  return c;
}

// Every value in `got` is the next unused value of `sent` (in order, values
// equal to the log's 6 decimals): a capture may miss values, never invent or
// reorder them.
void expect_subsequence(const std::vector<double>& got, const std::vector<double>& sent, const std::string& what) {
  std::size_t j = 0;
  for (std::size_t i = 0; i < got.size(); ++i) {
    while (j < sent.size() && std::fabs(sent[j] - got[i]) > 5.1e-7) ++j;
    ASSERT_LT(j, sent.size()) << what << ": logged value #" << i << " = " << got[i]
                              << " was never sent (or is out of order)";
    ++j;
  }
}

TEST(Replay, CleanPaperStreamGivesCompleteLogsWithTheirMetadata) {
  // Setup: our firmware, paper frames, 2 N x 2 rounds of 120 readings.
  TempDir tmp;
  StreamSpec spec;
  spec.runs = {{10, 1}, {10, 2}, {100, 1}, {100, 2}};
  spec.readings = 120;
  const auto stream = make_stream(spec);
  // Act
  const auto r = replay(tmp.path, stream.bytes, config_for(spec));
  // Check
  ASSERT_EQ(r.outcome, Outcome::completed) << r.message;
  EXPECT_EQ(r.fed, stream.bytes.size());
  std::size_t t = 0;
  for (auto [n, round] : spec.runs) {
    const fs::path p = tmp.path / run_file_name(n, round);
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_FALSE(fs::exists(fs::path(p.string() + ".partial")));
    const LogData d = read_log(p);
    EXPECT_EQ(d.info.samples, n);
    EXPECT_EQ(d.info.round, round);
    EXPECT_TRUE(d.warnings.empty());
    EXPECT_EQ(meta(d, "interval_ms"), "15");
    EXPECT_EQ(meta(d, "frame"), "paper");
    EXPECT_EQ(meta(d, "firmware"), "gyro-drift 1.2.3");
    EXPECT_EQ(meta(d, "port"), "replay:test");
    EXPECT_EQ(meta(d, "bias_sum_lsb"), std::to_string(testgen::bias_sum_for(n)));
    EXPECT_EQ(meta(d, "stillness_sd_lsb"), fmt::format("{:.3f}", (850000.0 + n) * 1e-3));
    // 850 LSB is far above the stillness limit, but the recording went on
    // polling with it (made without the check): replayed as recorded, said so.
    EXPECT_EQ(meta(d, "stillness_check"), "over the limit, replayed as recorded");
    EXPECT_EQ(meta(d, "calibration_rejections"), "0");
    EXPECT_NE(meta(d, "started_at"), "<absent>");
    ASSERT_EQ(d.rows.size(), 120u);
    for (std::size_t k = 0; k < d.rows.size(); ++k, ++t) {
      EXPECT_NEAR(d.rows[k].t_s, 0.015 * static_cast<double>(k), 1e-9);
      EXPECT_NEAR(d.rows[k].yaw_deg, stream.truth[t].yaw_deg, 5.1e-7) << "run N=" << n << " k=" << k;
    }
  }
  EXPECT_EQ(r.stats.decoder.resyncs, 0u);
}

TEST(Replay, RecordedRetryOfAMovingCalibrationReplaysAsItRan) {
  // Setup: a capture that rejected one moving calibration per run and used
  // the still one after it (9 LSB).
  TempDir tmp;
  StreamSpec spec;
  spec.extended = true;
  spec.runs = {{10, 1}, {100, 1}};
  spec.readings = 50;
  spec.moving_calibrations = 1;
  spec.still_spread_mlsb = 9000;
  const auto stream = make_stream(spec);
  // Act
  const auto r = replay(tmp.path, stream.bytes, config_for(spec));
  // Check: each moving one rejected again, each run logged whole with its still one.
  ASSERT_EQ(r.outcome, Outcome::completed) << r.message;
  EXPECT_EQ(r.stats.calibrations_rejected, 2u);
  std::size_t t = 0;
  for (auto [n, round] : spec.runs) {
    const LogData d = read_log(tmp.path / run_file_name(n, round));
    EXPECT_EQ(meta(d, "stillness_sd_lsb"), "9.000");
    EXPECT_EQ(meta(d, "calibration_rejections"), "1");
    EXPECT_EQ(meta(d, "stillness_check"), "<absent>");
    ASSERT_EQ(d.rows.size(), 50u);
    for (std::size_t k = 0; k < d.rows.size(); ++k, ++t) {
      EXPECT_NEAR(d.rows[k].yaw_deg, stream.truth[t].yaw_deg, 5.1e-7) << "N=" << n << " k=" << k;
    }
  }
}

TEST(Replay, ExtendedStreamHasTDevColumnAcrossTheClockWrap) {
  TempDir tmp;
  StreamSpec spec;
  spec.extended = true;
  spec.runs = {{50, 1}};
  spec.readings = 400;
  const auto stream = make_stream(spec);
  const auto r = replay(tmp.path, stream.bytes, config_for(spec));
  ASSERT_EQ(r.outcome, Outcome::completed) << r.message;
  const LogData d = read_log(tmp.path / "n50_r1.csv");
  ASSERT_EQ(d.info.columns, (std::vector<std::string>{"seq", "t_s", "yaw_deg", "t_dev_s"}));
  ASSERT_EQ(d.rows.size(), 400u);
  ASSERT_EQ(d.t_dev_s.size(), 400u);
  for (std::size_t k = 0; k < 400; ++k) {
    EXPECT_NEAR(d.rows[k].yaw_deg, stream.truth[k].yaw_deg, 5.1e-7);
    EXPECT_NEAR(d.t_dev_s[k], stream.truth[k].t_dev_s, 5.1e-7) << k;
  }
  // The device clock wrapped (it starts 65.5 ms before 2^32 us) and t_dev_s
  // kept growing.
  EXPECT_GT(d.t_dev_s.back(), 5.9);
}

// A seeded noisy stream of our firmware: the runs, `readings` each, the
// faults (garbage_every, drop_every) left for the caller to set.
StreamSpec seeded_spec(bool extended, std::uint64_t seed, std::vector<std::pair<int, int>> runs, int readings) {
  StreamSpec spec;
  spec.extended = extended;
  spec.runs = std::move(runs);
  spec.readings = readings;
  spec.seed = seed;
  return spec;
}

// Names a seeded case in failure messages.
std::string case_name(std::uint64_t seed, bool extended) {
  return fmt::format("seed {} {}", seed, extended ? "extended" : "paper");
}

// The yaw of every intact reading in the stream, in order.
std::vector<double> sent_yaw(const testgen::Stream& stream) {
  std::vector<double> sent;
  for (const auto& v : stream.truth) sent.push_back(v.yaw_deg);
  return sent;
}

// The log of run (n, round) in dir: its final name, else its .partial name.
fs::path run_log_path(const fs::path& dir, int n, int round) {
  fs::path p = dir / run_file_name(n, round);
  if (!fs::exists(p)) p += ".partial";
  return p;
}

void garbage_case(bool extended) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    {
      TempDir tmp;
      StreamSpec spec = seeded_spec(extended, seed, {{10, 1}, {1000, 1}}, 300);
      spec.garbage_every = 9;
      const auto stream = make_stream(spec);
      const auto r = replay(tmp.path, stream.bytes, config_for(spec));
      const std::string what = case_name(seed, extended);
      EXPECT_GT(r.stats.decoder.resyncs + r.stats.decoder.crc_failures, 0u) << what;
      const std::vector<double> sent = sent_yaw(stream);
      std::vector<double> got;
      std::size_t total = 0;
      for (auto [n, round] : spec.runs) {
        const fs::path p = run_log_path(tmp.path, n, round);
        ASSERT_TRUE(fs::exists(p)) << what << " " << p;
        const LogData d = read_log(p);
        for (const auto& row : d.rows) got.push_back(row.yaw_deg);
        total += d.rows.size();
      }
      expect_subsequence(got, sent, what);
      // Most of the values survive: every frame is intact, only separated.
      EXPECT_GE(total, extended ? 590u : 150u) << what;
    }
  }
}

void lost_byte_case(bool extended) {
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    {
      TempDir tmp;
      StreamSpec spec = seeded_spec(extended, seed, {{100, 1}, {100, 2}}, 250);
      spec.drop_every = 11;
      const auto stream = make_stream(spec);
      const auto r = replay(tmp.path, stream.bytes, config_for(spec));
      const std::string what = case_name(seed, extended);
      const std::vector<double> sent = sent_yaw(stream);
      std::vector<double> got;
      for (auto [n, round] : spec.runs) {
        const fs::path p = run_log_path(tmp.path, n, round);
        ASSERT_TRUE(fs::exists(p)) << what;
        const LogData d = read_log(p);
        EXPECT_EQ(d.info.samples, n);
        for (const auto& row : d.rows) got.push_back(row.yaw_deg);
        // A run with lost replies cannot complete: it stays .partial.
        EXPECT_EQ(p.extension(), ".partial") << what;
      }
      expect_subsequence(got, sent, what);
      EXPECT_GT(r.stats.decoder.resyncs + r.stats.decoder.crc_failures, 0u) << what;
      EXPECT_GT(got.size(), extended ? sent.size() * 3 / 4 : sent.size() / 4) << what;
    }
  }
}

TEST(Replay, GarbageNeverYieldsAWrongExtendedValueAndIsCounted) { garbage_case(true); }
TEST(Replay, LostBytesNeverYieldAWrongExtendedValue) { lost_byte_case(true); }

// Paper frames (no CRC) in a continuous recorded stream: the hard case
// ("A5 A5 43 | A4 | A5 AC 43 ...": a frame whose low byte is 0xA5 followed
// by garbage reads two ways). The decoder must drop what is ambiguous.
TEST(Replay, GarbageNeverYieldsAWrongPaperValue) { garbage_case(false); }
TEST(Replay, LostBytesNeverYieldAWrongPaperValue) { lost_byte_case(false); }

// The paper's firmware never answers identify: replayed without
// --paper-firmware its recording gives no reading, and the replay says why.
TEST(Replay, PaperOnlyStreamWithoutPaperFirmwareSaysToUseIt) {
  TempDir tmp;
  StreamSpec spec;
  spec.our_firmware = false;
  spec.readings = 50;
  const auto stream = make_stream(spec);
  auto c = config_for(spec);
  c.paper_firmware = false;
  RunFiles files(tmp.path, {{"port", "replay:test"}});
  CaptureHost host(files);
  Session s(c, host);
  run_replay(s, stream.bytes);
  EXPECT_EQ(s.stats().readings, 0u);
  const auto hint = replay_hint(stream.bytes, c, s.stats());
  ASSERT_TRUE(hint);
  EXPECT_NE(hint->find("--paper-firmware"), std::string::npos) << *hint;
  EXPECT_NE(hint->find("50 paper frames"), std::string::npos) << *hint;
  // No hint with --paper-firmware, nor for a stream of our firmware.
  EXPECT_FALSE(replay_hint(stream.bytes, config_for(spec), s.stats()));
  StreamSpec ours;
  ours.readings = 50;
  EXPECT_FALSE(replay_hint(make_stream(ours).bytes, c, s.stats()));
}

// A recording of the paper's firmware (paper frames only, no CRC) with line
// noise and lost bytes, replayed: once the alignment is confirmed, the frames
// that confirmed it are kept too. No value that was not sent, and the share
// of the intact frames kept (`min_share`; before rule 3d of
// gyro/frame_decoder.h it was 88 %).
void noisy_paper_stream_case(bool garbage_like_headers, double min_share) {
  std::size_t sent_total = 0;
  std::size_t got_total = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    TempDir tmp;
    StreamSpec spec;
    spec.our_firmware = false;
    spec.runs = {{10, 1}, {100, 1}};
    spec.readings = 300;
    spec.garbage_every = 47;  // coprime with drop_every: no reply both loses a byte and has garbage after it
    spec.drop_every = 101;    // (that would be a changed byte, which no decoder can tell without a CRC)
    spec.garbage_like_headers = garbage_like_headers;
    spec.seed = seed;
    const auto stream = make_stream(spec);
    const auto r = replay(tmp.path, stream.bytes, config_for(spec));
    const std::string what = case_name(seed, false);
    EXPECT_GT(r.stats.decoder.resyncs, 0u) << what;
    std::vector<double> got;
    for (auto [n, round] : spec.runs) {
      const fs::path p = run_log_path(tmp.path, n, round);
      if (!fs::exists(p)) continue;  // the first run took the second's readings
      for (const auto& row : read_log(p).rows) got.push_back(row.yaw_deg);
    }
    expect_subsequence(got, sent_yaw(stream), what);
    sent_total += stream.truth.size();
    got_total += got.size();
  }
  EXPECT_GE(static_cast<double>(got_total), min_share * static_cast<double>(sent_total))
      << got_total << " of " << sent_total << " intact readings replayed";
}

// Line noise: random bytes. A lost byte costs the damaged frame and the one
// after it (the bytes read as well as a whole frame and 2 garbage bytes).
TEST(Replay, NoisyPaperFirmwareStreamKeepsTheConfirmingFrames) { noisy_paper_stream_case(false, 0.98); }

// Garbage made of header values half the time: each such burst reads two ways
// more often, and the decoder drops rather than guesses.
TEST(Replay, NoisyPaperFirmwareStreamWithHeaderLikeGarbageLosesOnlyNextToIt) {
  noisy_paper_stream_case(true, 0.975);
}

TEST(Replay, PaperFirmwareWithAnotherHeaderByteAndNanWhileCalibrating) {
  TempDir tmp;
  StreamSpec spec;
  spec.our_firmware = false;
  spec.header = 0x5B;
  spec.nan_replies = 7;
  spec.runs = {{10, 1}, {500, 1}};
  spec.readings = 80;
  const auto stream = make_stream(spec);
  const auto r = replay(tmp.path, stream.bytes, config_for(spec));
  ASSERT_EQ(r.outcome, Outcome::completed) << r.message;
  EXPECT_EQ(r.stats.invalid_replies, 14u);
  std::size_t t = 0;
  for (auto [n, round] : spec.runs) {
    const LogData d = read_log(tmp.path / run_file_name(n, round));
    ASSERT_EQ(d.rows.size(), 80u);
    EXPECT_EQ(meta(d, "header_byte"), "0x5B");
    for (const auto& row : d.rows) EXPECT_NEAR(row.yaw_deg, stream.truth[t++].yaw_deg, 5.1e-7);
  }
}

TEST(Replay, StreamEndingEarlyKeepsThePartialAndStops) {
  TempDir tmp;
  StreamSpec spec;
  spec.runs = {{10, 1}};
  spec.readings = 90;
  const auto stream = make_stream(spec);
  auto c = config_for(spec);
  c.readings = 150;
  const auto r = replay(tmp.path, stream.bytes, c);
  EXPECT_EQ(r.outcome, Outcome::stopped);
  EXPECT_FALSE(fs::exists(tmp.path / "n10_r1.csv"));
  const LogData d = read_log(tmp.path / "n10_r1.csv.partial");
  EXPECT_EQ(d.rows.size(), 90u);
}

TEST(Replay, ResumeSkipsFinishedRunsAndKeepsAnOldPartialAside) {
  // Setup: a first campaign that ends after 1.5 runs.
  TempDir tmp;
  StreamSpec spec;
  spec.runs = {{10, 1}, {10, 2}};
  spec.readings = 60;
  const auto full = make_stream(spec);
  const std::vector<std::uint8_t> cut(full.bytes.begin(),
                                      full.bytes.begin() + static_cast<std::ptrdiff_t>(full.bytes.size() * 3 / 4));
  auto first = replay(tmp.path, cut, config_for(spec));
  ASSERT_EQ(first.outcome, Outcome::stopped);
  ASSERT_TRUE(fs::exists(tmp.path / "n10_r1.csv"));
  ASSERT_TRUE(fs::exists(tmp.path / "n10_r2.csv.partial"));
  // Without --resume the campaign refuses to touch the directory.
  auto refused = plan_runs(tmp.path, spec.runs, false);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.error().message.find("n10_r1.csv: exists already"), std::string::npos);
  // Act: resume with a stream of the missing run only.
  auto todo = plan_runs(tmp.path, spec.runs, true);
  ASSERT_TRUE(todo);
  ASSERT_EQ(*todo, (std::vector<std::pair<int, int>>{{10, 2}}));
  StreamSpec rest = spec;
  rest.runs = *todo;
  const auto stream = make_stream(rest);
  auto c = config_for(rest);
  const auto r = replay(tmp.path, stream.bytes, c);
  // Check
  ASSERT_EQ(r.outcome, Outcome::completed) << r.message;
  EXPECT_EQ(read_log(tmp.path / "n10_r2.csv").rows.size(), 60u);
  EXPECT_TRUE(fs::exists(tmp.path / "n10_r2.csv.partial.1"));  // the earlier attempt, kept
  EXPECT_FALSE(fs::exists(tmp.path / "n10_r2.csv.partial"));
}

TEST(Replay, UnwritableOutputIsAClearError) {
  TempDir tmp;
  const fs::path file = tmp.path / "not-a-dir";
  std::ofstream(file) << "x";
  auto r = plan_runs(file, {{10, 1}}, false);
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, Errc::io_error);
  EXPECT_NE(r.error().message.find("not-a-dir"), std::string::npos) << r.error().message;
}

TEST(Replay, CommittedFixturesMatchTheirGenerator) {
  // tests/capture/fixtures/extended_noisy.bin was made by make_stream with
  // the spec below (see tests/capture/README.md): regenerate and compare.
  StreamSpec spec;
  spec.extended = true;
  spec.runs = {{10, 1}, {100, 1}};
  spec.readings = 200;
  spec.garbage_every = 13;
  spec.drop_every = 29;
  spec.seed = 7;
  const auto s = make_stream(spec);
  std::ifstream in(std::string(GYRO_CAPTURE_FIXTURES) + "/extended_noisy.bin", std::ios::binary);
  ASSERT_TRUE(in) << "fixture missing";
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes, s.bytes);
}

}  // namespace
}  // namespace gyro::capture
