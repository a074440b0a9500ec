// The occupancy map (paper section VI): an OctoMap octree updated with the beam-based
// inverse sensor model, Eq. (12)-(13), log-odds l_occ = 0.85 (p_hit 0.7) and
// l_free = -0.4 (p_miss 0.4), with OctoMap's clamping.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "harmex/core/camera.hpp"

namespace octomap {
class OcTree;
}

namespace harmex::map {

/// The three states of a voxel (an explicit enum, never two booleans).
enum class CellState : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

const char* to_string(CellState s);

/// Occupancy map parameters; the defaults are the paper's and OctoMap's.
struct MapParams {
  double resolution_m = 0.2;         ///< leaf voxel edge
  double prob_hit = 0.7;             ///< Eq. (13) l_occ = logit(0.7) = 0.85
  double prob_miss = 0.4;            ///< Eq. (13) l_free = logit(0.4) = -0.4
  double clamp_min = 0.1192;         ///< OctoMap's lower clamping threshold (probability)
  double clamp_max = 0.971;          ///< OctoMap's upper clamping threshold (probability)
  double occupancy_threshold = 0.5;  ///< occupied above, free at or below

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// What one integration did. `ops` is the paper's "integration ops" (Table I: "the
/// approximate number of raytracing operations used to fuse depth measurements"): the cells
/// each beam's ray traversal steps through, its end cell included, summed over the beams.
/// OctoMap then merges the beams' cells so that each cell is updated once per scan
/// (free_updates, occupied_updates: far fewer, as neighbouring beams share most cells).
struct IntegrationStats {
  std::uint64_t rays = 0;
  std::uint64_t skipped = 0;  ///< invalid depths (NaN, 0, inf)
  std::uint64_t ray_steps = 0;
  std::uint64_t free_updates = 0;
  std::uint64_t occupied_updates = 0;
  std::uint64_t ops() const { return ray_steps; }
};

class OccupancyMap {
 public:
  explicit OccupancyMap(const MapParams& params = {});
  ~OccupancyMap();
  OccupancyMap(OccupancyMap&&) noexcept;
  OccupancyMap& operator=(OccupancyMap&&) noexcept;
  OccupancyMap(const OccupancyMap& other);
  OccupancyMap& operator=(const OccupancyMap& other);

  /// Loads a `.bt` (binary, max-likelihood) or `.ot` (full) OctoMap file. Throws IoError for
  /// a missing file and ParseError for a truncated or malformed one.
  static OccupancyMap load(const std::string& path);
  /// Writes `.bt` or `.ot` by extension (a `.bt` opens in octovis). Throws IoError.
  void save(const std::string& path) const;

  /// Integrates a depth image taken at T_world_camera. Invalid pixels (NaN, 0, inf) are
  /// skipped. Beams longer than max_range_m (<= 0: no limit) clear free space up to the
  /// range and mark nothing occupied, so a sensor should report depths beyond its range.
  IntegrationStats integrate_depth(const DepthImage& depth, const PinholeIntrinsics& intrinsics,
                                   const Eigen::Isometry3d& T_world_camera, double max_range_m);

  /// Integrates world-frame points seen from `origin`. Beams longer than max_range_m
  /// (max_range_m <= 0: no limit) clear free space up to the range, mark nothing occupied.
  IntegrationStats integrate_cloud(const std::vector<Eigen::Vector3d>& points_world,
                                   const Eigen::Vector3d& origin, double max_range_m);

  CellState state_at(const Eigen::Vector3d& point) const;
  double resolution_m() const;
  const MapParams& params() const { return params_; }
  std::uint64_t integration_ops() const { return integration_ops_; }

  /// Axis-aligned box of all known (free or occupied) leaves; false if the map is empty.
  bool known_bounds(Eigen::Vector3d& min, Eigen::Vector3d& max) const;

  std::size_t num_leaves() const;
  /// Centres of occupied leaves (pruned leaves are expanded to leaf resolution).
  std::vector<Eigen::Vector3d> occupied_centers() const;

  const octomap::OcTree& tree() const { return *tree_; }
  octomap::OcTree& tree() { return *tree_; }

 private:
  explicit OccupancyMap(std::unique_ptr<octomap::OcTree> tree);
  void apply_params();

  MapParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  std::uint64_t integration_ops_ = 0;
};

}  // namespace harmex::map
