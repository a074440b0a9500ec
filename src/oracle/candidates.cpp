#include "harmex/oracle/candidates.hpp"

#include <cmath>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::oracle {

void CandidateParams::validate() const {
  if (!(std::isfinite(view_spacing_m) && view_spacing_m > 0.0)) {
    throw InvalidArgument("candidates.view_spacing_m: must be a finite number > 0");
  }
  if (clearance_cells < 0) {
    throw InvalidArgument("candidates.clearance_cells: must be >= 0, got " +
                          std::to_string(clearance_cells));
  }
  if (!(std::isfinite(yaw_step_deg) && yaw_step_deg > 0.0 && yaw_step_deg <= 360.0)) {
    throw InvalidArgument("candidates.yaw_step_deg: must be in (0, 360]");
  }
  if (pitches_deg.empty()) throw InvalidArgument("candidates.pitches_deg: must not be empty");
  for (double p : pitches_deg) {
    if (!(std::isfinite(p) && p >= -90.0 && p <= 90.0)) {
      throw InvalidArgument("candidates.pitches_deg: every pitch must be in [-90, 90]");
    }
  }
}

std::vector<double> candidate_yaws_deg(const CandidateParams& params) {
  std::vector<double> out;
  // Counted, not accumulated, so that 12 steps of 30 degrees are exactly 0, 30, ..., 330.
  for (int k = 0;; ++k) {
    const double yaw = k * params.yaw_step_deg;
    if (yaw >= 360.0 - 1e-9) break;
    out.push_back(yaw);
  }
  return out;
}

std::vector<double> candidate_pitches_deg(const CandidateParams& params, bool is_2d) {
  if (is_2d) return {0.0};
  return params.pitches_deg;
}

bool is_clear_cell(const sim::GroundTruth& truth, const Eigen::Vector3i& k, int clearance_cells) {
  const int r = clearance_cells;
  const int rz = truth.is_2d() ? 0 : r;
  const Eigen::Vector3i lo = truth.min_index();
  const Eigen::Vector3i hi = lo + truth.dims() - Eigen::Vector3i::Ones();
  for (int dz = -rz; dz <= rz; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        const Eigen::Vector3i n = k + Eigen::Vector3i(dx, dy, dz);
        const bool outside = (n.array() < lo.array()).any() || (n.array() > hi.array()).any();
        if (outside || (truth.flags(n) & sim::GroundTruth::kSolid) != 0) return false;
      }
    }
  }
  return true;
}

std::vector<ViewPose> candidate_views(const sim::GroundTruth& truth, const Eigen::Vector3d& start_m,
                                      const CandidateParams& params) {
  params.validate();
  if (!start_m.allFinite()) throw InvalidArgument("candidates: the start has a NaN");
  const double s = params.view_spacing_m;
  const Eigen::AlignedBox3d box = truth.grid_box();
  // Lattice steps from the start that reach the grid's box on each side.
  Eigen::Vector3i lo, hi;
  for (int a = 0; a < 3; ++a) {
    lo[a] = static_cast<int>(std::floor((box.min()[a] - start_m[a]) / s));
    hi[a] = static_cast<int>(std::ceil((box.max()[a] - start_m[a]) / s));
  }
  if (truth.is_2d()) lo.z() = hi.z() = 0;
  const std::vector<double> yaws = candidate_yaws_deg(params);
  const std::vector<double> pitches = candidate_pitches_deg(params, truth.is_2d());

  std::vector<ViewPose> out;
  std::vector<std::uint8_t> taken(truth.num_cells(), 0);  // one position per cell
  const Eigen::Vector3i& gmin = truth.min_index();
  const Eigen::Vector3i& dims = truth.dims();
  for (int k = lo.z(); k <= hi.z(); ++k) {
    for (int j = lo.y(); j <= hi.y(); ++j) {
      for (int i = lo.x(); i <= hi.x(); ++i) {
        const Eigen::Vector3d p = start_m + s * Eigen::Vector3d(i, j, k);
        const Eigen::Vector3i cell = truth.index_of(p);
        if ((truth.flags(cell) & sim::GroundTruth::kReachable) == 0) continue;
        const Eigen::Vector3i g = cell - gmin;
        const std::size_t lin = (static_cast<std::size_t>(g.z()) * dims.y() + g.y()) * dims.x() +
                                static_cast<std::size_t>(g.x());
        if (taken[lin] != 0) continue;
        if (!is_clear_cell(truth, cell, params.clearance_cells)) continue;
        taken[lin] = 1;
        Eigen::Vector3d position = truth.center(cell);
        if (truth.is_2d()) position.z() = start_m.z();  // the explorer's plane
        for (double pitch : pitches) {
          for (double yaw : yaws) out.push_back({position, cell, yaw, pitch});
        }
      }
    }
  }
  return out;
}

}  // namespace harmex::oracle
