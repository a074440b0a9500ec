#include "harmex/plan/flux_streamline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::plan {

namespace {

using field::CellRole;

// The velocity along each axis at a cell's low and high face (positive along +axis), in
// flux units: only ratios matter for the path.
struct CellFlow {
  Eigen::Vector3d low = Eigen::Vector3d::Zero();
  Eigen::Vector3d high = Eigen::Vector3d::Zero();
};

CellFlow cell_flow(const field::HarmonicField& f, const map::CellIndex& c, field::NeumannForm form,
                   int axes) {
  const field::FaceWeights w = field::face_weights(f, c, form);
  const double phi = f.phi(c);
  CellFlow flow;
  for (int a = 0; a < axes; ++a) {
    if (w[2 * a] > 0.0) flow.high[a] = w[2 * a] * (phi - f.phi(c + map::kFaceNeighbours[2 * a]));
    if (w[2 * a + 1] > 0.0) {
      flow.low[a] = w[2 * a + 1] * (f.phi(c + map::kFaceNeighbours[2 * a + 1]) - phi);
    }
  }
  return flow;
}

// Pollock's exit from a cell: the first face the particle reaches from local position p (in
// cell units, [0, 1] per axis) and where it reaches it.
struct Exit {
  int axis = -1;
  bool high = false;  ///< through the +axis face
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
};

// Time to the face axis a's velocity carries the particle to; nullopt where the velocity is
// zero or changes sign before that face (the particle never gets there).
std::optional<double> time_to_face(double v0, double v1, double x, bool& high) {
  const double g = v1 - v0;  // dv/dx across the cell
  const double v = v0 + g * x;
  const double scale = std::max(std::abs(v0), std::abs(v1));
  const bool uniform = std::abs(g) <= 1e-12 * scale;
  if (v > 0.0 && v1 > 0.0) {
    high = true;
    return uniform ? (1.0 - x) / v : std::log(v1 / v) / g;
  }
  if (v < 0.0 && v0 < 0.0) {
    high = false;
    return uniform ? x / -v : std::log(v0 / v) / g;
  }
  return std::nullopt;
}

// Where axis a's coordinate is after time t: x + v (e^(g t) - 1) / g.
double position_after(double v0, double v1, double x, double t) {
  const double g = v1 - v0;
  const double v = v0 + g * x;
  const double gt = g * t;
  const double moved = std::abs(gt) < 1e-12 ? v * t : v * std::expm1(gt) / g;
  return std::clamp(x + moved, 0.0, 1.0);
}

std::optional<Exit> pollock_exit(const CellFlow& flow, const Eigen::Vector3d& p, int axes) {
  double best_t = std::numeric_limits<double>::infinity();
  Exit exit;
  for (int a = 0; a < axes; ++a) {
    bool high = false;
    const auto t = time_to_face(flow.low[a], flow.high[a], p[a], high);
    if (t && *t < best_t) {
      best_t = *t;
      exit.axis = a;
      exit.high = high;
    }
  }
  if (exit.axis < 0) return std::nullopt;
  for (int a = 0; a < axes; ++a) {
    exit.p[a] = a == exit.axis ? (exit.high ? 1.0 : 0.0)
                               : position_after(flow.low[a], flow.high[a], p[a], best_t);
  }
  return exit;
}

// A particle exactly on the stagnation plane of an axis whose flow diverges (the sensor at
// the centre of a symmetric source cell) never leaves it along that axis: moves it off the
// plane toward the face with the larger outflow, by far less than a cell. Returns true if it
// moved the particle.
bool break_symmetry(const CellFlow& flow, Eigen::Vector3d& p, int axes) {
  bool moved = false;
  for (int a = 0; a < axes; ++a) {
    const double v0 = flow.low[a], v1 = flow.high[a];
    const double v = v0 + (v1 - v0) * p[a];
    if (!(v1 > v0) || std::abs(v) > 1e-12 * std::max(-v0, v1)) continue;
    p[a] = std::clamp(p[a] + (v1 >= -v0 ? 1e-9 : -1e-9), 0.0, 1.0);
    moved = true;
  }
  return moved;
}

// The guard for an inexact field: the exit through the face with the largest outflow, at its
// centre; nullopt if no face has outflow (a local minimum).
std::optional<Exit> steepest_face(const CellFlow& flow, int axes) {
  double best = 0.0;
  Exit exit;
  for (int a = 0; a < axes; ++a) {
    if (flow.high[a] > best) best = flow.high[a], exit.axis = a, exit.high = true;
    if (-flow.low[a] > best) best = -flow.low[a], exit.axis = a, exit.high = false;
  }
  if (exit.axis < 0) return std::nullopt;
  exit.p = Eigen::Vector3d::Constant(0.5);
  if (axes == 2) exit.p.z() = 0.0;
  exit.p[exit.axis] = exit.high ? 1.0 : 0.0;
  return exit;
}

// The world point of local position p in cell c (in 2D at the start's height).
Eigen::Vector3d world_point(const field::HarmonicField& f, const map::CellIndex& c,
                            const Eigen::Vector3d& p, const Eigen::Vector3d& start) {
  Eigen::Vector3d w = f.origin_m() + (c.cast<double>() + p) * f.cell_m();
  if (f.is_2d()) w.z() = start.z();
  return w;
}

void check_start(const map::DenseGrid& grid, const field::HarmonicField& f,
                 const Eigen::Vector3d& start, const std::optional<map::CellIndex>& cell) {
  if (!f.same_geometry(grid)) {
    throw InvalidArgument("flux streamline: the field and the grid differ in geometry");
  }
  if (!start.allFinite() || !cell || !field::in_domain(f.role(*cell))) {
    throw InvalidArgument("flux streamline: the start is not in a domain cell of the field");
  }
}

void finish_at(Streamline& s, const field::HarmonicField& f, const map::CellIndex& target,
               const Eigen::Vector3d& start) {
  s.cells.push_back(target);
  s.status = StreamlineStatus::kReachedFrontier;
  s.reached_frontier = true;
  s.target_cell = target;
  const Eigen::Vector3d before = s.points.back();
  s.points.push_back(world_point(f, target, Eigen::Vector3d::Constant(0.5), start));
  const Eigen::Vector3d last = s.points.back() - before;
  if (last.norm() > 1e-12) s.end_view_direction = last.normalized();
}

}  // namespace

