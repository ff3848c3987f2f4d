// Uses libgyro through its installed headers and library only: a wire frame,
// a run log read (fmt inside), a line fit, and a noise-term fit (Eigen
// inside), so that every dependency the package declares is exercised.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "gyro/fit.h"
#include "gyro/log.h"
#include "gyro/noise_terms.h"
#include "gyro/version.h"
#include "gyro/wire.h"

namespace {

int fail(const char* what) {
  std::printf("%s\n", what);
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  // A paper frame encoded and decoded with the installed wire header.
  gyro::wire::PaperFrame sent{gyro::wire::binary16_from_float(1.5f)};
  uint8_t bytes[gyro::wire::kPaperFrameSize];
  gyro::wire::encode(sent, bytes);
  gyro::wire::PaperFrame got{};
  if (!gyro::wire::decode(bytes, got) || gyro::wire::float_from_binary16(got.yaw_binary16) != 1.5f) {
    return fail("wire round trip failed");
  }

  // A run log read, its rows fitted: yaw = 0.5 + 0.25 t exactly.
  const std::string text =
      "# gyro-drift log v1\n# samples: 10\n# round: 1\nseq,t_s,yaw_deg\n0,0,0.5\n1,1,0.75\n2,2,1\n3,3,1.25\n";
  auto reader = gyro::LogReader::from_text("consumer.csv", text);
  if (!reader) return fail("log reader refused a valid log");
  std::vector<double> t, y;
  for (;;) {
    auto batch = reader->next_batch();
    if (!batch) return fail("log read failed");
    if (batch->empty()) break;
    for (const auto& row : *batch) {
      t.push_back(row.t_s);
      y.push_back(row.yaw_deg);
    }
  }
  auto line = gyro::fit_line(t, y);
  if (!line || std::fabs(line->slope - 0.25) > 1e-12 || std::fabs(line->intercept - 0.5) > 1e-12) {
    return fail("line fit wrong");
  }

  // An Allan curve of white rate noise alone: the angle random walk comes back.
  std::vector<double> tau, adev;
  for (double s = 0.01; s < 100.0; s *= 2.0) {
    tau.push_back(s);
    adev.push_back(0.005 / std::sqrt(s));
  }
  auto noise = gyro::fit_noise_terms(tau, adev, {});
  if (!noise || std::fabs(noise->terms.angle_random_walk_dps_rthz - 0.005) > 5e-5) {
    return fail("noise-term fit wrong");
  }

  // The library reports the version the test expects.
  const auto v = gyro::version();
  std::printf("libgyro %.*s\n", static_cast<int>(v.size()), v.data());
  if (argc > 1 && std::strncmp(argv[1], v.data(), v.size()) != 0) return 1;
  return 0;
}
