#include "harmex/plan/tour_leg.hpp"

#include <algorithm>
#include <chrono>
#include <string>
#include <utility>

#include "harmex/core/error.hpp"
#include "harmex/field/face_weights.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/flux_streamline.hpp"

namespace harmex::plan {

using field::CellRole;
using map::CellIndex;
using map::CellState;

field::HarmonicField make_leg_problem(const map::DenseGrid& grid, const CellIndex& sensor,
                                      const std::vector<CellIndex>& target) {
  if (!grid.contains(sensor) || grid.state(sensor) != CellState::kFree) {
    throw InvalidArgument("tour leg: the sensor cell is outside the grid or not free");
  }
  field::HarmonicField f(grid);
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (grid.state(i) == CellState::kOccupied) f.set_role(i, CellRole::kWall);
  }
  std::vector<std::uint8_t> is_target(grid.size(), 0);
  for (const CellIndex& c : target) {
    if (grid.contains(c)) is_target[grid.linear(c)] = 1;
  }
  if (is_target[grid.linear(sensor)]) {
    throw InvalidArgument("tour leg: the sensor cell is a target cell (nothing to travel)");
  }
  // Flood the free cells from the sensor (face neighbours: the component A* reaches).
  f.set(sensor, CellRole::kSource, 1.0);
  std::vector<CellIndex> queue{sensor};
  const int n = map::num_face_neighbours(grid);
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const CellIndex c = queue[head];
    for (int k = 0; k < n; ++k) {
      const CellIndex m = c + map::kFaceNeighbours[k];
      if (grid.state(m) != CellState::kFree || f.role(m) != CellRole::kUnknown) continue;
      const std::size_t j = grid.linear(m);
      f.set_role(j, is_target[j] ? CellRole::kFrontier : CellRole::kInterior);
      queue.push_back(m);  // the flood passes a target cell too: the domain is all free space
    }
  }
  return f;
}

namespace {

// The leg's streamline, traced from its end: the field line that arrives at `arrive` (the
// target cell nearest the sensor by path) through the centre of that cell's face of most
// inflow, followed up the flux to the source and reversed. Traced forwards from the sensor it
// would leave through the source cell's face of most outflow, and which face that is says
// little about where the target lies: next to a point source phi is nearly radial, the
// direction to the sink a weak dipole on top, and the source's own walls (Eq. (9)'s doubled
// weights) outweigh it; the field line set off the wrong way then comes round the room
// (measured: 6 m and 28 m legs to clusters 0.2 m and 5 m away). At the sink the flow is
// well defined: it arrives square to the frontier. Reversing the flow is negating phi (the
// same face fluxes, opposite signs), with the source the cell the trace ends in and the
// target cells Dirichlet cells it starts from (it never re-enters them: phi = 0 there is
// the minimum). Returns the streamline from sensor_position to the centre of `arrive`.
Streamline trace_back(const map::DenseGrid& grid, const field::HarmonicField& f,
                      const CellIndex& arrive, const CellIndex& source,
                      const Eigen::Vector3d& sensor_position, field::NeumannForm form,
                      const StreamlineParams& params) {
  field::HarmonicField reversed = f;
  for (std::size_t i = 0; i < f.size(); ++i) {
    reversed.set_phi(i, -f.phi(i));
    if (f.role(i) == CellRole::kFrontier) reversed.set_role(i, CellRole::kSource);
  }
  reversed.set_role(grid.linear(source), CellRole::kFrontier);
  const field::FaceWeights w = field::face_weights(f, arrive, form);
  int best = -1;
  double best_in = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (w[k] <= 0.0) continue;
    const double in = w[k] * (f.phi(arrive + map::kFaceNeighbours[k]) - f.phi(arrive));
    if (in > best_in) best_in = in, best = k;
  }
  Streamline s;
  if (best < 0) {
    s.status = StreamlineStatus::kStalled;
    s.message = "no flow arrives at the target cell";
    s.points = {sensor_position};
    return s;
  }
  Eigen::Vector3d start =
      f.center(arrive) + (0.5 - 1e-6) * f.cell_m() * map::kFaceNeighbours[best].cast<double>();
  if (f.is_2d()) start.z() = sensor_position.z();
  s = trace_flux_streamline(grid, reversed, start, form, params);
  if (!s.reached_frontier) return s;
  // Reversed: the sensor, the face crossings from the source's to the target's, its centre.
  std::reverse(s.points.begin(), s.points.end());
  std::reverse(s.cells.begin(), s.cells.end());
  s.points.front() = sensor_position;
  Eigen::Vector3d end = f.center(arrive);
  if (f.is_2d()) end.z() = sensor_position.z();
  s.points.push_back(end);
  s.length_m = 0.0;
  for (std::size_t i = 1; i < s.points.size(); ++i) {
    s.length_m += (s.points[i] - s.points[i - 1]).norm();
  }
  s.target_cell = arrive;
  s.end_view_direction = (end - start).norm() > 1e-12 ? Eigen::Vector3d((end - start).normalized())
                                                      : Eigen::Vector3d::UnitX();
  s.message = "reached the target cluster";
  return s;
}

