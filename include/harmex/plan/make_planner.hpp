// Planners by name, with every planner's parameters in one struct, so a caller (the CLI, a
// config file) reaches each planner's settings through one door.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harmex/plan/frontier_planner.hpp"
#include "harmex/plan/frontier_tour_planner.hpp"
#include "harmex/plan/gain_field_planner.hpp"
#include "harmex/plan/harmonic_planner.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::plan {

/// The settings of every planner harmex knows; make_planner hands each its own part.
struct PlannerParams {
  HarmonicPlannerParams harmonic;           ///< "harmonic" (the paper's)
  FrontierPlannerParams frontier;           ///< "frontier" (the paper's baseline)
  GainFieldPlannerParams gain_field;        ///< "gain-field" (the screened gain field)
  FrontierTourPlannerParams frontier_tour;  ///< "frontier-tour" (a tour, harmonic legs)
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

/// The planner names harmex knows: "harmonic", "frontier", "nearest-frontier",
/// "gain-field", "frontier-tour".
std::vector<std::string> planner_names();

/// Makes a planner by name; throws InvalidArgument for an unknown name or bad params.
std::unique_ptr<Planner> make_planner(const std::string& name, const PlannerConfig& config,
                                      const PlannerParams& params = {});

}  // namespace harmex::plan
