// The streamline of max flow traced through the discrete flux of the harmonic field (paper
// section IV-D, by Pollock's semi-analytic particle tracking, as groundwater codes such as
// MODPATH do). The flux through the face between cells i and j is F_ij = w_ij (phi_i - phi_j)
// with w_ij the operator's face weight (field::face_weights); a wall face carries none. In
// each cell the velocity component along an axis varies linearly between the cell's two
// faces on that axis, so the time to reach each face, the exit face and the exit point are
// computed exactly (no step size). The trace leaves a cell only through a face with outflow,
// so phi falls strictly from cell to cell and the path cannot cycle; on a converged field
// every interior cell's outflow balances its inflow, so a cell entered always has an exit,
// and the trace ends in a frontier cell: the paper's guarantee (no local minima, every
// streamline ends in a frontier) holds for the discrete path. Each straight segment of the
// path joins two points on the faces of one cell, so the path never enters a wall or unknown
// cell (2D and 3D alike).
//
// Guards, for a field that is not converged (each one counted in Streamline::fallbacks): a
// cell with outflow but no finite exit from where the particle is (converging flow on every
// outflow axis) steps to the centre of its largest outflow face; a cell with no outflow face
// (a local minimum) stalls the trace.
#pragma once

#include <Eigen/Core>

#include "harmex/field/face_weights.hpp"
#include "harmex/field/harmonic_field.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/plan/streamline.hpp"

namespace harmex::plan {

/// Traces the flux streamline from `start` (a world point in a domain cell of `field`, which
/// must share the grid's geometry) to a frontier cell; the points are the start, every face
/// crossing and the centre of the frontier cell reached (in 2D at the start's height).
/// `form` is the Neumann form the field was solved with (its face weights). Throws
/// InvalidArgument if the geometries differ or the start is not in the field's domain.
Streamline trace_flux_streamline(const map::DenseGrid& grid, const field::HarmonicField& field,
                                 const Eigen::Vector3d& start, field::NeumannForm form,
                                 const StreamlineParams& params = {});

/// The worst flux balance along a traced path: over the interior cells in s.cells, the
/// largest |sum of the face fluxes| / (sum of the outflows). 0 on an exactly converged
/// field; what plan_harmonic_path compares with StreamlineParams::path_balance_ratio.
double worst_path_balance(const field::HarmonicField& field, const Streamline& s,
                          field::NeumannForm form);

}  // namespace harmex::plan
