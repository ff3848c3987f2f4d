// fw_version.h: the firmware's version, sent in the IdentityFrame
// (gyro/wire.h). Kept equal to the CMake project version; a host test
// (tests/firmware) fails when the two differ.
#ifndef GYRO_FW_VERSION_H
#define GYRO_FW_VERSION_H

#include <stdint.h>

namespace gyro {
namespace fw {

/// Firmware version major.minor.patch (the project's version).
const uint8_t kVersionMajor = 0;
const uint8_t kVersionMinor = 1;
const uint8_t kVersionPatch = 0;

}  // namespace fw
}  // namespace gyro

#endif  // GYRO_FW_VERSION_H
