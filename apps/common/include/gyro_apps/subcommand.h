// A subcommand of a gyro-drift program (`gyro-report allan`, `gyro-capture
// stream`) as its adder hands it to main: the CLI11 subcommand and what runs
// it. Only a forward declaration of CLI::App: the headers that declare an
// adder need not pull CLI11 into every file that includes them
// (gyro_apps/command_line.h parses and runs them).
//
//   gyro::apps::Subcommand add_allan_command(CLI::App& parent);
#pragma once

#include <functional>

namespace CLI {
class App;
}  // namespace CLI

namespace gyro::apps {

/// A subcommand added to an app: the CLI11 subcommand (its options bound to
/// state the adder keeps) and what runs it once the command line is parsed.
struct Subcommand {
  CLI::App* command = nullptr;  ///< owned by the parent app
  std::function<int()> run;     ///< runs the parsed subcommand; returns its exit code
};

}  // namespace gyro::apps
