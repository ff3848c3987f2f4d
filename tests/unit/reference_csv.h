// reference_csv.h: reads the reference tables of tests/fixtures/allan/ (made
// by make_reference.py with scipy and allantools): a header line, then rows
// of plain comma-separated cells. Shared by test_allan.cpp and
// test_chi_square.cpp.
#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace gyro::testdata {

/// The rows of tests/fixtures/allan/<name> after its header, each split at
/// commas; a missing file fails the calling test and gives no rows.
inline std::vector<std::vector<std::string>> read_reference_csv(const std::string& name) {
  // (A path, not std::string operator+: GCC 12 at -O2 warns -Warray-bounds
  // inside libstdc++ on that concatenation, a false positive.)
  std::ifstream in(std::filesystem::path(GYRO_FIXTURES_DIR) / "allan" / name);
  EXPECT_TRUE(in.good()) << "missing fixture " << name;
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

}  // namespace gyro::testdata
