// The command line of the gyro-drift programs: one parse for the main
// command and its CLI11 subcommands (`gyro-report allan`, `gyro-capture
// stream`), with the same exit codes and the same escaped error messages in
// every program.
//
//   CLI::App app{"gyro-report: ..."};
//   const gyro::apps::Subcommand allan = add_allan_command(app);
//   if (const int rc = gyro::apps::parse_command_line(app, argc, argv); rc >= 0) return rc;
//   if (auto rc = gyro::apps::run_chosen(app, {allan}, "gyro-report")) return *rc;
//   ... the main command
#pragma once

#include <CLI/CLI.hpp>
#include <cstdio>
#include <functional>
#include <initializer_list>
#include <optional>
#include <string>

#include "gyro/text_escape.h"
#include "gyro_apps/exit_code.h"
#include "gyro_apps/subcommand.h"

namespace gyro::apps {

/// Parses `argv` into `app` (and its subcommands). Returns -1 when the
/// command should run, else the exit code: exit_code::ok after --help or
/// --help-all (the help printed on stdout), exit_code::usage after a parse
/// error, printed on stderr with control characters escaped (the message
/// may quote an argument) and a pointer to --help.
inline int parse_command_line(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) {  // --help, --help-all
      app.exit(e);
      return exit_code::ok;
    }
    std::fprintf(stderr, "%s\nRun with --help for more information.\n", escape_control(e.what()).c_str());
    return exit_code::usage;
  }
  return -1;
}

/// A usage error found after parsing: "PROGRAM: MESSAGE" (escaped, as
/// parse_command_line() prints) and the pointer to --help; returns
/// exit_code::usage.
inline int usage_error(const std::string& program, const std::string& message) {
  std::fprintf(stderr, "%s: %s\nRun with --help for more information.\n", program.c_str(),
               escape_control(message).c_str());
  return exit_code::usage;
}

/// The first option or positional of `app` (or of its option groups) that
/// the command line gave, or nullptr.
inline const CLI::Option* first_given(const CLI::App& app) {
  for (const CLI::Option* opt : app.get_options()) {
    if (opt != app.get_help_ptr() && opt->count() > 0) return opt;
  }
  for (const CLI::App* group : app.get_subcommands([](const CLI::App* s) { return s->get_name().empty(); })) {
    if (const CLI::Option* opt = first_given(*group)) return opt;
  }
  return nullptr;
}

/// Runs the subcommand of `subcommands` that the parsed command line chose
/// and returns its exit code; nullopt when it chose none (the main command
/// runs). CLI11 takes a subcommand's name anywhere, so the main command's
/// own options or positionals before it would be dropped silently: that is
/// a usage error naming the subcommand.
inline std::optional<int> run_chosen(const CLI::App& app, std::initializer_list<Subcommand> subcommands,
                                     const std::string& program) {
  for (const Subcommand& sub : subcommands) {
    if (!sub.command->parsed()) continue;
    if (const CLI::Option* opt = first_given(app)) {
      const std::string& name = sub.command->get_name();
      const std::string file = opt->get_positional() ? "; a file of that name: ./" + name : std::string();
      return usage_error(program, "'" + name + "' is a subcommand: give it first and its options after it (" +
                                      opt->get_name() + " before it belongs to the main command" + file +
                                      ")");
    }
    return sub.run();
  }
  return std::nullopt;
}

}  // namespace gyro::apps
