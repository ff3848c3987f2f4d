// gyro/text_lines.h: reading a text file a line at a time with a cap on the
// line's length, so that a file with no line end (or a hostile one) cannot
// make a reader hold gigabytes. Every line-based reader of the tools uses
// the same cap as the run log's reader (gyro/log.h).
//
//   std::ifstream in(path, std::ios::binary);
//   gyro::LineReader lines(in, path);
//   std::string line;
//   for (;;) {
//     auto more = lines.next(line);
//     if (!more) return more.error();   // "PATH:LINE: line longer than ..."
//     if (!*more) break;
//     use(line, lines.line_no());
//   }
#pragma once

#include <cstddef>
#include <istream>
#include <string>
#include <utility>

#include "gyro/result.h"

namespace gyro {

/// The longest line the tools read, line end excluded (64 MiB): longer is a
/// parse_error naming file:line.
inline constexpr std::size_t kMaxLineBytes = std::size_t{64} << 20;

/// Lines of an input stream, '\n'-terminated; a '\r' just before the '\n'
/// is dropped too. The stream must outlive the reader.
class LineReader {
 public:
  /// `name` is how messages call the input (its path).
  LineReader(std::istream& in, std::string name, std::size_t max_bytes = kMaxLineBytes)
      : in_(in), name_(std::move(name)), max_(max_bytes) {}

  /// Puts the next line into `line`: true; false at the end of the input (a
  /// last line without '\n' is still handed out first). parse_error
  /// "NAME:LINE: line longer than N bytes" for a longer line (nothing much
  /// past the cap is read). A read error also ends the lines: check the
  /// stream's bad() after the last one.
  Result<bool> next(std::string& line);

  /// Number of the last line handed out (1-based; 0 before the first).
  [[nodiscard]] std::size_t line_no() const noexcept { return line_no_; }

 private:
  std::istream& in_;
  std::string name_;
  std::size_t max_;
  std::size_t line_no_ = 0;
};

}  // namespace gyro
