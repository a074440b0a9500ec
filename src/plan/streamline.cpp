#include "harmex/plan/streamline.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <optional>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/grid_traversal.hpp"

namespace harmex::plan {

using field::CellRole;
using map::CellIndex;

const char* to_string(StreamlineStatus status) {
  switch (status) {
    case StreamlineStatus::kReachedFrontier:
      return "reached-frontier";
    case StreamlineStatus::kNoFrontier:
      return "no-frontier";
    case StreamlineStatus::kStalled:
      return "stalled";
    case StreamlineStatus::kMaxSteps:
      return "max-steps";
  }
  return "?";
}

const char* to_string(StreamlineTracer tracer) {
  return tracer == StreamlineTracer::kFlux ? "flux" : "gradient";
}

void StreamlineParams::validate() const {
  if (!(step_cells > 0.0 && step_cells <= 0.5)) {
    throw InvalidArgument("streamline.step_cells must be in (0, 0.5], got " +
                          std::to_string(step_cells));
  }
  if (!(gradient_floor >= 0.0 && gradient_floor < 1.0)) {
    throw InvalidArgument("streamline.gradient_floor must be in [0, 1), got " +
                          std::to_string(gradient_floor));
  }
  if (progress_window_steps < 2) {
    throw InvalidArgument("streamline.progress_window_steps must be >= 2, got " +
                          std::to_string(progress_window_steps));
  }
  if (max_fallbacks < 1) {
    throw InvalidArgument("streamline.max_fallbacks must be >= 1, got " +
                          std::to_string(max_fallbacks));
  }
  if (fallback_cells < 1) {
    throw InvalidArgument("streamline.fallback_cells must be >= 1, got " +
                          std::to_string(fallback_cells));
  }
  if (max_steps < 0) {
    throw InvalidArgument("streamline.max_steps must be >= 0 (0: automatic), got " +
                          std::to_string(max_steps));
  }
  if (max_tightenings < 0 || max_tightenings > 20) {
    throw InvalidArgument("streamline.max_tightenings must be in 0..20, got " +
                          std::to_string(max_tightenings));
  }
  if (!(std::isfinite(path_balance_ratio) && path_balance_ratio >= 0.0)) {
    throw InvalidArgument("streamline.path_balance_ratio must be >= 0");
  }
  if (!(tighten_factor > 0.0 && tighten_factor < 1.0)) {
    throw InvalidArgument("streamline.tighten_factor must be in (0, 1), got " +
                          std::to_string(tighten_factor));
  }
}

namespace {

class Follower {
 public:
  Follower(const map::DenseGrid& grid, const field::HarmonicField& f, const StreamlineParams& p)
      : grid_(grid), f_(f), p_(p), h_(f.cell_m()), ds_(p.step_cells * f.cell_m()) {}

  // Cells a path may occupy: domain cells that the grid says are free.
  bool passable(const CellIndex& c) const {
    return f_.contains(c) && field::in_domain(f_.role(c)) &&
           grid_.state(c) == map::CellState::kFree;
  }

  // A cell with walls on two or more axes: a concave corner of the free space.
  bool concave_corner(const CellIndex& c) const {
    int axes = 0;
    for (int a = 0; a < (f_.is_2d() ? 2 : 3); ++a) {
      const bool wall = f_.role(c + map::kFaceNeighbours[2 * a]) == CellRole::kWall ||
                        f_.role(c + map::kFaceNeighbours[2 * a + 1]) == CellRole::kWall;
      axes += wall ? 1 : 0;
    }
    return axes >= 2;
  }

  // The unit descent direction at p, or nullopt where the relative gradient is below the
  // floor (or p is outside the domain).
  std::optional<Eigen::Vector3d> direction(const Eigen::Vector3d& p, double* rel = nullptr) const {
    const auto s = f_.sample(p);
    if (!s || !(s->scale > 0.0)) return std::nullopt;
    const double norm = s->gradient.norm();
    const double r = h_ * norm / s->scale;
    if (rel) *rel = r;
    if (!(r > p_.gradient_floor) || !(norm > 0.0)) return std::nullopt;
    Eigen::Vector3d d = -s->gradient / norm;
    if (f_.is_2d()) d.z() = 0.0;
    return d;
  }

