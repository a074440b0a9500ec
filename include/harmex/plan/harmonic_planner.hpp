// The paper's planner (section IV): solve Laplace's equation over the known free space
// with frontier cells at phi = 0 and the sensor at phi = 1, then follow the steepest-descent
// streamline from the sensor to a frontier. Each solve is warm-started from the last field.
#pragma once

#include <optional>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/plan/planner.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::plan {

/// The solve the planner runs: SolverParams' relative residual of 1e-6, sized to what the
/// flux streamline needs by StreamlineParams::path_balance_ratio (plan_harmonic_path solves
/// tighter where a cell the path crosses does not balance its flux: far from the sensor phi
/// falls to 1e-12 of its source value and a residual measured against the whole field
/// cannot resolve it there). The gradient tracer has no such check and wants 1e-10.
inline field::SolverParams exploration_solver_params() {
  field::SolverParams p;
  p.tolerance = 1e-6;
  return p;
}

struct HarmonicPlannerParams {
  field::SolverParams solver = exploration_solver_params();
  plan::StreamlineParams streamline;
  bool warm_start = true;  ///< start each solve from the previous field
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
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
  field::SolverWorkspace workspace_;  ///< the solver's arrays, reused from plan to plan
};

}  // namespace harmex::plan
