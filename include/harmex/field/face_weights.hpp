// The weights w_ij of a domain cell's faces in its row of the discrete Laplacian, the one
// rule both the operator's assembly and the flux streamline read: the flux through face
// ij is F_ij = w_ij (phi_i - phi_j), and a converged interior cell's fluxes sum to zero.
//
// Two forms of the zero-Neumann wall (paper Eq. (9) and the finite-volume one):
// - kMirror (Eq. (9), the paper's): per axis, two domain neighbours weigh 1 each; with one,
//   the wall neighbour mirrors it, so it weighs 2; with none the axis drops out. The
//   effective wall lies on the centre plane of the wall-adjacent cells; the matrix is not
//   symmetric (a wall-side cell weighs its neighbour 2, the neighbour weighs it 1).
// - kFace (finite volume): every face to a domain neighbour weighs 1 and a wall face carries
//   no flux. The wall lies on the cell face; the matrix is symmetric.
// Walls and unknown cells carry no flux in either form.
#pragma once

#include <array>

#include "harmex/field/harmonic_field.hpp"
#include "harmex/field/neumann_form.hpp"

namespace harmex::field {

/// One weight per face in map::kFaceNeighbours' order (+x, -x, +y, -y, +z, -z); 0 where the
/// neighbour is outside the domain (and for z in 2D). The diagonal is their sum.
using FaceWeights = std::array<double, 6>;

/// The face weights of cell c (any cell; the rule looks only at which neighbours are in the
/// domain).
FaceWeights face_weights(const HarmonicField& field, const map::CellIndex& c, NeumannForm form);

}  // namespace harmex::field