  // Classic RK4 on the unit direction field (arc-length parametrised).
  std::optional<Eigen::Vector3d> rk4(const Eigen::Vector3d& p, double* rel) const {
    const auto k1 = direction(p, rel);
    if (!k1) return std::nullopt;
    const Eigen::Vector3d k2 = direction(p + 0.5 * ds_ * *k1).value_or(*k1);
    const Eigen::Vector3d k3 = direction(p + 0.5 * ds_ * k2).value_or(k2);
    const Eigen::Vector3d k4 = direction(p + ds_ * k3).value_or(k3);
    Eigen::Vector3d d = (*k1 + 2.0 * k2 + 2.0 * k3 + k4) / 6.0;
    const double n = d.norm();
    if (!(n > 1e-9)) return k1;
    return Eigen::Vector3d(d / n);
  }

  // The mirrored stencil (Eq. (9)) reflects the field about the centre plane of every cell
  // beside a wall, so the continuous streamline of the discrete field never crosses that
  // plane (the normal gradient vanishes on it). A step that overshoots into the half cell
  // between the plane and the wall is integration error: project it back onto the plane,
  // where the path then slides along the wall as the field does, instead of creeping along
  // the wall face into the edges and corners of the free space.
  Eigen::Vector3d onto_mirror_planes(const Eigen::Vector3d& p) const {
    Eigen::Vector3d u = f_.grid_units(p);
    const CellIndex c = map::GridGeometry::floor_cell(u);
    for (int a = 0; a < (f_.is_2d() ? 2 : 3); ++a) {
      const double frac = u[a] - c[a];
      if ((frac > 0.5 && f_.role(c + map::kFaceNeighbours[2 * a]) == CellRole::kWall) ||
          (frac < 0.5 && f_.role(c + map::kFaceNeighbours[2 * a + 1]) == CellRole::kWall)) {
        u[a] = c[a] + 0.5;
      }
    }
    return f_.origin_m() + u * h_;
  }

  // A direction at a point on (or beyond) a wall's mirror plane loses its component into
  // that wall and keeps its full length along the plane: near a frontier cell above an
  // unknown floor cell, say, the interpolated direction points mostly down, and stepping by
  // it and projecting back would leave the path creeping on the spot. Nullopt if nothing
  // is left along the planes (a stagnation point).
  std::optional<Eigen::Vector3d> along_mirror_planes(const Eigen::Vector3d& p,
                                                     Eigen::Vector3d d) const {
    const Eigen::Vector3d u = f_.grid_units(p);
    const CellIndex c = map::GridGeometry::floor_cell(u);
    bool changed = false;
    for (int a = 0; a < (f_.is_2d() ? 2 : 3); ++a) {
      const double frac = u[a] - c[a];
      if ((d[a] > 0.0 && frac >= 0.5 - 1e-9 &&
           f_.role(c + map::kFaceNeighbours[2 * a]) == CellRole::kWall) ||
          (d[a] < 0.0 && frac <= 0.5 + 1e-9 &&
           f_.role(c + map::kFaceNeighbours[2 * a + 1]) == CellRole::kWall)) {
        d[a] = 0.0;
        changed = true;
      }
    }
    if (!changed) return d;
    const double n = d.norm();
    if (!(n > 1e-6)) return std::nullopt;
    return Eigen::Vector3d(d / n);
  }

  struct Move {
    enum Kind { kMoved, kReached, kBlocked } kind = kBlocked;
    Eigen::Vector3d point;
    CellIndex frontier;
  };

  // Moves from p by d, visiting every cell the segment crosses. A frontier cell ends the
  // move inside it; an impassable cell removes the step's component across the face it
  // would cross (sliding along the wall) and retries.
  Move step(const Eigen::Vector3d& p, Eigen::Vector3d d) const {
    for (int attempt = 0; attempt < 3; ++attempt) {
      if (d.norm() < 1e-6 * h_) break;
      int blocked_axis = -1;
      Move m;
      if (walk(p, d, m, blocked_axis)) {
        if (m.kind == Move::kMoved) m.point = onto_mirror_planes(m.point);
        return m;
      }
      if (blocked_axis < 0) break;
      d[blocked_axis] = 0.0;
    }
    return {};
  }

