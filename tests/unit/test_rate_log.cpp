// test_rate_log.cpp: the raw rate stream, frames -> samples (seq unwrapping,
// lost and stale frames) -> file (format, metadata checks, I/O failures).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/rate_log.h"

namespace {

using gyro::RateSample;
using gyro::RateStreamAssembler;
using gyro::wire::RateFrame;

std::vector<RateSample> feed(RateStreamAssembler& a, const std::vector<RateFrame>& frames) {
  std::vector<RateSample> out;
  for (const auto& f : frames) {
    auto s = a.add(f);
    out.insert(out.end(), s.begin(), s.end());
  }
  return out;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::filesystem::path temp_path(const std::string& name) {
  return std::filesystem::temp_directory_path() / (name + std::to_string(::getpid()) + ".csv");
}

TEST(RateStreamAssembler, ConsecutiveFramesAreSlotsOnTheDeviceTimeBase) {
  RateStreamAssembler a(5000, 131.0);
  const auto s = feed(a, {{0, 131}, {1, -262}, {2, 0}});
  ASSERT_EQ(s.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_EQ(s[k].seq, k);
    EXPECT_DOUBLE_EQ(s[k].t_s, 0.005 * static_cast<double>(k));
    EXPECT_FALSE(s[k].lost);
  }
  EXPECT_DOUBLE_EQ(s[0].rate_dps, 1.0);
  EXPECT_DOUBLE_EQ(s[1].rate_dps, -2.0);
  EXPECT_EQ(s[1].raw_lsb, -262);
  EXPECT_EQ(a.received(), 3u);
  EXPECT_EQ(a.lost(), 0u);
}

TEST(RateStreamAssembler, MissingSlotsBecomeLostSamplesNotAShorterSeries) {
  RateStreamAssembler a(1000, 131.0);
  const auto s = feed(a, {{0, 10}, {1, 11}, {4, 14}, {5, 15}});
  ASSERT_EQ(s.size(), 6u);
  EXPECT_TRUE(s[2].lost && s[3].lost);
  EXPECT_TRUE(std::isnan(s[2].rate_dps));
  EXPECT_DOUBLE_EQ(s[3].t_s, 0.003);
  EXPECT_EQ(s[4].raw_lsb, 14);
  EXPECT_DOUBLE_EQ(s[4].t_s, 0.004);
  EXPECT_EQ(a.lost(), 2u);
  EXPECT_EQ(a.received(), 4u);
}

TEST(RateStreamAssembler, AFirstFrameAfterSlotZeroCountsTheSlotsBefore) {
  RateStreamAssembler a(2000, 131.0);
  const auto s = feed(a, {{3, 7}});
  ASSERT_EQ(s.size(), 4u);
  EXPECT_EQ(a.lost(), 3u);
  EXPECT_EQ(s.back().seq, 3u);
}

TEST(RateStreamAssembler, SeqUnwrapsAcross65536) {
  RateStreamAssembler a(1000, 131.0);
  std::vector<RateFrame> frames;
  for (std::uint32_t k = 0; k < 70000; ++k) frames.push_back({static_cast<std::uint16_t>(k & 0xFFFFu), 1});
  const auto s = feed(a, frames);
  ASSERT_EQ(s.size(), 70000u);
  EXPECT_EQ(s.back().seq, 69999u);
  EXPECT_DOUBLE_EQ(s.back().t_s, 69.999);
  EXPECT_EQ(a.lost(), 0u);
  // A gap across the wrap: 65534 -> 2 is 3 lost slots.
  RateStreamAssembler b(1000, 131.0);
  std::vector<RateFrame> wrap;
  for (std::uint32_t k = 0; k <= 65534; ++k) wrap.push_back({static_cast<std::uint16_t>(k), 0});
  wrap.push_back({2, 0});
  const auto t = feed(b, wrap);
  EXPECT_EQ(b.lost(), 3u);
  EXPECT_EQ(t.back().seq, 65538u);
}

TEST(RateStreamAssembler, FramesBehindTheExpectedSlotAreStale) {
  RateStreamAssembler a(1000, 131.0);
  feed(a, {{0, 1}, {1, 2}, {2, 3}});
  EXPECT_TRUE(a.add({2, 99}).empty()) << "a duplicate";
  EXPECT_TRUE(a.add({65000, 99}).empty()) << "behind by 539 slots";
  EXPECT_EQ(a.stale(), 2u);
  const auto s = a.add({3, 4});
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].seq, 3u);
  EXPECT_EQ(a.lost(), 0u);
}

