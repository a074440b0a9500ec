// The leg to a frontier-tour's next cluster: the paper's harmonic field (section IV) with
// that cluster alone as the sink, phi = 0 on its cells (Eq. (3)), phi = 1 at the sensor
// cell, walls zero Neumann (Eq. (4), (5), (9)), followed from the sensor along the face-flux
// streamline (flux_streamline.hpp), re-solved tighter where the path's cells do not balance
// their flux (StreamlineParams::path_balance_ratio), as plan_harmonic_path does. The
// streamline is the one that arrives at the target cell nearest the sensor, traced from
// there up the flux to the sensor and reversed: next to a point source the flow's direction
// is set more by the source cell's own walls than by where the sink lies, so a trace set off
// from the sensor may leave the wrong way and come round the room (see tour_leg.cpp).
//
// The other frontier cells are ordinary free cells of the domain, their unknown faces walls
// (zero Neumann, as every unknown face is: no flux into unexplored space), not sinks. A sink
// there would take the flow meant for the target: the streamline could end on a cluster the
// tour does not visit next. Walling them off as obstacles would cut the target off wherever
// the only way to it runs along a frontier (a corridor whose floor is still a frontier).
// With the target the only sink, every streamline from the sensor ends in the target
// cluster: phi has no local minimum in the interior (paper section IV-A).
#pragma once

#include <Eigen/Core>
#include <vector>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/harmonic_plan.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::plan {

/// The leg's field: the free cells face-connected to the sensor cell are the domain, the
/// target cells in it Dirichlet 0 (kFrontier), the sensor cell Dirichlet 1 (kSource), the
/// rest of the domain interior, occupied cells walls. Throws InvalidArgument if the sensor
/// cell is outside the grid or not free, or is itself a target cell.
field::HarmonicField make_leg_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                                      const std::vector<map::CellIndex>& target);

/// Solves the leg's field and finds the flux streamline from sensor_position (a point in
/// the sensor cell) to the centre of `arrive`, a target cell (the one nearest by path). The
/// streamline's status is kNoFrontier (and nothing is solved) if no target cell is in the
/// sensor's free space. Throws InvalidArgument as make_leg_problem, if `arrive` is no target
/// cell of the sensor's free space, or for bad params (the tracer must be kFlux).
HarmonicPlan plan_leg(const map::DenseGrid& grid, const Eigen::Vector3d& sensor_position,
                      const map::CellIndex& sensor, const std::vector<map::CellIndex>& target,
                      const map::CellIndex& arrive, const field::SolverParams& solver,
                      const StreamlineParams& streamline,
                      field::SolverWorkspace* workspace = nullptr);

}  // namespace harmex::plan
