// gyro/name_list.h: a list of names (files, columns) as the messages write
// it, "a.csv, b.csv", so that every message lists them alike.
//
//   fmt::format("{}: not enough data", gyro::name_list(files));
#pragma once

#include <span>
#include <string>

namespace gyro {

/// `names` joined by ", ", as they are (escape them for a terminal where they
/// came from input: gyro/text_escape.h); empty for no names.
[[nodiscard]] std::string name_list(std::span<const std::string> names);

}  // namespace gyro
