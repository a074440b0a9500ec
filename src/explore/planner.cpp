#include "harmex/explore/planner.hpp"

#include "harmex/core/error.hpp"
#include "harmex/explore/frontier_planner.hpp"
#include "harmex/explore/harmonic_planner.hpp"
#include "harmex/explore/nearest_frontier_planner.hpp"

namespace harmex::explore {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kPath:
      return "path";
    case PlanStatus::kNoFrontier:
      return "no_frontier";
    case PlanStatus::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

std::vector<std::string> planner_names() { return {"harmonic", "frontier", "nearest-frontier"}; }

std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerConfig& config) {
  if (name == "harmonic") return std::make_unique<HarmonicPlanner>();
  if (name == "frontier") return std::make_unique<FrontierPlanner>(config);
  if (name == "nearest-frontier") return std::make_unique<NearestFrontierPlanner>(config);
  std::string known;
  for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgument("unknown planner '" + name + "', expected one of: " + known);
}

}  // namespace harmex::explore