TEST(RateLogWriter, WritesTheFormatWithLostSlotsAsNan) {
  const auto path = temp_path("gyro-rate-log-");
  {
    auto w =
        gyro::RateLogWriter::create(path, 5000, 131.0, {{"port", "/dev/ttyUSB0"}, {"firmware", "0.1.0"}});
    ASSERT_TRUE(w) << w.error().message;
    RateStreamAssembler a(5000, 131.0);
    for (const auto& s : feed(a, {{0, 148}, {2, -131}})) ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->close());
  }
  EXPECT_EQ(read_text(path),
            "# gyro-drift rate stream v1\n"
            "# interval_us: 5000\n"
            "# sensitivity_lsb_per_dps: 131\n"
            "# port: /dev/ttyUSB0\n"
            "# firmware: 0.1.0\n"
            "seq,t_s,rate_dps,raw_lsb\n"
            "0,0.000000,1.129771,148\n"
            "1,0.005000,nan,nan\n"
            "2,0.010000,-1.000000,-131\n");
  std::filesystem::remove(path);
}

TEST(RateLogWriter, RefusesBadArgumentsBeforeCreatingTheFile) {
  const auto path = temp_path("gyro-rate-bad-");
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 0, 131.0));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 0.0));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, std::nan("")));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"interval_us", "1"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a:b", "1"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a", "1\n2"}}));
  EXPECT_FALSE(gyro::RateLogWriter::create(path, 5000, 131.0, {{"a", "1"}, {"a", "2"}}));
  EXPECT_FALSE(std::filesystem::exists(path));
  auto missing = gyro::RateLogWriter::create("/nonexistent-dir/x.csv", 5000, 131.0);
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.error().code, gyro::Errc::io_error);
  EXPECT_NE(missing.error().message.find("/nonexistent-dir/x.csv"), std::string::npos);
}

TEST(RateLogWriter, ExclusiveCreateRefusesAnExistingFile) {
  const auto path = temp_path("gyro-rate-excl-");
  {
    std::ofstream out(path);
    out << "keep\n";
  }
  auto w = gyro::RateLogWriter::create(path, 5000, 131.0, {}, gyro::CreateMode::exclusive);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::io_error);
  EXPECT_EQ(read_text(path), "keep\n");
  std::filesystem::remove(path);
}

TEST(RateLogWriter, ADiskFullIsAnErrorOnEveryLaterCall) {
  auto w = gyro::RateLogWriter::create("/dev/full", 1000, 131.0);
  ASSERT_TRUE(w) << w.error().message;
  RateSample s;
  ASSERT_TRUE(w->write(s)) << "buffered";
  auto f = w->flush();
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().code, gyro::Errc::io_error);
  EXPECT_FALSE(w->write(s));
  EXPECT_FALSE(w->close());
}

// --- RateLogReader ---------------------------------------------------------

std::vector<gyro::RateRow> read_all(gyro::RateLogReader& r) {
  std::vector<gyro::RateRow> rows;
  for (;;) {
    auto b = r.next_batch();
    EXPECT_TRUE(b) << b.error().message;
    if (!b || b->empty()) break;
    rows.insert(rows.end(), b->begin(), b->end());
  }
  return rows;
}

