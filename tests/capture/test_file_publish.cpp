// test_file_publish.cpp: publishing without replacing, and when a growing
// file is fsynced (apps/gyro-capture/src/file_publish.h).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "file_publish.h"
#include "temp_files.h"

namespace gyro::capture {
namespace {

using test::inode;
using test::read_file;
using test::TempDir;
using test::write_file;

namespace fs = std::filesystem;
using namespace std::chrono_literals;

TEST(FilePublish, RenameNoReplaceMovesToAFreeName) {
  TempDir tmp;
  write_file(tmp.path / "a.partial", "new\n");
  EXPECT_EQ(rename_no_replace(tmp.path / "a.partial", tmp.path / "a"), 0);
  EXPECT_EQ(read_file(tmp.path / "a"), "new\n");
  EXPECT_FALSE(fs::exists(tmp.path / "a.partial"));
}

TEST(FilePublish, RenameNoReplaceKeepsAnExistingTarget) {
  TempDir tmp;
  write_file(tmp.path / "a.partial", "new\n");
  write_file(tmp.path / "a", "old\n");
  EXPECT_EQ(rename_no_replace(tmp.path / "a.partial", tmp.path / "a"), EEXIST);
  EXPECT_EQ(read_file(tmp.path / "a"), "old\n");
  EXPECT_EQ(read_file(tmp.path / "a.partial"), "new\n");
}

// The fallback for filesystems without RENAME_NOREPLACE never replaces either.
TEST(FilePublish, RenameByLinkKeepsAnExistingTarget) {
  TempDir tmp;
  write_file(tmp.path / "a.partial", "new\n");
  write_file(tmp.path / "a", "old\n");
  EXPECT_EQ(rename_by_link(tmp.path / "a.partial", tmp.path / "a"), EEXIST);
  EXPECT_EQ(read_file(tmp.path / "a"), "old\n");
  EXPECT_EQ(read_file(tmp.path / "a.partial"), "new\n");
  fs::remove(tmp.path / "a");
  EXPECT_EQ(rename_by_link(tmp.path / "a.partial", tmp.path / "a"), 0);
  EXPECT_EQ(read_file(tmp.path / "a"), "new\n");
  EXPECT_FALSE(fs::exists(tmp.path / "a.partial"));
}

// A dangling symlink at the target counts as a file there: not replaced.
TEST(FilePublish, PublishKeepsASymlinkAtTheTarget) {
  TempDir tmp;
  write_file(tmp.path / "a.partial", "new\n");
  fs::create_symlink(tmp.path / "elsewhere", tmp.path / "a");
  auto ok = publish_no_replace(tmp.path / "a.partial", tmp.path / "a");
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("exists already"), std::string::npos) << ok.error().message;
  EXPECT_NE(ok.error().message.find("a.partial"), std::string::npos) << "names where the data stays";
  EXPECT_TRUE(fs::is_symlink(tmp.path / "a"));
  EXPECT_FALSE(fs::exists(tmp.path / "elsewhere"));
}

TEST(FilePublish, SyncDirectoryOfAMissingDirectoryIsAnError) {
  TempDir tmp;
  EXPECT_TRUE(sync_directory(tmp.path));
  auto ok = sync_directory(tmp.path / "missing");
  ASSERT_FALSE(ok);
  EXPECT_NE(ok.error().message.find("missing"), std::string::npos);
}

TEST(SyncPolicy, DueAfterMaxRows) {
  const auto t0 = SyncPolicy::Clock::time_point{} + 100s;
  SyncPolicy p(4, 1s, t0);
  EXPECT_FALSE(p.row_written(t0));
  EXPECT_FALSE(p.row_written(t0 + 1ms));
  EXPECT_FALSE(p.row_written(t0 + 2ms));
  EXPECT_TRUE(p.row_written(t0 + 3ms));
  p.synced(t0 + 3ms);
  EXPECT_EQ(p.pending(), 0U);
  EXPECT_FALSE(p.row_written(t0 + 4ms));
  EXPECT_EQ(p.pending(), 1U);
}

TEST(SyncPolicy, DueAtTheFirstRowMaxAgeAfterTheLastSync) {
  const auto t0 = SyncPolicy::Clock::time_point{} + 100s;
  SyncPolicy p(0, 1s, t0);  // no row limit (the rate stream)
  for (int k = 0; k < 1000; ++k) EXPECT_FALSE(p.row_written(t0 + k * 900us));
  EXPECT_TRUE(p.row_written(t0 + 1s));
  p.synced(t0 + 1s);
  EXPECT_FALSE(p.row_written(t0 + 1999ms));
  EXPECT_TRUE(p.row_written(t0 + 2s));
}

}  // namespace
}  // namespace gyro::capture
