// rounds_reader.cpp: the --rounds table (gyro/rounds_reader.h), split by the
// project's CSV field splitter (csv_table_reader.h).
#include "gyro/rounds_reader.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>
#include <string_view>
#include <system_error>

#include "csv_table_reader.h"
#include "gyro/text_escape.h"
#include "gyro/text_lines.h"

namespace gyro {

namespace {

constexpr std::array<std::string_view, 5> kColumns = {"samples", "round", "intercept_deg", "slope_deg_per_s",
                                                      "r2"};

// The whole field as a T (a leading '+' allowed, as people write it).
template <typename T>
bool parse_whole(std::string_view s, T& out) {
  const char* first = s.data();
  const char* last = s.data() + s.size();
  if (first != last && *first == '+') ++first;  // from_chars does not take a leading '+'
  const auto [ptr, ec] = std::from_chars(first, last, out);
  return ec == std::errc() && ptr == last && first != last;
}

}  // namespace

Result<std::vector<RunFit>> read_rounds(std::istream& in, const std::string& name) {
  std::string line;
  std::size_t line_no = 0;
  LineReader lines(in, name);
  // The next line into `line` (false at the end), or the reader's error.
  std::optional<Error> read_error;
  auto next = [&] {
    auto more = lines.next(line);
    if (!more) {
      read_error = more.error();
      return false;
    }
    line_no = lines.line_no();
    return *more;
  };
  std::vector<std::string_view> fields;
  // The header row: names copied, since `line` is reused.
  std::vector<std::string> header;
  while (next()) {
    if (line.empty() || line.front() == '#') continue;
    detail::split_csv_fields(line, ',', /*trim=*/true, fields);
    header.assign(fields.begin(), fields.end());
    break;
  }
  if (read_error) return *read_error;
  if (header.empty()) {
    return make_error(
        Errc::parse_error,
        fmt::format("{}:{}: expected a header row (samples,round,intercept_deg,slope_deg_per_s,r2), "
                    "got the end of the file",
                    name, line_no + 1));
  }
  std::array<std::size_t, 5> col{};
  for (std::size_t k = 0; k < kColumns.size(); ++k) {
    const auto it = std::find(header.begin(), header.end(), kColumns[k]);
    if (it == header.end()) {
      return make_error(
          Errc::missing_metadata,
          fmt::format("{}:{}: header row has no column '{}' (needs samples, round, intercept_deg, "
                      "slope_deg_per_s, r2)",
                      name, line_no, kColumns[k]));
    }
    col[k] = static_cast<std::size_t>(it - header.begin());
  }
  std::vector<RunFit> runs;
  while (next()) {
    if (line.empty() || line.front() == '#') continue;
    detail::split_csv_fields(line, ',', /*trim=*/true, fields);
    if (fields.size() != header.size()) {
      return make_error(Errc::parse_error, fmt::format("{}:{}: expected {} fields, got {}: {}", name, line_no,
                                                       header.size(), fields.size(), quoted_excerpt(line)));
    }
    RunFit r;
    r.source = fmt::format("{}:{}", name, line_no);
    const std::array<int*, 2> ints = {&r.samples, &r.round};
    for (std::size_t k = 0; k < 2; ++k) {
      if (!parse_whole(fields[col[k]], *ints[k]) || *ints[k] < 1) {
        return make_error(Errc::parse_error,
                          fmt::format("{}:{}: column {}: expected an integer >= 1, got {}", name, line_no,
                                      kColumns[k], quoted_excerpt(fields[col[k]])));
      }
    }
    const std::array<double*, 3> reals = {&r.intercept_deg, &r.slope_dps, &r.r2};
    for (std::size_t k = 2; k < 5; ++k) {
      if (!parse_whole(fields[col[k]], *reals[k - 2]) || !std::isfinite(*reals[k - 2])) {
        return make_error(Errc::parse_error,
                          fmt::format("{}:{}: column {}: expected a number, got {}", name, line_no,
                                      kColumns[k], quoted_excerpt(fields[col[k]])));
      }
    }
    runs.push_back(std::move(r));
  }
  if (read_error) return *read_error;
  if (in.bad()) return make_error(Errc::io_error, fmt::format("{}: read failed", name));
  if (runs.empty())
    return make_error(Errc::too_few_points, fmt::format("{}: no rounds after the header row", name));
  return runs;
}

Result<std::vector<RunFit>> read_rounds(const std::filesystem::path& path) {
  const std::string name = path.generic_string();
  std::ifstream in(path, std::ios::binary);
  if (!in) return make_error(Errc::io_error, fmt::format("{}: cannot open", name));
  return read_rounds(in, name);
}

}  // namespace gyro
