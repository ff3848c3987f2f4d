// tui.h: the terminal UI (ncursesw), shown when gyro-capture runs on a
// terminal (stdin and stdout are ttys; --no-tui turns it off): the current
// N and round, progress bars for the run and the campaign with the time
// left, the live yaw plotted against time, the running drift slope,
// replies per second, timeouts, resyncs, the table of finished runs with
// their slopes, and the last messages. Keys: q stops cleanly (the current
// run stays .partial), p pauses / resumes the polling, Enter confirms a
// prompt (--paper-firmware).
#pragma once

#include <string>

#include "live_view.h"
#include "session.h"

namespace gyro::capture {

/// What a key press asks for.
enum class UiKey { none, quit, pause, confirm };

/// The ncurses screen. One at a time; the destructor restores the terminal.
class Tui {
 public:
  /// Takes over the terminal (initscr).
  Tui();
  Tui(const Tui&) = delete;
  Tui& operator=(const Tui&) = delete;
  ~Tui();

  /// Redraws everything from a snapshot (make_snapshot(), or one received
  /// from a daemon by `gyro-capture attach`).
  void draw(const UiSnapshot& snapshot);
  /// The next key press, if any (never blocks).
  UiKey poll_key();
};

}  // namespace gyro::capture
