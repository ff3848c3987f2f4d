// temp_files.h: the capture tests' scratch directory and file helpers.
//
//   TempDir tmp;                               // removed with its content at scope exit
//   write_file(tmp.path / "a.csv", "x\n");
//   EXPECT_EQ(read_file(tmp.path / "a.csv"), "x\n");
#pragma once

#include <stdlib.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace gyro::capture::test {

/// A new directory under the system's temp directory (canonical path),
/// removed recursively on destruction.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::string t = (std::filesystem::temp_directory_path() / "gyro-capture-test-XXXXXX").string();
    path = std::filesystem::canonical(::mkdtemp(t.data()));
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  /// The path of `name` inside the directory, as a string.
  [[nodiscard]] std::string file(const std::string& name) const { return (path / name).string(); }
};

/// The whole content of `p` ("" when it cannot be read).
inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Replaces `p`'s content with `text` (creating it), following symlinks.
inline void write_file(const std::filesystem::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// The inode of `p` itself (not following a symlink), 0 when it is absent.
inline ino_t inode(const std::filesystem::path& p) {
  struct stat st {};
  return ::lstat(p.c_str(), &st) == 0 ? st.st_ino : 0;
}

}  // namespace gyro::capture::test
