#include "tauex/map/occupancy_map.hpp"

#include <algorithm>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tauex/core/random.hpp"
#include "testing/matchers.hpp"

namespace tauex::map {
namespace {

MapConfig config() {
  MapConfig c;
  c.workspace_min = Vec3(-1.2, -1.2, 0.0);
  c.workspace_max = Vec3(1.2, 1.2, 2.4);
  c.resolution = 0.04;
  c.safe_center = Vec3(0, 0, 1.2);
  c.safe_radius = 0.35;
  return c;
}

/// A random scan from near the centre: rays to random endpoints, some hits, some max range.
Scan randomScan(Rng& rng) {
  Scan s;
  s.origin = Vec3(rng.uniform(-0.3, 0.3), rng.uniform(-0.3, 0.3), rng.uniform(0.9, 1.5));
  for (int i = 0; i < 400; ++i) {
    const Vec3 d(rng.uniform(-1, 1), rng.uniform(-1, 1), rng.uniform(-1, 1));
    s.endpoints.push_back(s.origin + rng.uniform(0.2, 1.6) * d.normalized());
    s.outcomes.push_back(rng.uniform01() < 0.6 ? RayOutcome::kHit : RayOutcome::kMaxRange);
  }
  return s;
}

std::string tempPath(const std::string& name) {
  return ::testing::TempDir() + "/tauex_map_" + name;
}

// The volumes of `m` recomputed from its octree's leaves (their sizes, clipped to the box).
MapVolumes octreeVolumes(const OccupancyMap& m) {
  MapVolumes v;
  const MapConfig& c = m.config();
  const octomap::OcTree& tree = m.octree();
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    // Leaf box from its key and depth, in double (coordinates are floats in OctoMap).
    const int level = static_cast<int>(tree.getTreeDepth()) - static_cast<int>(it.getDepth());
    const double size = c.resolution * static_cast<double>(1 << level);
    const octomap::OcTreeKey k = it.getIndexKey();
    double vol = 1.0;
    for (int a = 0; a < 3; ++a) {
      const double c0 = (static_cast<double>(k[static_cast<unsigned>(a)]) - 32768.0) * c.resolution;
      vol *=
          std::max(0.0, std::min(c0 + size, c.workspace_max[a]) - std::max(c0, c.workspace_min[a]));
    }
    (tree.isNodeOccupied(*it) ? v.occupied : v.free) += vol;
  }
  v.unknown = m.workspaceVolume() - v.free - v.occupied;
  v.explored = m.initialUnknownVolume() - v.unknown;
  return v;
}

void expectVolumesConsistent(const OccupancyMap& m) {
  const MapVolumes v = m.volumes();
  EXPECT_NEAR(v.unknown + v.free + v.occupied, m.workspaceVolume(), 1e-9);
  const MapVolumes o = octreeVolumes(m);
  EXPECT_NEAR(o.free, v.free, 1e-9);
  EXPECT_NEAR(o.occupied, v.occupied, 1e-9);
  EXPECT_NEAR(o.unknown, v.unknown, 1e-9);
  EXPECT_NEAR(o.explored, v.explored, 1e-9);
}

void expectGridMirrorsOctree(const OccupancyMap& m) {
  const DenseGrid& g = m.grid();
  int mismatches = 0;
  for (int i = 0; i < g.numCells(); ++i) {
    const auto k = g.key(g.unravel(i));
    const std::uint16_t key[3] = {k[0], k[1], k[2]};
    if (m.octreeState(key) != g.state(i)) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(OccupancyMapTest, StartsUnknownWithAFreeSafeRegion) {
  const OccupancyMap m(config());
  const DenseGrid& g = m.grid();
  EXPECT_EQ(g.size(0), 60);
  EXPECT_EQ(g.size(2), 60);
  int free_cells = 0;
  for (int i = 0; i < g.numCells(); ++i) {
    const bool inside = (g.cellCenter(g.unravel(i)) - Vec3(0, 0, 1.2)).norm() <= 0.35;
    EXPECT_EQ(g.state(i), inside ? VoxelState::kFree : VoxelState::kUnknown);
    free_cells += inside;
  }
  const MapVolumes v = m.volumes();
  EXPECT_NEAR(v.free, free_cells * 0.04 * 0.04 * 0.04, 1e-12);
  EXPECT_NEAR(v.free, 4.0 / 3.0 * M_PI * 0.35 * 0.35 * 0.35, 0.02);
  EXPECT_EQ(v.occupied, 0.0);
  EXPECT_NEAR(v.explored, 0.0, 1e-12);
  EXPECT_NEAR(m.initialUnknownVolume(), v.unknown, 1e-12);
  expectVolumesConsistent(m);
  expectGridMirrorsOctree(m);
  EXPECT_EQ(m.snapshot().size(), static_cast<std::size_t>(free_cells));
}

TEST(OccupancyMapTest, OneRayMarksFreeCellsBeforeTheHitAndTheHitOccupied) {
  MapConfig c = config();
  c.safe_radius = 0;
  OccupancyMap m(c);
  Scan s;
  s.origin = Vec3(0.02, 0.02, 1.22);  // a cell centre
  s.endpoints = {Vec3(0.42, 0.02, 1.22), Vec3(0.02, 0.50, 1.22)};
  s.outcomes = {RayOutcome::kHit, RayOutcome::kMaxRange};
  const auto changes = m.integrateScan(s);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(m.stateAt(Vec3(0.02 + 0.04 * i, 0.02, 1.22)), VoxelState::kFree) << i;
  }
  EXPECT_EQ(m.stateAt(Vec3(0.42, 0.02, 1.22)), VoxelState::kOccupied);
  EXPECT_EQ(m.stateAt(Vec3(0.46, 0.02, 1.22)), VoxelState::kUnknown);
  // The max-range ray frees the cells it crosses, not its end cell.
  EXPECT_EQ(m.stateAt(Vec3(0.02, 0.46, 1.22)), VoxelState::kFree);
  EXPECT_EQ(m.stateAt(Vec3(0.02, 0.50, 1.22)), VoxelState::kUnknown);
  // 10 + 12 free cells (the origin cell once), 1 occupied.
  EXPECT_EQ(changes.size(), 10u + 12u + 1u - 1u);
  EXPECT_NEAR(m.volumes().occupied, 0.04 * 0.04 * 0.04, 1e-12);
  expectVolumesConsistent(m);
}

TEST(OccupancyMapTest, VolumesAddUpAndExploredNeverDecreases) {
  OccupancyMap m(config());
  Rng rng(3);
  double explored = 0;
  for (int scan = 0; scan < 15; ++scan) {
    const auto changes = m.integrateScan(randomScan(rng));
    EXPECT_FALSE(changes.empty());
    expectVolumesConsistent(m);
    const double e = m.volumes().explored;
    EXPECT_GE(e, explored - 1e-12);
    explored = e;
  }
  EXPECT_GT(m.volumes().occupied, 0);
  expectGridMirrorsOctree(m);
}

TEST(OccupancyMapTest, ChangeSetsReplayedOnAFreshMapReproduceIt) {
  OccupancyMap m(config());
  OccupancyMap replica(config());
  Rng rng(11);
  for (int scan = 0; scan < 8; ++scan) {
    const auto changes = m.integrateScan(randomScan(rng));
    // Each change reports the cell's new state, different from the old.
    for (const VoxelChange& ch : changes) EXPECT_EQ(m.octreeState(ch.key), ch.state);
    replica.applyChanges(changes);
  }
  const DenseGrid& a = m.grid();
  const DenseGrid& b = replica.grid();
  int differ = 0;
  for (int i = 0; i < a.numCells(); ++i) differ += a.state(i) != b.state(i);
  EXPECT_EQ(differ, 0);
  EXPECT_NEAR(replica.volumes().explored, m.volumes().explored, 1e-9);
  expectGridMirrorsOctree(replica);
}

TEST(OccupancyMapTest, SingleObservationsDecideAndLogOddsAccumulate) {
  MapConfig c = config();
  c.safe_radius = 0;
  OccupancyMap m(c);
  const Vec3 o(0.02, 0.02, 1.22), cell(0.22, 0.02, 1.22), far(0.42, 0.02, 1.22);
  Scan hit{o, {cell}, {RayOutcome::kHit}};
  Scan through{o, {far}, {RayOutcome::kHit}};
  m.integrateScan(hit);
  EXPECT_EQ(m.stateAt(cell), VoxelState::kOccupied);
  // One hit (0.85) then misses of 0.41 each: occupied until the third miss.
  m.integrateScan(through);
  m.integrateScan(through);
  EXPECT_EQ(m.stateAt(cell), VoxelState::kOccupied);
  m.integrateScan(through);
  EXPECT_EQ(m.stateAt(cell), VoxelState::kFree);
}

TEST(OccupancyMapTest, BinaryAndFullFilesRoundTrip) {
  OccupancyMap m(config());
  Rng rng(5);
  for (int scan = 0; scan < 5; ++scan) m.integrateScan(randomScan(rng));
  for (const std::string ext : {".bt", ".ot"}) {
    SCOPED_TRACE(ext);
    const std::string path = tempPath("roundtrip" + ext);
    if (ext == ".bt") {
      m.writeBinary(path);
    } else {
      m.writeFull(path);
    }
    const OccupancyMap back = OccupancyMap::read(path, config());
    int differ = 0;
    for (int i = 0; i < m.grid().numCells(); ++i) {
      differ += m.grid().state(i) != back.grid().state(i);
    }
    EXPECT_EQ(differ, 0);
    EXPECT_NEAR(back.volumes().explored, m.volumes().explored, 1e-9);
    expectVolumesConsistent(back);
    std::remove(path.c_str());
  }
}

// Every node of the tree, inner ones with their log-odds: the .ot stream.
std::string fullTree(const OccupancyMap& m) {
  std::ostringstream out;
  m.octree().write(out);
  return out.str();
}

TEST(OccupancyMapTest, InnerNodesAboveTheTouchedCellsAreTheWholeTreesUpdate) {
  // Two maps take the same scans, one refreshing every inner node after each, one only those
  // above the cells the scan touched; then both read back a file and take more scans.
  OccupancyMap whole(config()), above(config());
  Rng rng(11);
  const auto integrate = [&](OccupancyMap& m, bool incremental, const Scan& scan) {
    OccupancyMap::setIncrementalInnerUpdate(incremental);
    const auto changes = m.integrateScan(scan);
    OccupancyMap::setIncrementalInnerUpdate(true);
    return changes;
  };
  for (int scan = 0; scan < 12; ++scan) {
    const Scan s = randomScan(rng);
    EXPECT_EQ(integrate(whole, false, s).size(), integrate(above, true, s).size());
    ASSERT_EQ(fullTree(whole), fullTree(above)) << "after scan " << scan;
  }
  const std::string path = tempPath("inner.bt");
  whole.writeBinary(path);
  OccupancyMap whole_back = OccupancyMap::read(path, config());
  OccupancyMap above_back = OccupancyMap::read(path, config());
  std::remove(path.c_str());
  for (int scan = 0; scan < 4; ++scan) {
    const Scan s = randomScan(rng);
    integrate(whole_back, false, s);
    integrate(above_back, true, s);
    ASSERT_EQ(fullTree(whole_back), fullTree(above_back)) << "after scan " << scan << " read back";
  }
}

TEST(OccupancyMapTest, ScansMarchedInTwoHalvesGiveTheSameMap) {
  // Rays crossing each other's cells and ending in them from both halves of each scan; a bad
  // endpoint in the second half leaves both maps as they were.
  OccupancyMap one(config()), two(config());
  Rng rng(5);
  for (int scan = 0; scan < 10; ++scan) {
    const Scan s = randomScan(rng);
    const auto changes_one = one.integrateScan(s, 1);
    const auto changes_two = two.integrateScan(s, 2);
    ASSERT_EQ(changes_one.size(), changes_two.size()) << "scan " << scan;
    for (std::size_t i = 0; i < changes_one.size(); ++i) {
      EXPECT_EQ(changes_one[i].state, changes_two[i].state);
      EXPECT_EQ(std::vector<int>(changes_one[i].key, changes_one[i].key + 3),
                std::vector<int>(changes_two[i].key, changes_two[i].key + 3));
    }
    ASSERT_EQ(fullTree(one), fullTree(two)) << "after scan " << scan;
    if (scan == 4) {
      Scan bad = randomScan(rng);
      bad.endpoints.back().y() = NAN;
      TAUEX_EXPECT_ERROR(two.integrateScan(bad, 2), ErrorCode::kInvalidArgument,
                         "scan.endpoints[399]");
      ASSERT_EQ(fullTree(one), fullTree(two));
    }
  }
  EXPECT_EQ(one.volumes().explored, two.volumes().explored);
}

TEST(OccupancyMapTest, ReadRejectsWrongFiles) {
  const OccupancyMap m(config());
  const std::string path = tempPath("res.bt");
  m.writeBinary(path);
  MapConfig other = config();
  other.resolution = 0.05;
  TAUEX_EXPECT_ERROR(OccupancyMap::read(path, other), ErrorCode::kInvalidArgument, "resolution");
  TAUEX_EXPECT_ERROR(OccupancyMap::read(tempPath("missing.ot"), config()), ErrorCode::kIoError,
                     "missing.ot");
  TAUEX_EXPECT_ERROR(OccupancyMap::read(path + ".txt", config()), ErrorCode::kIoError, ".txt");
  std::remove(path.c_str());
}

TEST(OccupancyMapTest, RejectsBadConfigAndScans) {
  MapConfig c = config();
  c.resolution = 0;
  TAUEX_EXPECT_ERROR(OccupancyMap{c}, ErrorCode::kInvalidParameter, "resolution");
  c = config();
  c.workspace_max.x() = -2;
  TAUEX_EXPECT_ERROR(OccupancyMap{c}, ErrorCode::kInvalidParameter, "workspace");
  c = config();
  c.prob_hit = 0.4;
  TAUEX_EXPECT_ERROR(OccupancyMap{c}, ErrorCode::kInvalidParameter, "prob_hit");
  OccupancyMap m(config());
  Scan s;
  s.endpoints = {Vec3(0, 0, 1)};
  TAUEX_EXPECT_ERROR(m.integrateScan(s), ErrorCode::kInvalidArgument, "scan.outcomes");
  s.outcomes = {RayOutcome::kHit};
  s.endpoints[0].x() = NAN;
  TAUEX_EXPECT_ERROR(m.integrateScan(s), ErrorCode::kInvalidArgument, "scan.endpoints[0]");
  VoxelChange outside;
  TAUEX_EXPECT_ERROR(m.applyChanges({outside}), ErrorCode::kInvalidArgument, "changes.key");
}

}  // namespace
}  // namespace tauex::map
