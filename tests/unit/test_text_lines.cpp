// Tests of gyro/text_lines.h: lines, line ends, the cap on a line's length.
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "gyro/text_lines.h"

namespace {

std::vector<std::string> all_lines(const std::string& text, std::size_t cap = gyro::kMaxLineBytes) {
  std::istringstream in(text);
  gyro::LineReader r(in, "f.csv", cap);
  std::vector<std::string> out;
  std::string line;
  for (;;) {
    auto more = r.next(line);
    EXPECT_TRUE(more) << (more ? "" : more.error().message);
    if (!more || !*more) break;
    out.push_back(line);
    EXPECT_EQ(r.line_no(), out.size());
  }
  return out;
}

TEST(LineReader, LinesAndLineEnds) {
  EXPECT_EQ(all_lines("a\nb\r\n\nlast"), (std::vector<std::string>{"a", "b", "", "last"}));
  EXPECT_EQ(all_lines(""), std::vector<std::string>{});
  EXPECT_EQ(all_lines("x\n"), std::vector<std::string>{"x"});
  EXPECT_EQ(all_lines("a\rb\n"), std::vector<std::string>{"a\rb"});  // only a '\r' before '\n' is a line end
}

TEST(LineReader, LineAtTheCapIsReadOneLongerIsAnErrorNamingFileAndLine) {
  EXPECT_EQ(all_lines("12345\n123\r\n", 5), (std::vector<std::string>{"12345", "123"}));
  EXPECT_EQ(all_lines("12345\r\n", 5), std::vector<std::string>{"12345"});
  std::istringstream in("ok\n123456\nnever\n");
  gyro::LineReader r(in, "f.csv", 5);
  std::string line;
  ASSERT_TRUE(r.next(line));
  auto more = r.next(line);
  ASSERT_FALSE(more);
  EXPECT_EQ(more.error().code, gyro::Errc::parse_error);
  EXPECT_EQ(more.error().message, "f.csv:2: line longer than 5 bytes");
}

}  // namespace
