// Tests of gyro/log.h: the run log reader and writer (docs/formats.md, the run log).
// Expected values come from the C library (strtod, snprintf) or are written
// out by hand, never from the code under test.
#include <fmt/core.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "gyro/log.h"
#include "sanitizer_scale.h"

namespace {

namespace fs = std::filesystem;

/// A fresh directory for one test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            (std::string("gyro_test_log_") + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void write_file(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
  ASSERT_TRUE(out.good());
}

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// The double a 6-decimal text of v reads back as, computed with the C library.
double six_decimals(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return std::strtod(buf, nullptr);
}

/// Every row of a reader, or the error.
struct ReadAll {
  std::vector<gyro::LogRow> rows;
  std::optional<gyro::Error> error;
  std::size_t batches = 0;
};

ReadAll read_all(gyro::LogReader& reader) {
  ReadAll out;
  for (;;) {
    auto batch = reader.next_batch();
    if (!batch) {
      out.error = batch.error();
      return out;
    }
    if (batch->empty()) return out;
    ++out.batches;
    out.rows.insert(out.rows.end(), batch->begin(), batch->end());
  }
}

/// The error of reading `text` (at open or at a row), or nullopt if it reads.
std::optional<gyro::Error> error_of(const std::string& text, const std::string& source = "runs/a.csv") {
  auto reader = gyro::LogReader::from_text(source, text);
  if (!reader) return reader.error();
  return read_all(*reader).error;
}

const std::string kHead = "# gyro-drift log v1\n# samples: 10\n# round: 2\nseq,t_s,yaw_deg\n";

// --- writer -> reader ---------------------------------------------------------------------

TEST(LogTest, WriterWritesTheContractFormat) {
  TempDir dir;
  const fs::path p = dir.path() / "run.csv";
  auto w = gyro::LogWriter::create(p, 100, 3, {{"interval_ms", "15"}});
  ASSERT_TRUE(w) << w.error().message;
  ASSERT_TRUE(w->write_row(0, 0.0, 0.0));
  ASSERT_TRUE(w->write_row(1, 0.015013, 0.000183));
  ASSERT_TRUE(w->write_row(2, 0.03, -1.5));
  ASSERT_TRUE(w->close());
  EXPECT_EQ(read_file(p),
            "# gyro-drift log v1\n# samples: 100\n# round: 3\n# interval_ms: 15\nseq,t_s,yaw_deg\n"
            "0,0.000000,0.000000\n1,0.015013,0.000183\n2,0.030000,-1.500000\n");
  EXPECT_EQ(w->path(), p);
}

TEST(LogTest, RoundTripWithExtraMetadataColumnsNegativeValuesAndLargeTime) {
  TempDir dir;
  const fs::path p = dir.path() / "run.csv";
  const std::vector<std::pair<std::string, std::string>> meta = {
      {"port", "/dev/ttyUSB0"}, {"baud", "115200"}, {"started_at", "2026-12-13T02:55:00Z"}};
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> yaw(-720.0, 720.0);
  std::vector<std::array<double, 4>> expected;  // t, yaw, extra1, extra2
  {
    auto w = gyro::LogWriter::create(p, 1000, 5, meta, {"t_dev_s", "temp_c"});
    ASSERT_TRUE(w) << w.error().message;
    for (std::uint64_t i = 0; i < 10000; ++i) {
      const double t = 1.0e6 + 0.015 * static_cast<double>(i);
      const double y = yaw(rng);
      const std::array<double, 2> extra = {t * 1.001, -40.0 + static_cast<double>(i % 100)};
      ASSERT_TRUE(w->write_row(i, t, y, extra));
      expected.push_back({six_decimals(t), six_decimals(y), extra[0], extra[1]});
    }
    ASSERT_TRUE(w->close());
  }
  auto r = gyro::LogReader::open(p);
  ASSERT_TRUE(r) << r.error().message;
  const gyro::LogInfo& info = r->info();
  EXPECT_EQ(info.source, p.string());
  EXPECT_EQ(info.samples, 1000);
  EXPECT_EQ(info.round, 5);
  const std::vector<std::pair<std::string, std::string>> all_meta = {
      {"samples", "1000"}, {"round", "5"}, meta[0], meta[1], meta[2]};
  EXPECT_EQ(info.metadata, all_meta);
  EXPECT_EQ(info.columns, (std::vector<std::string>{"seq", "t_s", "yaw_deg", "t_dev_s", "temp_c"}));
  ASSERT_TRUE(info.get("baud").has_value());
  EXPECT_EQ(*info.get("baud"), "115200");
  EXPECT_FALSE(info.get("nope").has_value());

  const ReadAll all = read_all(*r);
  ASSERT_FALSE(all.error) << all.error->message;
  ASSERT_EQ(all.rows.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    ASSERT_EQ(all.rows[i].t_s, expected[i][0]) << "row " << i;
    ASSERT_EQ(all.rows[i].yaw_deg, expected[i][1]) << "row " << i;
  }
  EXPECT_EQ(r->rows_read(), expected.size());
  EXPECT_TRUE(r->warnings().empty());
}

TEST(LogTest, ColumnsInAnotherOrderAndUnknownColumnsIgnored) {
  const std::string text =
      "# samples: 1\n# round: 1\nyaw_deg,note,t_s\n-0.5,x,1.25\n2,,3\n1.5E-05,a b c,1e2\n";
  auto r = gyro::LogReader::from_text("mem", text);
  ASSERT_TRUE(r) << r.error().message;
  const ReadAll all = read_all(*r);
  ASSERT_FALSE(all.error) << all.error->message;
  ASSERT_EQ(all.rows.size(), 3u);
  EXPECT_EQ(all.rows[0].t_s, 1.25);
  EXPECT_EQ(all.rows[0].yaw_deg, -0.5);
  EXPECT_EQ(all.rows[1].t_s, 3.0);
  EXPECT_EQ(all.rows[1].yaw_deg, 2.0);
  EXPECT_EQ(all.rows[2].t_s, 100.0);
  EXPECT_EQ(all.rows[2].yaw_deg, std::strtod("1.5E-05", nullptr));
}

