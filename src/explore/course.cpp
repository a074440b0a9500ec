#include "harmex/explore/course.hpp"

#include <algorithm>

#include "harmex/map/frontier.hpp"
#include "harmex/plan/path_utils.hpp"

namespace harmex::explore {

Course Course::from_plan(const plan::PlanResult& plan, const map::DenseGrid& grid) {
  Course c{plan.path,    plan.goal_view_direction, plan.target,
           std::nullopt, plan.target_cluster,      plan.replan_seen_fraction};
  if (plan.target) {
    c.aim = grid.center(*plan.target) + grid.cell_m() * plan::into_unknown(grid, *plan.target);
  }
  return c;
}

bool Course::still_good(const map::DenseGrid& grid) const {
  if (path.size() <= 1 || !plan::path_is_free(grid, path)) return false;
  // A course to a cluster goes to see the cluster, not its one target cell: it ends when
  // enough of the cluster is seen (FUEL's rule), the cell's own clearing aside.
  if (!target_cluster.empty()) return !cluster_seen(grid);
  return !target || map::is_frontier(grid, *target);
}

bool Course::cluster_seen(const map::DenseGrid& grid) const {
  if (target_cluster.empty()) return false;
  std::size_t seen = 0;
  for (const map::CellIndex& c : target_cluster) seen += map::is_frontier(grid, c) ? 0 : 1;
  return static_cast<double>(seen) >=
         replan_seen_fraction * static_cast<double>(target_cluster.size());
}

void Course::stand_off(double standoff_m) {
  path = plan::stop_short(path, *aim, standoff_m);
  const Eigen::Vector3d look = *aim - path.back();
  if (look.norm() > 1e-9) view = look.normalized();
}

Walk walk(const std::vector<Eigen::Vector3d>& path, double budget_m) {
  Walk w;
  if (path.empty()) {
    w.reached_end = true;
    return w;
  }
  Eigen::Vector3d here = path.front();
  for (std::size_t i = 1; i < path.size(); ++i) {
    const Eigen::Vector3d step = path[i] - here;
    const double len = step.norm();
    if (len < 1e-12) continue;
    w.direction = step / len;
    const double left = budget_m - w.travelled_m;
    if (len > left + 1e-9 || (len >= left - 1e-9 && i + 1 < path.size())) {
      // The budget runs out on this segment (or exactly at a vertex before the end).
      here += step * (std::clamp(left, 0.0, len) / len);
      w.travelled_m += std::clamp(left, 0.0, len);
      w.visited.push_back(here);
      w.remaining.push_back(here);
      w.remaining.insert(w.remaining.end(), path.begin() + static_cast<std::ptrdiff_t>(i),
                         path.end());
      return w;
    }
    here = path[i];
    w.travelled_m += len;
    w.visited.push_back(here);
  }
  w.reached_end = true;
  if (w.visited.empty()) w.visited.push_back(here);
  w.remaining = {here};
  return w;
}

}  // namespace harmex::explore
