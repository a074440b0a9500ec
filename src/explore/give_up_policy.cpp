#include "harmex/explore/give_up_policy.hpp"

#include <algorithm>
#include <cmath>

#include "harmex/explore/planning_grid.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::explore {

namespace {

// Frontier cells 6-connected (4 in 2D) to `seed` through frontier cells, within radius_m.
std::vector<map::CellIndex> connected_frontier(const map::DenseGrid& grid,
                                               const map::CellIndex& seed, double radius_m) {
  std::vector<map::CellIndex> out{seed};
  std::vector<std::uint8_t> seen(grid.size(), 0);
  seen[grid.linear(seed)] = 1;
  const double r2 = std::pow(radius_m / grid.cell_m(), 2);
  for (std::size_t head = 0; head < out.size(); ++head) {
    for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
      const map::CellIndex m = out[head] + map::kFaceNeighbours[i];
      if (!grid.contains(m) || seen[grid.linear(m)]) continue;
      seen[grid.linear(m)] = 1;
      if ((m - seed).squaredNorm() > r2 || !map::is_frontier(grid, m)) continue;
      out.push_back(m);
    }
  }
  return out;
}

}  // namespace

GiveUpPolicy::GiveUpPolicy(int max_arrivals, double radius_m)
    : max_arrivals_(max_arrivals), radius_m_(radius_m) {}

void GiveUpPolicy::record_arrival(const map::DenseGrid& grid, const map::CellIndex& target) {
  ++arrivals_[grid.linear(target)];
}

int GiveUpPolicy::arrivals_at(const map::DenseGrid& grid, const map::CellIndex& cell) const {
  const auto it = arrivals_.find(grid.linear(cell));
  return it == arrivals_.end() ? 0 : it->second;
}

void GiveUpPolicy::apply(map::DenseGrid& grid) {
  bool walled_more = false;
  for (auto& [cell_linear, n] : arrivals_) {
    if (n < max_arrivals_) continue;
    n = 0;
    const map::CellIndex c = grid.unlinear(cell_linear);
    if (!map::is_frontier(grid, c)) continue;
    // Giving up a frontier cell treats the unknown beyond it as solid: the free cell stays
    // free (and traversable) but no longer draws the planner.
    for (const auto& g : connected_frontier(grid, c, radius_m_)) {
      ++given_up_;
      for (int i = 0; i < map::num_face_neighbours(grid); ++i) {
        const map::CellIndex m = g + map::kFaceNeighbours[i];
        if (grid.contains(m) && grid.state(m) == map::CellState::kUnknown) {
          walled_off_.push_back(m);
        }
      }
    }
    walled_more = true;
  }
  if (walled_more) wall_off(grid, walled_off_);
}

bool GiveUpPolicy::stuck(const Eigen::Vector3d& here, bool on_course, double cell_m) {
  recent_.push_back(here);
  if (recent_.size() > static_cast<std::size_t>(kStuckScans)) recent_.pop_front();
  if (!on_course || recent_.size() < static_cast<std::size_t>(kStuckScans)) return false;
  double spread = 0.0;
  for (const auto& q : recent_) spread = std::max(spread, (q - recent_.front()).norm());
  if (spread >= 2.0 * cell_m) return false;
  recent_.clear();
  return true;
}

}  // namespace harmex::explore
