// The two discrete forms of the zero-Neumann wall (paper Eq. (4), (5)) every solver, the
// multigrid hierarchy and the flux streamline share (field::face_weights is the rule):
// - kMirror, the paper's Eq. (9): the wall's fictitious value mirrors the opposite
//   neighbour, which puts the effective wall on the centre plane of the wall-adjacent
//   cells; the matrix is not symmetric (Table I and every speed figure use it).
// - kFace, the finite-volume form: no flux through a wall face, which puts the wall on the
//   face (half a cell further out); the matrix is symmetric, so conjugate gradients apply.
#pragma once

#include <string>

namespace harmex::field {

enum class NeumannForm { kMirror, kFace };

/// "mirror", "face".
const char* to_string(NeumannForm form);
/// Parses the names to_string writes; throws InvalidArgument for anything else.
NeumannForm parse_neumann_form(const std::string& name);

}  // namespace harmex::field
