// attach.h: `gyro-capture attach SOCKET` -- the terminal UI of a running
// daemon. It connects to the daemon's --socket, reads its JSON lines (one
// UiSnapshot each) and draws them; `q` leaves without disturbing the
// daemon (which only notices a client gone). Without a terminal it prints
// one plain line per second instead. Exit 0 when the user leaves or the
// daemon ends, 1 when the socket cannot be reached or speaks something else.
#pragma once

namespace gyro::capture {

/// Runs the attach client on `socket_path`; returns the exit code.
int run_attach(const char* socket_path);

}  // namespace gyro::capture
