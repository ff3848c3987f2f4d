// gyro/stream_filter.h: the low-pass filter a stream file says its sensor
// had, read from the file's `# key: value` lines.
//
// gyro-capture stream writes, from the device's IdentityFrame, into the
// header of the rate stream and the IMU stream (docs/formats.md):
//
//   # dlpf_cfg: 2
//   # dlpf_bandwidth_hz: 98
//
// `dlpf_bandwidth_hz` is the filter's equivalent noise bandwidth (the
// MPU6050 DLPF's, gyro::dlpf_bandwidth_hz()); a file with only `dlpf_cfg`
// (written before the bandwidth line) gets the bandwidth from it. Any file
// with these lines among its leading `#` lines counts, so another logger can
// state its filter too. `gyro-report allan` fits only above the tau where
// that filter bends the curve (gyro/filter_bend.h).
//
//   auto f = gyro::read_stream_filter("still.csv");
//   if (!f) return fail(f.error());
//   if (*f) tau_min = gyro::filter_bend_tau_s((*f)->bandwidth_hz);
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>

#include "gyro/result.h"

namespace gyro {

/// The filter a file states.
struct StreamFilter {
  double bandwidth_hz = 0;          ///< equivalent noise bandwidth, Hz (> 0, finite)
  std::optional<int> dlpf_cfg;      ///< the MPU6050's DLPF_CFG (0..7), when given
  bool bandwidth_from_cfg = false;  ///< no dlpf_bandwidth_hz line: the bandwidth is dlpf_cfg's
};

/// Reads the `#` lines before the first other line of `path` (blank lines
/// skipped) for `dlpf_bandwidth_hz` and `dlpf_cfg`. Returns nullopt when
/// neither is there. Fails with io_error (cannot open/read) or parse_error
/// (file:line: a bandwidth that is not a positive finite number, a dlpf_cfg
/// that is not an integer 0..7).
Result<std::optional<StreamFilter>> read_stream_filter(const std::filesystem::path& path);

}  // namespace gyro
