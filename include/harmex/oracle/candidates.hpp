// The offline oracle's candidate views (design/exploration-planners.md, "An offline oracle
// for a known world"): camera poses on a lattice over the true world's reachable free
// space, every position with a fan of yaws and pitches, from which the set cover picks.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "harmex/sim/ground_truth.hpp"

namespace harmex::oracle {

struct CandidateParams {
  /// Lattice spacing (m) of the view positions, anchored at the start: the positions are the
  /// cells holding start + view_spacing_m * (i, j, k).
  double view_spacing_m = 0.5;
  /// A view's cell has no solid cell and no cell outside the grid within this many cells
  /// (Chebyshev distance; in the plane in 2D): the camera stands clear of walls.
  int clearance_cells = 1;
  /// Yaws 0, yaw_step_deg, ... below 360 (degrees about world +z from +x).
  double yaw_step_deg = 30.0;
  /// Pitches up from the horizontal (degrees, each in [-90, 90]); a 2D world uses 0 only.
  std::vector<double> pitches_deg = {-30.0, 0.0, 30.0};
  /// Throws InvalidArgument naming the field ("candidates.view_spacing_m: ...").
  void validate() const;
};

/// One camera pose.
struct ViewPose {
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  Eigen::Vector3i cell = Eigen::Vector3i::Zero();  ///< the ground truth's lattice index
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
};

/// The reachable cells on the lattice through `start_m` that are clear_cells clear of
/// solids, each as its cell centre (in 2D at the start's height: the explorer's plane), in
/// lattice order (z, then y, then x), every one with each pitch (outer) and yaw (inner).
std::vector<ViewPose> candidate_views(const sim::GroundTruth& truth, const Eigen::Vector3d& start_m,
                                      const CandidateParams& params);

/// The yaws and pitches every candidate position takes (2D: pitch 0 only).
std::vector<double> candidate_yaws_deg(const CandidateParams& params);
std::vector<double> candidate_pitches_deg(const CandidateParams& params, bool is_2d);

/// True if no solid cell and no cell outside the grid lies within `clearance_cells` of
/// lattice cell k (in its layer in 2D).
bool is_clear_cell(const sim::GroundTruth& truth, const Eigen::Vector3i& k, int clearance_cells);

}  // namespace harmex::oracle
