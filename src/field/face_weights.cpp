#include "harmex/field/face_weights.hpp"

#include "harmex/map/frontier.hpp"

namespace harmex::field {

FaceWeights face_weights(const HarmonicField& field, const map::CellIndex& c, NeumannForm form) {
  FaceWeights w{};
  const int axes = field.is_2d() ? 2 : 3;
  for (int a = 0; a < axes; ++a) {
    const bool has[2] = {in_domain(field.role(c + map::kFaceNeighbours[2 * a])),
                         in_domain(field.role(c + map::kFaceNeighbours[2 * a + 1]))};
    // Eq. (9): with one neighbour missing, the present one stands for both.
    const double weight = form == NeumannForm::kFace || (has[0] && has[1]) ? 1.0 : 2.0;
    for (int s = 0; s < 2; ++s) w[2 * a + s] = has[s] ? weight : 0.0;
  }
  return w;
}

}  // namespace harmex::field
