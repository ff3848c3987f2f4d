// test_name_list.cpp: the lists of names the messages write (gyro/name_list.h).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "gyro/name_list.h"

namespace {

TEST(NameList, NamesAreJoinedByACommaAndASpaceAsTheyAre) {
  EXPECT_EQ(gyro::name_list(std::vector<std::string>{}), "");
  EXPECT_EQ(gyro::name_list(std::vector<std::string>{"a.csv"}), "a.csv");
  EXPECT_EQ(gyro::name_list(std::vector<std::string>{"a.csv", "", "c d.csv"}), "a.csv, , c d.csv");
}

}  // namespace
