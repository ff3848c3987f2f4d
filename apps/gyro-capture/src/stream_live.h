// stream_live.h: `gyro-capture stream`, the raw rate stream on a port (the
// StreamSession of stream_session.h driven by Asio: the port, one timer, a
// progress timer, SIGINT/SIGTERM). The samples go to FILE.partial through
// gyro::RateLogWriter, flushed every second, renamed to FILE when the
// recording is complete; a recording cut short (signal, fault, the port
// gone) keeps its .partial with every sample received. An existing FILE is
// never overwritten.
//
// Exit codes as the campaign's: 0 complete, 1 error, 2 bad command line, 3
// stopped by a signal.
#pragma once

namespace gyro::capture {

/// Parses the subcommand's options (argv[0] is "stream") and runs it.
int stream_main(int argc, char** argv);

}  // namespace gyro::capture
