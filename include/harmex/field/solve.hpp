// Solving for the harmonic field (paper section IV-B and IV-C).
//
// The exploration problem on a DenseGrid and a sensor cell: the domain is the free cells
// 6-connected (4 in 2D) to the sensor cell, the flood stopping at frontier cells (beyond a
// phi = 0 cell the field is identically 0 and no streamline goes there). Frontier cells are
// Dirichlet phi = 0 (Eq. (3)), the sensor cell Dirichlet phi = 1, occupied cells and the grid
// edge Neumann (Eq. (4), (5)) through the mirrored stencil (Eq. (8), (9)), or with
// SolverParams::neumann = kFace through zero flux at the wall face.
//
// Warm start: a solve may start from an earlier field on another grid (the map grew): each
// interior cell takes the earlier value at its centre's world position; cells new to the
// domain take the mean of their already-valued neighbours, spreading outwards.
#pragma once

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/solve_summary.hpp"
#include "harmex/field/solver_params.hpp"
#include "harmex/field/solver_workspace.hpp"
#include "harmex/map/dense_grid.hpp"

namespace harmex::field {

/// Counts of the exploration problem's cells.
struct ProblemStats {
  std::size_t domain_cells = 0;
  std::size_t frontier_cells = 0;
  std::size_t cut_off_free_cells = 0;  ///< free cells not in the domain
  bool sensor_on_frontier = false;
};

/// Builds the roles and Dirichlet values of the exploration problem. Throws InvalidArgument
/// if the sensor cell is outside the grid, occupied or unknown.
HarmonicField make_exploration_problem(const map::DenseGrid& grid, const map::CellIndex& sensor,
                                       ProblemStats* stats = nullptr);

/// Solves the Dirichlet-Neumann problem a field describes: interior cells are unknowns,
/// frontier and source cells keep their phi, walls per params.neumann. Interior phi is
/// overwritten with the solution (started from 0, or from warm_start when given). With a
/// workspace, its memory is reused (see solver_workspace.hpp); the result is the same.
SolveSummary solve_dirichlet(HarmonicField& field, const SolverParams& params,
                             const HarmonicField* warm_start = nullptr,
                             SolverWorkspace* workspace = nullptr);

/// The exploration solve: make_exploration_problem + solve_dirichlet. If the sensor cell is a
/// frontier, or no frontier is reachable, returns that status without solving (out holds
/// the roles; phi is 1 on the domain for kNoFrontier). Throws InvalidArgument for a bad
/// sensor cell or bad params. out's arrays are reused when it already holds a field; with
/// a workspace, so is the solver's memory (the result is the same either way).
SolveSummary solve_harmonic(const map::DenseGrid& grid, const map::CellIndex& sensor,
                            const SolverParams& params, HarmonicField& out,
                            const HarmonicField* warm_start = nullptr,
                            SolverWorkspace* workspace = nullptr);

}  // namespace harmex::field