field::SolverParams tighten(field::SolverParams p, double factor) {
  p.tolerance = std::max(p.tolerance * factor, 1e-14);
  p.max_relative_change = std::max(p.max_relative_change * factor, 1e-14);
  if (p.max_iterations > 0) p.max_iterations *= 10;
  return p;
}

}  // namespace

HarmonicPlan plan_leg(const map::DenseGrid& grid, const Eigen::Vector3d& sensor_position,
                      const CellIndex& sensor, const std::vector<CellIndex>& target,
                      const CellIndex& arrive, const field::SolverParams& solver,
                      const StreamlineParams& streamline, field::SolverWorkspace* workspace) {
  solver.validate();
  streamline.validate();
  if (streamline.tracer != StreamlineTracer::kFlux) {
    throw InvalidArgument("tour leg: the streamline tracer must be flux");
  }
  const auto t0 = std::chrono::steady_clock::now();
  HarmonicPlan plan;
  plan.field = make_leg_problem(grid, sensor, target);
  if (!grid.contains(arrive) || plan.field.role(arrive) != CellRole::kFrontier) {
    throw InvalidArgument(
        "tour leg: the arrival cell is not a target cell in the sensor's free space");
  }
  if (plan.field.count(CellRole::kFrontier) == 0) {
    plan.streamline.status = StreamlineStatus::kNoFrontier;
    plan.streamline.points = {sensor_position};
    plan.streamline.message = "no cell of the target cluster is in the sensor's free space";
    plan.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return plan;
  }
  field::SolverParams params = solver;
  field::HarmonicField retry_start;
  const field::HarmonicField* warm = nullptr;
  for (int attempt = 0; attempt <= streamline.max_tightenings; ++attempt) {
    plan.summary = field::solve_dirichlet(plan.field, params, warm, workspace);
    ++plan.solves;
    plan.total_work_units += plan.summary.work_units;
    plan.voxel_updates += plan.summary.voxel_updates;
    plan.streamline =
        trace_back(grid, plan.field, arrive, sensor, sensor_position, solver.neumann, streamline);
    plan.total_fallbacks += plan.streamline.fallbacks;
    // Sized to the path, as the exploration solve is (plan_harmonic_path).
    const bool resolved = streamline.path_balance_ratio <= 0.0 ||
                          worst_path_balance(plan.field, plan.streamline, solver.neumann) <=
                              streamline.path_balance_ratio;
    if ((plan.streamline.reached_frontier && resolved) || attempt == streamline.max_tightenings) {
      break;
    }
    params = tighten(params, streamline.tighten_factor);
    retry_start = plan.field;
    warm = &retry_start;
  }
  plan.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return plan;
}

}  // namespace harmex::plan