TEST(RateLogReader, ReadsBackWhatTheWriterWroteWithLostSlotsAsNan) {
  const auto path = temp_path("gyro-rate-read-");
  {
    auto w = gyro::RateLogWriter::create(path, 5000, 131.0, {{"port", "/dev/ttyUSB0"}});
    ASSERT_TRUE(w) << w.error().message;
    RateStreamAssembler a(5000, 131.0);
    for (const auto& s : feed(a, {{0, 148}, {2, -131}, {3, 7}})) ASSERT_TRUE(w->write(s));
    ASSERT_TRUE(w->close());
  }
  gyro::LogReadOptions tiny;  // block and batch edges too
  tiny.block_bytes = 64;
  tiny.batch_rows = 1;
  for (const auto& options : {gyro::LogReadOptions{}, tiny}) {
    auto r = gyro::RateLogReader::open(path, options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->interval_us(), 5000.0);
    EXPECT_EQ(r->info().get("port"), "/dev/ttyUSB0");
    const auto rows = read_all(*r);
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0].t_s, 0.0);
    EXPECT_EQ(rows[0].rate_dps, 1.129771);
    EXPECT_EQ(rows[1].t_s, 0.005);
    EXPECT_TRUE(std::isnan(rows[1].rate_dps));
    EXPECT_EQ(rows[2].rate_dps, -1.0);
    EXPECT_EQ(rows[3].t_s, 0.015);
    EXPECT_EQ(r->rows_read(), 4u);
    EXPECT_TRUE(r->warnings().empty());
  }
  std::filesystem::remove(path);
}

TEST(RateLogReader, AnotherLoggersCsvWithCommentsAndOtherColumnsReads) {
  const std::string text =
      "# a raw rate stream from another logger\n# interval_us: 20000\nrate_dps,temp_c,t_s\n"
      "0.5,25.0,0.0\nNaN,25.0,0.02\n-1.25e-3,25.1,0.04\n";
  auto r = gyro::RateLogReader::from_text("other.csv", text);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->interval_us(), 20000.0);
  const auto rows = read_all(*r);
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].rate_dps, 0.5);
  EXPECT_TRUE(std::isnan(rows[1].rate_dps));
  EXPECT_EQ(rows[2].rate_dps, -1.25e-3);
  EXPECT_EQ(rows[2].t_s, 0.04);
}

TEST(RateLogReader, TheMagicLineOfAnotherVersionIsRefused) {
  auto r = gyro::RateLogReader::from_text("v2.csv", "# gyro-drift rate stream v2\nt_s,rate_dps\n0,1\n");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::parse_error);
  EXPECT_EQ(r.error().message.rfind("v2.csv:1: unsupported rate stream version", 0), 0u) << r.error().message;
}

TEST(RateLogReader, MissingColumnsBadNumbersAndABadIntervalNameWhere) {
  auto no_rate = gyro::RateLogReader::from_text("a.csv", "# interval_us: 5000\nseq,t_s,yaw_deg\n0,0,0\n");
  ASSERT_FALSE(no_rate);
  EXPECT_EQ(no_rate.error().code, gyro::Errc::missing_metadata);
  EXPECT_NE(no_rate.error().message.find("rate_dps"), std::string::npos) << no_rate.error().message;

  auto r = gyro::RateLogReader::from_text("b.csv", "t_s,rate_dps\n0.0,0.1\n0.01,zz\n");
  ASSERT_TRUE(r) << r.error().message;
  auto b = r->next_batch();
  ASSERT_FALSE(b);
  EXPECT_EQ(b.error().message.rfind("b.csv:3: column rate_dps", 0), 0u) << b.error().message;

  auto bad_interval = gyro::RateLogReader::from_text("c.csv", "# interval_us: fast\nt_s,rate_dps\n0,1\n");
  ASSERT_FALSE(bad_interval);
  EXPECT_EQ(bad_interval.error().code, gyro::Errc::parse_error);
  EXPECT_NE(bad_interval.error().message.find("interval_us"), std::string::npos)
      << bad_interval.error().message;
}

TEST(RateLogReader, ARunLogIsNotARateStream) {
  // The run log's magic is no key: value line, but a comment here; the missing
  // column names what is wrong.
  auto r = gyro::RateLogReader::from_text("run.csv",
                                          "# gyro-drift log v1\n# samples: 10\n# round: 1\n"
                                          "seq,t_s,yaw_deg\n0,0,0\n");
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().message.find("rate_dps"), std::string::npos) << r.error().message;
}

/// Every row of a rate stream read from `text`, or the first error's message.
std::string read_all(const std::string& text, std::vector<gyro::RateRow>& rows) {
  auto r = gyro::RateLogReader::from_text("x.csv", text);
  if (!r) return r.error().message;
  for (;;) {
    auto b = r->next_batch();
    if (!b) return b.error().message;
    if (b->empty()) return "";
    rows.insert(rows.end(), b->begin(), b->end());
  }
}

