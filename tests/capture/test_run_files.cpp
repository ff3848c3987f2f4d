// test_run_files.cpp: the campaign's log files on disk
// (apps/gyro-capture/src/run_files.h): a final log is published without
// ever replacing a file, a .partial is never written through a planted
// symlink, and the fsyncs docs/capture.md promises happen (the file before
// its rename, the directory after create and rename, the growing file every
// kSyncRows rows).
//
// fsync() is interposed in this executable: every call is recorded with the
// name its descriptor has at that moment (/proc/self/fd) and whether the
// final log exists then, and passed on to the kernel.
#include <gtest/gtest.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "run_files.h"
#include "temp_files.h"

namespace {

namespace fs = std::filesystem;

struct FsyncCall {
  std::string path;           // what the descriptor names at the call
  bool final_exists = false;  // the watched final log existed then
};
std::vector<FsyncCall> g_fsyncs;
fs::path g_watched;  // the final log whose existence each call records

}  // namespace

// Records the call, then does what libc's fsync does.
extern "C" int fsync(int fd) {
  std::array<char, 4096> buf{};
  const std::string link = "/proc/self/fd/" + std::to_string(fd);
  const ssize_t n = ::readlink(link.c_str(), buf.data(), buf.size() - 1);
  std::error_code ec;
  g_fsyncs.push_back({n > 0 ? std::string(buf.data(), static_cast<std::size_t>(n)) : std::string(),
                      !g_watched.empty() && fs::exists(g_watched, ec)});
  return static_cast<int>(::syscall(SYS_fsync, fd));
}

namespace gyro::capture {
namespace {

using test::inode;
using test::read_file;
using test::TempDir;
using test::write_file;

RunStart run_10_1() {
  RunStart run;
  run.samples = 10;
  run.round = 1;
  run.metadata = {{"interval_ms", "15"}};
  return run;
}

Reading reading(std::uint64_t k) {
  Reading r;
  r.seq = k;
  r.t_s = 0.015 * static_cast<double>(k);
  r.yaw_deg = 0.001 * static_cast<double>(k);
  return r;
}

std::size_t count_fsyncs(const fs::path& p) {
  std::size_t n = 0;
  for (const auto& c : g_fsyncs) n += c.path == p.string() ? 1U : 0U;
  return n;
}

// Another process made the final log while the run was recorded: it is kept
// as it was, the run's data stays in its .partial, the error says so.
TEST(RunFiles, PublishNeverReplacesAnExistingFinalLog) {
  TempDir tmp;
  RunFiles files(tmp.path, {{"port", "test"}});
  ASSERT_TRUE(files.begin(run_10_1()));
  for (std::uint64_t k = 0; k < 5; ++k) ASSERT_TRUE(files.write(reading(k)));
  write_file(tmp.path / "n10_r1.csv", "precious\n");
  auto ok = files.end(true);
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("exists already"), std::string::npos) << ok.error().message;
  EXPECT_EQ(read_file(tmp.path / "n10_r1.csv"), "precious\n");
  const std::string partial = read_file(tmp.path / "n10_r1.csv.partial");
  EXPECT_NE(partial.find("\n4,0.060000,0.004000\n"), std::string::npos) << partial;
  EXPECT_TRUE(files.finished().empty());
}

// A dangling symlink planted at the .partial path: the run refuses it and
// nothing is created at its target.
TEST(RunFiles, PlantedDanglingSymlinkAtPartialIsRefused) {
  TempDir tmp;
  fs::create_symlink(tmp.path / "victim", tmp.path / "n10_r1.csv.partial");
  RunFiles files(tmp.path, {});
  auto ok = files.begin(run_10_1());
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("n10_r1.csv.partial"), std::string::npos) << ok.error().message;
  EXPECT_FALSE(fs::exists(tmp.path / "victim"));
  EXPECT_TRUE(fs::is_symlink(tmp.path / "n10_r1.csv.partial"));
}

// A symlink to an existing file: refused, the file untouched, the link left
// where it is for the operator to look at.
TEST(RunFiles, PlantedSymlinkToAFileIsRefused) {
  TempDir tmp;
  write_file(tmp.path / "victim", "keep\n");
  fs::create_symlink(tmp.path / "victim", tmp.path / "n10_r1.csv.partial");
  RunFiles files(tmp.path, {});
  auto ok = files.begin(run_10_1());
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("not a regular file"), std::string::npos) << ok.error().message;
  EXPECT_EQ(read_file(tmp.path / "victim"), "keep\n");
  EXPECT_TRUE(fs::is_symlink(tmp.path / "n10_r1.csv.partial"));
  EXPECT_FALSE(fs::exists(tmp.path / "n10_r1.csv.partial.1"));
}

