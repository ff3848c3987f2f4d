// reference_csv.h: reads the tests' reference tables (tests/fixtures/allan/,
// made by make_reference.py with scipy and allantools; the paper's tables in
// tests/fixtures/paper/): a header line, then rows of plain comma-separated
// cells. Shared by the unit suites that compare against them.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gyro::testdata {

/// The rows of the CSV file at `path` after its header line, each split at
/// commas; a missing file fails the calling test and gives no rows.
inline std::vector<std::vector<std::string>> read_csv_rows(const std::filesystem::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in.good()) << "cannot open " << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

/// read_csv_rows() of tests/fixtures/allan/<name>. (A path, not std::string
/// operator+: GCC 12 at -O2 warns -Warray-bounds inside libstdc++ on that
/// concatenation, a false positive.)
inline std::vector<std::vector<std::string>> read_reference_csv(const std::string& name) {
  return read_csv_rows(std::filesystem::path(GYRO_FIXTURES_DIR) / "allan" / name);
}

}  // namespace gyro::testdata
