#pragma once

#include <fstream>
#include <functional>
#include <string>

#include "tauex/core/events.hpp"

namespace tauex::cli {

/// Writes a run's events to files in a directory as they arrive: events.jsonl (every event,
/// voxel changes included), trace.csv (one row per sensing and per executed step: simulated
/// time, energy, volumes; no wall-clock values, so the same run gives the same bytes) and
/// trajectory.csv (executed joint samples).
class RunRecorder : public EventSink {
 public:
  /// \throws tauex::Error (io_error) if the files cannot be created.
  RunRecorder(const std::string& dir, int dof);

  void onEvent(const Event& event) override;
  /// Called after each event with it (for progress display).
  void setListener(std::function<void(const Event&)> fn) { listener_ = std::move(fn); }

  double energy() const { return energy_; }
  int steps() const { return step_; }

 private:
  void traceRow(const char* kind, int step, double t, const MapVolumes& v, double predicted,
                double obtained);

  std::ofstream events_, trace_, trajectory_;
  std::function<void(const Event&)> listener_;
  double energy_ = 0.0;
  int step_ = 0;
  MapVolumes volumes_;
};

}  // namespace tauex::cli
