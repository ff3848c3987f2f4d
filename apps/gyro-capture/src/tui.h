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
  /// Takes over the terminal (initscr); `title` heads the screen.
  explicit Tui(std::string title);
  Tui(const Tui&) = delete;
  Tui& operator=(const Tui&) = delete;
  ~Tui();

  /// Redraws everything. `seconds_left` is the campaign's estimated
  /// remaining time.
  void draw(const Session& session, const SessionConfig& config, const LiveView& view, Time now,
            double run_seconds_left, double campaign_seconds_left, double campaign_fraction);
  /// The next key press, if any (never blocks).
  UiKey poll_key();

 private:
  std::string title_;
};

}  // namespace gyro::capture
