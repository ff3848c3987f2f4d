// test_apps_comma_list.cpp: the apps' comma-list splitter
// (gyro_apps/comma_list.h), and that the options built on it still refuse
// empty, unknown and repeated items with their own messages.
#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <vector>

#include "gyro_apps/comma_list.h"
#include "plot_renderer.h"

namespace {

using gyro::apps::split_comma_list;
using V = std::vector<std::string_view>;

TEST(CommaList, SplitsAtEveryCommaKeepingEmptyItemsUntrimmed) {
  EXPECT_EQ(split_comma_list("gx,gy,gz"), (V{"gx", "gy", "gz"}));
  EXPECT_EQ(split_comma_list("arw"), (V{"arw"}));
  EXPECT_EQ(split_comma_list(""), (V{""}));
  EXPECT_EQ(split_comma_list(","), (V{"", ""}));
  EXPECT_EQ(split_comma_list("a,,b"), (V{"a", "", "b"}));
  EXPECT_EQ(split_comma_list("a,"), (V{"a", ""}));
  EXPECT_EQ(split_comma_list(",a"), (V{"", "a"}));
  EXPECT_EQ(split_comma_list(" png , svg"), (V{" png ", " svg"}));
}

TEST(CommaList, ItemsAreViewsIntoTheList) {
  const std::string list = "1e-3,0.5";
  const auto items = split_comma_list(list);
  ASSERT_EQ(items.size(), 2u);
  EXPECT_EQ(items[0].data(), list.data());
  EXPECT_EQ(items[1].data(), list.data() + 5);
}

TEST(CommaList, PlotFormatsOnTopOfIt) {
  using gyro::report::PlotFormat;
  auto f = gyro::report::parse_plot_formats(" PNG,svg ,pdf");
  ASSERT_TRUE(f) << f.error().message;
  EXPECT_EQ(*f, (std::vector<PlotFormat>{PlotFormat::png, PlotFormat::svg, PlotFormat::pdf}));
  f = gyro::report::parse_plot_formats("png,,svg");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().message, "--plot-format: '' is not a format (give png, svg, pdf, comma-separated)");
  f = gyro::report::parse_plot_formats("svg,SVG");
  ASSERT_FALSE(f);
  EXPECT_EQ(f.error().message, "--plot-format: 'svg' given twice");
}

}  // namespace