 private:
  // Returns true with m set when the segment is free or ends in a frontier; false with the
  // blocking face's axis otherwise. One face at a time (kOneCell): every cell is entered
  // through one face, whose axis is the one to slide along where that cell is blocked.
  bool walk(const Eigen::Vector3d& p, const Eigen::Vector3d& d, Move& m, int& blocked_axis) const {
    map::GridRay ray;
    ray.start = f_.grid_units(p);
    ray.direction = d / h_;
    bool reached = false;
    const bool free = map::traverse(ray, map::CornerRule::kOneCell, [&](const map::CellVisit& v) {
      if (v.crossed == 0) return true;  // the start cell, where the path already is
      if (!passable(v.cell)) {
        blocked_axis = v.axis();
        return false;
      }
      if (f_.role(v.cell) != CellRole::kFrontier) return true;
      // End inside the frontier cell, halfway through the part of the segment in it.
      m.kind = Move::kReached;
      m.point = p + 0.5 * (v.t_enter + v.t_exit) * d;
      m.frontier = v.cell;
      reached = true;
      return false;
    });
    if (free) {
      m.kind = Move::kMoved;
      m.point = p + d;
    }
    return free || reached;
  }

  const map::DenseGrid& grid_;
  const field::HarmonicField& f_;
  const StreamlineParams& p_;
  double h_;
  double ds_;
};

// The way to look from the end cell: down the field, or where phi is flat there, into the
// cell's unknown neighbours.
Eigen::Vector3d view_into_unknown(const map::DenseGrid& grid, const field::HarmonicField& f,
                                  const CellIndex& c, const Eigen::Vector3d& fallback) {
  const Eigen::Vector3d v = -f.cell_gradient(c);
  if (v.norm() > 0.0) return v.normalized();
  return map::unknown_neighbour_direction(grid, c).value_or(fallback);
}

}  // namespace

Streamline follow_streamline(const map::DenseGrid& grid, const field::HarmonicField& f,
                             const Eigen::Vector3d& start, const StreamlineParams& params) {
  params.validate();
  if (!f.same_geometry(grid)) {
    throw InvalidArgument("streamline: the field and the grid have different geometry");
  }
  Follower fw(grid, f, params);
  const auto c0 = f.cell_of(start);
  if (!c0 || !fw.passable(*c0)) {
    throw InvalidArgument(
        "streamline: the start point is not in a free cell of the field's domain");
  }
  Streamline out;
  out.points.push_back(start);
  const double h = f.cell_m();
  std::size_t domain = 0;
  bool any_frontier = false;
  for (std::size_t i = 0; i < f.size(); ++i) {
    domain += field::in_domain(f.role(i)) ? 1 : 0;
    any_frontier = any_frontier || f.role(i) == CellRole::kFrontier;
  }
  Eigen::Vector3d last_dir = Eigen::Vector3d::UnitX();
  auto finish_at = [&](const CellIndex& target, const Eigen::Vector3d& p) {
    out.status = StreamlineStatus::kReachedFrontier;
    out.reached_frontier = true;
    out.target_cell = target;
    const auto g = f.gradient(p);
    if (g && g->norm() > 0.0) {
      Eigen::Vector3d v = -*g;
      if (f.is_2d()) v.z() = 0.0;
      out.end_view_direction = v.norm() > 0.0 ? v.normalized() : last_dir;
    } else {
      out.end_view_direction = view_into_unknown(grid, f, target, last_dir);
    }
    out.message = "reached the frontier cell after " + std::to_string(out.steps) + " steps";
  };
  if (f.role(*c0) == CellRole::kFrontier) {
    finish_at(*c0, start);
    out.end_view_direction = view_into_unknown(grid, f, *c0, last_dir);
    return out;
  }
  if (!any_frontier) {
    out.status = StreamlineStatus::kNoFrontier;
    out.message = "the field has no frontier cell";
    return out;
  }
  const int max_steps = params.max_steps > 0
                            ? params.max_steps
                            : static_cast<int>(std::min<double>(
                                  4.0 * static_cast<double>(domain) / params.step_cells + 100.0,
                                  std::numeric_limits<int>::max() / 2));
  Eigen::Vector3d p = start;
  std::deque<double> window;  // phi at the last steps of the continuous path
  int discrete_left = 0;
  auto add_point = [&](const Eigen::Vector3d& q) {
    out.length_m += (q - out.points.back()).norm();
    out.points.push_back(q);
  };
  auto fall_back = [&](const char* /*why: gradient floor, blocked, no progress*/) {
    ++out.fallbacks;
    discrete_left = out.fallbacks >= params.max_fallbacks ? std::numeric_limits<int>::max()
                                                          : params.fallback_cells;
    window.clear();
  };

  while (out.steps < max_steps) {
    ++out.steps;
    const CellIndex c = *f.cell_of(p);
    if (discrete_left > 0) {
      // Discrete steepest descent: to the face neighbour with the lowest phi, if lower.
      CellIndex best = c;
      double best_phi = f.phi(c);
      for (int k = 0; k < map::num_face_neighbours(grid); ++k) {
        const CellIndex m = c + map::kFaceNeighbours[k];
        if (!fw.passable(m)) continue;
        if (f.phi(m) < best_phi) {
          best_phi = f.phi(m);
          best = m;
        }
      }
      if (best == c) {
        out.status = StreamlineStatus::kStalled;
        out.message = "discrete descent found no lower neighbour (an unconverged field)";
        return out;
      }
      // From p in c to best's centre the segment stays in c and best.
      const Eigen::Vector3d q = f.center(best);
      const int pieces = std::max(1, static_cast<int>(std::ceil((q - p).norm() / (0.5 * h))));
      const Eigen::Vector3d from = p;
      for (int k = 1; k <= pieces; ++k) add_point(from + (q - from) * (double(k) / pieces));
      last_dir = (q - from).normalized();
      p = q;
      --discrete_left;
      if (f.role(best) == CellRole::kFrontier) {
        finish_at(best, p);
        return out;
      }
      continue;
    }
    double rel = 0.0;
    auto dir = fw.rk4(p, &rel);
    if (dir && f.role(c) != CellRole::kSource) dir = fw.along_mirror_planes(p, *dir);
    if (!dir && f.role(c) == CellRole::kSource) {
      // At the source (a Dirichlet maximum) a symmetric neighbourhood cancels the central
      // difference: leave toward the lowest neighbour. Defined behaviour, not a fallback.
      double lowest = std::numeric_limits<double>::infinity();
      for (int k = 0; k < map::num_face_neighbours(grid); ++k) {
        const CellIndex m = c + map::kFaceNeighbours[k];
        if (fw.passable(m) && f.phi(m) < lowest) {
          lowest = f.phi(m);
          dir = map::kFaceNeighbours[k].cast<double>();
        }
      }
    }
    if (!dir && fw.concave_corner(c)) {
      // The mirrored stencil puts a wall on the centre line of the cells beside it, so a path
      // along a wall runs into the stagnation point of a concave corner, where the field's
      // own continuation is along the other wall: one cell of steepest descent turns it.
      // Part of following a converged field, not a fallback.
      ++out.corner_turns;
      discrete_left = 1;
      window.clear();
      continue;
    }
    if (!dir) {
      fall_back("gradient floor");
      continue;
    }
    if (f.role(c) != CellRole::kSource) {
      out.min_relative_gradient = std::min(out.min_relative_gradient, rel);
    }
    const auto mv = fw.step(p, params.step_cells * h * *dir);
    if (mv.kind == Follower::Move::kBlocked) {
      fall_back("blocked");
      continue;
    }
    last_dir = (mv.point - p).normalized();
    add_point(mv.point);
    p = mv.point;
    if (mv.kind == Follower::Move::kReached) {
      finish_at(mv.frontier, p);
      return out;
    }
    const double v = f.value(p).value_or(std::numeric_limits<double>::infinity());
    out.min_phi = std::min(out.min_phi, v);
    window.push_back(v);
    if (static_cast<int>(window.size()) > params.progress_window_steps) {
      const double old = window.front();
      window.pop_front();
      if (!(v < old)) {
        if (fw.concave_corner(*f.cell_of(p))) {
          // Along the edge where two walls' mirror planes meet, the interpolated field can
          // flatten out between cell centres (the same stagnation as a corner): one cell of
          // steepest descent, which on a converged field always finds a lower neighbour.
          ++out.corner_turns;
          discrete_left = 1;
          window.clear();
        } else {
          fall_back("no progress");  // phi has not fallen: a cycle
        }
      }
    }
  }
  out.status = StreamlineStatus::kMaxSteps;
  out.message = "no frontier after " + std::to_string(out.steps) + " steps";
  return out;
}

}  // namespace harmex::plan
