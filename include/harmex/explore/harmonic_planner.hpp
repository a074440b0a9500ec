// The paper's planner (section IV): solve Laplace's equation over the known free space
// with frontier cells at phi = 0 and the sensor at phi = 1, then follow the steepest-descent
// streamline from the sensor to a frontier. Each solve is warm-started from the last field.
#pragma once

#include <optional>

#include "harmex/explore/planner.hpp"
#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::explore {

struct HarmonicPlannerParams {
  field::SolverParams solver;
  plan::StreamlineParams streamline;
  bool warm_start = true;  ///< start each solve from the previous field
};

class HarmonicPlanner : public Planner {
 public:
  explicit HarmonicPlanner(const HarmonicPlannerParams& params = {});
  std::string name() const override { return "harmonic"; }
  PlanResult plan(const PlanRequest& request) override;
  std::optional<double> potential_at(const map::CellIndex& cell) const override;
  /// The field of the last plan (empty before the first).
  const field::HarmonicField& field() const { return field_; }

 private:
  HarmonicPlannerParams params_;
  field::HarmonicField field_;
};

}  // namespace harmex::explore
