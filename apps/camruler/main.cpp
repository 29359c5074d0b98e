// camruler: entry point. Dispatches to the subcommands registered by the cmd_*.cpp files.
#include "command.h"
#include "exit_codes.h"

#include <algorithm>
#include <exception>
#include <iostream>
#include <map>

namespace camruler::app {

namespace {
std::vector<Command>& registry() {
  static std::vector<Command> commands;
  return commands;
}
}  // namespace

bool register_command(Command command) {
  registry().push_back(std::move(command));
  return true;
}

const std::vector<Command>& registered_commands() {
  return registry();
}

}  // namespace camruler::app

int main(int argc, char** argv) {
  using namespace camruler::app;
  CLI::App app{"camruler: turn an ordinary camera into a measuring instrument"};
  app.set_version_flag("--version", std::string("camruler ") + CAMRULER_VERSION);
  app.require_subcommand(1);
  std::vector<Command> commands = registered_commands();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  std::map<CLI::App*, RunFn> runners;
  // A name with a space ("stereo calibrate") is a subcommand of a group ("stereo").
  std::map<std::string, CLI::App*> groups;
  for (const Command& command : commands) {
    CLI::App* parent = &app;
    std::string leaf = command.name;
    if (auto space = command.name.find(' '); space != std::string::npos) {
      const std::string group = command.name.substr(0, space);
      leaf = command.name.substr(space + 1);
      if (!groups.count(group)) {
        groups[group] = app.add_subcommand(group, group + " commands (see --help)");
        groups[group]->require_subcommand(1);
      }
      parent = groups[group];
    }
    CLI::App* sub = parent->add_subcommand(leaf, command.description);
    runners[sub] = command.setup(*sub);
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "camruler: " << e.what() << " (see camruler --help)\n";
    return kExitUsage;
  }
  try {
    for (auto& [sub, run] : runners) {
      if (sub->parsed()) return run();
    }
  } catch (const std::exception& e) {
    std::cerr << "camruler: internal error: " << e.what() << "; please report it.\n";
    return kExitInternal;
  }
  return kExitUsage;
}