TEST(RateLogReader, TheWritersLayoutReadsAsTheSameRowsInAnyColumnOrder) {
  // The writer's own column order has a straight-line row parser; the same
  // rows with the columns swapped take the general one. Both must agree, on
  // the rows the writer puts (lost slots) and on the ones it never does.
  const std::vector<std::vector<std::string>> rows{{"0", "0.000000", "1.145038", "150"},
                                                   {"1", "0.005000", "nan", "nan"},
                                                   {"2", "0.010000", "NaN", "nan"},
                                                   {"3", "0.015000", "-0.5e-1", "-7"},
                                                   {"4", "0.020000", "2.5", ""},
                                                   {"5", "0.025000", "3.25", "12\r"},
                                                   {"6", "6.25e-2", "1", "x"},
                                                   // seq and raw_lsb of every length about 8
                                                   {"1234567", "0.035000", "-1.5", "-32768"},
                                                   {"12345678", "0.040000", "1.5", "12345678"},
                                                   {"123456789", "0.045000", "-0.25", "123456789"},
                                                   {"123456789012", "0.050000", "0", "abcdefghijk"}};
  std::string ours = "# gyro-drift rate stream v1\nseq,t_s,rate_dps,raw_lsb\n";
  std::string swapped = "# gyro-drift rate stream v1\nseq,raw_lsb,rate_dps,t_s\n";
  for (const auto& f : rows) {
    ours += f[0] + "," + f[1] + "," + f[2] + "," + f[3] + "\n";
    const std::string cr = f[3].ends_with('\r') ? "\r" : "";
    const std::string raw = cr.empty() ? f[3] : f[3].substr(0, f[3].size() - 1);
    swapped += f[0] + "," + raw + "," + f[2] + "," + f[1] + cr + "\n";
  }
  std::vector<gyro::RateRow> a, b;
  ASSERT_EQ(read_all(ours, a), "");
  ASSERT_EQ(read_all(swapped, b), "");
  ASSERT_EQ(a.size(), rows.size());
  ASSERT_EQ(b.size(), rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(a[i].t_s, b[i].t_s) << i;
    if (std::isnan(b[i].rate_dps)) {
      EXPECT_TRUE(std::isnan(a[i].rate_dps)) << i;
    } else {
      EXPECT_EQ(a[i].rate_dps, b[i].rate_dps) << i;
    }
  }
  EXPECT_TRUE(std::isnan(a[1].rate_dps));
  EXPECT_EQ(a[3].rate_dps, -0.05);
  EXPECT_EQ(a[6].t_s, 0.0625);
  // A bad field still names file:line and the column, on either path.
  std::vector<gyro::RateRow> c;
  EXPECT_EQ(read_all("seq,t_s,rate_dps,raw_lsb\n0,0.0,1.0,1\n1,0.005,nanx,2\n", c)
                .rfind("x.csv:3: column rate_dps", 0),
            0u);
  EXPECT_EQ(read_all("seq,t_s,rate_dps,raw_lsb\n0,0.0,1.0,1\n1,0.005,1.0\n", c)
                .rfind("x.csv:3: expected 4 fields", 0),
            0u);
  EXPECT_EQ(read_all("seq,t_s,rate_dps,raw_lsb\n0,0.0,1.0,1\n1,0.005,1.0,2,3\n2,0.010,1.0,1\n", c)
                .rfind("x.csv:3: expected 4 fields", 0),
            0u);
  EXPECT_EQ(read_all("seq,t_s,rate_dps,raw_lsb\n0,0.0,1.0,1\n12a,0.005,1.0,2\n2,0.010,1.0,1\n", c)
                .rfind("x.csv:3: column seq", 0),
            0u);
}

}  // namespace

