#include "stream/stream_encoder.hpp"

#include <gtest/gtest.h>

#include "testing/matchers.hpp"

namespace tauex::server {
namespace {

VoxelChange voxel(std::uint16_t x, std::uint16_t y, std::uint16_t z, VoxelState s) {
  VoxelChange v;
  v.key[0] = x;
  v.key[1] = y;
  v.key[2] = z;
  v.state = s;
  return v;
}

TEST(VoxelFrame, ByteLayoutIsLittleEndian) {
  const std::string f = encodeVoxelFrame(FrameKind::kVoxelChanges, 0x01020304u,
                                         {voxel(0x1234, 0xabcd, 0x0001, VoxelState::kOccupied)});
  const std::string expected("\x01\x04\x03\x02\x01\x01\x00\x00\x00\x34\x12\xcd\xab\x01\x00\x02",
                             16);
  EXPECT_EQ(f, expected);
  EXPECT_EQ(f.size(), kVoxelFrameHeaderBytes + kVoxelRecordBytes);
}

TEST(VoxelFrame, RoundTrips) {
  std::vector<VoxelChange> voxels;
  for (std::uint16_t i = 0; i < 300; ++i) {
    voxels.push_back(voxel(i, static_cast<std::uint16_t>(65535 - i),
                           static_cast<std::uint16_t>(i * 7), static_cast<VoxelState>(i % 3)));
  }
  const std::string bytes = encodeVoxelFrame(FrameKind::kVoxelSnapshot, 77, voxels);
  const VoxelFrame f = decodeVoxelFrame(bytes);
  EXPECT_EQ(f.kind, FrameKind::kVoxelSnapshot);
  EXPECT_EQ(f.seq, 77u);
  ASSERT_EQ(f.voxels.size(), voxels.size());
  for (std::size_t i = 0; i < voxels.size(); ++i) {
    for (int a = 0; a < 3; ++a) EXPECT_EQ(f.voxels[i].key[a], voxels[i].key[a]);
    EXPECT_EQ(f.voxels[i].state, voxels[i].state);
  }
  EXPECT_TRUE(decodeVoxelFrame(encodeVoxelFrame(FrameKind::kVoxelChanges, 0, {})).voxels.empty());
}

TEST(VoxelFrame, BadFramesAreRejected) {
  TAUEX_EXPECT_ERROR(decodeVoxelFrame(std::string("\x01\x00", 2)), ErrorCode::kInvalidArgument,
                     "frame");
  std::string f =
      encodeVoxelFrame(FrameKind::kVoxelChanges, 1, {voxel(1, 2, 3, VoxelState::kFree)});
  std::string wrong_kind = f;
  wrong_kind[0] = 9;
  TAUEX_EXPECT_ERROR(decodeVoxelFrame(wrong_kind), ErrorCode::kInvalidArgument, "frame.kind");
  TAUEX_EXPECT_ERROR(decodeVoxelFrame(f.substr(0, f.size() - 1)), ErrorCode::kInvalidArgument,
                     "frame.count");
  std::string wrong_state = f;
  wrong_state.back() = 3;
  TAUEX_EXPECT_ERROR(decodeVoxelFrame(wrong_state), ErrorCode::kInvalidArgument,
                     "frame.voxels[0].state");
}

TEST(EventMessage, EachEventHasItsTypeAndSequence) {
  ScanApplied scan;
  scan.step = 3;
  scan.volumes.explored = 0.5;
  scan.changes.push_back(voxel(1, 1, 1, VoxelState::kFree));
  nlohmann::json j = eventMessage(scan, 10);
  EXPECT_EQ(j.at("type"), "metrics");
  EXPECT_EQ(j.at("seq"), 10);
  EXPECT_EQ(j.at("changed_voxels"), 1);
  EXPECT_DOUBLE_EQ(j.at("volumes").at("explored_m3").get<double>(), 0.5);

  RobotMoved moved;
  moved.t = {0.0, 0.1};
  moved.q = {VecX::Zero(2), VecX::Ones(2)};
  j = eventMessage(moved, 11);
  EXPECT_EQ(j.at("type"), "robot");
  EXPECT_EQ(j.at("q")[1], nlohmann::json({1.0, 1.0}));

  EXPECT_EQ(eventMessage(EnergySpent{1, 0.2, 3.0}, 12).at("energy"), 3.0);
  EXPECT_EQ(eventMessage(PlanChosen{}, 13).at("type"), "plan");
  Finished done;
  done.reason = StopReason::kEnergyBudget;
  j = eventMessage(done, 14);
  EXPECT_EQ(j.at("type"), "finished");
  EXPECT_EQ(j.at("reason"), "energy_budget");
}

}  // namespace
}  // namespace tauex::server
