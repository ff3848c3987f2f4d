// gyro/create_mode.h: how a log writer (gyro::LogWriter, gyro::RateLogWriter)
// creates its file.
//
// A program that must never destroy data (gyro-capture) creates with
// `exclusive`: the call fails when anything is at the path already,
// including a symlink someone planted there, so nothing is ever truncated or
// written through a link:
//
//   auto w = gyro::LogWriter::create("runs/n10_r1.csv.partial", 10, 1, {}, {},
//                                    gyro::CreateMode::exclusive);
#pragma once

namespace gyro {

enum class CreateMode {
  truncate,   ///< create, or truncate what is there (a symlink is followed)
  exclusive,  ///< O_CREAT | O_EXCL | O_NOFOLLOW: io_error when the path exists (a symlink included)
};

}  // namespace gyro
