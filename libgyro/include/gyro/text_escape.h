// gyro/text_escape.h: text that came from input (log metadata, file names,
// lines of a CSV) made safe for where the tools write it: a terminal or a
// message, a Markdown table, a CSV cell.
//
// Input is never trusted to be printable: an ESC byte sent raw to a terminal
// is a command to it, a '|' or a line end in a Markdown cell breaks the
// table, a CSV cell starting with '=' is a formula to a spreadsheet.
//
//   fmt::print(stderr, "note: {}\n", gyro::escape_control(file_name));
//   row += gyro::markdown_code_cell(source);   // `n10_r1.csv`
//   line += gyro::csv_text_cell(source);       // '=cmd, "a,b"
//   msg += gyro::quoted_excerpt(line);         // 'first 60 bytes'...
#pragma once

#include <cstddef>
#include <string>
#include <string_view>

namespace gyro {

/// `s` with every character a terminal could act on written visibly: \n \r
/// \t as those two characters, other C0 controls, DEL and bytes that are not
/// UTF-8 as \xHH, C1 controls (U+0080..U+009F) and the line and paragraph
/// separators (U+2028, U+2029) as \uHHHH. Printable text (UTF-8 included)
/// and backslashes are kept, so escaping twice changes nothing.
std::string escape_control(std::string_view s);

/// `s` for a message that echoes input: in single quotes, printable ASCII as
/// is, every other byte (and ' and \) as \xHH, cut after `max_bytes` bytes
/// of `s` with "..." after the closing quote.
std::string quoted_excerpt(std::string_view s, std::size_t max_bytes = 60);

/// `s` as the text of a Markdown (GitHub table) cell: \ ` | * _ [ ] < >
/// backslash-escaped (nothing renders as markup or splits the cell), and
/// control characters and line ends as escape_control() writes them.
std::string markdown_cell(std::string_view s);

/// `s` as a code span in a Markdown table cell: fenced with one backtick
/// more than the longest run of backticks in it (CommonMark), '|' written
/// \| (the table's escape, which also holds inside code spans), control
/// characters and line ends as escape_control() writes them.
std::string markdown_code_cell(std::string_view s);

/// `s` as a CSV text cell (RFC 4180, and the OWASP rule against formula
/// injection): control characters as escape_control() writes them; a cell
/// starting with = + - @ (or a tab or CR, before escaping) gets a leading
/// single quote unless it is a plain decimal number (-0.5 stays a number);
/// then in double quotes (with " doubled) when it holds , or ". Line ends
/// are escaped, so a cell never spans lines.
std::string csv_text_cell(std::string_view s);

}  // namespace gyro
