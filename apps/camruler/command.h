// Subcommand registry of the camruler program. Each cmd_*.cpp file registers one subcommand at
// static-initialisation time, so main.cpp never changes when a subcommand is added:
//
//   static const bool registered = camruler::app::register_command(
//       {"measure", "Measure objects in photos with a reference sheet", &setup_measure});
//
// `setup` adds the subcommand's options to the CLI11 sub-app it is given and returns the function
// that runs it after parsing; that function returns the process exit code (see exit_codes.h).
#pragma once

#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace camruler::app {

using RunFn = std::function<int()>;

struct Command {
  std::string name;
  std::string description;
  std::function<RunFn(CLI::App& sub)> setup;
};

bool register_command(Command command);
const std::vector<Command>& registered_commands();

}  // namespace camruler::app
