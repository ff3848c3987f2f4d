// stream_live.h: `gyro-capture stream`, the raw rate stream on a port (the
// StreamSession of stream_session.h driven by Asio: the port, one timer, a
// progress timer, SIGINT/SIGTERM). The samples go to FILE.partial through
// gyro::RateLogWriter, flushed every second, renamed to FILE when the
// recording is complete; a recording cut short (signal, fault, the port
// gone) keeps its .partial with every sample received. An existing FILE is
// never overwritten.
//
// Exit codes as the campaign's (gyro_apps/exit_code.h): ok complete, failed,
// usage, stopped by a signal.
#pragma once

#include "gyro_apps/subcommand.h"

namespace gyro::capture {

/// Adds `stream` to `parent` as a subcommand with its options and --help;
/// once `parent` has parsed a command line that chose it, run() checks its
/// options (exit_code::usage) and records.
apps::Subcommand add_stream_command(CLI::App& parent);

}  // namespace gyro::capture
