#pragma once

#include <memory>
#include <string>
#include <vector>

#include <octomap/OcTree.h>

#include "tauex/core/events.hpp"
#include "tauex/core/types.hpp"
#include "tauex/map/dense_grid.hpp"

namespace tauex::map {

/// How one ray of a scan ended.
enum class RayOutcome : std::uint8_t {
  kHit = 0,           ///< hit the world at the endpoint: free before it, occupied at it
  kMaxRange = 1,      ///< nothing within max range: free up to the endpoint only
  kSelfOccluded = 2,  ///< blocked by the robot's own link at the endpoint: free before it only
  kNoReturn = 3,      ///< no usable reading (closer than the minimum range): ignored
};

/// One range scan in the world frame W: the sensor origin and, per ray, its endpoint [m] and
/// how it ended. endpoints.size() == outcomes.size().
struct Scan {
  Vec3 origin = Vec3::Zero();
  std::vector<Vec3> endpoints;
  std::vector<RayOutcome> outcomes;
};

/// The map's geometry and sensor model.
///
/// Occupancy semantics (OctoMap's log-odds model, its default parameters): a cell nobody has
/// observed is unknown (no octree node). A ray that passes through a cell is a miss
/// (log-odds += logit(prob_miss)), the cell at a hit endpoint is a hit (+= logit(prob_hit));
/// values are clamped to [logit(clamping_min), logit(clamping_max)] and a cell is occupied iff
/// its probability exceeds 0.5, free otherwise. So the first observation of a cell decides
/// its state (one hit → occupied, one miss → free), and later observations move it by
/// log-odds: a clamped free cell needs 3 hits to turn occupied and a clamped occupied cell 9
/// misses to turn free. Within one scan a cell that is both crossed and hit counts as hit only
/// (as OctoMap's insertPointCloud). The safe region and replayed changes are set to the clamping
/// bound of their state. Cells are only ever created inside the workspace box.
struct MapConfig {
  Vec3 workspace_min = Vec3::Zero();  ///< workspace box in W [m]
  Vec3 workspace_max = Vec3::Zero();  ///< [m]
  double resolution = 0.04;           ///< finest cell edge [m]
  Vec3 safe_center = Vec3::Zero();    ///< centre of the safe region ball in W [m]
  double safe_radius = 0.0;           ///< [m]; cells whose centre lies in the ball start free
  double prob_hit = 0.7;              ///< in (0.5, 1)
  double prob_miss = 0.4;             ///< in (0, 0.5)
  double clamping_min = 0.1192;       ///< in (0, 0.5)
  double clamping_max = 0.971;        ///< in (0.5, 1)
};

/// The exploration map: an OctoMap octree over the workspace box holding unknown, free and
/// occupied space, with exact volumes, per-update change sets, .bt/.ot files and a dense grid
/// mirror for fast read-only queries. Owned by one run; not thread-safe for writing, and
/// const readers must not overlap a write.
class OccupancyMap {
 public:
  /// A map of the workspace, all unknown except the safe region (free).
  /// \throws tauex::Error (invalid_parameter) naming the bad field of `config`.
  explicit OccupancyMap(const MapConfig& config);
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap&) = delete;
  OccupancyMap& operator=(const OccupancyMap&) = delete;

  const MapConfig& config() const { return config_; }
  double resolution() const { return config_.resolution; }

  /// Integrates a scan (see MapConfig for the semantics). Rays are marched through the grid
  /// cells (Amanatides–Woo); the parts outside the workspace box are ignored.
  /// \return the cells whose state changed, sorted by (z, y, x) key, with their new state
  ///         (found through OctoMap's change detection).
  /// On `threads` > 1 the rays are marched in two halves at once, with the same result.
  /// \throws tauex::Error (invalid_argument) if the scan's sizes differ or a point is not finite.
  std::vector<VoxelChange> integrateScan(const Scan& scan, int threads = 1);

  /// Sets each listed cell to its state (the clamping bound of the state; unknown cells are
  /// left alone). Replaying every change set of a run on a fresh map reproduces every cell's
  /// state (not its log-odds).
  /// \return the changes that took effect.
  /// \throws tauex::Error (invalid_argument) for a key outside the workspace grid.
  std::vector<VoxelChange> applyChanges(const std::vector<VoxelChange>& changes);

  /// Every known cell as a change from the all-unknown map (a snapshot for a new listener).
  std::vector<VoxelChange> snapshot() const;

  /// Volumes [m³] from the dense mirror, updated with every change: unknown + free + occupied =
  /// the workspace volume; explored = initially unknown volume that is no longer unknown.
  MapVolumes volumes() const;
  /// Volume of the workspace box [m³].
  double workspaceVolume() const;
  /// Volume unknown at the start (the workspace minus the safe region's cells) [m³].
  double initialUnknownVolume() const { return initial_unknown_; }

  /// State at a world point [m] (outside the workspace: unknown).
  VoxelState stateAt(const Vec3& p_W) const { return grid_.stateAt(p_W); }
  /// State of an octree key, read from the octree itself.
  VoxelState octreeState(const std::uint16_t key[3]) const;
  const DenseGrid& grid() const { return grid_; }
  const octomap::OcTree& octree() const { return *tree_; }

  /// Writes the maximum-likelihood tree (.bt, OctoMap's binary format).
  /// \throws tauex::Error (io_error).
  void writeBinary(const std::string& path) const;
  /// Writes the full tree with log-odds (.ot).
  /// \throws tauex::Error (io_error).
  void writeFull(const std::string& path) const;
  /// Reads a map written by writeBinary (.bt) or writeFull (.ot), chosen by the extension.
  /// `config` gives the workspace, safe region (for the explored volume) and sensor model.
  /// \throws tauex::Error (io_error, parse_error, or invalid_argument "resolution" when the
  ///         file's resolution differs from config.resolution).
  static OccupancyMap read(const std::string& path, const MapConfig& config);

  /// Whether integrateScan() refreshes only the inner nodes above the cells a scan touched
  /// (default) or every inner node of the tree, process-wide. Every node holds the same value
  /// either way: an inner node's occupancy is the largest of its children's, and the others'
  /// children did not change.
  static void setIncrementalInnerUpdate(bool on);

 private:
  VoxelState nodeState(const octomap::OcTreeNode* node) const;
  std::vector<VoxelChange> collectChanges();

  MapConfig config_;
  std::unique_ptr<octomap::OcTree> tree_;
  DenseGrid grid_;
  double initial_unknown_ = 0.0;
  std::vector<std::uint8_t> mark_;  ///< per-cell scratch for one scan (0 none, 1 miss, 2 hit)
  std::vector<int> touched_;
  std::vector<std::uint8_t> mark_second_;  ///< mark_ and touched_ of a second half of the rays
  std::vector<int> touched_second_;
  std::vector<std::uint64_t> paths_;  ///< scratch: the touched cells' child paths
  bool inner_current_ = true;         ///< every inner node holds its children's largest occupancy
};

}  // namespace tauex::map
