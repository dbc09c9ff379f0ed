#include "tauex/io/event_json.hpp"

#include "tauex/io/json_util.hpp"

namespace tauex::io {

using nlohmann::json;

json toJson(const MapVolumes& v) {
  return {
      {"unknown", v.unknown}, {"free", v.free}, {"occupied", v.occupied}, {"explored", v.explored}};
}

namespace {

struct Encoder {
  bool include_voxels;

  json operator()(const ScanApplied& e) const {
    json j = {{"type", "scan_applied"},
              {"step", e.step},
              {"t", e.t},
              {"volumes", toJson(e.volumes)},
              {"changed", e.changes.size()},
              {"predicted_gain", e.predicted_gain},
              {"obtained_gain", e.obtained_gain},
              {"energy", e.energy}};
    if (include_voxels) {
      json v = json::array();
      for (const auto& c : e.changes) {
        v.push_back({c.key[0], c.key[1], c.key[2], static_cast<int>(c.state)});
      }
      j["voxels"] = std::move(v);
    }
    return j;
  }
  json operator()(const RobotMoved& e) const {
    return {{"type", "robot_moved"}, {"step", e.step}, {"t", e.t}, {"q", toJson(e.q)}};
  }
  json operator()(const EnergySpent& e) const {
    return {{"type", "energy_spent"},
            {"step", e.step},
            {"t", e.t},
            {"energy", e.energy},
            {"torque_ratio", e.torque_ratio}};
  }
  json operator()(const PlanChosen& e) const {
    return {{"type", "plan_chosen"},
            {"step", e.step},
            {"path", toJson(e.path)},
            {"predicted_gain", e.predicted_gain},
            {"predicted_cost", e.predicted_cost},
            {"utility", e.utility},
            {"tree_size", e.tree_size}};
  }
  json operator()(const Finished& e) const {
    json j = {{"type", "finished"},
              {"reason", stopReasonName(e.reason)},
              {"steps", e.steps},
              {"t", e.t},
              {"energy", e.energy},
              {"volumes", toJson(e.volumes)},
              {"max_torque_ratio", e.max_torque_ratio},
              {"scans", e.scans}};
    if (!e.message.empty()) j["message"] = e.message;
    if (!e.metrics.empty()) j["metrics"] = e.metrics;
    return j;
  }
};

}  // namespace

json eventToJson(const Event& event, bool include_voxels) {
  return std::visit(Encoder{include_voxels}, event);
}

}  // namespace tauex::io
