// The port's UUCP lock file (port_lock.h) and LockedPort on a pty: a
// refused process never touches the holder's lock; a pid-only lock of a
// live program is respected; a dead or malformed one is taken over; links
// and non-files planted at the lock path are refused and left alone.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "port.h"
#include "port_lock.h"
#include "temp_files.h"

namespace fs = std::filesystem;
using gyro::capture::LockedPort;
using gyro::capture::PortLockFile;

namespace {

using gyro::capture::test::inode;
using gyro::capture::test::TempDir;
using gyro::capture::test::write_file;

std::string slurp(const std::string& path) { return gyro::capture::test::read_file(path); }

std::string uucp(long pid) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%10ld\n", pid);
  return buf;
}

// A child that lives until killed; its /proc/PID/comm is "sleep".
pid_t start_sleeper() {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execlp("sleep", "sleep", "60", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Wait until exec has happened, so comm names the program.
  for (int i = 0; i < 500 && gyro::capture::process_name(pid) != "sleep"; ++i) ::usleep(2000);
  return pid;
}

void stop(pid_t pid) {
  ::kill(pid, SIGKILL);
  ::waitpid(pid, nullptr, 0);
}

// The pid of a process that has exited (and been reaped).
pid_t dead_pid() {
  const pid_t pid = ::fork();
  if (pid == 0) ::_exit(0);
  ::waitpid(pid, nullptr, 0);
  return pid;
}

}  // namespace

TEST(PortLock, RefusedAcquiresNeverTouchTheHoldersFile) {
  TempDir dir;
  const std::string path = dir.file("LCK..ttyTEST");
  auto holder = PortLockFile::acquire(path);
  ASSERT_TRUE(holder) << holder.error().message;
  const ino_t ino = inode(path);
  const std::string content = slurp(path);
  EXPECT_EQ(content, uucp(::getpid()));
  // flock locks belong to the open file description: a second acquire in
  // this process competes as a second process would.
  for (int i = 0; i < 2; ++i) {
    auto refused = PortLockFile::acquire(path);
    ASSERT_FALSE(refused);
    EXPECT_NE(refused.error().message.find("in use by process " + std::to_string(::getpid())),
              std::string::npos)
        << refused.error().message;
    ASSERT_TRUE(fs::exists(path)) << "refused acquire " << i + 1 << " removed the holder's lock file";
    EXPECT_EQ(inode(path), ino);
    EXPECT_EQ(slurp(path), content);
  }
}

TEST(PortLock, ReleaseRemovesOnlyItsOwnFile) {
  TempDir dir;
  const std::string path = dir.file("LCK..ttyTEST");
  {
    auto lock = PortLockFile::acquire(path);
    ASSERT_TRUE(lock);
  }
  EXPECT_FALSE(fs::exists(path));
  {
    auto lock = PortLockFile::acquire(path);
    ASSERT_TRUE(lock);
    // Someone replaces the file under us: it is theirs, not ours to delete.
    fs::remove(path);
    write_file(path, uucp(1));
  }
  EXPECT_TRUE(fs::exists(path));
}

TEST(PortLock, PidOnlyLockOfALiveProgramIsRespected) {
  TempDir dir;
  const std::string path = dir.file("LCK..ttyTEST");
  const pid_t other = start_sleeper();
  write_file(path, uucp(other));  // what minicom writes: the pid, no flock
  const ino_t ino = inode(path);
  auto lock = PortLockFile::acquire(path);
  stop(other);
  ASSERT_FALSE(lock);
  const std::string& msg = lock.error().message;
  EXPECT_NE(msg.find("in use by process " + std::to_string(other) + " (sleep)"), std::string::npos) << msg;
  EXPECT_EQ(inode(path), ino);
  EXPECT_EQ(slurp(path), uucp(other));
}

TEST(PortLock, LockOfADeadProcessIsTakenOverWithANote) {
  TempDir dir;
  const std::string path = dir.file("LCK..ttyTEST");
  const pid_t gone = dead_pid();
  write_file(path, uucp(gone));
  auto lock = PortLockFile::acquire(path);
  ASSERT_TRUE(lock) << lock.error().message;
  ASSERT_EQ(lock->notes().size(), 1U);
  EXPECT_NE(lock->notes()[0].find("stale lock of process " + std::to_string(gone)), std::string::npos)
      << lock->notes()[0];
  EXPECT_EQ(slurp(path), uucp(::getpid()));
}

