// gyro_apps/comma_list.h: the one splitter of the apps' comma-separated
// option values (allan --rate-column gx,gy,gz and --fit arw,bi, recommend's
// number lists, --plot-format png,svg). It only splits: what an item may be
// (trimmed, lowercased, a number, not repeated) is each option's own check,
// so that its message can name the option and the item.
//
//   for (std::string_view item : gyro::apps::split_comma_list(value))
//     if (!known(item)) return usage(fmt::format("--fit: '{}' is not ...", item));
#pragma once

#include <string_view>
#include <vector>

namespace gyro::apps {

/// The items of `list` between commas, in order, as views into `list` (which
/// must outlive them). Nothing is trimmed and empty items are kept, so the
/// caller can refuse them: "a,,b" gives {"a", "", "b"}, "" gives {""}, "a,"
/// gives {"a", ""}. Never empty.
inline std::vector<std::string_view> split_comma_list(std::string_view list) {
  std::vector<std::string_view> items;
  for (;;) {
    const std::size_t comma = list.find(',');
    items.push_back(list.substr(0, comma));
    if (comma == std::string_view::npos) return items;
    list.remove_prefix(comma + 1);
  }
}

}  // namespace gyro::apps
