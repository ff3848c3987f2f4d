// Capped line reading (see gyro/text_lines.h).
#include "gyro/text_lines.h"

#include <fmt/format.h>

namespace gyro {

Result<bool> LineReader::next(std::string& line) {
  line.clear();
  std::streambuf* buf = in_.rdbuf();
  if (buf == nullptr || !in_.good()) return false;
  bool any = false;
  for (;;) {
    const auto c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in_.setstate(std::ios::eofbit);
      if (!any) return false;
      break;
    }
    any = true;
    if (c == '\n') break;
    if (line.size() >= max_) {
      // A '\r' right at the cap may still be the line's end.
      if (!(line.size() == max_ && c == '\r' && buf->sgetc() == '\n')) {
        return make_error(Errc::parse_error, fmt::format("{}:{}: line longer than {} bytes", name_, line_no_ + 1, max_));
      }
    }
    line += static_cast<char>(c);
  }
  if (!line.empty() && line.back() == '\r') line.pop_back();
  ++line_no_;
  return true;
}

}  // namespace gyro
