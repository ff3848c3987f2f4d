// json_output: the printer's layout (scalar-only containers on one line,
// others one member per line), and the values it prints reading back as the
// document that was built: doubles bit for bit, NaN as null, strings escaped.
#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>

#include "json_output.h"

namespace {

using gyro::report::json_text;
using nlohmann::ordered_json;

TEST(JsonOutput, ScalarContainersOnOneLineOthersOneMemberPerLine) {
  ordered_json doc;
  doc["samples"] = 10;
  doc["runs"] = ordered_json::array({{{"round", 1}, {"slope", 0.5}}, {{"round", 2}, {"slope", 0.25}}});
  doc["band"] = {0.1, 0.9};
  doc["average"] = {{"slope", 0.375}, {"band", {1, 2}}};
  doc["empty"] = ordered_json::array();
  doc["none"] = ordered_json::object();
  EXPECT_EQ(json_text(doc),
            "{\n"
            "  \"samples\": 10,\n"
            "  \"runs\": [\n"
            "    {\"round\": 1, \"slope\": 0.5},\n"
            "    {\"round\": 2, \"slope\": 0.25}\n"
            "  ],\n"
            "  \"band\": [0.1, 0.9],\n"
            "  \"average\": {\"slope\": 0.375, \"band\": [1, 2]},\n"
            "  \"empty\": [],\n"
            "  \"none\": {}\n"
            "}\n");
}

TEST(JsonOutput, DoublesReadBackBitForBit) {
  const double values[] = {0.1,
                           1.0 / 3.0,
                           -2.5e-300,
                           5e-324,
                           std::numeric_limits<double>::max(),
                           -0.0,
                           1e21,
                           123456789.0,
                           0.0012401531501110106};
  ordered_json doc = ordered_json::array();
  for (double v : values) doc.push_back(v);
  const ordered_json back = ordered_json::parse(json_text(doc));
  ASSERT_EQ(back.size(), std::size(values));
  for (std::size_t i = 0; i < back.size(); ++i) {
    ASSERT_TRUE(back[i].is_number()) << i;
    const double v = back[i].get<double>();
    EXPECT_EQ(std::bit_cast<std::uint64_t>(v), std::bit_cast<std::uint64_t>(values[i])) << i << ": " << v;
  }
}

TEST(JsonOutput, NonFiniteIsNullAndOptionalsToo) {
  ordered_json doc;
  doc["nan"] = std::numeric_limits<double>::quiet_NaN();
  doc["inf"] = -std::numeric_limits<double>::infinity();
  doc["missing"] = gyro::report::json_or_null(std::nullopt);
  doc["present"] = gyro::report::json_or_null(2.0);
  EXPECT_EQ(json_text(doc), "{\"nan\": null, \"inf\": null, \"missing\": null, \"present\": 2}\n");
}

TEST(JsonOutput, StringsAndKeysAreEscaped) {
  ordered_json doc;
  doc["a\"b"] = std::string("line\nnext\ttab \x01 \\ end");
  doc["flag"] = true;
  doc["off"] = false;
  doc["big"] = std::uint64_t{18446744073709551615u};
  doc["neg"] = std::int64_t{-9223372036854775807 - 1};
  const std::string text = json_text(doc);
  EXPECT_EQ(text,
            "{\"a\\\"b\": \"line\\nnext\\ttab \\u0001 \\\\ end\", \"flag\": true, \"off\": false, "
            "\"big\": 18446744073709551615, \"neg\": -9223372036854775808}\n");
  EXPECT_EQ(ordered_json::parse(text), doc);
}

}  // namespace
