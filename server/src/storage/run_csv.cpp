#include "storage/run_csv.hpp"

#include <iomanip>
#include <sstream>

namespace tauex::server {

const char* const kTraceCsvHeader =
    "kind,step,t_s,energy,explored_m3,unknown_m3,free_m3,occupied_m3,predicted_gain_m3,"
    "obtained_gain_m3,torque_ratio";

TraceCsvWriter::TraceCsvWriter(std::ostream& out) : out_(out) {
  out_ << std::setprecision(10) << kTraceCsvHeader << '\n';
}

void TraceCsvWriter::row(const char* kind, int step, double t, const MapVolumes& v,
                         double predicted, double obtained, double torque_ratio) {
  out_ << kind << ',' << step << ',' << t << ',' << energy_ << ',' << v.explored << ',' << v.unknown
       << ',' << v.free << ',' << v.occupied << ',' << predicted << ',' << obtained << ','
       << torque_ratio << '\n';
}

void TraceCsvWriter::onEvent(const Event& event) {
  if (const auto* s = std::get_if<ScanApplied>(&event)) {
    volumes_ = s->volumes;
    energy_ = s->energy;
    row("scan", s->step, s->t, s->volumes, s->predicted_gain, s->obtained_gain, 0.0);
  } else if (const auto* e = std::get_if<EnergySpent>(&event)) {
    energy_ = e->energy;
    step_ = e->step;
    row("step", e->step, e->t, volumes_, 0.0, 0.0, e->torque_ratio);
  } else if (std::holds_alternative<Finished>(event)) {
    out_.flush();
  }
}

std::string trajectoryCsv(const std::vector<std::string>& joint_names,
                          const std::vector<std::pair<double, std::vector<double>>>& samples) {
  std::ostringstream csv;
  csv << std::setprecision(10) << "t_s";
  for (const auto& name : joint_names) csv << ",q_" << name;
  for (const auto& name : joint_names) csv << ",dq_" << name;
  csv << '\n';
  const std::size_t n = samples.size();
  // A motion ends where time stops increasing (the next motion starts from rest at its own t).
  const auto joined = [&](std::size_t a, std::size_t b) {
    return samples[b].first > samples[a].first;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const auto& [t, q] = samples[i];
    csv << t;
    for (std::size_t k = 0; k < joint_names.size(); ++k) csv << ',' << (k < q.size() ? q[k] : 0.0);
    const std::size_t a = i > 0 && joined(i - 1, i) ? i - 1 : i;
    const std::size_t b = i + 1 < n && joined(i, i + 1) ? i + 1 : i;
    const double dt = samples[b].first - samples[a].first;
    for (std::size_t k = 0; k < joint_names.size(); ++k) {
      double dq = 0.0;
      if (dt > 0 && k < samples[a].second.size() && k < samples[b].second.size()) {
        dq = (samples[b].second[k] - samples[a].second[k]) / dt;
      }
      csv << ',' << dq;
    }
    csv << '\n';
  }
  return csv.str();
}

}  // namespace tauex::server
