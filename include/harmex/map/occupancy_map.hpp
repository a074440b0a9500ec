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
  /// OctoMap's discretised insertion (OcTree::computeDiscreteUpdate, graph2tree -discretize):
  /// the beams whose end points fall in the same voxel are traced once, to that voxel's
  /// centre. Eq. (13) is applied as before (a voxel is updated at most once per scan, occupied
  /// winning over free, so the occupied voxels are the same); the free ones are those the
  /// rays to the centres pass. It traces about one ray per visible surface voxel whatever
  /// the image size: paper_room's first scan at 512 x 384 traces 469 of 196,608 beams (6 ms
  /// against 79 ms exact, build/bench/harmex_bench_scan). Off by default (and the paper's,
  /// section VI: "for each pixel in the depth image, a beam is cast") because its map is
  /// wrong in the walls: a ray to the centre of a voxel behind the surface enters it through
  /// a neighbouring wall voxel (the traversal steps one axis at a time) and clears that one,
  /// 34 voxels inside solids on that first scan at 128 x 96, 36 at 512 x 384, where the exact
  /// insertion's beams end just inside the surface. It explores worse: at 128 x 96, harmonic,
  /// each world's start, 1.36-1.96x the scans on maze, office, paper_room_51, pillars and
  /// two_floors (paper_room 95 against 132), leaving 0.01-0.15 % of the surface unmapped
  /// where the exact insertion mapped all of it.
  bool discretize = false;
  /// A beam clears a voxel only where its chord through the voxel is at least this fraction
  /// of the voxel's edge. OctoMap's traversal steps one axis at a time, so a beam through a
  /// voxel edge or corner visits one of the voxels it only touches, chosen by float rounding:
  /// the simulated camera at a cell centre, on grid-aligned walls, looks exactly through a
  /// wall's seam along a pixel diagonal, and its hits, pushed 1 mm into the surface
  /// (sim::kSurfaceBias_m), clip the solid voxels beside a corner. Both cleared wall voxels:
  /// cave seed 2, 3D, 6 of 22,936 solid voxels free, and the robot then drove into them.
  /// 0.01 (2 mm at 0.2 m) is above that push and far below any sensor's noise. 0 gives
  /// OctoMap's insertPointCloud exactly (graph2tree).
  double min_clear_chord_fraction = 0.01;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// What one integration did, or (OccupancyMap::integration_totals) all of them. `ops()` is
/// the paper's "integration ops" (Table I: "the approximate number of raytracing operations
/// used to fuse depth measurements"), counted as the paper's figures count them: one per
/// beam, i.e. per pixel of a depth image. Table I's per-scan figures, 18e6 / 90 = 2.0e5 and
/// 25e6 / 130 = 1.9e5, are the Bumblebee2's 512 x 384 = 1.97e5 pixels; a cell-step count
/// would be ten times that or more. The work OctoMap does is counted beside it: the rays it
/// traces (one per beam, or one per end voxel with MapParams::discretize) and the cells
/// those rays step through. OctoMap then merges the traced cells so that each cell is
/// updated once per scan (free_updates, occupied_updates: far fewer still, as neighbouring
/// beams share most cells).
struct IntegrationStats {
  std::uint64_t rays = 0;         ///< points offered, valid or not
  std::uint64_t skipped = 0;      ///< invalid depths (NaN, 0, inf): no beam
  std::uint64_t traced_rays = 0;  ///< rays traced: one per beam, or per end voxel (discretize)
  std::uint64_t ray_steps = 0;    ///< cells the traced rays step through, end cells included
  std::uint64_t free_updates = 0;
  std::uint64_t occupied_updates = 0;
  /// Beams inserted: every valid point, whether it ends in a hit or at max range.
  std::uint64_t rays_cast() const { return rays - skipped; }
  /// Table I's integration ops: rays cast.
  std::uint64_t ops() const { return rays_cast(); }
  IntegrationStats& operator+=(const IntegrationStats& other);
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
  /// With params().discretize, OctoMap's computeDiscreteUpdate (see MapParams::discretize).
  IntegrationStats integrate_cloud(const std::vector<Eigen::Vector3d>& points_world,
                                   const Eigen::Vector3d& origin, double max_range_m);

  CellState state_at(const Eigen::Vector3d& point) const;
  double resolution_m() const;
  const MapParams& params() const { return params_; }
  /// Table I's integration ops over every integration so far (integration_totals().ops()).
  std::uint64_t integration_ops() const { return integration_totals_.ops(); }
  /// Every integration's stats summed (copied with the map).
  const IntegrationStats& integration_totals() const { return integration_totals_; }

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
  IntegrationStats integration_totals_;
};

}  // namespace harmex::map
