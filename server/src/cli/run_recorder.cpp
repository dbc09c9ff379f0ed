#include "cli/run_recorder.hpp"

#include <iomanip>

#include "tauex/core/error.hpp"
#include "tauex/io/event_json.hpp"

namespace tauex::cli {

namespace {
std::ofstream openFile(const std::string& path) {
  std::ofstream f(path, std::ios::trunc);
  TAUEX_CHECK(f.good(), ErrorCode::kIoError, path, "cannot create file");
  f << std::setprecision(10);
  return f;
}
}  // namespace

RunRecorder::RunRecorder(const std::string& dir, int dof)
    : events_(openFile(dir + "/events.jsonl")),
      trace_(openFile(dir + "/trace.csv")),
      trajectory_(openFile(dir + "/trajectory.csv")) {
  trace_ << "kind,step,t_s,energy,explored_m3,unknown_m3,free_m3,occupied_m3,predicted_gain_m3,"
            "obtained_gain_m3\n";
  trajectory_ << "t_s";
  for (int i = 0; i < dof; ++i) trajectory_ << ",q" << i;
  trajectory_ << "\n";
}

void RunRecorder::traceRow(const char* kind, int step, double t, const MapVolumes& v,
                           double predicted, double obtained) {
  trace_ << kind << ',' << step << ',' << t << ',' << energy_ << ',' << v.explored << ','
         << v.unknown << ',' << v.free << ',' << v.occupied << ',' << predicted << ',' << obtained
         << '\n';
}

void RunRecorder::onEvent(const Event& event) {
  events_ << io::eventToJson(event).dump() << '\n';
  if (const auto* s = std::get_if<ScanApplied>(&event)) {
    volumes_ = s->volumes;
    energy_ = s->energy;
    traceRow("scan", s->step, s->t, s->volumes, s->predicted_gain, s->obtained_gain);
  } else if (const auto* m = std::get_if<RobotMoved>(&event)) {
    for (std::size_t i = 0; i < m->t.size(); ++i) {
      trajectory_ << m->t[i];
      for (Eigen::Index k = 0; k < m->q[i].size(); ++k) trajectory_ << ',' << m->q[i][k];
      trajectory_ << '\n';
    }
  } else if (const auto* e = std::get_if<EnergySpent>(&event)) {
    energy_ = e->energy;
    step_ = e->step;
    traceRow("step", e->step, e->t, volumes_, 0.0, 0.0);
  } else if (std::holds_alternative<Finished>(event)) {
    events_.flush();
    trace_.flush();
    trajectory_.flush();
  }
  if (listener_) listener_(event);
}

}  // namespace tauex::cli
