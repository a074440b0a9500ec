#include "harmex/plan/tour_leg.hpp"

#include <algorithm>
#include <chrono>
#include <string>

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

// Where the leg's streamline leaves the sensor's cell: the centre of its face with the most
// outflow, a hair inside the neighbour. Flow diverges in every direction from the source,
// so the field line through the sensor's own position in its cell may set off away from the
// target (behind a stagnation plane it does) and come round a long way; the one through the
// centre of the steepest face is the leg's central line.
Eigen::Vector3d source_exit(const field::HarmonicField& f, const CellIndex& source,
                            field::NeumannForm form, const Eigen::Vector3d& sensor_position) {
  const field::FaceWeights w = field::face_weights(f, source, form);
  int best = -1;
  double best_out = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (w[k] <= 0.0) continue;
    const double out = w[k] * (f.phi(source) - f.phi(source + map::kFaceNeighbours[k]));
    if (out > best_out) best_out = out, best = k;
  }
  if (best < 0) return sensor_position;
  const Eigen::Vector3d n = map::kFaceNeighbours[best].cast<double>();
  Eigen::Vector3d p = f.center(source) + (0.5 + 1e-6) * f.cell_m() * n;
  if (f.is_2d()) p.z() = sensor_position.z();
  return p;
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
                      const field::SolverParams& solver, const StreamlineParams& streamline,
                      field::SolverWorkspace* workspace) {
  solver.validate();
  streamline.validate();
  if (streamline.tracer != StreamlineTracer::kFlux) {
    throw InvalidArgument("tour leg: the streamline tracer must be flux");
  }
  const auto t0 = std::chrono::steady_clock::now();
  HarmonicPlan plan;
  plan.field = make_leg_problem(grid, sensor, target);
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
    const Eigen::Vector3d exit = source_exit(plan.field, sensor, solver.neumann, sensor_position);
    plan.streamline = trace_flux_streamline(grid, plan.field, exit, solver.neumann, streamline);
    if (exit != sensor_position) {
      plan.streamline.points.insert(plan.streamline.points.begin(), sensor_position);
      plan.streamline.length_m += (exit - sensor_position).norm();
    }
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
