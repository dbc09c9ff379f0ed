#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "tauex/core/events.hpp"

namespace tauex::server {

/// Version of the stream protocol announced in `hello`.
inline constexpr int kStreamProtocolVersion = 1;

/// First byte of a binary stream frame.
enum class FrameKind : std::uint8_t {
  kVoxelChanges = 1,   ///< voxels whose state changed with one scan
  kVoxelSnapshot = 2,  ///< every known voxel of the map (part of a snapshot)
};

/// Size of the binary frame header: u8 kind, u32 seq, u32 count.
inline constexpr std::size_t kVoxelFrameHeaderBytes = 9;
/// Size of one voxel record: 3×u16 key, u8 state.
inline constexpr std::size_t kVoxelRecordBytes = 7;

/// One WebSocket frame to send: text (JSON) or binary.
struct Frame {
  bool binary = false;
  std::string data;
};
using FramePtr = std::shared_ptr<const Frame>;

FramePtr textFrame(const nlohmann::json& message);

/// Encodes a voxel frame, little-endian: u8 kind, u32 seq, u32 count, then per voxel the
/// octree key (3×u16: x, y, z) and the state (u8: 0 unknown, 1 free, 2 occupied).
std::string encodeVoxelFrame(FrameKind kind, std::uint32_t seq,
                             const std::vector<VoxelChange>& voxels);

/// A decoded voxel frame.
struct VoxelFrame {
  FrameKind kind = FrameKind::kVoxelChanges;
  std::uint32_t seq = 0;
  std::vector<VoxelChange> voxels;
};

/// Decodes a voxel frame.
/// \throws tauex::Error invalid_argument when the size, kind or a state byte is wrong.
VoxelFrame decodeVoxelFrame(std::string_view bytes);

/// The JSON message of an engine event with its sequence number: `metrics` for ScanApplied
/// (its voxels travel in a binary frame) and EnergySpent, `robot` for RobotMoved, `plan` for
/// PlanChosen, `finished` for Finished.
nlohmann::json eventMessage(const Event& event, std::uint64_t seq);

/// The volumes as JSON {unknown_m3, free_m3, occupied_m3, explored_m3}.
nlohmann::json volumesJson(const MapVolumes& v);

}  // namespace tauex::server
