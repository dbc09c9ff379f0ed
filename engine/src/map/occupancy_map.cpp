#include "tauex/map/occupancy_map.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <fstream>

#include <octomap/AbstractOcTree.h>

#include "tauex/core/error.hpp"
#include "tauex/core/parallel.hpp"

namespace tauex::map {
namespace {

void checkProbability(double p, double lo, double hi, const char* field) {
  TAUEX_CHECK(std::isfinite(p) && p > lo && p < hi, ErrorCode::kInvalidParameter, field,
              "must lie in (" + std::to_string(lo) + ", " + std::to_string(hi) + ")");
}

void checkConfig(const MapConfig& c) {
  TAUEX_CHECK(std::isfinite(c.resolution) && c.resolution >= 1e-3 && c.resolution <= 1.0,
              ErrorCode::kInvalidParameter, "resolution", "must lie in [0.001, 1] m");
  TAUEX_CHECK(c.workspace_min.allFinite() && c.workspace_max.allFinite() &&
                  (c.workspace_max.array() > c.workspace_min.array()).all(),
              ErrorCode::kInvalidParameter, "workspace", "needs finite min < max on every axis");
  TAUEX_CHECK(((c.workspace_max - c.workspace_min) / c.resolution).maxCoeff() <= 1024.0,
              ErrorCode::kInvalidParameter, "workspace",
              "spans more than 1024 cells on an axis at this resolution");
  TAUEX_CHECK(c.workspace_min.cwiseAbs().maxCoeff() < 30000 * c.resolution &&
                  c.workspace_max.cwiseAbs().maxCoeff() < 30000 * c.resolution,
              ErrorCode::kInvalidParameter, "workspace", "lies outside the octree's key range");
  TAUEX_CHECK(std::isfinite(c.safe_radius) && c.safe_radius >= 0 && c.safe_center.allFinite(),
              ErrorCode::kInvalidParameter, "safe_radius", "must be finite and >= 0");
  checkProbability(c.prob_hit, 0.5, 1.0, "prob_hit");
  checkProbability(c.prob_miss, 0.0, 0.5, "prob_miss");
  checkProbability(c.clamping_min, 0.0, 0.5, "clamping_min");
  checkProbability(c.clamping_max, 0.5, 1.0, "clamping_max");
}

// OccupancyMap::setIncrementalInnerUpdate.
std::atomic<bool> g_incremental_inner{true};

// A key's child indices from the root (bits 45–47) down to the last level (bits 0–2), each as
// OctoMap's computeChildIdx gives it: the keys below one node have codes that agree on its
// level and above, so sorted codes list them in one run.
std::uint64_t childPath(const octomap::OcTreeKey& key, int levels) {
  std::uint64_t code = 0;
  for (int level = levels - 1; level >= 0; --level) {
    code = code << 3 | octomap::computeChildIdx(key, level);
  }
  return code;
}

// Sets every inner node above paths[begin, end) (sorted child paths that all pass through
// `node`, at `level`) to the largest occupancy of its children, children first, as
// OcTree::updateInnerOccupancy does for the whole tree.
void updateInnerRecurs(octomap::OcTree& tree, octomap::OcTreeNode* node, int level,
                       const std::vector<std::uint64_t>& paths, std::size_t begin,
                       std::size_t end) {
  if (!tree.nodeHasChildren(node)) return;
  if (level > 0) {
    const auto childOf = [&](std::size_t i) {
      return static_cast<unsigned>(paths[i] >> (3 * level) & 7);
    };
    for (std::size_t b = begin; b < end;) {
      const unsigned child = childOf(b);
      std::size_t e = b + 1;
      while (e < end && childOf(e) == child) ++e;
      if (tree.nodeChildExists(node, child)) {
        updateInnerRecurs(tree, tree.getNodeChild(node, child), level - 1, paths, b, e);
      }
      b = e;
    }
  }
  node->updateOccupancyChildren();
}

// The sensor model of `c` and change detection, on a tree of the map.
void configureTree(octomap::OcTree& tree, const MapConfig& c) {
  tree.setProbHit(c.prob_hit);
  tree.setProbMiss(c.prob_miss);
  tree.setClampingThresMin(c.clamping_min);
  tree.setClampingThresMax(c.clamping_max);
  tree.setOccupancyThres(0.5);
  tree.enableChangeDetection(true);
}

}  // namespace

OccupancyMap::OccupancyMap(const MapConfig& config) : config_(config) {
  checkConfig(config_);
  tree_ = std::make_unique<octomap::OcTree>(config_.resolution);
  configureTree(*tree_, config_);

  // The grid spans the keys of the cells that meet the box (half-open at the top).
  const double res = config_.resolution;
  std::array<std::uint16_t, 3> key_min{};
  std::array<int, 3> size{};
  for (int a = 0; a < 3; ++a) {
    // In double: OctoMap's float coordToKey may be off by one at exact cell boundaries.
    const double lo = std::floor(config_.workspace_min[a] / res + 1e-9);
    const double hi = std::ceil(config_.workspace_max[a] / res - 1e-9);
    key_min[static_cast<std::size_t>(a)] = static_cast<std::uint16_t>(lo + 32768.0);
    size[static_cast<std::size_t>(a)] = static_cast<int>(hi - lo);
  }
  grid_ = DenseGrid(key_min, size, res, config_.workspace_min, config_.workspace_max);
  mark_.assign(static_cast<std::size_t>(grid_.numCells()), 0);

  if (config_.safe_radius > 0) {
    const float free_value = tree_->getClampingThresMinLog();
    for (int i = 0; i < grid_.numCells(); ++i) {
      const CellIndex c = grid_.unravel(i);
      if ((grid_.cellCenter(c) - config_.safe_center).norm() > config_.safe_radius) continue;
      const auto k = grid_.key(c);
      tree_->setNodeValue(octomap::OcTreeKey(k[0], k[1], k[2]), free_value, true);
    }
    tree_->updateInnerOccupancy();
    collectChanges();
  }
  initial_unknown_ = grid_.volume(VoxelState::kUnknown);
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

VoxelState OccupancyMap::nodeState(const octomap::OcTreeNode* node) const {
  if (node == nullptr) return VoxelState::kUnknown;
  return tree_->isNodeOccupied(node) ? VoxelState::kOccupied : VoxelState::kFree;
}

VoxelState OccupancyMap::octreeState(const std::uint16_t key[3]) const {
  return nodeState(tree_->search(octomap::OcTreeKey(key[0], key[1], key[2])));
}

std::vector<VoxelChange> OccupancyMap::collectChanges() {
  std::vector<VoxelChange> changes;
  for (auto it = tree_->changedKeysBegin(); it != tree_->changedKeysEnd(); ++it) {
    const octomap::OcTreeKey& k = it->first;
    const std::uint16_t key[3] = {k[0], k[1], k[2]};
    CellIndex c;
    if (!grid_.cellOfKey(key, c)) continue;
    const int li = grid_.linear(c.x, c.y, c.z);
    const VoxelState s = nodeState(tree_->search(k));
    if (s == grid_.state(li)) continue;
    grid_.set(li, s);
    changes.push_back(VoxelChange{{key[0], key[1], key[2]}, s});
  }
  tree_->resetChangeDetection();
  std::sort(changes.begin(), changes.end(), [](const VoxelChange& a, const VoxelChange& b) {
    return std::make_tuple(a.key[2], a.key[1], a.key[0]) <
           std::make_tuple(b.key[2], b.key[1], b.key[0]);
  });
  return changes;
}

std::vector<VoxelChange> OccupancyMap::integrateScan(const Scan& scan, int threads) {
  TAUEX_CHECK(scan.endpoints.size() == scan.outcomes.size(), ErrorCode::kInvalidArgument,
              "scan.outcomes", "needs one outcome per endpoint");
  TAUEX_CHECK(scan.origin.allFinite(), ErrorCode::kInvalidArgument, "scan.origin",
              "must be finite");
  const std::size_t rays = scan.endpoints.size();
  for (std::size_t r = 0; r < rays; ++r) {
    TAUEX_CHECK(scan.outcomes[r] == RayOutcome::kNoReturn || scan.endpoints[r].allFinite(),
                ErrorCode::kInvalidArgument, "scan.endpoints[" + std::to_string(r) + "]",
                "must be finite");
  }
  // Marks the cells the rays [begin, end) cross (1) or end in with a hit (2), listing each in
  // the order first touched.
  const auto march = [&](std::size_t begin, std::size_t end, std::vector<std::uint8_t>& mark,
                         std::vector<int>& touched) {
    touched.clear();
    for (std::size_t r = begin; r < end; ++r) {
      if (scan.outcomes[r] == RayOutcome::kNoReturn) continue;
      const Vec3& p = scan.endpoints[r];
      CellIndex end_cell;
      const int end_linear =
          grid_.cellOf(p, end_cell) ? grid_.linear(end_cell.x, end_cell.y, end_cell.z) : -1;
      grid_.traverse(scan.origin, p - scan.origin, 0.0, 1.0, [&](int li, double, double) {
        if (li == end_linear) return false;  // the endpoint's cell is not crossed
        auto& m = mark[static_cast<std::size_t>(li)];
        if (m == 0) {
          m = 1;
          touched.push_back(li);
        }
        return true;
      });
      if (scan.outcomes[r] == RayOutcome::kHit && end_linear >= 0) {
        auto& m = mark[static_cast<std::size_t>(end_linear)];
        if (m == 0) touched.push_back(end_linear);
        m = 2;
      }
    }
  };
  if (threads <= 1) {
    march(0, rays, mark_, touched_);
  } else {
    // Two halves at once; then the cells only the second touched follow the first's, in its
    // order, and a cell either ends a hit in is a hit: the marks and order of one march.
    mark_second_.resize(mark_.size(), 0);
    parallelFor(2, threads, [&](std::size_t half) {
      if (half == 0) march(0, rays / 2, mark_, touched_);
      if (half == 1) march(rays / 2, rays, mark_second_, touched_second_);
    });
    for (const int li : touched_second_) {
      auto& m = mark_[static_cast<std::size_t>(li)];
      auto& second = mark_second_[static_cast<std::size_t>(li)];
      if (m == 0) touched_.push_back(li);
      m = std::max(m, second);
      second = 0;
    }
  }
  const bool above_touched = inner_current_ && g_incremental_inner.load(std::memory_order_relaxed);
  const int levels = static_cast<int>(tree_->getTreeDepth());
  paths_.clear();
  for (const int li : touched_) {
    const auto k = grid_.key(grid_.unravel(li));
    const octomap::OcTreeKey key(k[0], k[1], k[2]);
    tree_->updateNode(key, mark_[static_cast<std::size_t>(li)] == 2, true);
    mark_[static_cast<std::size_t>(li)] = 0;
    if (above_touched) paths_.push_back(childPath(key, levels));
  }
  if (above_touched) {
    // The inner nodes above the touched cells, bottom-up, to the largest of their children's.
    if (!paths_.empty() && tree_->getRoot() != nullptr) {
      std::sort(paths_.begin(), paths_.end());
      updateInnerRecurs(*tree_, tree_->getRoot(), levels - 1, paths_, 0, paths_.size());
    }
  } else {
    tree_->updateInnerOccupancy();
    inner_current_ = true;
  }
  return collectChanges();
}

void OccupancyMap::setIncrementalInnerUpdate(bool on) {
  g_incremental_inner.store(on);
}

std::vector<VoxelChange> OccupancyMap::applyChanges(const std::vector<VoxelChange>& changes) {
  for (const VoxelChange& ch : changes) {
    CellIndex c;
    TAUEX_CHECK(grid_.cellOfKey(ch.key, c), ErrorCode::kInvalidArgument, "changes.key",
                "lies outside the workspace grid");
    if (ch.state == VoxelState::kUnknown) continue;
    const float value = ch.state == VoxelState::kOccupied ? tree_->getClampingThresMaxLog()
                                                          : tree_->getClampingThresMinLog();
    tree_->setNodeValue(octomap::OcTreeKey(ch.key[0], ch.key[1], ch.key[2]), value, true);
  }
  tree_->updateInnerOccupancy();
  return collectChanges();
}

std::vector<VoxelChange> OccupancyMap::snapshot() const {
  std::vector<VoxelChange> out;
  for (int i = 0; i < grid_.numCells(); ++i) {
    const VoxelState s = grid_.state(i);
    if (s == VoxelState::kUnknown) continue;
    const auto k = grid_.key(grid_.unravel(i));
    out.push_back(VoxelChange{{k[0], k[1], k[2]}, s});
  }
  return out;
}

double OccupancyMap::workspaceVolume() const {
  return (config_.workspace_max - config_.workspace_min).prod();
}

MapVolumes OccupancyMap::volumes() const {
  MapVolumes v;
  v.free = grid_.volume(VoxelState::kFree);
  v.occupied = grid_.volume(VoxelState::kOccupied);
  v.unknown = workspaceVolume() - v.free - v.occupied;
  v.explored = initial_unknown_ - v.unknown;
  return v;
}

void OccupancyMap::writeBinary(const std::string& path) const {
  TAUEX_CHECK(tree_->writeBinaryConst(path), ErrorCode::kIoError, path,
              "cannot write the .bt file");
}

void OccupancyMap::writeFull(const std::string& path) const {
  TAUEX_CHECK(tree_->write(path), ErrorCode::kIoError, path, "cannot write the .ot file");
}

OccupancyMap OccupancyMap::read(const std::string& path, const MapConfig& config) {
  OccupancyMap map(config);
  TAUEX_CHECK(std::ifstream(path).good(), ErrorCode::kIoError, path, "cannot open the file");
  std::unique_ptr<octomap::OcTree> tree;
  const auto dot = path.find_last_of('.');
  const std::string ext = dot == std::string::npos ? "" : path.substr(dot);
  if (ext == ".bt") {
    tree = std::make_unique<octomap::OcTree>(config.resolution);
    TAUEX_CHECK(tree->readBinary(path), ErrorCode::kParseError, path, "not an OctoMap .bt file");
  } else if (ext == ".ot") {
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(path));
    TAUEX_CHECK(any != nullptr, ErrorCode::kParseError, path, "not an OctoMap .ot file");
    auto* as_octree = dynamic_cast<octomap::OcTree*>(any.get());
    TAUEX_CHECK(as_octree != nullptr, ErrorCode::kParseError, path,
                "holds a " + any->getTreeType() + ", not an OcTree");
    any.release();
    tree.reset(as_octree);
  } else {
    throw Error(ErrorCode::kInvalidArgument, path, "needs the extension .bt or .ot");
  }
  TAUEX_CHECK(std::abs(tree->getResolution() - config.resolution) < 1e-9,
              ErrorCode::kInvalidArgument, "resolution",
              "the file's resolution " + std::to_string(tree->getResolution()) +
                  " m differs from the configured " + std::to_string(config.resolution) + " m");
  configureTree(*tree, config);
  map.tree_ = std::move(tree);
  map.inner_current_ = false;  // a file's inner nodes are refreshed on the first scan
  for (int i = 0; i < map.grid_.numCells(); ++i) {
    map.grid_.set(i, map.octreeState(map.grid_.key(map.grid_.unravel(i)).data()));
  }
  return map;
}

}  // namespace tauex::map
