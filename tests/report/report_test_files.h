// A scratch directory for gyro_report_core's unit tests: small run logs and
// CSVs written as exact text, removed with the directory when the test ends.
//
//   ScratchDir dir("inputs");
//   const auto log = dir.write("n10/r1.csv", "# gyro-drift log v1\n...");
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace gyro::report::test {

class ScratchDir {
 public:
  /// A fresh, empty directory under the system's temp directory; `tag` keeps
  /// the tests' directories apart.
  explicit ScratchDir(std::string_view tag)
      : root_(std::filesystem::temp_directory_path() /
              ("gyro_report_" + std::string(tag) + "_" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(root_);
    std::filesystem::create_directories(root_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return root_; }

  /// Writes `text` to `relative` (its folders made) and returns its path.
  std::filesystem::path write(const std::string& relative, std::string_view text) const {
    const std::filesystem::path p = root_ / relative;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path root_;
};

/// A run log of N `samples`, `round`, extra `meta` lines ("key: value\n"
/// each) and `rows` (the seq,t_s,yaw_deg lines after the header).
inline std::string run_log(int samples, int round, std::string_view meta, std::string_view rows) {
  return "# gyro-drift log v1\n# samples: " + std::to_string(samples) +
         "\n# round: " + std::to_string(round) + "\n" + std::string(meta) + "seq,t_s,yaw_deg\n" +
         std::string(rows);
}

}  // namespace gyro::report::test
