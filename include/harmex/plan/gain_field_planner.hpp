// The screened harmonic gain field (issue #18; docs: "A screened gain field"): solve
// (Laplacian - kappa^2) phi = 0 over the known free space with zero-Neumann walls and each
// frontier cluster k Dirichlet at its gain g_k (field/screened_solve.hpp), and ascend
// u = log phi from the sensor. By Varadhan's formula phi ~ sum_k g_k exp(-kappa d_k), so the
// ascent heads for argmax_k (log g_k - kappa d_k): one parameter between the flux-weighted
// field (kappa -> 0, the paper's harmonic-measure preference for large far frontiers) and
// nearest-frontier weighted by gain (large kappa); ln(10) / kappa metres is what a ten
// times bigger cluster is worth. The screened operator has no interior maximum (a discrete
// maximum principle, kappa > 0), so every ascent ends on a frontier cell.
//
// The ascent is the face-flux streamline (flux_streamline.hpp) of the field, traced up the
// flux: the tracer descends -phi, whose face fluxes are phi's reversed, so it leaves each
// cell through a face into larger phi (the path cannot cycle), and its per-cell arithmetic
// uses only ratios of neighbouring values, which keep their precision however small phi is
// (grad u = grad phi / phi: the same streamline as log phi's). Where phi at the sensor is
// below what the solve resolves (a sensor many 1 / kappa from every frontier; see
// screened_solve.hpp), the planner takes Varadhan's limit itself: one Dijkstra, the cluster
// of least d_k - ln(g_k) / kappa, and the geodesic path there (counted as a fallback).
//
// Planning ops: the solve's voxel updates (plus Dijkstra expansions on a fallback).
#pragma once

#include <optional>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/screened_solve.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/plan/frontier_clusters.hpp"
#include "harmex/plan/planner.hpp"

namespace harmex::plan {

struct GainFieldPlannerParams {
  /// kappa: how fast a cluster's pull decays with geodesic distance, per metre. > 0.
  double kappa_per_m = 1.0;
  /// g_k = (cells of cluster k)^gain_exponent, scaled so the largest is 1; 0 gives every
  /// cluster the same gain (the nearest wins for large kappa). >= 0.
  double gain_exponent = 1.0;
  FrontierClusterParams clusters;
  field::NeumannForm neumann = field::NeumannForm::kMirror;  ///< the wall form (Eq. (9))
  /// The screened solve's local stop rule (ScreenedSolveParams).
  double local_tolerance = 1e-6;
  double relevance_ratio = 1e-6;
  int max_cycles = 100;
  /// phi at the sensor below this (the largest gain being 1) is taken as unresolved: the
  /// Varadhan fallback plans instead. Above the solve's floor of about 1e-30.
  double min_resolved_phi = 1e-24;
  /// 0: the course ends when its target cell is seen (the harmonic planner's rule); in
  /// (0, 1]: when this fraction of the target's cluster is (PlanResult::target_cluster).
  double replan_seen_fraction = 0.0;

  /// The screened solve these settings give.
  field::ScreenedSolveParams screened() const;
  /// Throws InvalidArgument naming the bad field.
  void validate() const;
};

class GainFieldPlanner : public Planner {
 public:
  /// Throws InvalidArgument for bad params.
  explicit GainFieldPlanner(const GainFieldPlannerParams& params = {});
  std::string name() const override { return "gain-field"; }
  /// kPath with the ascent from the sensor to a frontier cell (target, ends_in_target, the
  /// view into its cluster's unknown side); begin_plan's answers where the sensor is
  /// outside, on a frontier or no frontier is reachable. Throws InvalidArgument for a NaN
  /// sensor position.
  PlanResult plan(const PlanRequest& request) override;
  /// phi of the last plan's field (the screened one).
  std::optional<double> potential_at(const map::CellIndex& cell) const override;
  const field::HarmonicField& field() const { return field_; }

  /// The gains of a set of cluster sizes (the largest 1).
  static std::vector<double> gains(const std::vector<FrontierCluster>& clusters, double exponent);

 private:
  GainFieldPlannerParams params_;
  field::HarmonicField field_;
  field::SolverWorkspace workspace_;
};

/// The gain field's boundary value problem: the free cells face-connected to the sensor
/// cell through non-frontier cells are interior, the frontier cells they reach Dirichlet at
/// their cluster's gain (labels: cluster_labels), occupied cells walls. The sensor cell
/// (which must be free and not a frontier) is interior. Throws InvalidArgument otherwise.
field::HarmonicField make_gain_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                                       const std::vector<int>& labels,
                                       const std::vector<double>& gains);

}  // namespace harmex::plan
