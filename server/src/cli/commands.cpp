#include "cli/args.hpp"

namespace tauex::cli {

const std::vector<Command>& commands() {
  static const std::vector<Command> all = {robotsCommand(), scenesCommand(), runCommand(), energyCommand(),
                                           planCommand(), serveCommand(), experimentCommand()};
  return all;
}

}  // namespace tauex::cli
