// Uses libgyro through its installed headers and library only.
#include <cstdio>
#include <cstring>

#include "gyro/version.h"
#include "gyro/wire.h"

int main(int argc, char** argv) {
  // A paper frame encoded and decoded with the installed wire header.
  gyro::wire::PaperFrame sent{gyro::wire::binary16_from_float(1.5f)};
  uint8_t bytes[gyro::wire::kPaperFrameSize];
  gyro::wire::encode(sent, bytes);
  gyro::wire::PaperFrame got{};
  if (!gyro::wire::decode(bytes, got) || gyro::wire::float_from_binary16(got.yaw_binary16) != 1.5f) {
    std::puts("wire round trip failed");
    return 1;
  }
  // The library itself must link and report the version the test expects.
  const auto v = gyro::version();
  std::printf("libgyro %.*s\n", static_cast<int>(v.size()), v.data());
  if (argc > 1 && std::strncmp(argv[1], v.data(), v.size()) != 0) return 1;
  return 0;
}
