#pragma once

#include <string>
#include <vector>

namespace tauex::cli {

/// `tauex experiment exploration --out DIR [...]`: argv are the arguments after "experiment".
int runExplorationStudyCommand(const std::vector<std::string>& argv);

/// `tauex experiment merge OUT DIR...`: argv are the arguments after "experiment".
int runStudyMergeCommand(const std::vector<std::string>& argv);

/// `tauex experiment shards --shards N [...]`: argv are the arguments after "experiment".
int runStudyShardsCommand(const std::vector<std::string>& argv);

}  // namespace tauex::cli