// An earlier attempt's .partial is moved aside to the first free .partial.K.
TEST(RunFiles, EarlierPartialIsMovedAsideNeverOverwritten) {
  TempDir tmp;
  write_file(tmp.path / "n10_r1.csv.partial", "attempt 1\n");
  write_file(tmp.path / "n10_r1.csv.partial.1", "attempt 0\n");
  RunFiles files(tmp.path, {});
  ASSERT_TRUE(files.begin(run_10_1()));
  ASSERT_TRUE(files.end(false));
  EXPECT_EQ(read_file(tmp.path / "n10_r1.csv.partial.1"), "attempt 0\n");
  EXPECT_EQ(read_file(tmp.path / "n10_r1.csv.partial.2"), "attempt 1\n");
  EXPECT_NE(read_file(tmp.path / "n10_r1.csv.partial").find("# samples: 10\n"), std::string::npos);
}

// The fsyncs of docs/capture.md "Files and --resume": the directory after
// the .partial is created, the file before its rename, the directory after.
TEST(RunFiles, FsyncsTheFileBeforeTheRenameAndTheDirectoryAfterCreateAndRename) {
  TempDir tmp;
  const fs::path partial = tmp.path / "n10_r1.csv.partial";
  g_watched = tmp.path / "n10_r1.csv";
  g_fsyncs.clear();
  RunFiles files(tmp.path, {});
  ASSERT_TRUE(files.begin(run_10_1()));
  EXPECT_EQ(count_fsyncs(tmp.path), 1U) << "the directory after the .partial was created";
  for (std::uint64_t k = 0; k < 3; ++k) ASSERT_TRUE(files.write(reading(k)));
  g_fsyncs.clear();
  ASSERT_TRUE(files.end(true));
  ASSERT_EQ(g_fsyncs.size(), 2U);
  EXPECT_EQ(g_fsyncs[0].path, partial.string()) << "the file, still under its .partial name";
  EXPECT_FALSE(g_fsyncs[0].final_exists);
  EXPECT_EQ(g_fsyncs[1].path, tmp.path.string()) << "then the directory";
  EXPECT_TRUE(g_fsyncs[1].final_exists) << "after the rename";
  g_watched.clear();
}

// A growing log is fsynced every kSyncRows rows (or a second, see
// SyncPolicy), so a power cut loses fewer than kSyncRows rows.
TEST(RunFiles, GrowingLogIsFsyncedEverySyncRowsRows) {
  TempDir tmp;
  const fs::path partial = tmp.path / "n10_r1.csv.partial";
  RunFiles files(tmp.path, {});
  ASSERT_TRUE(files.begin(run_10_1()));
  g_fsyncs.clear();
  // Written at once, far faster than a second: only the row count triggers.
  for (std::uint64_t k = 0; k + 1 < 64; ++k) ASSERT_TRUE(files.write(reading(k)));
  EXPECT_EQ(count_fsyncs(partial), 0U);
  ASSERT_TRUE(files.write(reading(63)));
  EXPECT_EQ(count_fsyncs(partial), 1U) << "at the 64th row";
  for (std::uint64_t k = 64; k < 128; ++k) ASSERT_TRUE(files.write(reading(k)));
  EXPECT_EQ(count_fsyncs(partial), 2U) << "at the 128th row";
  ASSERT_TRUE(files.end(false));
}

// A run cut short is fsynced too: its .partial keeps what was received.
TEST(RunFiles, CutShortRunIsFsynced) {
  TempDir tmp;
  const fs::path partial = tmp.path / "n10_r1.csv.partial";
  RunFiles files(tmp.path, {});
  ASSERT_TRUE(files.begin(run_10_1()));
  ASSERT_TRUE(files.write(reading(0)));
  g_fsyncs.clear();
  ASSERT_TRUE(files.end(false));
  EXPECT_EQ(count_fsyncs(partial), 1U);
  EXPECT_TRUE(fs::exists(partial));
  EXPECT_FALSE(fs::exists(tmp.path / "n10_r1.csv"));
}

}  // namespace
}  // namespace gyro::capture

namespace gyro::capture {
namespace {

TEST(RunFiles, ReservedTemperaturesAreFilledInPlaceBeforeThePublish) {
  TempDir tmp;
  RunFiles files(tmp.path, {{"port", "test"}});
  RunStart run = run_10_1();
  run.reserved = {{"temp_c_start", "unknown", 8}, {"temp_c_end", "unknown", 8}};
  ASSERT_TRUE(files.begin(run));
  for (std::uint64_t k = 0; k < 5; ++k) ASSERT_TRUE(files.write(reading(k)));
  EXPECT_NE(read_file(tmp.path / "n10_r1.csv.partial").find("# temp_c_end: unknown \n"), std::string::npos)
      << "a .partial cut here says unknown";
  ASSERT_TRUE(files.fill("temp_c_start", "31.53"));
  ASSERT_TRUE(files.fill("temp_c_end", "30.97"));
  EXPECT_FALSE(files.fill("bias_dps", "1")) << "only a reserved key";
  ASSERT_TRUE(files.end(true));
  auto r = LogReader::open(tmp.path / "n10_r1.csv");
  ASSERT_TRUE(r) << r.error().message;
  EXPECT_EQ(r->info().get("temp_c_start"), "31.53");
  EXPECT_EQ(r->info().get("temp_c_end"), "30.97");
  auto rows = r->next_batch();
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 5u);
  EXPECT_FALSE(files.fill("temp_c_end", "1")) << "no log open";
}

}  // namespace
}  // namespace gyro::capture
