// gyro-report's subcommands on CLI11: each one added with its own help
// formatter, and the main command's --help listing them by the first line
// of their help.
//
//   CLI::App& app = subcommand(parent, "allan", kAllanHelp, 30);
//   parent.formatter(std::make_shared<SubcommandListing>());
#pragma once

#include <CLI/CLI.hpp>
#include <cstddef>
#include <string>

namespace gyro::report {

/// Adds subcommand `name` to `parent` with `help` as the text atop its
/// --help (its first line also lists it in the parent's --help, see
/// SubcommandListing) and a formatter of its own, options `column_width`
/// wide. The subcommand is owned by `parent`.
CLI::App& subcommand(CLI::App& parent, const std::string& name, const std::string& help,
                     std::size_t column_width);

/// The main command's help formatter: lists each subcommand by the first
/// line of its help ("gyro-report allan: overlapping Allan deviation ..."),
/// not the whole text its own --help shows.
class SubcommandListing : public CLI::Formatter {
 public:
  std::string make_subcommand(const CLI::App* sub) const override;
};

}  // namespace gyro::report
