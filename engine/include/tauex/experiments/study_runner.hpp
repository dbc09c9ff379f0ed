#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tauex/core/cancel.hpp"
#include "tauex/core/events.hpp"
#include "tauex/experiments/study_files.hpp"
#include "tauex/geometry/scene.hpp"
#include "tauex/session/run_setup.hpp"

// Running a study (or one shard of it) into a directory, resumable.

namespace tauex::experiments {

/// Runs one request and sends its events to `sink` (must be callable from several threads at
/// once, one run each).
using StudyRunner = std::function<Finished(const session::RunSetup& setup, EventSink& sink,
                                           const CancelToken* cancel)>;

/// What runStudy needs besides the definition.
struct StudyEnvironment {
  std::vector<AlgorithmInfo> algorithms;  ///< available algorithms (parameters, defaults)
  std::map<std::string, std::shared_ptr<const geometry::Scene>> scenes;    ///< by name
  std::map<std::string, std::shared_ptr<const robot::RobotModel>> robots;  ///< by id
  StudyRunner runner;  ///< empty: the engine's, runs::execute
};

/// Progress of runStudy: runs finished (including those found finished on disk) of the
/// shard's total, and the run that just finished. Called under a lock from worker threads.
using StudyProgress = std::function<void(long done, long total, const StudyRunKey& key)>;

/// What runStudy did.
struct StudyRunSummary {
  long runs = 0;     ///< runs of the shard
  long skipped = 0;  ///< found finished in DIR (resumed)
  long ran = 0;      ///< run now
};

/// Before its runs, runStudy writes each scene's explorable volume to explorableFilePath (the
/// same in every shard; a file already there must have been made with the same robot,
/// resolution and samples). Then it runs the shard's runs that DIR does not already hold, `jobs` at
/// a time (≤ 0: hardware threads; each run single-threaded), writing each trace to runFilePath(dir,
/// key) as soon as it finishes. A run file already present is kept if it was made with the same
/// request and is an error otherwise, so a resumed study gives the same traces as an uninterrupted
/// one. \throws tauex::Error (invalid_argument naming the run file) for a run file made with a
///         different request; unknown_scene / unknown_robot; errors of the runs.
StudyRunSummary runStudy(const ExplorationStudyDefinition& definition, const StudyShard& shard,
                         const StudyEnvironment& environment, const std::string& dir, int jobs,
                         const StudyProgress& progress = {}, const CancelToken* cancel = nullptr);

}  // namespace tauex::experiments
