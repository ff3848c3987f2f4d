// make_stream: writes a device byte stream for gyro-capture's replay tests
// (and its truth: every reading sent intact, as CSV). The committed fixtures
// in tests/capture/fixtures/ were made with it (see tests/capture/README.md):
//   make_stream --out F.bin --truth F.truth.csv [--paper-firmware] [--extended]
//               [--samples 10,100] [--rounds 1] [--readings 100]
//               [--garbage-every K] [--drop-every K] [--nan-replies K] [--seed S]
//               [--header-byte DECIMAL]
#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

#include "stream_gen.h"

namespace {
int wire_header_default() { return gyro::wire::kHeaderPaper; }
}  // namespace

int main(int argc, char** argv) {
  gyro::testgen::StreamSpec spec;
  std::string out, truth;
  std::vector<int> samples{10};
  int rounds = 1;
  bool paper = false;
  CLI::App app{"make_stream: a device byte stream for gyro-capture --replay"};
  app.add_option("--out", out)->required();
  app.add_option("--truth", truth);
  app.add_flag("--paper-firmware", paper);
  app.add_flag("--extended", spec.extended);
  app.add_option("--samples", samples)->delimiter(',');
  app.add_option("--rounds", rounds);
  app.add_option("--readings", spec.readings);
  app.add_option("--garbage-every", spec.garbage_every);
  app.add_option("--drop-every", spec.drop_every);
  app.add_option("--nan-replies", spec.nan_replies);
  app.add_option("--seed", spec.seed);
  int header = wire_header_default();
  app.add_option("--header-byte", header, "paper reply header (decimal)");
  CLI11_PARSE(app, argc, argv);
  spec.our_firmware = !paper;
  spec.header = static_cast<std::uint8_t>(header);
  spec.runs.clear();
  for (int n : samples)
    for (int r = 1; r <= rounds; ++r) spec.runs.emplace_back(n, r);
  const auto s = gyro::testgen::make_stream(spec);
  std::FILE* f = std::fopen(out.c_str(), "wb");
  if (!f || std::fwrite(s.bytes.data(), 1, s.bytes.size(), f) != s.bytes.size() || std::fclose(f) != 0) {
    std::fprintf(stderr, "make_stream: cannot write %s\n", out.c_str());
    return 1;
  }
  if (!truth.empty()) {
    std::FILE* t = std::fopen(truth.c_str(), "w");
    if (!t) return 1;
    std::fprintf(t, "samples,round,yaw_deg,t_dev_s\n");
    for (const auto& v : s.truth) std::fprintf(t, "%d,%d,%.9f,%.6f\n", v.samples, v.round, v.yaw_deg, v.t_dev_s);
    if (std::fclose(t) != 0) return 1;
  }
  std::printf("make_stream: %zu bytes, %zu intact readings, %d dropped, %d garbage bytes\n", s.bytes.size(),
              s.truth.size(), s.dropped, s.garbage_bytes);
  return 0;
}
