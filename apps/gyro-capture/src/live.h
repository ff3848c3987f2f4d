// live.h: the Asio edge. One io_context runs the whole capture: the serial
// port (async reads feed Session::on_bytes), one steady_timer armed at
// Session::next_deadline() (the poll schedule, reply windows, command
// timeouts), a signal_set (SIGINT, SIGTERM: the campaign stops cleanly, the
// current run keeps its .partial, files are flushed and closed), stdin for
// the operator's confirmations (--paper-firmware), and a progress timer
// that prints a plain line every --progress-s seconds (no terminal needed:
// CI, pipes, journald).
#pragma once

#include <string>

#include "options.h"
#include "session.h"

namespace gyro::capture {

/// Runs the campaign on the port named by `opt` and returns the program's
/// exit code (0 complete, 1 error, 3 stopped before the end).
int run_live(const CaptureOptions& opt, SessionConfig config);

}  // namespace gyro::capture