TEST(LogTest, MagicLineIsOptionalAndMetadataValuesAreTrimmed) {
  const std::string text = "#samples:7\n#   round :   4  \n# note: a: b\nt_s,yaw_deg\n0,0\n";
  auto r = gyro::LogReader::from_text("mem", text);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->info().samples, 7);
  EXPECT_EQ(r->info().round, 4);
  ASSERT_TRUE(r->info().get("note"));
  EXPECT_EQ(*r->info().get("note"), "a: b");
}

// --- errors name file:line and what was expected ----------------------------------------

TEST(LogTest, MalformedNumberNamesItsLineAndColumn) {
  const auto e = error_of(kHead + "0,0.0,0.0\n1,0.1,0.2\n2,0.2,0.00x1\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, gyro::Errc::parse_error);
  EXPECT_EQ(e->message, "runs/a.csv:7: column yaw_deg: expected a number, got '0.00x1'");
}

TEST(LogTest, MalformedTimeNamesItsLine) {
  const auto e = error_of(kHead + "0,abc,0.0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message, "runs/a.csv:5: column t_s: expected a number, got 'abc'");
}

TEST(LogTest, NumbersThatAreNotFiniteOrHaveBlanksAreErrors) {
  for (const std::string bad :
       {"nan", "inf", "-inf", "1e400", " 1.0", "1.0 ", "+1.0", "", "0x10", "1e", "--1"}) {
    const auto e = error_of(kHead + "0,0.5,0\n1," + bad + ",0\n");
    ASSERT_TRUE(e) << "'" << bad << "'";
    EXPECT_EQ(e->code, gyro::Errc::parse_error);
    EXPECT_EQ(e->message.rfind("runs/a.csv:6: column t_s: expected a number, got '", 0), 0u) << e->message;
  }
}

TEST(LogTest, BadSeqIsAnError) {
  const auto e = error_of(kHead + "0,0,0\n-1,0.1,0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message, "runs/a.csv:6: column seq: expected an unsigned integer, got '-1'");
  const auto big = error_of(kHead + "99999999999999999999,0.1,0\n");  // > 2^64
  ASSERT_TRUE(big);
  EXPECT_NE(big->message.find("runs/a.csv:5: column seq"), std::string::npos) << big->message;
}

TEST(LogTest, MissingSamplesIsNamed) {
  const auto e = error_of("# gyro-drift log v1\n# round: 2\nseq,t_s,yaw_deg\n0,0,0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, gyro::Errc::missing_metadata);
  EXPECT_EQ(e->message.rfind("runs/a.csv:3: ", 0), 0u) << e->message;
  EXPECT_NE(e->message.find("'# samples: N'"), std::string::npos) << e->message;
}

TEST(LogTest, MissingRoundIsNamed) {
  const auto e = error_of("# samples: 2\nt_s,yaw_deg\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, gyro::Errc::missing_metadata);
  EXPECT_EQ(e->message.rfind("runs/a.csv:2: ", 0), 0u) << e->message;
  EXPECT_NE(e->message.find("'# round: N'"), std::string::npos) << e->message;
}

TEST(LogTest, MissingColumnIsNamed) {
  const auto e = error_of("# samples: 2\n# round: 1\nseq,time,yaw_deg\n0,0,0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, gyro::Errc::missing_metadata);
  EXPECT_EQ(e->message, "runs/a.csv:3: header row has no column 't_s' (its columns: seq,time,yaw_deg)");
  const auto y = error_of("# samples: 2\n# round: 1\nt_s\n0\n");
  ASSERT_TRUE(y);
  EXPECT_EQ(y->message, "runs/a.csv:3: header row has no column 'yaw_deg' (its columns: t_s)");
}

TEST(LogTest, WrongFieldCountNamesItsLine) {
  const auto few = error_of(kHead + "0,0,0\n1,0.1\n");
  ASSERT_TRUE(few);
  EXPECT_EQ(few->message, "runs/a.csv:6: expected 3 fields (seq,t_s,yaw_deg), got 2: '1,0.1'");
  const auto many = error_of(kHead + "0,0,0,7\n");
  ASSERT_TRUE(many);
  EXPECT_EQ(many->message, "runs/a.csv:5: expected 3 fields (seq,t_s,yaw_deg), got 4: '0,0,0,7'");
  const auto many_ignored = error_of("# samples: 1\n# round: 1\nt_s,yaw_deg,x\n0,0,1,2\n");
  ASSERT_TRUE(many_ignored);
  EXPECT_EQ(many_ignored->message.rfind("runs/a.csv:4: expected 3 fields", 0), 0u) << many_ignored->message;
}

TEST(LogTest, BadSamplesAndRoundValues) {
  for (const std::string v : {"0", "abc", "-1", "1.5", "", "99999999999", "+3", "3x"}) {
    const auto e = error_of("# gyro-drift log v1\n# samples: " + v + "\n# round: 1\nt_s,yaw_deg\n");
    ASSERT_TRUE(e) << v;
    EXPECT_EQ(e->code, gyro::Errc::parse_error);
    EXPECT_EQ(e->message, "runs/a.csv:2: metadata 'samples': expected an integer >= 1, got '" + v + "'");
  }
  const auto r = error_of("# samples: 1\n# round: 0\nt_s,yaw_deg\n");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->message, "runs/a.csv:2: metadata 'round': expected an integer >= 1, got '0'");
}

TEST(LogTest, DuplicateMetadataKey) {
  const auto e = error_of("# samples: 1\n# round: 1\n# samples: 2\nt_s,yaw_deg\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->code, gyro::Errc::parse_error);
  EXPECT_EQ(e->message, "runs/a.csv:3: duplicate metadata key 'samples' (first given on line 1)");
  std::string many = "# samples: 1\n# round: 1\n";
  for (int i = 0; i < 5000; ++i) many += "# k" + std::to_string(i) + ": v\n";
  const auto too_many = error_of(many + "t_s,yaw_deg\n");
  ASSERT_TRUE(too_many);
  EXPECT_EQ(too_many->message, "runs/a.csv:4097: more than 4096 metadata lines");
}

TEST(LogTest, HashLinesThatAreNotMetadata) {
  const auto plain = error_of("# samples: 1\n# a plain comment\n# round: 1\nt_s,yaw_deg\n");
  ASSERT_TRUE(plain);
  EXPECT_EQ(
      plain->message,
      "runs/a.csv:2: expected a '# key: value' metadata line or the header row, got '# a plain comment'");
  const auto version = error_of("# gyro-drift log v2\n# samples: 1\n# round: 1\nt_s,yaw_deg\n");
  ASSERT_TRUE(version);
  EXPECT_EQ(version->message.rfind("runs/a.csv:1: unsupported log version", 0), 0u) << version->message;
  const auto empty_key = error_of("# samples: 1\n# : x\n");
  ASSERT_TRUE(empty_key);
  EXPECT_EQ(empty_key->message.rfind("runs/a.csv:2: metadata line with an empty key", 0), 0u);
}

TEST(LogTest, HeaderRowProblems) {
  const auto empty = error_of("# samples: 1\n# round: 1\n");
  ASSERT_TRUE(empty);
  EXPECT_EQ(empty->code, gyro::Errc::parse_error);
  EXPECT_EQ(empty->message.rfind("runs/a.csv:3: expected the header row", 0), 0u) << empty->message;
  const auto nothing = error_of("");
  ASSERT_TRUE(nothing);
  EXPECT_EQ(nothing->message.rfind("runs/a.csv:1: expected the header row", 0), 0u) << nothing->message;
  const auto twice = error_of("# samples: 1\n# round: 1\nt_s,yaw_deg,t_s\n");
  ASSERT_TRUE(twice);
  EXPECT_EQ(twice->message, "runs/a.csv:3: header row: column 't_s' named twice");
  std::string wide = "# samples: 1\n# round: 1\nt_s,yaw_deg";
  for (int i = 0; i < 5000; ++i) wide += ",c" + std::to_string(i);
  const auto too_wide = error_of(wide + "\n");
  ASSERT_TRUE(too_wide);
  EXPECT_EQ(too_wide->message, "runs/a.csv:3: header row: more than 4096 columns");
  const auto blank = error_of("# samples: 1\n# round: 1\nt_s,,yaw_deg\n");
  ASSERT_TRUE(blank);
  EXPECT_EQ(blank->message.rfind("runs/a.csv:3: header row: column 2 has an empty name", 0), 0u);
}

TEST(LogTest, ErrorIsStickyAndRowsBeforeItAreHandedOut) {
  const std::string text = kHead + "0,0,0\n1,0.1,0.1\nbad\n3,0.3,0.3\n";
  auto r = gyro::LogReader::from_text("runs/a.csv", text, {.block_bytes = 64, .batch_rows = 2});
  ASSERT_TRUE(r);
  auto first = r->next_batch();
  ASSERT_TRUE(first);
  EXPECT_EQ(first->size(), 2u);
  auto second = r->next_batch();
  ASSERT_FALSE(second);
  EXPECT_EQ(second.error().message.rfind("runs/a.csv:7: expected 3 fields", 0), 0u) << second.error().message;
  auto third = r->next_batch();
  ASSERT_FALSE(third);
  EXPECT_EQ(third.error().message, second.error().message);
}

TEST(LogTest, MissingFileIsIoError) {
  TempDir dir;
  auto r = gyro::LogReader::open(dir.path() / "nope.csv");
  ASSERT_FALSE(r);
  EXPECT_EQ(r.error().code, gyro::Errc::io_error);
  EXPECT_EQ(r.error().message.rfind((dir.path() / "nope.csv").string() + ": cannot open", 0), 0u)
      << r.error().message;
  auto d = gyro::LogReader::open(dir.path());
  ASSERT_FALSE(d);
  EXPECT_EQ(d.error().code, gyro::Errc::io_error) << d.error().message;
}

// --- line ends, blank lines, truncation ---------------------------------------------------

TEST(LogTest, TruncatedLastLineIsDroppedWithAWarning) {
  const std::string text = kHead + "0,0,0\n1,0.1,0.1\n2,0.2,0.";  // outlives the reader
  auto r = gyro::LogReader::from_text("runs/a.csv", text);
  ASSERT_TRUE(r);
  const ReadAll all = read_all(*r);
  ASSERT_FALSE(all.error);
  EXPECT_EQ(all.rows.size(), 2u);
  ASSERT_EQ(r->warnings().size(), 1u);
  EXPECT_EQ(r->warnings()[0], "runs/a.csv:7: last line has no line end (capture cut short?): dropped");
}

TEST(LogTest, TruncatedHeaderIsAnErrorThatSaysSo) {
  const auto e = error_of("# samples: 1\n# round: 1\nt_s,yaw");
  ASSERT_TRUE(e);
  EXPECT_NE(e->message.find("the last line has no line end"), std::string::npos) << e->message;
}

TEST(LogTest, CrLfAndByteOrderMarkReadLikeLf) {
  std::string crlf;
  for (const char c : "\xEF\xBB\xBF" + kHead + "0,0.5,-0.25\n1,1.5,1e-3\n") {
    if (c == '\n') crlf += '\r';
    if (c != '\0') crlf += c;
  }
  auto r = gyro::LogReader::from_text("mem", crlf);
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->info().columns, (std::vector<std::string>{"seq", "t_s", "yaw_deg"}));
  EXPECT_EQ(r->info().samples, 10);
  const ReadAll all = read_all(*r);
  ASSERT_FALSE(all.error) << all.error->message;
  ASSERT_EQ(all.rows.size(), 2u);
  EXPECT_EQ(all.rows[0].yaw_deg, -0.25);
  EXPECT_EQ(all.rows[1].yaw_deg, 0.001);
  EXPECT_TRUE(r->warnings().empty());
  // A '\r' that is not just before '\n' is not a line end.
  const auto e = error_of(kHead + "0,0.5,1\r2\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message, "runs/a.csv:5: column yaw_deg: expected a number, got '1\\x0d2'");
}

TEST(LogTest, BlankLinesAreSkippedWithOneWarning) {
  auto r =
      gyro::LogReader::from_text("runs/a.csv", "# samples: 1\n\n# round: 1\nt_s,yaw_deg\n0,0\n\r\n1,1\n\n");
  ASSERT_TRUE(r) << r.error().message;
  const ReadAll all = read_all(*r);
  ASSERT_FALSE(all.error) << all.error->message;
  EXPECT_EQ(all.rows.size(), 2u);
  ASSERT_EQ(r->warnings().size(), 1u);
  EXPECT_EQ(r->warnings()[0], "runs/a.csv:2: 3 blank lines skipped (this is the first)");
}

TEST(LogTest, ErrorLineNumbersCountBlankLines) {
  const auto e = error_of(kHead + "0,0,0\n\n\n1,x,0\n");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->message, "runs/a.csv:8: column t_s: expected a number, got 'x'");
}

// --- batches and blocks -------------------------------------------------------------------

/// A log of `rows` rows written by hand (values chosen to be exact in text).
std::string log_text(std::size_t rows) {
  std::string s = kHead;
  for (std::size_t i = 0; i < rows; ++i) {
    s += std::to_string(i) + "," + std::to_string(i) + ".25,-" + std::to_string(i % 1000) + ".5\n";
  }
  return s;
}

/// log_text(700) with a CRLF row and an exponent row (the careful parser)
/// on top and a truncated tail.
std::string awkward_log_text() { return log_text(700) + "700,700.25,-7e2\r\n701,701.25,-701.5\n702,70"; }

void expect_rows(const std::vector<gyro::LogRow>& rows, std::size_t n) {
  ASSERT_EQ(rows.size(), n);
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(rows[i].t_s, static_cast<double>(i) + 0.25) << i;
    ASSERT_EQ(rows[i].yaw_deg, -(static_cast<double>(i % 1000) + 0.5)) << i;
  }
}

TEST(LogTest, BatchBoundariesOfTheDefaultBatch) {
  TempDir dir;
  const std::size_t b = gyro::kLogBatchRows;
  for (const std::size_t n : {std::size_t{0}, std::size_t{1}, b - 1, b, b + 1, 2 * b, 3 * b + 17}) {
    const std::string text = log_text(n);
    const fs::path p = dir.path() / fmt::format("n{}.csv", n);
    write_file(p, text);
    auto f = gyro::LogReader::open(p);
    ASSERT_TRUE(f) << f.error().message;
    const ReadAll from_file = read_all(*f);
    ASSERT_FALSE(from_file.error) << from_file.error->message;
    expect_rows(from_file.rows, n);
    EXPECT_EQ(from_file.batches, (n + b - 1) / b) << n;
    EXPECT_EQ(f->rows_read(), n);
    auto m = gyro::LogReader::from_text(p.string(), text);
    ASSERT_TRUE(m);
    const ReadAll from_text = read_all(*m);
    ASSERT_FALSE(from_text.error);
    expect_rows(from_text.rows, n);
    EXPECT_EQ(m->info().metadata, f->info().metadata);
    EXPECT_EQ(m->info().columns, f->info().columns);
  }
}

TEST(LogTest, SmallBlocksAndBatchesSplitLinesEverywhere) {
  TempDir dir;
  const std::size_t n = 700;
  // A truncated tail, CRLF rows and an exponent row (the slow path) on top.
  const std::string text = awkward_log_text();
  const fs::path p = dir.path() / "run.csv";
  write_file(p, text);
  for (const std::size_t block : std::initializer_list<std::size_t>{64, 65, 77, 100, 128, 4096}) {
    for (const std::size_t batch : std::initializer_list<std::size_t>{1, 3, 64, 4096}) {
      auto f = gyro::LogReader::open(p, {.block_bytes = block, .batch_rows = batch});
      ASSERT_TRUE(f) << f.error().message;
      const ReadAll all = read_all(*f);
      ASSERT_FALSE(all.error) << all.error->message;
      ASSERT_EQ(all.rows.size(), n + 2) << block << " " << batch;
      std::vector<gyro::LogRow> head(all.rows.begin(), all.rows.begin() + n);
      expect_rows(head, n);
      EXPECT_EQ(all.rows[n].yaw_deg, -700.0);
      EXPECT_EQ(all.rows[n + 1].t_s, 701.25);
      ASSERT_EQ(f->warnings().size(), 1u);
      EXPECT_EQ(f->warnings()[0], p.string() + ":" + std::to_string(n + 7) +
                                      ": last line has no line end (capture cut short?): dropped");
    }
  }
}

TEST(LogTest, FileSizesExactlyAtTheDefaultBlockBoundary) {
  TempDir dir;
  const std::size_t block = gyro::LogReadOptions{}.block_bytes;
  // Rows of 16 bytes ("000123,5.250000\n"), padded by a metadata value so
  // that the file ends exactly at the block's end (then one byte past it:
  // a complete row, or a truncated one).
  for (const std::size_t size : {block, 2 * block, block + 16, block + 1}) {
    const std::size_t rows = (size - 4096) / 16;
    std::string body;
    for (std::size_t i = 0; i < rows; ++i) {
      char buf[32];
      std::snprintf(buf, sizeof buf, "%06zu,5.250000\n", i % 1000000);
      body += buf;
    }
    const std::string fixed = "# samples: 1\n# round: 1\n# pad: \nt_s,yaw_deg\n";
    const bool truncated = size % 16 != 0;
    const std::string tail = truncated ? "7" : "";
    const std::size_t pad = size - fixed.size() - body.size() - tail.size();
    const std::string text =
        "# samples: 1\n# round: 1\n# pad: " + std::string(pad, 'p') + "\nt_s,yaw_deg\n" + body + tail;
    ASSERT_EQ(text.size(), size);
    const fs::path p = dir.path() / "block.csv";
    write_file(p, text);
    auto f = gyro::LogReader::open(p);
    ASSERT_TRUE(f) << f.error().message;
    const ReadAll all = read_all(*f);
    ASSERT_FALSE(all.error) << all.error->message;
    ASSERT_EQ(all.rows.size(), rows) << size;
    EXPECT_EQ(all.rows.back().t_s, static_cast<double>((rows - 1) % 1000000));
    EXPECT_EQ(all.rows.back().yaw_deg, 5.25);
    EXPECT_EQ(f->warnings().size(), truncated ? 1u : 0u) << size;
  }
}

TEST(LogTest, LineLongerThanTheBlockGrowsIt) {
  TempDir dir;
  const fs::path p = dir.path() / "run.csv";
  const std::string note(5000, 'n');
  write_file(p, "# samples: 1\n# round: 1\n# note: " + note + "\nt_s,yaw_deg,x\n1,2," + note + "\n");
  auto f = gyro::LogReader::open(p, {.block_bytes = 64, .batch_rows = 16});
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(*f->info().get("note"), note);
  const ReadAll all = read_all(*f);
  ASSERT_FALSE(all.error) << all.error->message;
  ASSERT_EQ(all.rows.size(), 1u);
  EXPECT_EQ(all.rows[0].yaw_deg, 2.0);
}

TEST(LogTest, OpenAndFromTextAgreeOnErrorsAndWarnings) {
  TempDir dir;
  const fs::path p = dir.path() / "bad.csv";
  const std::string text = log_text(5000) + "\n5000,1,2,3\n";
  write_file(p, text);
  auto f = gyro::LogReader::open(p, {.block_bytes = 100, .batch_rows = 4096});
  auto m = gyro::LogReader::from_text(p.string(), text);
  ASSERT_TRUE(f);
  ASSERT_TRUE(m);
  const ReadAll a = read_all(*f);
  const ReadAll b = read_all(*m);
  ASSERT_TRUE(a.error);
  ASSERT_TRUE(b.error);
  EXPECT_EQ(a.error->message, b.error->message);
  EXPECT_EQ(a.error->message, p.string() + ":5006: expected 3 fields (seq,t_s,yaw_deg), got 4: '5000,1,2,3'");
  EXPECT_EQ(a.rows.size(), b.rows.size());
}

// --- the number parser --------------------------------------------------------------------

/// strtod's reading of s when it takes all of s and gives a finite value.
std::optional<double> strtod_whole(const std::string& s) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size() || !std::isfinite(v)) return std::nullopt;
  return v;
}

// --- parts parsed side by side (LogReadOptions::threads) ----------------------------------

/// Rows of 23 bytes ("0003,0003.000000,2.500000"), kHead's 4 lines before
/// them (row i is line i + 5); the rows in `bad` have "2.5000x0" as yaw_deg,
/// of the same length, so that where the parts are cut does not move.
std::string fixed_rows(std::size_t rows, const std::vector<std::size_t>& bad = {}) {
  std::string s = kHead;
  for (std::size_t i = 0; i < rows; ++i) {
    const bool is_bad = std::find(bad.begin(), bad.end(), i) != bad.end();
    s += fmt::format("{:04},{:04}.000000,{}\n", i, i, is_bad ? "2.5000x0" : "2.500000");
  }
  return s;
}

/// The options that cut every round into parts of `part_min_bytes` or more
/// (up to 4 per thread), however short.
gyro::LogReadOptions in_parts(unsigned threads, std::size_t batch_rows = 4096,
                              std::size_t block_bytes = 1 << 20, std::size_t part_min_bytes = 1) {
  return {.block_bytes = block_bytes,
          .batch_rows = batch_rows,
          .threads = threads,
          .part_min_bytes = part_min_bytes};
}

TEST(LogTest, PartsGiveTheRowsOfOneThreadAtEveryCut) {
  // 700 rows with CRLF, an exponent (the careful parser) and a truncated
  // tail, in rounds of 64..4096 bytes cut into 2 or 3 parts, so that cuts
  // fall inside lines (moved to their ends), at the careful rows and at the
  // tail: the same rows and the same warning as on one thread.
  TempDir dir;
  const std::size_t n = 700;
  const std::string text = awkward_log_text();
  const fs::path p = dir.path() / "run.csv";
  write_file(p, text);
  for (const unsigned threads : {2u, 3u}) {
    for (const std::size_t block : std::initializer_list<std::size_t>{64, 77, 100, 4096}) {
      for (const std::size_t batch : std::initializer_list<std::size_t>{1, 3, 4096}) {
        auto f = gyro::LogReader::open(p, in_parts(threads, batch, block));
        ASSERT_TRUE(f) << f.error().message;
        const ReadAll all = read_all(*f);
        ASSERT_FALSE(all.error) << all.error->message;
        ASSERT_EQ(all.rows.size(), n + 2) << threads << " " << block << " " << batch;
        std::vector<gyro::LogRow> head(all.rows.begin(), all.rows.begin() + n);
        expect_rows(head, n);
        EXPECT_EQ(all.rows[n].yaw_deg, -700.0);
        EXPECT_EQ(all.rows[n + 1].t_s, 701.25);
        ASSERT_EQ(f->warnings().size(), 1u);
        EXPECT_EQ(f->warnings()[0], p.string() + ":" + std::to_string(n + 7) +
                                        ": last line has no line end (capture cut short?): dropped");
      }
    }
  }
  auto m = gyro::LogReader::from_text(p.string(), text, in_parts(2, 64));
  ASSERT_TRUE(m);
  const ReadAll all = read_all(*m);
  ASSERT_FALSE(all.error) << all.error->message;
  EXPECT_EQ(all.rows.size(), n + 2);
  EXPECT_EQ(m->warnings().size(), 1u);
}

TEST(LogTest, ABadRowAtTheStartOfTheSecondPartNamesItsLine) {
  // Five rows in two parts (115 bytes, parts of 50 or more): the even share
  // ends inside row 2 (byte 57), so the cut moves to its end and the second
  // part starts at row 3, line 8.
  const std::string text = fixed_rows(5, {3});
  for (const std::size_t batch : std::initializer_list<std::size_t>{1, 2, 3, 4096}) {
    auto r = gyro::LogReader::from_text("runs/a.csv", text, in_parts(2, batch, 1 << 20, 50));
    ASSERT_TRUE(r);
    const ReadAll all = read_all(*r);
    ASSERT_TRUE(all.error);
    EXPECT_EQ(all.error->message, "runs/a.csv:8: column yaw_deg: expected a number, got '2.5000x0'");
    // The rows of the batches before the bad row's batch, as on one thread.
    EXPECT_EQ(all.rows.size(), 3 / batch * batch) << batch;
    auto again = r->next_batch();
    ASSERT_FALSE(again);
    EXPECT_EQ(again.error().message, all.error->message);
  }
}

TEST(LogTest, ABadRowInEveryPlaceAndInBothPartsNamesTheFirst) {
  const std::size_t n = 9;
  for (std::size_t first = 0; first < n; ++first) {
    for (std::size_t second = first; second < n; ++second) {
      const std::string text = fixed_rows(n, {first, second});
      const std::string want =
          fmt::format("runs/a.csv:{}: column yaw_deg: expected a number, got '2.5000x0'", first + 5);
      for (const unsigned threads : {1u, 2u, 3u}) {
        for (const std::size_t batch : std::initializer_list<std::size_t>{1, 4, 4096}) {
          auto r = gyro::LogReader::from_text("runs/a.csv", text, in_parts(threads, batch));
          ASSERT_TRUE(r);
          const ReadAll all = read_all(*r);
          ASSERT_TRUE(all.error);
          ASSERT_EQ(all.error->message, want) << first << " " << second << " " << threads << " " << batch;
          ASSERT_EQ(all.rows.size(), first / batch * batch) << first << " " << threads << " " << batch;
        }
      }
    }
  }
}

TEST(LogTest, PartsCountBlankLinesAndLineNumbersAcrossTheCut) {
  // Blank lines (LF and CRLF) in both parts: one warning naming the first;
  // an error after them counts them.
  const std::string rows = "0,0,0\n1,1,1\n\n2,2,2\n\r\n3,3,3\n4,4,4\n\n5,5,5\n";
  // The texts outlive their readers.
  const std::string spread = kHead + "\n" + rows;
  const std::string then_bad = kHead + rows + "x,6,6\n";
  const std::string leading = kHead + "\n\n\n0,0,0\n1,1,1\n2,2,2\n";
  for (const unsigned threads : {1u, 2u, 3u}) {
    auto r = gyro::LogReader::from_text("runs/a.csv", spread, in_parts(threads));
    ASSERT_TRUE(r);
    const ReadAll all = read_all(*r);
    ASSERT_FALSE(all.error) << all.error->message;
    ASSERT_EQ(all.rows.size(), 6u);
    for (std::size_t i = 0; i < 6; ++i) EXPECT_EQ(all.rows[i].t_s, static_cast<double>(i));
    ASSERT_EQ(r->warnings().size(), 1u);
    // kHead's 4 lines, then the blank line 5 (in the head) and 3 more.
    EXPECT_EQ(r->warnings()[0], "runs/a.csv:5: 4 blank lines skipped (this is the first)");
    auto late = gyro::LogReader::from_text("runs/a.csv", then_bad, in_parts(threads));
    ASSERT_TRUE(late);
    const ReadAll bad = read_all(*late);
    ASSERT_TRUE(bad.error);
    EXPECT_EQ(bad.error->message, "runs/a.csv:14: column seq: expected an unsigned integer, got 'x'");
    // Only blank lines in the first part: the first blank line is in it.
    auto blanks = gyro::LogReader::from_text("runs/a.csv", leading, in_parts(threads));
    ASSERT_TRUE(blanks);
    ASSERT_FALSE(read_all(*blanks).error);
    ASSERT_EQ(blanks->warnings().size(), 1u);
    EXPECT_EQ(blanks->warnings()[0], "runs/a.csv:5: 3 blank lines skipped (this is the first)");
  }
}

TEST(LogTest, PartsOfFilesWithZeroOneAndTwoRows) {
  TempDir dir;
  for (const std::size_t n : {0u, 1u, 2u}) {
    const std::string text = fixed_rows(n);
    const fs::path p = dir.path() / "small.csv";
    write_file(p, text);
    for (const unsigned threads : {2u, 3u}) {
      auto f = gyro::LogReader::open(p, in_parts(threads, 4096, 64));
      ASSERT_TRUE(f) << f.error().message;
      auto m = gyro::LogReader::from_text(p.string(), text, in_parts(threads));
      ASSERT_TRUE(m) << m.error().message;
      for (gyro::LogReader* r : {&*f, &*m}) {
        const ReadAll all = read_all(*r);
        ASSERT_FALSE(all.error) << all.error->message;
        ASSERT_EQ(all.rows.size(), n) << threads;
        for (std::size_t i = 0; i < n; ++i) {
          EXPECT_EQ(all.rows[i].t_s, static_cast<double>(i));
          EXPECT_EQ(all.rows[i].yaw_deg, 2.5);
        }
        EXPECT_TRUE(r->warnings().empty());
        EXPECT_EQ(r->rows_read(), n);
      }
    }
  }
}

TEST(LogTest, PartsReadCrLfLikeLf) {
  std::string crlf;
  for (const char c : fixed_rows(40, {})) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  for (const unsigned threads : {2u, 3u}) {
    auto r = gyro::LogReader::from_text("mem", crlf, in_parts(threads, 7));
    ASSERT_TRUE(r);
    const ReadAll all = read_all(*r);
    ASSERT_FALSE(all.error) << all.error->message;
    ASSERT_EQ(all.rows.size(), 40u);
    for (std::size_t i = 0; i < 40; ++i) ASSERT_EQ(all.rows[i].t_s, static_cast<double>(i));
    EXPECT_TRUE(r->warnings().empty());
  }
}

TEST(LogTest, ManyRowsInTheDefaultPartsReadAsOnOneThread) {
  // Large enough for the default part size (64 KiB): 40000 rows, 2 parts
  // per 1 MiB block, a bad row late in the file.
  TempDir dir;
  const std::size_t n = 40000;
  const fs::path p = dir.path() / "run.csv";
  write_file(p, log_text(n) + "40000,1,x\n");
  for (const unsigned threads : {1u, 2u}) {
    auto f = gyro::LogReader::open(p, {.threads = threads});
    ASSERT_TRUE(f);
    const ReadAll all = read_all(*f);
    ASSERT_TRUE(all.error);
    EXPECT_EQ(all.error->message, p.string() + ":40005: column yaw_deg: expected a number, got 'x'");
    std::vector<gyro::LogRow> head(all.rows.begin(), all.rows.end());
    expect_rows(head, n / 4096 * 4096);
  }
}

TEST(LogTest, NumberParserAgreesWithStrtodOnAMillionRandomDecimals) {
  std::mt19937_64 rng(20261213);
  const auto digits = [&](std::size_t n, bool nonzero_first) {
    std::string s;
    for (std::size_t i = 0; i < n; ++i) {
      const auto d = static_cast<char>('0' + (nonzero_first && i == 0 ? 1 + rng() % 9 : rng() % 10));
      s += d;
    }
    return s;
  };
  std::size_t mismatches = 0;
  // A tenth under ASan: about 10,000 of each shape still reach every path.
  const std::size_t count = gyro::testdata::sanitizer_scaled(1'000'000, 10);
  for (std::size_t i = 0; i < count; ++i) {
    std::string s;
    if (rng() % 2) s += '-';
    const int shape = static_cast<int>(rng() % 10);
    if (shape < 6) {  // the log's own shape, short and long (the hand path and past it)
      s += digits(1 + rng() % 12, false) + "." + digits(1 + rng() % 14, false);
    } else if (shape == 6) {  // integers, up to 25 digits
      s += digits(1 + rng() % 25, rng() % 2 != 0);
    } else if (shape == 7) {  // exponents
      s += digits(1 + rng() % 17, true) + "." + digits(rng() % 10, false) + (rng() % 2 ? "e" : "E") +
           (rng() % 2 ? "-" : "") + std::to_string(rng() % 330);
    } else if (shape == 8) {  // near 2^53 and many significant digits
      s += std::to_string((std::uint64_t{1} << 53) - 50 + rng() % 100) + "." + digits(rng() % 4, false);
      if (s.back() == '.') s.pop_back();
    } else {  // tiny values with long fractions
      s += "0." + std::string(rng() % 20, '0') + digits(1 + rng() % 20, true);
    }
    const auto expected = strtod_whole(s);
    const auto got = gyro::parse_log_number(s);
    if (expected.has_value() != got.has_value() ||
        (expected && std::memcmp(&*expected, &*got, sizeof(double)) != 0)) {
      if (++mismatches < 10) ADD_FAILURE() << "'" << s << "': strtod " << (expected ? *expected : -1.0);
    }
  }
  EXPECT_EQ(mismatches, 0u);
}

/// A random number text of the shapes a log may hold (fast and slow paths).
std::string random_number(std::mt19937_64& rng) {
  std::string s;
  if (rng() % 2) s += '-';
  const auto digits = [&](std::size_t n) {
    std::string d;
    for (std::size_t i = 0; i < n; ++i) d += static_cast<char>('0' + rng() % 10);
    return d;
  };
  switch (rng() % 4) {
    case 0:
      s += digits(1 + rng() % 7) + "." + digits(6);
      break;  // what LogWriter writes
    case 1:
      s += digits(1 + rng() % 12) + "." + digits(1 + rng() % 12);
      break;  // up to 24 digits
    case 2:
      s += digits(1 + rng() % 20);
      break;  // integers
    default:
      s += digits(1 + rng() % 3) + "." + digits(rng() % 5) + "e-" + std::to_string(rng() % 30);
      break;
  }
  if (s == "-" || s.back() == '.') s += '0';
  return s;
}

TEST(LogTest, ReaderAgreesWithStrtodOnRandomRowsInBothLayouts) {
  TempDir dir;
  std::mt19937_64 rng(7);
  for (const bool standard : {true, false}) {
    std::string text = "# samples: 3\n# round: 1\n";
    text += standard ? "seq,t_s,yaw_deg\n" : "x,yaw_deg,t_s\n";
    std::vector<std::pair<double, double>> expected;  // t, yaw
    // 200,000 rows span many 4 KiB blocks and 1000-row batches; a tenth
    // still does under ASan.
    const std::size_t rows = gyro::testdata::sanitizer_scaled(200'000, 10);
    for (std::size_t i = 0; i < rows; ++i) {
      const std::string t = random_number(rng);
      const std::string y = random_number(rng);
      expected.emplace_back(std::strtod(t.c_str(), nullptr), std::strtod(y.c_str(), nullptr));
      text += standard ? fmt::format("{},{},{}", i, t, y) : fmt::format("a{},{},{}", i, y, t);
      text += i % 3 == 0 ? "\r\n" : "\n";
    }
    const fs::path p = dir.path() / "random.csv";
    write_file(p, text);
    auto f = gyro::LogReader::open(p, {.block_bytes = 4096, .batch_rows = 1000});
    auto m = gyro::LogReader::from_text("mem", text);
    ASSERT_TRUE(f) << f.error().message;
    ASSERT_TRUE(m) << m.error().message;
    for (gyro::LogReader* r : {&*f, &*m}) {
      const ReadAll all = read_all(*r);
      ASSERT_FALSE(all.error) << all.error->message;
      ASSERT_EQ(all.rows.size(), expected.size());
      for (std::size_t i = 0; i < expected.size(); ++i) {
        ASSERT_EQ(all.rows[i].t_s, expected[i].first) << "row " << i;
        ASSERT_EQ(all.rows[i].yaw_deg, expected[i].second) << "row " << i;
      }
    }
  }
}

TEST(LogTest, NumberParserRejectsWhatIsNotAPlainFiniteDecimal) {
  for (const std::string bad : {"", "-", ".", "+1", " 1", "1 ", "1e", "1e+", "0x1p3", "nan", "inf",
                                "infinity", "1e400", "-1e309", "1..2", "1.2.3", "1,2",
                                "\xEF\xBB\xBF"
                                "1"}) {
    EXPECT_FALSE(gyro::parse_log_number(bad).has_value()) << "'" << bad << "'";
  }
  EXPECT_EQ(gyro::parse_log_number("-0.000000").value(), 0.0);
  EXPECT_TRUE(std::signbit(gyro::parse_log_number("-0.000000").value()));
  EXPECT_EQ(gyro::parse_log_number(".5").value(), 0.5);
  EXPECT_EQ(gyro::parse_log_number("5.").value(), 5.0);
  EXPECT_EQ(gyro::parse_log_number("1e-400").value(), 0.0);
}

// --- writer errors ------------------------------------------------------------------------

TEST(LogTest, WriterRejectsInvalidArguments) {
  TempDir dir;
  const fs::path p = dir.path() / "w.csv";
  using Meta = std::vector<std::pair<std::string, std::string>>;
  EXPECT_EQ(gyro::LogWriter::create(p, 0, 1).error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(gyro::LogWriter::create(p, 1, 0).error().code, gyro::Errc::invalid_argument);
  for (const Meta& bad :
       {Meta{{"a:b", "1"}}, Meta{{"", "1"}}, Meta{{"k", "x\ny"}}, Meta{{"k\n", "1"}}, Meta{{"samples", "3"}},
        Meta{{"round", "3"}}, Meta{{"k", "1"}, {"k", "2"}}, Meta{{" k", "1"}}, Meta{{"k", "1 "}}}) {
    auto w = gyro::LogWriter::create(p, 1, 1, bad);
    ASSERT_FALSE(w) << bad[0].first;
    EXPECT_EQ(w.error().code, gyro::Errc::invalid_argument);
  }
  for (const std::string bad : {"", "a,b", "a#", "t_s", "seq", "yaw_deg", "x\r", "q\""}) {
    auto w = gyro::LogWriter::create(p, 1, 1, {}, {bad});
    ASSERT_FALSE(w) << bad;
    EXPECT_EQ(w.error().code, gyro::Errc::invalid_argument);
  }
  EXPECT_FALSE(gyro::LogWriter::create(p, 1, 1, {}, {"x", "x"}));
  auto w = gyro::LogWriter::create(p, 1, 1, {}, {"x"});
  ASSERT_TRUE(w);
  EXPECT_EQ(w->write_row(0, 0.0, 0.0).error().code, gyro::Errc::invalid_argument);  // no extra given
  const std::array<double, 1> one = {1.0};
  EXPECT_EQ(w->write_row(0, NAN, 0.0, one).error().code, gyro::Errc::invalid_argument);
  EXPECT_EQ(w->write_row(0, 0.0, INFINITY, one).error().code, gyro::Errc::invalid_argument);
  ASSERT_TRUE(w->write_row(0, 0.0, 1.0, one));
  ASSERT_TRUE(w->close());
  ASSERT_TRUE(w->close());
  EXPECT_EQ(w->write_row(1, 0.0, 1.0, one).error().code, gyro::Errc::io_error);
  EXPECT_EQ(
      read_file(p),
      "# gyro-drift log v1\n# samples: 1\n# round: 1\nseq,t_s,yaw_deg,x\n0,0.000000,1.000000,1.000000\n");
}

TEST(LogTest, WriterCannotCreateIsIoError) {
  TempDir dir;
  auto w = gyro::LogWriter::create(dir.path() / "no" / "such" / "dir.csv", 1, 1);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::io_error);
}

// CreateMode::exclusive never truncates a file nor writes through a symlink.
TEST(LogTest, ExclusiveCreateRefusesAnExistingFileAndASymlink) {
  TempDir dir;
  const fs::path p = dir.path() / "x.csv";
  write_file(p, "keep\n");
  auto w = gyro::LogWriter::create(p, 1, 1, {}, {}, gyro::CreateMode::exclusive);
  ASSERT_FALSE(w);
  EXPECT_EQ(w.error().code, gyro::Errc::io_error);
  EXPECT_NE(w.error().message.find("exists already"), std::string::npos) << w.error().message;
  EXPECT_EQ(read_file(p), "keep\n");
  const fs::path link = dir.path() / "link.csv";
  fs::create_symlink(dir.path() / "target.csv", link);
  EXPECT_FALSE(gyro::LogWriter::create(link, 1, 1, {}, {}, gyro::CreateMode::exclusive));
  EXPECT_FALSE(fs::exists(dir.path() / "target.csv")) << "the dangling symlink was not followed";
  auto fresh = gyro::LogWriter::create(dir.path() / "new.csv", 1, 1, {}, {}, gyro::CreateMode::exclusive);
  ASSERT_TRUE(fresh) << fresh.error().message;
  EXPECT_TRUE(fresh->close());
  EXPECT_EQ(read_file(dir.path() / "new.csv"),
            "# gyro-drift log v1\n# samples: 1\n# round: 1\nseq,t_s,yaw_deg\n");
}

TEST(LogTest, FullDiskIsIoErrorFromWriteRowFlushAndClose) {
  if (!fs::exists("/dev/full")) GTEST_SKIP() << "no /dev/full";
  {
    auto w = gyro::LogWriter::create("/dev/full", 10, 1);
    ASSERT_TRUE(w) << w.error().message;
    std::optional<gyro::Error> failed;
    for (std::uint64_t i = 0; i < 1'000'000 && !failed; ++i) {
      auto r = w->write_row(i, 0.015 * static_cast<double>(i), 0.001);
      if (!r) failed = r.error();
    }
    ASSERT_TRUE(failed) << "write_row never reported the full disk";
    EXPECT_EQ(failed->code, gyro::Errc::io_error);
    EXPECT_NE(failed->message.find("/dev/full"), std::string::npos) << failed->message;
    EXPECT_EQ(w->write_row(0, 0.0, 0.0).error().code, gyro::Errc::io_error);
    EXPECT_EQ(w->flush().error().code, gyro::Errc::io_error);
    EXPECT_EQ(w->close().error().code, gyro::Errc::io_error);
  }
  {
    auto w = gyro::LogWriter::create("/dev/full", 10, 1);
    ASSERT_TRUE(w);
    ASSERT_TRUE(w->write_row(0, 0.0, 0.0));
    auto f = w->flush();
    ASSERT_FALSE(f);
    EXPECT_EQ(f.error().code, gyro::Errc::io_error);
  }
  {
    auto w = gyro::LogWriter::create("/dev/full", 10, 1);
    ASSERT_TRUE(w);
    auto c = w->close();
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().code, gyro::Errc::io_error);
  }
}

TEST(LogTest, DurableFlushReachesTheFile) {
  TempDir dir;
  const fs::path p = dir.path() / "d.csv";
  auto w = gyro::LogWriter::create(p, 2, 3);
  ASSERT_TRUE(w);
  ASSERT_TRUE(w->write_row(7, 1.0, 2.0));
  ASSERT_TRUE(w->flush(true));
  EXPECT_EQ(read_file(p),
            "# gyro-drift log v1\n# samples: 2\n# round: 3\nseq,t_s,yaw_deg\n7,1.000000,2.000000\n");
  ASSERT_TRUE(w->close());
}

}  // namespace
