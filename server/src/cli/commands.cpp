#include "cli/args.hpp"

namespace tauex::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {robotsCommand(), scenesCommand(), runCommand(), energyCommand(),
                                           planCommand(), serveCommand()};
  return all;
}

}  // namespace tauex::cli
