#include "harmex/plan/make_planner.hpp"

#include "harmex/core/error.hpp"
#include "harmex/plan/nearest_frontier_planner.hpp"

namespace harmex::plan {

void PlannerParams::validate() const {
  harmonic.validate();
  frontier.validate();
  gain_field.validate();
  frontier_tour.validate();
}

std::vector<std::string> planner_names() {
  return {"harmonic", "frontier", "nearest-frontier", "gain-field", "frontier-tour"};
}

std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerConfig& config,
                                      const PlannerParams& params) {
  if (name == "harmonic") return std::make_unique<HarmonicPlanner>(params.harmonic);
  if (name == "frontier") return std::make_unique<FrontierPlanner>(config, params.frontier);
  if (name == "nearest-frontier") return std::make_unique<NearestFrontierPlanner>(config);
  if (name == "gain-field") return std::make_unique<GainFieldPlanner>(params.gain_field);
  if (name == "frontier-tour") return std::make_unique<FrontierTourPlanner>(params.frontier_tour);
  std::string known;
  for (const auto& n : planner_names()) known += (known.empty() ? "" : ", ") + n;
  throw InvalidArgument("unknown planner '" + name + "', expected one of: " + known);
}

}  // namespace harmex::plan
