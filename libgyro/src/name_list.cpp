// The lists of names in messages (gyro/name_list.h).
#include "gyro/name_list.h"

namespace gyro {

std::string name_list(std::span<const std::string> names) {
  std::string out;
  for (const std::string& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

}  // namespace gyro
