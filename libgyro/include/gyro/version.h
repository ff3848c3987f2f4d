// gyro/version.h: the version of libgyro, at compile time and at run time.
#pragma once

#include <string_view>

namespace gyro {

/// The library's version as "MAJOR.MINOR.PATCH" (the build's, not the
/// headers': the two differ only when a program links another libgyro).
std::string_view version() noexcept;

}  // namespace gyro
