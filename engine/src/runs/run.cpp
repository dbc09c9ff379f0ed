#include "tauex/runs/run.hpp"

#include <chrono>
#include <utility>

#include "tauex/coverage/algorithms.hpp"
#include "tauex/coverage/cov_explorer.hpp"
#include "tauex/exploration/algorithms.hpp"
#include "tauex/exploration/explorer.hpp"

namespace tauex::runs {
namespace {

// The registry of exploration runs: each entry makes its run.
struct ExplorationRunEntry {
  AlgorithmInfo info;
  std::unique_ptr<session::ExplorationRun> (*make)(session::RunSetup setup);
};

template <class Run>
std::unique_ptr<session::ExplorationRun> makeRun(session::RunSetup setup) {
  return std::make_unique<Run>(std::move(setup));
}

const std::vector<ExplorationRunEntry>& explorationRunEntries() {
  static const std::vector<ExplorationRunEntry> all = [] {
    std::vector<ExplorationRunEntry> entries;
    for (const auto& a : exploration::explorationAlgorithms()) {
      entries.push_back({a, &makeRun<exploration::Explorer>});
    }
    entries.push_back({coverage::covAlgorithm(), &makeRun<coverage::CovExplorer>});
    return entries;
  }();
  return all;
}

}  // namespace

const std::vector<AlgorithmInfo>& explorationRunAlgorithms() {
  static const std::vector<AlgorithmInfo> all = infosOf(explorationRunEntries());
  return all;
}

const std::vector<AlgorithmInfo>& runAlgorithms() {
  static const std::vector<AlgorithmInfo> all = [] {
    std::vector<AlgorithmInfo> infos = explorationRunAlgorithms();
    const auto& more = coverage::coverageAlgorithms();
    infos.insert(infos.end(), more.begin(), more.end());
    return infos;
  }();
  return all;
}

std::unique_ptr<session::ExplorationRun> makeExplorationRun(session::RunSetup setup) {
  return findEntry(explorationRunEntries(), explorationRunAlgorithms(), setup.request.algorithm,
                   "exploration")
      .make(std::move(setup));
}

RunOutcome execute(const session::RunSetup& setup, EventSink& sink, const CancelToken* cancel,
                   const std::string& map_dir) {
  const auto t0 = std::chrono::steady_clock::now();
  RunOutcome out;
  if (setup.request.kind == "coverage") {
    out.coverage = coverage::runCoverage(setup.robot, setup.scene, setup.request, sink, cancel);
    out.finished = out.coverage->finished;
  } else {
    const auto run = makeExplorationRun(setup);
    out.finished = run->run(sink, cancel);
    if (!map_dir.empty()) {
      run->map().writeFull(map_dir + "/map.ot");
      run->map().writeBinary(map_dir + "/map.bt");
    }
  }
  out.status = statusOf(out.finished.reason);
  out.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace tauex::runs