TEST(RateLogReader, PartsOnTwoThreadsGiveTheRowsLostSlotsAndBytesOfOne) {
  // Rows of the writer's layout with lost slots, read in parts of a few
  // rows: the same rows as on one thread, and bytes_read() after each batch
  // counts up to the last row handed out (what the series' reserve uses).
  const std::string head = "# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n";
  std::string text = head;
  std::vector<std::size_t> row_end;  // bytes up to the end of each row
  for (int i = 0; i < 50; ++i) {
    char buf[64];
    if (i % 7 == 3) {
      std::snprintf(buf, sizeof buf, "%d,%d.%06d,nan,nan\n", i, i / 200, i % 200 * 5000);
    } else {
      std::snprintf(buf, sizeof buf, "%d,%d.%06d,%d.250000,%d\n", i, i / 200, i % 200 * 5000, i, i);
    }
    text += buf;
    row_end.push_back(text.size());
  }
  for (const unsigned threads : {1u, 2u, 3u}) {
    gyro::LogReadOptions options;
    options.batch_rows = 4;
    options.threads = threads;
    options.part_min_bytes = 1;
    auto r = gyro::RateLogReader::from_text("rate.csv", text, options);
    ASSERT_TRUE(r) << r.error().message;
    EXPECT_EQ(r->bytes_read(), head.size());
    std::size_t n = 0;
    for (;;) {
      auto batch = r->next_batch();
      ASSERT_TRUE(batch) << batch.error().message;
      if (batch->empty()) break;
      for (const auto& row : *batch) {
        if (n % 7 == 3) {
          EXPECT_TRUE(std::isnan(row.rate_dps)) << n;
        } else {
          EXPECT_EQ(row.rate_dps, static_cast<double>(n) + 0.25) << n;
        }
        EXPECT_EQ(row.t_s, static_cast<double>(n * 5000) / 1e6) << n;  // as the text rounds
        ++n;
      }
      EXPECT_EQ(r->bytes_read(), row_end[n - 1]) << threads << " " << n;
    }
    EXPECT_EQ(n, 50u);
    EXPECT_EQ(r->bytes_read(), text.size());
  }
}

namespace {

/// Every row's t_s and rate_dps through next_batch(), in two columns.
void batches_to_columns(gyro::RateLogReader& r, std::vector<double>& t, std::vector<double>& v,
                        std::string& error) {
  for (;;) {
    auto batch = r.next_batch();
    if (!batch) {
      error = batch.error().message;
      return;
    }
    if (batch->empty()) return;
    for (const auto& row : *batch) {
      t.push_back(row.t_s);
      v.push_back(row.rate_dps);
    }
  }
}

/// Same bits, so that NaN equals NaN.
bool same_values(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

}  // namespace

TEST(RateLogReader, AppendRestGivesTheRowsCountsAndWarningsOfTheBatches) {
  // Many rounds of a few parts (tiny blocks and parts), on one to three
  // threads, with lost slots, a blank line, a comment and a last line
  // without its line end: append_rest() after k batches gives what the
  // batches to the end give.
  std::string text = "# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n";
  for (int i = 0; i < 300; ++i) {
    char buf[64];
    if (i % 11 == 5) {
      std::snprintf(buf, sizeof buf, "%d,%d.%06d,nan,nan\n", i, i / 200, i % 200 * 5000);
    } else {
      std::snprintf(buf, sizeof buf, "%d,%d.%06d,%d.125000,%d\n", i, i / 200, i % 200 * 5000, i % 37, i);
    }
    text += buf;
    if (i == 100) text += "\n";
  }
  text += "300,1.500000,0.5,65";  // no line end: dropped with a warning
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const std::size_t first_batches : {0u, 1u, 7u}) {
      gyro::LogReadOptions options;
      options.batch_rows = 5;
      options.threads = threads;
      options.part_min_bytes = 40;
      auto ref = gyro::RateLogReader::from_text("rate.csv", text, options);
      auto r = gyro::RateLogReader::from_text("rate.csv", text, options);
      ASSERT_TRUE(ref && r);
      std::vector<double> t_ref, v_ref, t, v;
      std::string error;
      batches_to_columns(*ref, t_ref, v_ref, error);
      ASSERT_EQ(error, "");
      for (std::size_t b = 0; b < first_batches; ++b) {
        auto batch = r->next_batch();
        ASSERT_TRUE(batch);
        for (const auto& row : *batch) {
          t.push_back(row.t_s);
          v.push_back(row.rate_dps);
        }
      }
      const auto rest = r->append_rest(t, v);
      ASSERT_TRUE(rest) << rest.error().message;
      EXPECT_EQ(t.size(), 300u);
      EXPECT_TRUE(same_values(t, t_ref)) << threads << " " << first_batches;
      EXPECT_TRUE(same_values(v, v_ref)) << threads << " " << first_batches;
      EXPECT_EQ(r->rows_read(), 300u);
      EXPECT_EQ(r->bytes_read(), ref->bytes_read());
      EXPECT_EQ(r->warnings(), ref->warnings());
      ASSERT_EQ(r->warnings().size(), 2u);  // the blank line and the cut last line
      auto after = r->next_batch();
      ASSERT_TRUE(after);
      EXPECT_TRUE(after->empty());
    }
  }
}

