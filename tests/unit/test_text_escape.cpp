// Tests of gyro/text_escape.h: what reaches a terminal, a Markdown table or
// a CSV cell from input text.
#include <gtest/gtest.h>

#include <string>

#include "gyro/text_escape.h"

namespace {

TEST(TextEscape, ControlCharactersAreShownNotSent) {
  EXPECT_EQ(gyro::escape_control("plain text, 1.5 deg"), "plain text, 1.5 deg");
  EXPECT_EQ(gyro::escape_control("a\x1b[2Jb"), "a\\x1b[2Jb");
  EXPECT_EQ(gyro::escape_control("l1\nl2\r\tx"), "l1\\nl2\\r\\tx");
  EXPECT_EQ(gyro::escape_control(std::string("nul\0del\x7f", 8)), "nul\\x00del\\x7f");
  // UTF-8 text is kept; C1 controls and the line separators are escaped,
  // bytes that are not UTF-8 too (a raw 0x9b is CSI on some terminals).
  EXPECT_EQ(gyro::escape_control("\xc2\xb0 \xe2\x80\x94"), "\xc2\xb0 \xe2\x80\x94");
  EXPECT_EQ(gyro::escape_control("\xc2\x9b" "1m"), "\\u009b1m");
  EXPECT_EQ(gyro::escape_control("a\xe2\x80\xa8" "b"), "a\\u2028b");
  EXPECT_EQ(gyro::escape_control("\x9b\xff\xc3"), "\\x9b\\xff\\xc3");
  EXPECT_EQ(gyro::escape_control("\xe0\x80\x80"), "\\xe0\\x80\\x80");  // overlong
}

TEST(TextEscape, EscapingTwiceChangesNothing) {
  const std::string once = gyro::escape_control("x\x1by\nz\xc2\x85\\n");
  EXPECT_EQ(gyro::escape_control(once), once);
}

TEST(TextEscape, QuotedExcerptIsShortAndPrintable) {
  EXPECT_EQ(gyro::quoted_excerpt("ab'c\\"), "'ab\\x27c\\x5c'");
  EXPECT_EQ(gyro::quoted_excerpt(std::string(100, 'x'), 10), "'xxxxxxxxxx'...");
  EXPECT_EQ(gyro::quoted_excerpt("\x1b"), "'\\x1b'");
}

TEST(TextEscape, MarkdownCellCannotBreakTheTable) {
  EXPECT_EQ(gyro::markdown_cell("a|b`c"), "a\\|b\\`c");
  EXPECT_EQ(gyro::markdown_cell("x\ny"), "x\\\\ny");  // the line end shown as \n, its backslash escaped
  EXPECT_EQ(gyro::markdown_cell("*b* [l](u) <i>"), "\\*b\\* \\[l\\](u) \\<i\\>");
  EXPECT_EQ(gyro::markdown_cell("\x1b"), "\\\\x1b");
}

TEST(TextEscape, MarkdownCodeCellFencesPastEveryBacktick) {
  EXPECT_EQ(gyro::markdown_code_cell("n10_r1.csv"), "`n10_r1.csv`");
  EXPECT_EQ(gyro::markdown_code_cell("a`b"), "``a`b``");
  EXPECT_EQ(gyro::markdown_code_cell("``x"), "``` ``x ```");
  EXPECT_EQ(gyro::markdown_code_cell("a|b"), "`a\\|b`");
  EXPECT_EQ(gyro::markdown_code_cell("a\nb\x1b"), "`a\\nb\\x1b`");
}

TEST(TextEscape, CsvTextCellNeutralisesFormulas) {
  EXPECT_EQ(gyro::csv_text_cell("=cmd|' /C calc'!A0"), "'=cmd|' /C calc'!A0");
  EXPECT_EQ(gyro::csv_text_cell("+1+2"), "'+1+2");
  EXPECT_EQ(gyro::csv_text_cell("-x"), "'-x");
  EXPECT_EQ(gyro::csv_text_cell("@SUM(A1)"), "'@SUM(A1)");
  EXPECT_EQ(gyro::csv_text_cell("\tx"), "'\\tx");
  // Numbers stay numbers.
  EXPECT_EQ(gyro::csv_text_cell("-0.5"), "-0.5");
  EXPECT_EQ(gyro::csv_text_cell("+3"), "+3");
  EXPECT_EQ(gyro::csv_text_cell("-1.5e-05"), "-1.5e-05");
  EXPECT_EQ(gyro::csv_text_cell("-1e"), "'-1e");
  // Quoting (RFC 4180), and no line end inside a cell.
  EXPECT_EQ(gyro::csv_text_cell("a,b"), "\"a,b\"");
  EXPECT_EQ(gyro::csv_text_cell("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(gyro::csv_text_cell("=a,b"), "\"'=a,b\"");
  EXPECT_EQ(gyro::csv_text_cell("l1\nl2"), "l1\\nl2");
  EXPECT_EQ(gyro::csv_text_cell("logs/n10_r1.csv"), "logs/n10_r1.csv");
}

}  // namespace
