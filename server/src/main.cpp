// tauex: minimum-energy exploration for articulated robots. Entry point of the command line.

#include <exception>
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.hpp"

#include "tauex/core/error.hpp"
#include "tauex/core/version.hpp"

namespace {

/// All subcommands, in the order `tauex --help` lists them.
const std::vector<tauex::cli::Command>& commands() {
  namespace cli = tauex::cli;
  static const std::vector<cli::Command> all = {
      cli::robotsCommand(), cli::scenesCommand(), cli::energyCommand(),    cli::runCommand(),
      cli::serveCommand(),  cli::planCommand(),   cli::experimentCommand()};
  return all;
}

void printHelp() {
  std::cout
      << "usage: tauex [--version] [--help] COMMAND [ARGS]\n\n"
         "Minimum-energy motion planning, coverage and exploration for articulated robots.\n\n"
         "commands:\n";
  for (const auto& c : commands()) {
    std::cout << "  " << c.name << std::string(12 - std::min<std::size_t>(11, c.name.size()), ' ')
              << c.summary << "\n";
  }
  std::cout << "\nRun 'tauex COMMAND --help' for the options of a command.\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    printHelp();
    return args.empty() ? 2 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "tauex " << tauex::kVersion << " (" << tauex::kGitRevision << ")\n";
    return 0;
  }
  for (const auto& c : commands()) {
    if (c.name != args[0]) continue;
    try {
      return c.run(std::vector<std::string>(args.begin() + 1, args.end()));
    } catch (const tauex::Error& e) {
      std::cerr << "tauex " << c.name << ": error: " << e.what() << " [" << e.codeName() << "]\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "tauex " << c.name << ": internal error: " << e.what() << "\n";
      return 1;
    }
  }
  std::cerr << "tauex: unknown command '" << args[0] << "' (see tauex --help)\n";
  return 2;
}