TEST(RateLogReader, AppendRestNamesTheFirstBadRowAsTheBatchesDo) {
  std::string text = "t_s,rate_dps\n";
  for (int i = 0; i < 200; ++i) text += std::to_string(i) + ".5,1.25\n";
  text += "200.5,fast\n201.5,1\n";
  for (const unsigned threads : {1u, 2u}) {
    gyro::LogReadOptions options;
    options.threads = threads;
    options.part_min_bytes = 30;
    auto ref = gyro::RateLogReader::from_text("bad.csv", text, options);
    auto r = gyro::RateLogReader::from_text("bad.csv", text, options);
    ASSERT_TRUE(ref && r);
    std::vector<double> t, v;
    std::string expected;
    batches_to_columns(*ref, t, v, expected);
    ASSERT_EQ(expected.rfind("bad.csv:202: column rate_dps", 0), 0u) << expected;
    t.clear();
    v.clear();
    const auto rest = r->append_rest(t, v);
    ASSERT_FALSE(rest);
    EXPECT_EQ(rest.error().message, expected);
    EXPECT_LE(t.size(), 200u);  // at most the rows before the bad one
    auto again = r->next_batch();
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().message, expected);
  }
}

TEST(RateLogReader, AFileReadAheadOfItsRoundsGivesTheRowsOfTheText) {
  // A file is read a block ahead while a round is parsed. Small blocks
  // (many reads), a row longer than half a block (no read ahead there: the
  // buffer grows), a blank line and a cut last line: the same rows, counts
  // and warnings as the text in memory, on one to three threads.
  std::string text = "# gyro-drift rate stream v1\n# interval_us: 5000\nseq,t_s,rate_dps,raw_lsb\n";
  for (int i = 0; i < 3000; ++i) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%d,%d.%06d,%d.5,%d", i, i / 200, i % 200 * 5000, i % 13 - 6, i);
    text += buf;
    if (i == 1500) text += std::string(700, '7');  // a raw_lsb of 700 digits
    text += "\n";
    if (i == 2200) text += "\n";
  }
  text += "3000,15.000000,1.5,1";  // no line end
  const auto path = temp_path("gyro-rate-ahead-");
  {
    std::ofstream out(path, std::ios::binary);
    out << text;
  }
  for (const unsigned threads : {1u, 2u, 3u}) {
    for (const bool whole : {true, false}) {
      gyro::LogReadOptions options;
      options.block_bytes = 1024;
      options.batch_rows = 7;
      options.threads = threads;
      options.part_min_bytes = 64;
      auto file = gyro::RateLogReader::open(path, options);
      auto mem = gyro::RateLogReader::from_text(path.string(), text, options);
      ASSERT_TRUE(file && mem);
      std::vector<double> t_ref, v_ref, t, v;
      std::string error;
      batches_to_columns(*mem, t_ref, v_ref, error);
      ASSERT_EQ(error, "");
      if (whole) {
        const auto r = file->append_rest(t, v);
        ASSERT_TRUE(r) << r.error().message;
      } else {
        batches_to_columns(*file, t, v, error);
        ASSERT_EQ(error, "");
      }
      EXPECT_EQ(t.size(), 3000u);
      EXPECT_TRUE(same_values(t, t_ref)) << threads << " " << whole;
      EXPECT_TRUE(same_values(v, v_ref)) << threads << " " << whole;
      EXPECT_EQ(file->rows_read(), 3000u);
      EXPECT_EQ(file->bytes_read(), mem->bytes_read());
      EXPECT_EQ(file->warnings(), mem->warnings());
      EXPECT_EQ(file->warnings().size(), 2u);
    }
  }
  std::filesystem::remove(path);
}
