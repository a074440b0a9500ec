#include "harmex/explore/explorer_params.hpp"

#include <cmath>

#include "harmex/core/error.hpp"

namespace harmex::explore {

void ExplorerParams::validate() const {
  map.validate();
  if (bounds.isEmpty() || !bounds.min().allFinite() || !bounds.max().allFinite()) {
    throw InvalidArgument("explorer: bounds are empty, inverted or not finite");
  }
  if (!(std::isfinite(scan_spacing_m) && scan_spacing_m > 0.0)) {
    throw InvalidArgument("explorer: scan_spacing_m must be positive");
  }
  if (max_scans < 1) throw InvalidArgument("explorer: max_scans must be at least 1");
  if (!(std::isfinite(time_limit_s) && time_limit_s >= 0.0)) {
    throw InvalidArgument("explorer: time_limit_s must be >= 0");
  }
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: robot_radius_m must be >= 0");
  }
  if (!(std::isfinite(give_up_radius_m) && give_up_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: give_up_radius_m must be >= 0");
  }
  if (max_arrivals_per_target < 1) {
    throw InvalidArgument("explorer: max_arrivals_per_target must be at least 1");
  }
  if (!(std::isfinite(view_standoff_m) && view_standoff_m >= 0.0)) {
    throw InvalidArgument("explorer: view_standoff_m must be >= 0");
  }
  if (!(std::isfinite(relocate_radius_m) && relocate_radius_m >= 0.0)) {
    throw InvalidArgument("explorer: relocate_radius_m must be >= 0");
  }
  if (snapshot_every < 0) throw InvalidArgument("explorer: snapshot_every must be >= 0");
}

}  // namespace harmex::explore
