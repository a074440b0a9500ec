// How the loop stops looping on a frontier it cannot clear. A frontier cell reached often
// enough without being cleared (no camera pose can see past it) is given up: the frontier
// cells connected to it nearby are given up with it, and the unknown cells beyond them are
// walled off for planning from then on, so the planner is no longer drawn there. A course
// that keeps the camera within a cell or two for several scans (caught in a corner) counts
// as an arrival at its target.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <deque>
#include <map>
#include <optional>
#include <vector>

#include "harmex/map/dense_grid.hpp"

namespace harmex::explore {

class GiveUpPolicy {
 public:
  /// max_arrivals: arrivals at a cell that stays a frontier before it is given up;
  /// radius_m: the frontier cells connected to it within this distance go with it.
  GiveUpPolicy(int max_arrivals, double radius_m);

  /// The camera reached `target` (the end of its course, or stuck on the way).
  void record_arrival(const map::DenseGrid& grid, const map::CellIndex& target);
  /// Arrivals at `cell` since it was last considered for giving up.
  int arrivals_at(const map::DenseGrid& grid, const map::CellIndex& cell) const;

  /// Gives up every frontier cell of `grid` reached max_arrivals times and walls off the
  /// unknown beyond, in `grid` too.
  void apply(map::DenseGrid& grid);

  /// The unknown cells treated as solid (pass to planning_grid).
  const std::vector<map::CellIndex>& walled_off() const { return walled_off_; }
  /// Frontier cells given up so far.
  std::size_t given_up_cells() const { return given_up_; }

  /// Watches the scan positions of a course: true (and forgets them) once the last
  /// kStuckScans lie within two cells of the first of them.
  bool stuck(const Eigen::Vector3d& here, bool on_course, double cell_m);

 private:
  static constexpr int kStuckScans = 8;
  int max_arrivals_;
  double radius_m_;
  std::map<std::size_t, int> arrivals_;  ///< frontier cell (linear index) -> arrivals
  std::vector<map::CellIndex> walled_off_;
  std::size_t given_up_ = 0;
  std::deque<Eigen::Vector3d> recent_;  ///< the last scan positions
};

}  // namespace harmex::explore
