#include "harmex/sim/start_poses.hpp"

#include <cmath>
#include <numeric>
#include <random>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"

namespace harmex::sim {

void StartDrawParams::validate() const {
  if (count < 1) throw InvalidArgument("starts: count must be >= 1, got " + std::to_string(count));
  if (!(std::isfinite(clearance_m) && clearance_m >= 0.0)) {
    throw InvalidArgument("starts: clearance_m must be a finite number >= 0");
  }
}

namespace {

// True if no solid cell and no cell outside the grid has its centre within `clearance_m`
// of cell k's centre (in the plane of k in 2D).
bool is_clear(const GroundTruth& truth, const Eigen::Vector3i& k, double clearance_m) {
  const double res = truth.resolution_m();
  const int r = static_cast<int>(std::floor(clearance_m / res + 1e-9));
  const int rz = truth.is_2d() ? 0 : r;
  const Eigen::Vector3i lo = truth.min_index();
  const Eigen::Vector3i hi = lo + truth.dims() - Eigen::Vector3i::Ones();
  for (int dz = -rz; dz <= rz; ++dz) {
    for (int dy = -r; dy <= r; ++dy) {
      for (int dx = -r; dx <= r; ++dx) {
        if (res * res * (dx * dx + dy * dy + dz * dz) > clearance_m * clearance_m + 1e-12) continue;
        const Eigen::Vector3i n = k + Eigen::Vector3i(dx, dy, dz);
        const bool outside = (n.array() < lo.array()).any() || (n.array() > hi.array()).any();
        if (outside || (truth.flags(n) & GroundTruth::kSolid) != 0) return false;
      }
    }
  }
  return true;
}

}  // namespace

std::vector<Eigen::Vector3i> start_candidates(const GroundTruth& truth, double clearance_m) {
  std::vector<Eigen::Vector3i> out;
  const Eigen::Vector3i& lo = truth.min_index();
  const Eigen::Vector3i& d = truth.dims();
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const Eigen::Vector3i k = lo + Eigen::Vector3i(x, y, z);
        if ((truth.flags(k) & GroundTruth::kReachable) == 0) continue;
        if (is_clear(truth, k, clearance_m)) out.push_back(k);
      }
    }
  }
  return out;
}

std::vector<StartPose> draw_start_poses(const GroundTruth& truth, const StartDrawParams& params) {
  params.validate();
  std::vector<Eigen::Vector3i> cells = start_candidates(truth, params.clearance_m);
  if (cells.empty()) {
    throw InvalidArgument("starts: no reachable free cell is " +
                          std::to_string(params.clearance_m) +
                          " m (clearance_m) clear of every solid");
  }
  std::mt19937_64 rng(params.seed);
  std::vector<StartPose> out;
  // A partial Fisher-Yates shuffle: the first i cells are the draws so far.
  std::size_t used = 0;
  for (int i = 0; i < params.count; ++i) {
    if (used == cells.size()) used = 0;  // every candidate drawn: start a fresh round
    const std::size_t j = used + uniform_below(rng, cells.size() - used);
    std::swap(cells[used], cells[j]);
    StartPose pose;
    pose.position = truth.center(cells[used]);
    // Hundredths of a degree: exact in every table and command line that shows it.
    pose.yaw_deg = std::floor(36000.0 * uniform_unit(rng)) / 100.0;
    pose.pitch_deg = 0.0;
    out.push_back(pose);
    ++used;
  }
  return out;
}

}  // namespace harmex::sim
