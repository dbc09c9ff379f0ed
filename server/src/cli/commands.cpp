#include "cli/args.hpp"

namespace tauex::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {robotsCommand(),    scenesCommand(), energyCommand(),
                                           runCommand(),       serveCommand(),  planCommand(),
                                           experimentCommand()};
  return all;
}

}  // namespace tauex::cli
