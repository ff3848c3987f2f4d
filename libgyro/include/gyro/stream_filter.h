// gyro/stream_filter.h: the low-pass filter a stream file says its sensor
// had, read from the file's `# dlpf_cfg:` and `# dlpf_bandwidth_hz:` lines
// (docs/formats.md, "The rate stream"), so that a noise fit can take the
// shape that filter gives the Allan curve (gyro/filter_bend.h).
//
//   auto f = gyro::read_stream_filter("still.csv");
//   if (!f) return fail(f.error());
//   if (*f) use((*f)->bandwidth_hz);   // Hz, e.g. for gyro::filter_bend_tau_s()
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
/// skipped) for `dlpf_bandwidth_hz` and `dlpf_cfg`, from any file (another
/// logger can state its filter too). A file with only `dlpf_cfg` gets that
/// setting's bandwidth (gyro::dlpf_bandwidth_hz()). Returns nullopt when
/// neither is there. Fails with io_error (cannot open/read) or parse_error
/// (file:line: a bandwidth that is not a positive finite number, a dlpf_cfg
/// that is not an integer 0..7).
Result<std::optional<StreamFilter>> read_stream_filter(const std::filesystem::path& path);

}  // namespace gyro
