// test_dir_lock.cpp: one campaign per output directory
// (apps/gyro-capture/src/dir_lock.h). flock() locks belong to an open file
// description, so two acquire() calls in one process contend as two
// processes would.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "dir_lock.h"
#include "temp_files.h"

namespace gyro::capture {
namespace {

using test::inode;
using test::read_file;
using test::TempDir;
using test::write_file;

namespace fs = std::filesystem;

TEST(DirLock, HolderNamesItselfInTheLockFile) {
  TempDir tmp;
  auto lock = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_TRUE(lock) << lock.error().message;
  EXPECT_EQ(lock->path(), tmp.path / ".gyro-capture.lock");
  EXPECT_EQ(read_file(lock->path()), std::to_string(::getpid()) + " gyro-capture\n");
  EXPECT_TRUE(lock->taken_over().empty());
}

// A second and a third instance are refused, naming the holder; the
// holder's file is the same file, with the same text, throughout.
TEST(DirLock, SecondAndThirdAreRefusedAndNeverTouchTheHoldersFile) {
  TempDir tmp;
  auto holder = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_TRUE(holder);
  const ino_t ino = inode(holder->path());
  const std::string text = read_file(holder->path());
  for (int i = 0; i < 2; ++i) {
    auto again = DirLock::acquire(tmp.path, "gyro-capture");
    ASSERT_FALSE(again);
    const std::string& m = again.error().message;
    EXPECT_NE(m.find("in use by gyro-capture (pid " + std::to_string(::getpid())), std::string::npos) << m;
    EXPECT_NE(m.find(".gyro-capture.lock"), std::string::npos) << m;
    EXPECT_NE(m.find("--out"), std::string::npos) << m;
    EXPECT_EQ(inode(holder->path()), ino);
    EXPECT_EQ(read_file(holder->path()), text);
  }
}

// The holder lets go: the file goes, and the next campaign gets the lock.
TEST(DirLock, ReleaseRemovesTheFileAndFreesTheDirectory) {
  TempDir tmp;
  {
    auto holder = DirLock::acquire(tmp.path, "gyro-capture");
    ASSERT_TRUE(holder);
  }
  EXPECT_FALSE(fs::exists(tmp.path / ".gyro-capture.lock"));
  auto next = DirLock::acquire(tmp.path, "gyro-capture");
  EXPECT_TRUE(next) << next.error().message;
}

// A file left by a killed holder holds no flock: stale, taken over.
TEST(DirLock, StaleLockIsTakenOver) {
  TempDir tmp;
  {
    std::ofstream out(tmp.path / ".gyro-capture.lock");
    out << "99999999 gyro-capture\n";
  }
  auto lock = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_TRUE(lock) << lock.error().message;
  EXPECT_EQ(lock->taken_over(), "99999999 gyro-capture");
  EXPECT_EQ(read_file(lock->path()), std::to_string(::getpid()) + " gyro-capture\n");
}

// Another program holding the flock (its own text in the file) is named.
TEST(DirLock, ForeignHolderIsNamedAsItWroteItself) {
  TempDir tmp;
  const fs::path p = tmp.path / ".gyro-capture.lock";
  const int fd = ::open(p.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::write(fd, "4242\n", 5), 5);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  auto lock = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("pid 4242"), std::string::npos) << lock.error().message;
  EXPECT_EQ(read_file(p), "4242\n");
  ::close(fd);
}

TEST(DirLock, SymlinkAtTheLockPathIsRefusedNotFollowed) {
  TempDir tmp;
  fs::create_symlink(tmp.path / "victim", tmp.path / ".gyro-capture.lock");
  auto lock = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("symlink"), std::string::npos) << lock.error().message;
  EXPECT_FALSE(fs::exists(tmp.path / "victim"));
}

TEST(DirLock, HardLinkedLockFileIsRefused) {
  TempDir tmp;
  {
    std::ofstream out(tmp.path / "victim");
    out << "precious\n";
  }
  fs::create_hard_link(tmp.path / "victim", tmp.path / ".gyro-capture.lock");
  auto lock = DirLock::acquire(tmp.path, "gyro-capture");
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("one link"), std::string::npos) << lock.error().message;
  EXPECT_EQ(read_file(tmp.path / "victim"), "precious\n");
}

}  // namespace
}  // namespace gyro::capture
