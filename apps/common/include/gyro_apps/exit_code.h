// The exit codes of the gyro-drift programs, in one place, so that a script
// (or systemd's SuccessExitStatus) can tell a usage error from bad input
// and a campaign stopped early from one that failed. docs/capture.md ("Exit
// codes") documents them for users.
//
//   int main(int argc, char** argv) {
//     if (!parse(argc, argv)) return gyro::exit_code::usage;
//     return run() ? gyro::exit_code::ok : gyro::exit_code::failed;
//   }
//
// gyro-report and gyro-capture share the first set; gyro-rig predates it and
// keeps its own documented values (gyro::exit_code::rig).
#pragma once

namespace gyro::exit_code {

/// Success: gyro-report wrote every output; gyro-capture completed every run
/// of the campaign (or found them all done already).
inline constexpr int ok = 0;
/// Failed: bad input, an output that cannot be written, a port or device
/// error. The message on stderr says which (and names the file).
inline constexpr int failed = 1;
/// A bad command line (unknown option, bad value, missing argument): nothing
/// was read or written.
inline constexpr int usage = 2;
/// gyro-capture only: stopped before the end (SIGINT, SIGTERM, `q`, the end of
/// a replayed stream); every file written is valid, the run cut short keeps
/// its .partial.
inline constexpr int stopped = 3;

/// gyro-rig's exit codes (docs/rig.md).
namespace rig {
inline constexpr int ok = 0;                ///< after --duration or a signal
inline constexpr int usage = 1;             ///< bad usage or setup (an option value, the fault schedule)
inline constexpr int firmware_missing = 2;  ///< firmware missing or unreadable, or the pty/link not made
inline constexpr int firmware_stopped = 3;  ///< the firmware stopped or crashed
inline constexpr int io_failure = 4;        ///< an I/O failure while running
}  // namespace rig

}  // namespace gyro::exit_code
