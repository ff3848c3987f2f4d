// gyro-report's subcommands on CLI11 (see cli_subcommand.h).
#include "cli_subcommand.h"

#include <memory>
#include <sstream>
#include <string>

namespace gyro::report {

CLI::App& subcommand(CLI::App& parent, const std::string& name, const std::string& help,
                     std::size_t column_width) {
  CLI::App* app = parent.add_subcommand(name, help);
  // Its own formatter: the parent's (shared by default) lists subcommands by one line.
  auto formatter = std::make_shared<CLI::Formatter>();
  formatter->column_width(column_width);
  app->formatter(formatter);
  return *app;
}

std::string SubcommandListing::make_subcommand(const CLI::App* sub) const {
  const std::string& help = sub->get_description();
  std::stringstream out;
  CLI::detail::format_help(out, sub->get_name(), help.substr(0, help.find('\n')), get_column_width());
  return out.str();
}

}  // namespace gyro::report
