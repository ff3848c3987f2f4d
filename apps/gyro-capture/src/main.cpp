// gyro-capture: runs the paper's campaign against a device (or a recorded
// byte stream) and writes one run log per (N, round). See docs/capture.md.
//
// Exit codes: gyro_apps/exit_code.h (ok: every run of the campaign complete;
// stopped: the logs written so far are valid and the run cut short keeps its
// .partial).
#include <fmt/format.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <optional>
#include <string>
#include <vector>

#include "attach.h"
#include "capture_host.h"
#include "dir_lock.h"
#include "gyro_apps/command_line.h"
#include "gyro_apps/exit_code.h"
#include "live.h"
#include "options.h"
#include "replay.h"
#include "run_files.h"
#include "session.h"
#include "stderr_line.h"
#include "stream_live.h"

namespace {

using namespace gyro::capture;

int campaign_exit_code(const Session& s) {
  switch (s.outcome()) {
    case Outcome::completed:
      return gyro::exit_code::ok;
    case Outcome::stopped:
      return gyro::exit_code::stopped;
    default:
      return gyro::exit_code::failed;
  }
}

void print_summary(const Session& s) {
  const SessionStats st = s.stats();
  std::fprintf(
      stderr,
      "gyro-capture: %d/%d runs complete, %llu readings, %llu requests, %llu timeouts, %llu stale replies, "
      "%llu resyncs, %llu CRC failures, %llu invalid replies, %llu stale bytes, %llu calibrations rejected\n",
      st.runs_done, st.runs_total, static_cast<unsigned long long>(st.readings),
      static_cast<unsigned long long>(st.requests), static_cast<unsigned long long>(st.timeouts),
      static_cast<unsigned long long>(st.stale_replies), static_cast<unsigned long long>(st.decoder.resyncs),
      static_cast<unsigned long long>(st.decoder.crc_failures),
      static_cast<unsigned long long>(st.invalid_replies), static_cast<unsigned long long>(st.stale_bytes),
      static_cast<unsigned long long>(st.calibrations_rejected));
  if (!s.message().empty()) stderr_line(s.message());
}

int run_replay_main(const CaptureOptions& opt, SessionConfig config) {
  std::ifstream in(opt.replay, std::ios::binary);
  if (!in) {
    stderr_line(fmt::format("{}: cannot open the replay file", opt.replay));
    return gyro::exit_code::failed;
  }
  const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) {
    stderr_line(fmt::format("{}: read error", opt.replay));
    return gyro::exit_code::failed;
  }
  // One campaign per output directory, held until the end (dir_lock.h).
  if (auto ok = prepare_out_dir(opt.out); !ok) {
    stderr_line(ok.error().message);
    return gyro::exit_code::failed;
  }
  auto out_lock = DirLock::acquire(opt.out, "gyro-capture");
  if (!out_lock) {
    stderr_line(out_lock.error().message);
    return gyro::exit_code::failed;
  }
  if (!out_lock->taken_over().empty()) {
    stderr_line(fmt::format("{}: took over a stale lock (\"{}\": that process is gone)",
                            out_lock->path().string(), out_lock->taken_over()));
  }
  auto planned = plan_runs(opt.out, campaign_runs(config), opt.resume);
  if (!planned) {
    stderr_line(planned.error().message);
    return gyro::exit_code::failed;
  }
  if (planned->empty()) {
    stderr_line(fmt::format("every run of the campaign is in {} already", opt.out));
    return gyro::exit_code::ok;
  }
  config.runs = *planned;
  config.flush_before_request = false;

  RunFiles files(opt.out, {{"port", fmt::format("replay:{}", opt.replay)},
                           {"baud", fmt::format("{}", opt.baud)}});
  CaptureHost host(files);
  host.on_note = [](std::string_view text) { stderr_line(text); };
  host.on_prompt = [](std::string_view text) {
    stderr_line(fmt::format("{} -- replay: taken as confirmed", text));
  };
  RawRecorder raw;
  if (!opt.raw_out.empty()) {
    auto ok = raw.open(opt.raw_out, opt.resume);
    if (!ok) {
      stderr_line(ok.error().message);
      return gyro::exit_code::failed;
    }
    if (*ok != opt.raw_out)
      stderr_line(fmt::format("--resume: {} is kept; recording into {}", opt.raw_out, *ok));
  }
  Session session(config, host);
  std::optional<gyro::Error> raw_error;
  run_replay(session, bytes, [&](std::span<const std::uint8_t> b) {
    if (raw_error) return;
    if (auto ok = raw.append(b); !ok) {
      raw_error = ok.error();
      session.stop(ok.error().message);
    }
  });
  if (auto ok = raw.close(); !ok && !raw_error) raw_error = ok.error();
  print_summary(session);
  if (auto hint = replay_hint(bytes, config, session.stats())) stderr_line(*hint);
  if (raw_error) {
    stderr_line(raw_error->message);
    return gyro::exit_code::failed;
  }
  return campaign_exit_code(session);
}

}  // namespace

int main(int argc, char** argv) {
  CaptureOptions opt;
  CLI::App app{"gyro-capture: runs the gyro-drift campaign and writes one log per run"};
  add_options(app, opt);
  std::string socket_path;
  CLI::App* attach = app.add_subcommand(
      "attach", "gyro-capture attach SOCKET: the terminal UI of a running daemon (--daemon --socket SOCKET)");
  attach->add_option("SOCKET", socket_path, "the daemon's --socket")->required();
  const gyro::apps::Subcommand stream = add_stream_command(app);
  // A subcommand needs none of the campaign's options (--port or --replay).
  for (CLI::App* sub : {attach, stream.command}) CLI::TriggerOff(sub, app.get_option_group("source"));
  app.require_subcommand(0, 1);
  if (const int rc = gyro::apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
  const gyro::apps::Subcommand attach_ui{attach, [&socket_path] { return run_attach(socket_path.c_str()); }};
  if (auto rc = gyro::apps::run_chosen(app, {stream, attach_ui}, "gyro-capture")) return *rc;

  auto config = make_config(opt);
  if (!config) {
    // The message may quote an option's value.
    stderr_line(config.error().message);
    return gyro::exit_code::usage;
  }
  if (!opt.replay.empty()) return run_replay_main(opt, std::move(*config));
  const char* term = std::getenv("TERM");  // initscr() exits the process on an unknown terminal
  const bool usable_term = term && *term && std::string_view(term) != "dumb";
  opt.tui = !opt.daemon && !opt.no_tui && usable_term && ::isatty(STDIN_FILENO) && ::isatty(STDOUT_FILENO);
  return run_live(opt, std::move(*config));
}
