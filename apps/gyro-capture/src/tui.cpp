#include "tui.h"

#include <curses.h>
#include <fmt/format.h>

#include <algorithm>
#include <clocale>
#include <cmath>
#include <string>
#include <vector>

namespace gyro::capture {
namespace {

std::string bar(double fraction, int width) {
  fraction = std::clamp(fraction, 0.0, 1.0);
  const int full = static_cast<int>(std::lround(fraction * width));
  return "[" + std::string(static_cast<std::size_t>(full), '#') +
         std::string(static_cast<std::size_t>(width - full), '-') + "]";
}

std::string duration_text(double s) {
  if (!(s >= 0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  if (t >= 3600) return fmt::format("{}h{:02}m", t / 3600, (t / 60) % 60);
  if (t >= 60) return fmt::format("{}m{:02}s", t / 60, t % 60);
  return fmt::format("{}s", t);
}

void put(int y, int x, const std::string& text) {
  const int w = COLS - x;
  if (y < 0 || y >= LINES || w <= 0) return;
  mvaddnstr(y, x, text.c_str(), w);
}

}  // namespace

Tui::Tui() {
  std::setlocale(LC_ALL, "");
  initscr();
  cbreak();
  noecho();
  nodelay(stdscr, TRUE);
  keypad(stdscr, TRUE);
  curs_set(0);
}

Tui::~Tui() { endwin(); }

UiKey Tui::poll_key() {
  for (;;) {
    const int c = getch();
    if (c == ERR) return UiKey::none;
    if (c == 'q' || c == 'Q') return UiKey::quit;
    if (c == 'p' || c == 'P') return UiKey::pause;
    if (c == '\n' || c == '\r' || c == KEY_ENTER) return UiKey::confirm;
  }
}

void Tui::draw(const UiSnapshot& st) {
  erase();
  int y = 0;
  attron(A_BOLD);
  put(y, 0, fmt::format("gyro-capture  {}  [{}]{}", st.title, st.phase, st.paused ? "  PAUSED" : ""));
  attroff(A_BOLD);
  y += 2;
  const double run_fraction =
      st.readings > 0 ? static_cast<double>(st.run_readings) / static_cast<double>(st.readings) : 0.0;
  put(y++, 0, fmt::format("run {}/{}  N={}  round {}   readings {}/{} {} {:3.0f}%  left {}", st.run_index + 1,
                          st.runs_total, st.samples, st.round, st.run_readings, st.readings, bar(run_fraction, 20),
                          run_fraction * 100, duration_text(st.run_left_s)));
  put(y++, 0, fmt::format("campaign {}/{} runs done {} {:3.0f}%  left {}", st.runs_done, st.runs_total,
                          bar(st.campaign_fraction, 20), st.campaign_fraction * 100, duration_text(st.campaign_left_s)));
  put(y++, 0, fmt::format("yaw {:+.4f} deg at {:.2f} s   slope {} deg/s   replies/s {}", st.last_yaw_deg, st.last_t_s,
                          st.slope_dps ? fmt::format("{:.5f}", *st.slope_dps) : std::string("-"), st.replies_per_s));
  put(y++, 0,
      fmt::format("timeouts {}  stale replies {}  resyncs {}  CRC failures {}  invalid {}  stale bytes {}  "
                  "disconnects {}",
                  st.timeouts, st.stale_replies, st.resyncs, st.crc_failures, st.invalid, st.stale_bytes,
                  st.disconnects));
  ++y;

  // The live yaw against time.
  const int plot_h = std::max(4, std::min(12, LINES - y - 12));
  const int label_w = 11;
  const int plot_w = std::max(10, COLS - label_w - 1);
  const auto& pts = st.points;
  if (!pts.empty()) {
    double lo = pts.front().second, hi = lo;
    for (const auto& p : pts) {
      lo = std::min(lo, p.second);
      hi = std::max(hi, p.second);
    }
    if (hi - lo < 1e-6) {
      hi += 5e-7;
      lo -= 5e-7;
    }
    const double t0 = pts.front().first;
    const double t1 = std::max(pts.back().first, t0 + 1e-9);
    std::vector<std::string> grid(static_cast<std::size_t>(plot_h), std::string(static_cast<std::size_t>(plot_w), ' '));
    for (const auto& [t, yaw] : pts) {
      const auto col = static_cast<std::size_t>(std::clamp(
          static_cast<int>((t - t0) / (t1 - t0) * (plot_w - 1)), 0, plot_w - 1));
      const auto row = static_cast<std::size_t>(std::clamp(
          static_cast<int>(std::lround((hi - yaw) / (hi - lo) * (plot_h - 1))), 0, plot_h - 1));
      grid[row][col] = '*';
    }
    for (int r = 0; r < plot_h; ++r) {
      std::string label = r == 0 ? fmt::format("{:+9.4f} ", hi)
                          : r == plot_h - 1 ? fmt::format("{:+9.4f} ", lo)
                                            : std::string(10, ' ');
      put(y + r, 0, label + "|" + grid[static_cast<std::size_t>(r)]);
    }
    put(y + plot_h, 0, fmt::format("{:>10} +{} t {:.1f}..{:.1f} s (yaw, deg)", "", std::string(8, '-'), t0, t1));
  } else {
    put(y, 0, "(no readings yet in this run)");
  }
  y += plot_h + 2;

  // Finished runs.
  put(y++, 0, "   N  round  readings  slope deg/s      R^2");
  const auto& fin = st.finished;
  const int rows = std::max(0, std::min(static_cast<int>(fin.size()), LINES - y - 3 - 2));
  for (int i = static_cast<int>(fin.size()) - rows; i < static_cast<int>(fin.size()); ++i) {
    const auto& r = fin[static_cast<std::size_t>(i)];
    put(y++, 0, fmt::format("{:>4}  {:>5}  {:>8}  {:>11}  {:>7}{}", r.samples, r.round, r.readings,
                            r.slope_dps ? fmt::format("{:.5f}", *r.slope_dps) : "-",
                            r.r2 ? fmt::format("{:.4f}", *r.r2) : "-", r.completed ? "" : "  (cut short)"));
  }
  ++y;
  for (const auto& n : st.notes) {
    if (y >= LINES - 1) break;
    put(y++, 0, n);
  }
  put(LINES - 1, 0,
      st.prompting ? "Enter: confirm   q: quit" : "q: quit (the current run stays .partial)   p: pause");
  refresh();
}

}  // namespace gyro::capture