Streamline trace_flux_streamline(const map::DenseGrid& grid, const field::HarmonicField& field,
                                 const Eigen::Vector3d& start, field::NeumannForm form,
                                 const StreamlineParams& params) {
  params.validate();
  std::optional<map::CellIndex> cell = field.cell_of(start);
  if (field.is_2d() && cell) cell->z() = 0;
  check_start(grid, field, start, cell);
  const int axes = field.is_2d() ? 2 : 3;
  Streamline s;
  s.points = {start};
  if (field.role(*cell) == CellRole::kFrontier) {
    finish_at(s, field, *cell, start);
    return s;
  }
  Eigen::Vector3d p = (start - field.origin_m()) / field.cell_m() - cell->cast<double>();
  p = p.cwiseMax(0.0).cwiseMin(1.0);
  if (axes == 2) p.z() = 0.5;
  // phi falls strictly from cell to cell, so no cell is entered twice.
  const std::size_t max_cells =
      params.max_steps > 0 ? static_cast<std::size_t>(params.max_steps) : field.size() + 1;
  for (std::size_t n = 0; n < max_cells; ++n) {
    ++s.steps;
    s.cells.push_back(*cell);
    const CellFlow flow = cell_flow(field, *cell, form, axes);
    std::optional<Exit> exit = pollock_exit(flow, p, axes);
    if (!exit && break_symmetry(flow, p, axes)) {
      ++s.ties;
      exit = pollock_exit(flow, p, axes);
    }
    if (!exit) {
      exit = steepest_face(flow, axes);
      if (!exit) {
        s.status = StreamlineStatus::kStalled;
        s.message = "no face of the cell has outflow (a local minimum: the field is not converged)";
        return s;
      }
      ++s.fallbacks;
      s.points.push_back(world_point(field, *cell, Eigen::Vector3d::Constant(0.5), start));
    }
    s.points.push_back(world_point(field, *cell, exit->p, start));
    s.length_m += (s.points.back() - s.points[s.points.size() - 2]).norm();
    s.min_phi = std::min(s.min_phi, field.phi(*cell));
    *cell += map::kFaceNeighbours[2 * exit->axis + (exit->high ? 0 : 1)];
    p = exit->p;
    p[exit->axis] = exit->high ? 0.0 : 1.0;
    if (field.role(*cell) == CellRole::kFrontier) {
      finish_at(s, field, *cell, start);
      s.length_m += (s.points.back() - s.points[s.points.size() - 2]).norm();
      return s;
    }
  }
  s.status = StreamlineStatus::kMaxSteps;
  s.message = "max_steps cells traced without reaching a frontier";
  return s;
}

double worst_path_balance(const field::HarmonicField& field, const Streamline& s,
                          field::NeumannForm form) {
  const int axes = field.is_2d() ? 2 : 3;
  double worst = 0.0;
  for (const map::CellIndex& c : s.cells) {
    if (field.role(c) != CellRole::kInterior) continue;
    const CellFlow flow = cell_flow(field, c, form, axes);
    double net = 0.0, out = 0.0;
    for (int a = 0; a < axes; ++a) {
      net += flow.high[a] - flow.low[a];
      out += std::max(flow.high[a], 0.0) + std::max(-flow.low[a], 0.0);
    }
    worst = std::max(worst, out > 0.0 ? std::abs(net) / out : 1.0);
  }
  return worst;
}

}  // namespace harmex::plan
