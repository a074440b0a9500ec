// The offline oracle (design/exploration-planners.md, "An offline oracle for a known world";
// issue #18): on the true world, what no online explorer can beat by much. Candidate views
// on a lattice of the reachable free space (candidates.hpp), the surface cells each sees by
// ray casting with the world's camera (visibility.hpp), the fewest views that see the
// required share of the surface by integer programming (cover.hpp), and the shortest open
// tour from the start through them over geodesic free-space distances (tour.hpp).
//
// The tour is a feasible path, an upper bound on the best path that sees that much; choosing
// the fewest views and then touring them is not the joint optimum, so it is "the oracle's
// tour", not "the optimum". The LP bound bounds the number of views from below (of any view
// set from these candidates); the spanning tree bounds a tour through the chosen views.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "harmex/oracle/candidates.hpp"
#include "harmex/oracle/cover.hpp"
#include "harmex/oracle/tour.hpp"
#include "harmex/oracle/visibility.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sim/world_spec.hpp"

namespace harmex::oracle {

struct OracleParams {
  CandidateParams candidates;
  VisibilityParams visibility;
  CoverParams cover;
  TourParams tour;
  /// The explorer scans at its start pose before it moves: count what that scan sees as
  /// covered for free (so the start's yaw and pitch matter).
  bool start_scan = true;
  /// Throws InvalidArgument naming the field ("cover.time_limit_s: ...").
  void validate() const;
};

/// A chosen view, in tour order.
struct OracleView {
  ViewPose pose;
  std::size_t cells_seen = 0;  ///< observable surface cells it sees
  std::size_t new_cells = 0;   ///< of them, not seen by the start scan or an earlier view
  double path_m = 0.0;         ///< the tour's length from the start to it
};

struct OracleTimes {
  double candidates_s = 0.0;
  double visibility_s = 0.0;
  double cover_s = 0.0;
  double tour_s = 0.0;
  double total_s = 0.0;
};

struct OracleResult {
  std::size_t candidate_positions = 0;        ///< lattice cells that hold views
  std::size_t candidates = 0;                 ///< candidate views (positions x yaws x pitches)
  std::size_t candidates_seeing = 0;          ///< of them, those that see a surface cell
  std::size_t surface_cells = 0;              ///< the ground truth's observable surface
  std::size_t unobservable_cells = 0;         ///< surface cells no candidate (nor the start) sees
  std::vector<Eigen::Vector3i> unobservable;  ///< their lattice indices, in the grid's order
  std::size_t observable_cells = 0;           ///< surface_cells - unobservable_cells: the target
  std::size_t start_scan_cells = 0;           ///< target cells the start scan sees
  std::size_t covered_cells = 0;              ///< target cells the start scan and the views see
  CoverResult cover;                          ///< the set cover (its counts exclude the start scan)
  std::vector<OracleView> views;              ///< the chosen views in tour order
  double tour_length_m = 0.0;
  double tour_lower_bound_m = 0.0;          ///< spanning tree over the start and the views
  double nearest_neighbour_length_m = 0.0;  ///< the tour before 2-opt and Or-opt
  std::uint64_t rays_cast = 0;
  OracleTimes time;
};

/// Runs the oracle from `start` (in the truth's reachable free space; its pitch is taken as
/// 0 in a 2D world) with the world's camera. Throws InvalidArgument for bad params or a
/// start outside the reachable free space.
OracleResult run_oracle(const sim::World& world, const sim::GroundTruth& truth,
                        const sim::StartPose& start, const OracleParams& params);

}  // namespace harmex::oracle