TEST(PortLock, MalformedPidIsStaleOnlyWhenNoFlockIsHeld) {
  TempDir dir;
  const std::string path = dir.file("LCK..ttyTEST");
  write_file(path, "not a pid\n");
  {
    // Held: refused, and left as it is.
    const int held = ::open(path.c_str(), O_RDWR);
    ASSERT_GE(held, 0);
    ASSERT_EQ(::flock(held, LOCK_EX), 0);
    auto refused = PortLockFile::acquire(path);
    EXPECT_FALSE(refused);
    EXPECT_EQ(slurp(path), "not a pid\n");
    ::close(held);
  }
  auto lock = PortLockFile::acquire(path);
  ASSERT_TRUE(lock) << lock.error().message;
  ASSERT_EQ(lock->notes().size(), 1U);
  EXPECT_NE(lock->notes()[0].find("holds no pid"), std::string::npos) << lock->notes()[0];
}

TEST(PortLock, SymlinkAtTheLockPathIsRefusedAndItsTargetKept) {
  TempDir dir;
  const std::string victim = dir.file("precious");
  write_file(victim, "keep me\n");
  const std::string path = dir.file("LCK..ttyTEST");
  fs::create_symlink(victim, path);
  auto lock = PortLockFile::acquire(path);
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("symbolic link"), std::string::npos) << lock.error().message;
  EXPECT_EQ(slurp(victim), "keep me\n");
  EXPECT_TRUE(fs::is_symlink(path));
  // A dangling one must not create its target either.
  const std::string dangling = dir.file("LCK..ttyOTHER");
  fs::create_symlink(dir.file("created-by-root"), dangling);
  EXPECT_FALSE(PortLockFile::acquire(dangling));
  EXPECT_FALSE(fs::exists(dir.file("created-by-root")));
}

TEST(PortLock, HardLinkAtTheLockPathIsRefusedAndItsTargetKept) {
  TempDir dir;
  const std::string victim = dir.file("precious");
  write_file(victim, "keep me\n");
  const std::string path = dir.file("LCK..ttyTEST");
  fs::create_hard_link(victim, path);
  auto lock = PortLockFile::acquire(path);
  ASSERT_FALSE(lock);
  EXPECT_NE(lock.error().message.find("hard links"), std::string::npos) << lock.error().message;
  EXPECT_EQ(slurp(victim), "keep me\n");
}

TEST(PortLock, NonFilesAtTheLockPathAreRefused) {
  TempDir dir;
  const std::string fifo = dir.file("LCK..fifo");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0644), 0);
  auto a = PortLockFile::acquire(fifo);
  ASSERT_FALSE(a);
  EXPECT_NE(a.error().message.find("not a regular file"), std::string::npos) << a.error().message;
  const std::string sub = dir.file("LCK..dir");
  fs::create_directory(sub);
  EXPECT_FALSE(PortLockFile::acquire(sub));
  EXPECT_TRUE(fs::is_directory(sub));
}

TEST(PortLock, LockedPortOnAPtyRefusesASecondOpenAndKeepsTheLock) {
  TempDir dir;
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  ::close(slave);
  std::string lock_path;
  {
    auto first = LockedPort::open(name, 115200, dir.file(""));
    ASSERT_TRUE(first) << first.error().message;
    lock_path = first->lock_path();
    const ino_t ino = inode(lock_path);
    for (int i = 0; i < 2; ++i) {
      auto second = LockedPort::open(name, 115200, dir.file(""));
      ASSERT_FALSE(second);
      EXPECT_EQ(second.error().message.rfind(std::string(name) + ": in use by process", 0), 0U)
          << second.error().message;
      ASSERT_TRUE(fs::exists(lock_path));
      EXPECT_EQ(inode(lock_path), ino);
    }
  }
  EXPECT_FALSE(fs::exists(lock_path)) << "the holder removes its lock when it closes";
  ::close(master);
}
