#include "stream/stream_encoder.hpp"

#include "tauex/core/error.hpp"
#include "tauex/io/json_util.hpp"

namespace tauex::server {

FramePtr textFrame(const nlohmann::json& message) {
  return std::make_shared<const Frame>(Frame{false, message.dump()});
}

namespace {

void putU16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xff));
  out.push_back(static_cast<char>((v >> 8) & 0xff));
}

void putU32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

std::uint32_t getU32(std::string_view b, std::size_t at) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) v |= std::uint32_t(static_cast<unsigned char>(b[at + i])) << (8 * i);
  return v;
}

std::uint16_t getU16(std::string_view b, std::size_t at) {
  return static_cast<std::uint16_t>(static_cast<unsigned char>(b[at]) |
                                    (static_cast<unsigned char>(b[at + 1]) << 8));
}

}  // namespace

std::string encodeVoxelFrame(FrameKind kind, std::uint32_t seq,
                             const std::vector<VoxelChange>& voxels) {
  std::string out;
  out.reserve(kVoxelFrameHeaderBytes + kVoxelRecordBytes * voxels.size());
  out.push_back(static_cast<char>(kind));
  putU32(out, seq);
  putU32(out, static_cast<std::uint32_t>(voxels.size()));
  for (const auto& v : voxels) {
    putU16(out, v.key[0]);
    putU16(out, v.key[1]);
    putU16(out, v.key[2]);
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
  f.seq = getU32(bytes, 1);
  const std::uint32_t count = getU32(bytes, 5);
  TAUEX_CHECK(bytes.size() == kVoxelFrameHeaderBytes + std::size_t(count) * kVoxelRecordBytes,
              ErrorCode::kInvalidArgument, "frame.count",
              "count " + std::to_string(count) + " does not match the frame size " +
                  std::to_string(bytes.size()));
  f.voxels.resize(count);
  for (std::uint32_t i = 0; i < count; ++i) {
    const std::size_t at = kVoxelFrameHeaderBytes + std::size_t(i) * kVoxelRecordBytes;
    VoxelChange& v = f.voxels[i];
    v.key[0] = getU16(bytes, at);
    v.key[1] = getU16(bytes, at + 2);
    v.key[2] = getU16(bytes, at + 4);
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
      nlohmann::json q = nlohmann::json::array();
      for (const auto& qi : e.q) q.push_back(io::toJson(qi));
      return {{"type", "robot"}, {"seq", seq}, {"step", e.step}, {"t", e.t}, {"q", q}};
    }
    nlohmann::json operator()(const EnergySpent& e) const {
      return {{"type", "metrics"}, {"seq", seq},         {"step", e.step},
              {"t", e.t},          {"energy", e.energy}, {"torque_ratio", e.torque_ratio}};
    }
    nlohmann::json operator()(const PlanChosen& e) const {
      nlohmann::json path = nlohmann::json::array();
      for (const auto& q : e.path) path.push_back(io::toJson(q));
      return {{"type", "plan"},
              {"seq", seq},
              {"step", e.step},
              {"path", path},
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
