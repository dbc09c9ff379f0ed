#include "stream/run_hub.hpp"

#include <gtest/gtest.h>

#include "tauex/core/error.hpp"

namespace tauex::server {
namespace {

ScanApplied scanOf(int step, std::uint16_t x, VoxelState state) {
  ScanApplied s;
  s.step = step;
  VoxelChange v;
  v.key[0] = x;
  v.key[1] = 7;
  v.key[2] = 9;
  v.state = state;
  s.changes.push_back(v);
  return s;
}

/// Drains a client: parsed text messages and decoded binary frames, in order.
struct Received {
  std::vector<nlohmann::json> texts;
  std::vector<VoxelFrame> voxels;
  std::vector<std::string> order;  ///< "type" of each frame ("voxels" for binary)
};

Received drain(ClientQueue& q) {
  Received r;
  while (FramePtr f = q.pop()) {
    if (f->binary) {
      r.voxels.push_back(decodeVoxelFrame(f->data));
      r.order.push_back("voxels");
    } else {
      r.texts.push_back(nlohmann::json::parse(f->data));
      r.order.push_back(r.texts.back().at("type").get<std::string>());
    }
  }
  return r;
}

StreamInfo info() {
  StreamInfo i;
  i.run_id = "r1";
  i.robot = "arm6";
  i.scene = "E1";
  i.map_resolution = 0.04;
  return i;
}

TEST(RunHub, JoinerGetsHelloSnapshotThenLiveFramesInOrder) {
  RunHub hub(info());
  auto client = std::make_shared<ClientQueue>(100, nullptr);
  hub.subscribe(client);
  hub.publishStatus(RunStatus::kRunning, 0.0);
  hub.onEvent(scanOf(1, 1, VoxelState::kFree));
  hub.onEvent(EnergySpent{1, 0.5, 2.0});
  const Received r = drain(*client);
  const std::vector<std::string> expected = {"hello",  "snapshot", "voxels", "status",
                                             "voxels", "metrics",  "metrics"};
  EXPECT_EQ(r.order, expected);
  EXPECT_EQ(r.texts[0].at("run_id"), "r1");
  EXPECT_EQ(r.texts[0].at("protocol"), kStreamProtocolVersion);
  // Live frames carry consecutive sequence numbers after the snapshot's.
  EXPECT_EQ(r.texts[1].at("seq"), 0);
  EXPECT_EQ(r.texts[2].at("seq"), 1);
  EXPECT_EQ(r.voxels[1].seq, 2u);
  EXPECT_EQ(r.texts[3].at("seq"), 3);
  EXPECT_EQ(r.texts[4].at("seq"), 4);
  EXPECT_EQ(hub.lastSeq(), 4u);
}

TEST(RunHub, LateJoinerSeesTheSamePictureAsAnEarlyOne) {
  RunHub hub(info());
  auto early = std::make_shared<ClientQueue>(1000, nullptr);
  hub.subscribe(early);
  hub.onEvent(scanOf(1, 1, VoxelState::kFree));
  hub.onEvent(scanOf(2, 2, VoxelState::kOccupied));
  hub.onEvent(scanOf(3, 1, VoxelState::kOccupied));  // voxel 1 flips
  auto late = std::make_shared<ClientQueue>(1000, nullptr);
  hub.subscribe(late);
  hub.onEvent(scanOf(4, 3, VoxelState::kFree));

  // Apply what each client received to a voxel map; both must end equal.
  const auto apply = [](const Received& r) {
    std::map<std::uint16_t, VoxelState> m;
    for (const auto& f : r.voxels) {
      for (const auto& v : f.voxels) m[v.key[0]] = v.state;
    }
    return m;
  };
  const Received e = drain(*early);
  const Received l = drain(*late);
  EXPECT_EQ(apply(e), apply(l));
  EXPECT_EQ(apply(l).size(), 3u);
  EXPECT_EQ(apply(l).at(1), VoxelState::kOccupied);
  // The late snapshot is as of seq 6 (3 scans × 2 frames); the next live frame is 7.
  EXPECT_EQ(l.texts[1].at("type"), "snapshot");
  EXPECT_EQ(l.texts[1].at("seq"), 6);
  EXPECT_EQ(l.voxels.back().seq, 7u);
}

TEST(RunHub, SlowClientIsResyncedWithBoundedQueueAndOthersGetEverything) {
  RunHub hub(info());
  auto slow = std::make_shared<ClientQueue>(8, nullptr);
  auto fast = std::make_shared<ClientQueue>(100000, nullptr);
  hub.subscribe(slow);
  hub.subscribe(fast);
  for (int i = 0; i < 1000; ++i) {
    hub.onEvent(scanOf(i, static_cast<std::uint16_t>(i), VoxelState::kFree));
    EXPECT_LE(slow->size(), 3u + 8u);
  }
  EXPECT_GT(slow->resyncs(), 0u);
  const Received s = drain(*slow);
  ASSERT_FALSE(s.texts.empty());
  // After the last resync the slow client holds a full snapshot plus at most 8 live frames.
  std::size_t snapshot_at = 0;
  for (std::size_t i = 0; i < s.order.size(); ++i) {
    if (s.order[i] == "snapshot") snapshot_at = i;
  }
  EXPECT_EQ(s.order.front(), "resync");
  const VoxelFrame& snap = s.voxels.front();
  EXPECT_EQ(snap.kind, FrameKind::kVoxelSnapshot);
  EXPECT_LE(s.order.size() - snapshot_at, 2u + 8u);

  const Received f = drain(*fast);
  std::size_t changes = 0;
  std::uint64_t last = 0;
  for (const auto& v : f.voxels) {
    if (v.kind != FrameKind::kVoxelChanges) continue;
    EXPECT_GT(v.seq, last);
    last = v.seq;
    ++changes;
  }
  EXPECT_EQ(changes, 1000u);
}

TEST(RunHub, FinishedRunReplaysItsEnd) {
  RunHub hub(info());
  hub.onEvent(scanOf(1, 5, VoxelState::kOccupied));
  Finished done;
  done.reason = StopReason::kNoInformativeConfiguration;
  done.steps = 1;
  hub.onEvent(done);
  hub.publishStatus(RunStatus::kSucceeded, 1.0);
  auto viewer = std::make_shared<ClientQueue>(10, nullptr);
  hub.subscribe(viewer);
  const Received r = drain(*viewer);
  ASSERT_EQ(r.order.size(), 3u);
  EXPECT_EQ(r.texts[1].at("status"), "succeeded");
  EXPECT_EQ(r.texts[1].at("finished").at("reason"), "no_informative_configuration");
  EXPECT_EQ(r.voxels[0].voxels.size(), 1u);
}

TEST(RunHub, DroppedClientsAreForgotten) {
  RunHub hub(info());
  auto a = std::make_shared<ClientQueue>(10, nullptr);
  hub.subscribe(a);
  EXPECT_EQ(hub.clientCount(), 1u);
  a.reset();
  hub.onEvent(EnergySpent{});
  EXPECT_EQ(hub.clientCount(), 0u);
}

// Seats are counted from before the handshake, so viewers joining at once cannot pass the cap.
TEST(RunHub, ViewerSeatsAreCappedAndGivenBack) {
  RunHub hub(info());
  auto first = hub.takeSeat(2);
  auto second = hub.takeSeat(2);
  ASSERT_NE(first, nullptr);
  ASSERT_NE(second, nullptr);
  EXPECT_EQ(hub.takeSeat(2), nullptr);  // no client has subscribed yet: the seats count
  EXPECT_EQ(hub.seatsTaken(), 2u);
  EXPECT_EQ(hub.clientCount(), 0u);
  first.reset();
  EXPECT_EQ(hub.seatsTaken(), 1u);
  auto third = hub.takeSeat(2);
  EXPECT_NE(third, nullptr);
  EXPECT_EQ(hub.takeSeat(2), nullptr);
  second.reset();
  third.reset();
  EXPECT_EQ(hub.seatsTaken(), 0u);
}

TEST(RunHub, AFinishedRunsPictureSurvivesInANewHub) {
  RunHub hub(info());
  hub.onEvent(scanOf(1, 1, VoxelState::kFree));
  hub.onEvent(scanOf(2, 2, VoxelState::kOccupied));
  hub.onEvent(scanOf(3, 1, VoxelState::kOccupied));
  RobotMoved moved;
  moved.step = 3;
  moved.t = {1.5};
  moved.q = {VecX::Constant(6, 0.25)};
  hub.onEvent(moved);
  hub.onEvent(EnergySpent{3, 1.5, 4.0});
  Finished done;
  done.reason = StopReason::kMaxIterations;
  done.steps = 3;
  done.energy = 4.0;
  hub.onEvent(done);
  hub.publishStatus(RunStatus::kSucceeded, 1.0);
  const auto [state, voxels] = hub.finalPicture();

  // Through JSON text and bytes, as the files keep them.
  RunHub restored(info());
  restored.restorePicture(nlohmann::json::parse(state.dump()), voxels);
  restored.publishStatus(RunStatus::kSucceeded, 1.0);
  const std::vector<VoxelChange> a = hub.voxels();
  const std::vector<VoxelChange> b = restored.voxels();
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(b[i].key[0], a[i].key[0]);
    EXPECT_EQ(b[i].state, a[i].state);
  }
  auto late = std::make_shared<ClientQueue>(100, nullptr);
  auto late_restored = std::make_shared<ClientQueue>(100, nullptr);
  hub.subscribe(late);
  restored.subscribe(late_restored);
  const Received x = drain(*late);
  const Received y = drain(*late_restored);
  const nlohmann::json& sx = x.texts.at(1);
  const nlohmann::json& sy = y.texts.at(1);
  EXPECT_EQ(sy.at("status"), "succeeded");
  EXPECT_EQ(sy.at("robot"), sx.at("robot"));
  EXPECT_EQ(sy.at("metrics"), sx.at("metrics"));
  EXPECT_EQ(sy.at("finished").at("reason"), "max_iterations");
  EXPECT_EQ(sy.at("voxels"), 2);
  ASSERT_EQ(y.voxels.size(), 1u);
  EXPECT_EQ(y.voxels[0].voxels.size(), 2u);
  EXPECT_THROW(restored.restorePicture(state, "xy"), Error);
}

}  // namespace
}  // namespace tauex::server
