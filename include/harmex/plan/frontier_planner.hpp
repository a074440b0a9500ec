// The paper's baseline (section III-B.1 and VII-A): frontier-based exploration as an
// information-gain search. N camera poses are hypothesised at random in the known free
// space reachable from the sensor; each is scored by the number of distinct frontier cells
// it would see, found by casting W x H rays through the camera's field of view ("for N poses
// it must perform N * W * H raytracing operations"); the best pose is reached by A* over the
// occupancy grid. If no pose sees a frontier it falls back to the nearest frontier
// (Yamauchi), so it never stalls while a reachable frontier is left. The loop replans at
// every scan, so the pose chosen last time is scored again as one more candidate, and wins
// ties: the robot keeps its goal until a fresh pose would see strictly more. A sensor
// whose own cell is a frontier stays (stay_path) and looks at that cell's unknown side.
//
// Visibility: a ray walks the grid from the camera out to max_range_m and stops at the first
// occupied or unknown cell (it cannot see through an obstacle, nor past the first unknown
// cell: what lies there is unknown). Every frontier cell it passes counts, including the
// last free cell before the unknown one (that cell is a frontier by definition, since the
// walk steps through faces). The frontier cells seen are counted once per pose.
//
// In a 2D grid (grid.is_2d()) poses lie in the plane with pitch 0, and the camera sees the
// plane through the one horizontal row of its image, so a pose casts rays_w rays.
//
// Planning ops (Table I): the rays cast by all candidates, N * W * H, the paper's count ("for
// N poses it must perform N * W * H raytracing operations"; its A* is "negligible" and left
// out). The grid cells those rays visit (PlanResult::planning_cell_steps) and the A*
// expansions (and the wavefront's, on a fallback: PlanResult::search_expansions) are kept
// beside it.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "harmex/plan/nearest_frontier_planner.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::plan {

/// Defaults: 25 candidates of 32 x 24 rays (the 128 x 96 image sampled every 4th pixel,
/// about 2 deg apart at 65 deg hfov, 0.17 m at 5 m: finer than a 0.2 m cell), 19,200 rays a
/// plan (on paper_room_51 their ray-cell visits were 0.41 M a plan on average over a run).
/// Table I's 51 x 10^6 planning ops over 130 scans are 3.9 x 10^5 rays a plan: two poses of
/// the paper's 512 x 384 pixels (configs/paper.yaml sets that: on paper_room 0.31 s a plan
/// against the default's 8 ms).
struct FrontierPlannerParams {
  int candidates = 25;           ///< N: poses hypothesised per plan
  int rays_w = 32;               ///< W: rays across the image
  int rays_h = 24;               ///< H: rays down the image (unused in a 2D grid)
  double min_pitch_deg = -60.0;  ///< candidate pitch is uniform in [min, max] (3D only)
  double max_pitch_deg = 60.0;
  /// Score the pose chosen by the previous plan again, as one more candidate that wins
  /// ties, until it is reached: the loop replans at every scan (every scan_spacing_m), and
  /// a fresh random draw alone would send the robot somewhere else each time.
  bool keep_goal = true;
  /// Throws InvalidArgument naming the field.
  void validate() const;
};

/// What scoring one pose did.
struct PoseScore {
  int frontier_cells = 0;            ///< distinct frontier cells seen
  std::uint64_t rays = 0;            ///< rays cast (the planning ops)
  std::uint64_t cells_visited = 0;   ///< grid cells the rays visited
  std::vector<map::CellIndex> seen;  ///< the distinct frontier cells, in linear order
};

class FrontierPlanner : public Planner {
 public:
  /// Throws InvalidArgument for bad params or config (intrinsics, max_range_m).
  explicit FrontierPlanner(const PlannerConfig& config, const FrontierPlannerParams& params = {});

  std::string name() const override { return "frontier"; }
  PlanResult plan(const PlanRequest& request) override;

  /// The number of distinct frontier cells a camera at `position` looking along (yaw, pitch)
  /// would see in `grid` (pitch is ignored in a 2D grid, where the position's height is
  /// too). Fills `stats` if given.
  int score(const map::DenseGrid& grid, const Eigen::Vector3d& position, double yaw_deg,
            double pitch_deg, PoseScore* stats = nullptr) const;

  const FrontierPlannerParams& params() const { return params_; }
  const PlannerConfig& config() const { return config_; }

 private:
  /// Per-plan scratch: a stamp per cell so that each pose counts a cell once in O(1).
  struct Scratch {
    std::vector<std::uint32_t> stamp;
    std::uint32_t current = 0;
    std::vector<std::size_t> seen;  ///< linear indices of the frontier cells seen
    std::uint64_t visited = 0;      ///< cells the last pose's rays visited
    std::uint64_t rays = 0;         ///< rays the last pose cast
  };
  int score_impl(const map::DenseGrid& grid, const Eigen::Vector3d& position, double yaw_deg,
                 double pitch_deg, const std::vector<std::uint8_t>* frontier_mask, Scratch& scratch,
                 PoseScore* stats) const;

  PlannerConfig config_;
  FrontierPlannerParams params_;
  std::vector<Eigen::Vector3d> rays_3d_;  ///< unit ray directions, camera optical frame
  std::vector<Eigen::Vector3d> rays_2d_;  ///< the horizontal row, for 2D grids
  struct Goal {
    map::CellIndex cell;
    double yaw_deg = 0.0;
    double pitch_deg = 0.0;
  };
  std::mt19937_64 rng_;
  std::optional<Goal> goal_;  ///< the pose the last plan went for
  NearestFrontierPlanner fallback_;
};

}  // namespace harmex::plan
