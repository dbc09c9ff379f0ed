#include "stream/stream_encoder.hpp"

#include "tauex/core/error.hpp"
#include "tauex/io/json_util.hpp"

namespace tauex::server {

FramePtr textFrame(const nlohmann::json& message) {
  return std::make_shared<const Frame>(Frame{false, message.dump()});
}

namespace {

// Little-endian unsigned integers of `bytes` bytes.
void put(std::string& out, std::uint32_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint32_t get(std::string_view b, std::size_t at, int bytes) {
  std::uint32_t v = 0;
  for (int i = 0; i < bytes; ++i)
    v |= std::uint32_t(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

}  // namespace

std::string encodeVoxelFrame(FrameKind kind, std::uint32_t seq,
                             const std::vector<VoxelChange>& voxels) {
  std::string out;
  out.reserve(kVoxelFrameHeaderBytes + kVoxelRecordBytes * voxels.size());
  out.push_back(static_cast<char>(kind));
  put(out, seq, 4);
  put(out, static_cast<std::uint32_t>(voxels.size()), 4);
  for (const auto& v : voxels) {
    for (const std::uint16_t k : v.key) put(out, k, 2);
    out.push_back(static_cast<char>(v.state));
  }
  return out;
}

VoxelFrame decodeVoxelFrame(std::string_view bytes) {
  TAUEX_CHECK(bytes.size() >= kVoxelFrameHeaderBytes, ErrorCode::kInvalidArgument, "frame",
              "shorter than the 9-byte header");
  VoxelFrame f;
  const auto kind = static_cast<unsigned char>(bytes[0]);
  TAUEX_CHECK(kind == 1 || kind == 2, ErrorCode::kInvalidArgument, "frame.kind",
              "unknown frame kind " + std::to_string(kind));
  f.kind = static_cast<FrameKind>(kind);
  f.seq = get(bytes, 1, 4);
  const std::uint32_t count = get(bytes, 5, 4);
  TAUEX_CHECK(bytes.size() == kVoxelFrameHeaderBytes + std::size_t(count) * kVoxelRecordBytes,
              ErrorCode::kInvalidArgument, "frame.count",
              "count " + std::to_string(count) + " does not match the frame size " +
                  std::to_string(bytes.size()));
  f.voxels.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = kVoxelFrameHeaderBytes + std::size_t(i) * kVoxelRecordBytes;
    VoxelChange& v = f.voxels[i];
    for (int k = 0; k < 3; ++k) v.key[k] = static_cast<std::uint16_t>(get(bytes, at + 2 * k, 2));
    const auto state = static_cast<unsigned char>(bytes[at + 6]);
    TAUEX_CHECK(state <= 2, ErrorCode::kInvalidArgument,
                "frame.voxels[" + std::to_string(i) + "].state",
                "unknown voxel state " + std::to_string(state));
    v.state = static_cast<VoxelState>(state);
  }
  return f;
}

nlohmann::json volumesJson(const MapVolumes& v) {
  return {{"unknown_m3", v.unknown},
          {"free_m3", v.free},
          {"occupied_m3", v.occupied},
          {"explored_m3", v.explored}};
}

nlohmann::json eventMessage(const Event& event, std::uint64_t seq) {
  struct Visitor {
    std::uint64_t seq;
    nlohmann::json operator()(const ScanApplied& e) const {
      return {{"type", "metrics"},
              {"seq", seq},
              {"step", e.step},
              {"t", e.t},
              {"volumes", volumesJson(e.volumes)},
              {"predicted_gain_m3", e.predicted_gain},
              {"obtained_gain_m3", e.obtained_gain},
              {"changed_voxels", e.changes.size()}};
    }
    nlohmann::json operator()(const RobotMoved& e) const {
      return {
          {"type", "robot"}, {"seq", seq}, {"step", e.step}, {"t", e.t}, {"q", io::toJson(e.q)}};
    }
    nlohmann::json operator()(const EnergySpent& e) const {
      return {{"type", "metrics"}, {"seq", seq},         {"step", e.step},
              {"t", e.t},          {"energy", e.energy}, {"torque_ratio", e.torque_ratio}};
    }
    nlohmann::json operator()(const PlanChosen& e) const {
      return {{"type", "plan"},
              {"seq", seq},
              {"step", e.step},
              {"path", io::toJson(e.path)},
              {"predicted_gain_m3", e.predicted_gain},
              {"predicted_cost", e.predicted_cost},
              {"utility", e.utility},
              {"tree_size", e.tree_size}};
    }
    nlohmann::json operator()(const Finished& e) const {
      nlohmann::json j = {{"type", "finished"},
                          {"seq", seq},
                          {"reason", stopReasonName(e.reason)},
                          {"steps", e.steps},
                          {"t", e.t},
                          {"energy", e.energy},
                          {"volumes", volumesJson(e.volumes)},
                          {"max_torque_ratio", e.max_torque_ratio},
                          {"scans", e.scans},
                          {"message", e.message}};
      if (!e.metrics.empty()) j["metrics"] = e.metrics;
      return j;
    }
  };
  return std::visit(Visitor{seq}, event);
}

}  // namespace tauex::server
