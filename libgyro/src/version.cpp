#include "gyro/version.h"

namespace gyro {

std::string_view version() noexcept { return GYRO_VERSION_STRING; }

}  // namespace gyro
