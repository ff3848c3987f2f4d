// Tests of gyro-rig --rotate's parser (apps/gyro-rig/rotation_option.h).
#include <gtest/gtest.h>

#include <string>

#include "rotation_option.h"

using gyro::rig::parse_rotation;

TEST(RigRotationOption, StartEndAndRateAboutZ) {
  auto seg = parse_rotation("10:20.5:-90");
  ASSERT_TRUE(seg) << seg.error().message;
  EXPECT_EQ(seg->start_s, 10.0);
  EXPECT_EQ(seg->end_s, 20.5);
  EXPECT_EQ(seg->rate_dps[0], 0.0);
  EXPECT_EQ(seg->rate_dps[1], 0.0);
  EXPECT_EQ(seg->rate_dps[2], -90.0);
  auto blanks = parse_rotation(" 0 : 1 : 5 ");
  ASSERT_TRUE(blanks) << blanks.error().message;
  EXPECT_EQ(blanks->end_s, 1.0);
}

TEST(RigRotationOption, AnythingElseNamesTheOptionAndShowsTheTextEscaped) {
  for (const std::string bad :
       {"5:1:10", "1:1:10", "-1:2:3", "1:2", "1-2-3", "1:2:3x", "", "a:b:c", "1:2:3:4"}) {
    auto seg = parse_rotation(bad);
    ASSERT_FALSE(seg) << bad;
    EXPECT_EQ(seg.error().code, gyro::Errc::invalid_argument);
    EXPECT_EQ(seg.error().message.rfind("--rotate '", 0), 0u) << seg.error().message;
    EXPECT_NE(seg.error().message.find("START:END:RATE"), std::string::npos);
  }
  const auto esc = parse_rotation("1:2:3\x1b[2J");
  ASSERT_FALSE(esc);
  EXPECT_EQ(esc.error().message.find('\x1b'), std::string::npos) << esc.error().message;
  EXPECT_NE(esc.error().message.find("\\x1b[2J"), std::string::npos) << esc.error().message;
}
