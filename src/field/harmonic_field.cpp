#include "harmex/field/harmonic_field.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "harmex/core/error.hpp"
#include "harmex/field/face_weights.hpp"
#include "harmex/map/frontier.hpp"

namespace harmex::field {

const char* to_string(CellRole role) {
  switch (role) {
    case CellRole::kWall:
      return "wall";
    case CellRole::kUnknown:
      return "unknown";
    case CellRole::kInterior:
      return "interior";
    case CellRole::kFrontier:
      return "frontier";
    case CellRole::kSource:
      return "source";
  }
  return "?";
}

HarmonicField::HarmonicField(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m,
                             double cell_m)
    : GridGeometry(dims, origin_m, cell_m), roles_(size(), CellRole::kUnknown), phi_(size(), 0.0) {}

HarmonicField::HarmonicField(const map::DenseGrid& grid)
    : HarmonicField(grid.dims(), grid.origin_m(), grid.cell_m()) {}

void HarmonicField::reset(const map::DenseGrid& grid) {
  static_cast<map::GridGeometry&>(*this) = grid.geometry();
  roles_.assign(grid.size(), CellRole::kUnknown);
  phi_.assign(grid.size(), 0.0);
}

void HarmonicField::set(const map::CellIndex& c, CellRole role, double phi) {
  const std::size_t i = linear(c);
  roles_[i] = role;
  phi_[i] = phi;
}

std::size_t HarmonicField::count(CellRole role) const {
  return static_cast<std::size_t>(std::count(roles_.begin(), roles_.end(), role));
}

double HarmonicField::stencil_average(const map::CellIndex& c, NeumannForm form) const {
  // The weights of the operator's row (face_weights: the one rule), so a converged interior
  // cell equals its weighted mean whichever form it was solved with.
  const FaceWeights w = face_weights(*this, c, form);
  double sum = 0.0;
  double weight = 0.0;
  for (int k = 0; k < 6; ++k) {
    if (w[k] == 0.0) continue;
    sum += w[k] * phi(c + map::kFaceNeighbours[k]);
    weight += w[k];
  }
  return weight > 0.0 ? sum / weight : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Vector3d HarmonicField::cell_gradient(const map::CellIndex& c, NeumannForm form) const {
  Eigen::Vector3d g = Eigen::Vector3d::Zero();
  const int axes = is_2d() ? 2 : 3;
  const double v = phi(c);
  for (int a = 0; a < axes; ++a) {
    const map::CellIndex p = c + map::kFaceNeighbours[2 * a];
    const map::CellIndex m = c + map::kFaceNeighbours[2 * a + 1];
    const CellRole rp = role(p);
    const CellRole rm = role(m);
    const bool hp = in_domain(rp);
    const bool hm = in_domain(rm);
    if (hp && hm) {
      g[a] = (phi(p) - phi(m)) / (2.0 * cell_m());
    } else if (hp && rm == CellRole::kUnknown) {
      g[a] = (phi(p) - v) / cell_m();  // open toward unknown space: one-sided
    } else if (hm && rp == CellRole::kUnknown) {
      g[a] = (v - phi(m)) / cell_m();
    } else if (form == NeumannForm::kFace && (hp || hm)) {
      // The face form's fictitious wall value is the cell's own: zero flux through the face.
      g[a] = hp ? (phi(p) - v) / (2.0 * cell_m()) : (v - phi(m)) / (2.0 * cell_m());
    }
    // Otherwise (kMirror) a wall on one side mirrors the other (Eq. (9)): zero normal
    // derivative.
  }
  return g;
}

namespace {

// The 2x2x2 block of cell centres around p, its trilinear weights, and which of its corners
// are domain cells connected to p's own cell within the block.
struct Block {
  map::CellIndex base;  // corner (0,0,0)
  double w[8];
  bool use[8];
};

bool make_block(const HarmonicField& f, const Eigen::Vector3d& p, Block& b) {
  const Eigen::Vector3d u = f.grid_units(p);
  const std::optional<map::CellIndex> own = f.cell_at_units(u);
  if (!own || !in_domain(f.role(*own))) return false;
  Eigen::Vector3d t;
  for (int a = 0; a < 3; ++a) {
    const double s = u[a] - 0.5;
    b.base[a] = static_cast<int>(std::floor(s));
    t[a] = s - b.base[a];
  }
  const bool flat = f.is_2d();
  if (flat) {
    b.base.z() = 0;
    t.z() = 0.0;
  }
  bool ok[8];
  for (int k = 0; k < 8; ++k) {
    const map::CellIndex c = b.base + map::CellIndex(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const double wx = (k & 1) ? t.x() : 1.0 - t.x();
    const double wy = (k & 2) ? t.y() : 1.0 - t.y();
    const double wz = (k & 4) ? t.z() : 1.0 - t.z();
    b.w[k] = wx * wy * wz;
    ok[k] = !(flat && (k & 4)) && in_domain(f.role(c));
    b.use[k] = false;
  }
  // Flood from p's own corner through face-adjacent corners (one bit apart), so a cell across
  // a wall's edge or corner does not leak into the interpolation.
  const map::CellIndex d = *own - b.base;
  const int start = d.x() | (d.y() << 1) | (d.z() << 2);
  int stack[8];
  int top = 0;
  stack[top++] = start;
  b.use[start] = true;
  while (top > 0) {
    const int k = stack[--top];
    for (int bit = 0; bit < 3; ++bit) {
      const int m = k ^ (1 << bit);
      if (ok[m] && !b.use[m]) {
        b.use[m] = true;
        stack[top++] = m;
      }
    }
  }
  return true;
}

}  // namespace

std::optional<HarmonicField::Sample> HarmonicField::sample(const Eigen::Vector3d& p) const {
  Block b;
  if (!make_block(*this, p, b)) return std::nullopt;
  Sample s;
  double wsum = 0.0;
  for (int k = 0; k < 8; ++k) {
    if (!b.use[k]) continue;
    const map::CellIndex c = b.base + map::CellIndex(k & 1, (k >> 1) & 1, (k >> 2) & 1);
    const double v = phi(c);
    s.value += b.w[k] * v;
    s.gradient += b.w[k] * cell_gradient(c);
    s.scale = std::max(s.scale, std::abs(v));
    wsum += b.w[k];
  }
  // p's own cell has weight >= 1/8, so wsum is never tiny.
  s.value /= wsum;
  s.gradient /= wsum;
  return s;
}

std::optional<double> HarmonicField::value(const Eigen::Vector3d& p) const {
  const auto s = sample(p);
  if (!s) return std::nullopt;
  return s->value;
}

std::optional<Eigen::Vector3d> HarmonicField::gradient(const Eigen::Vector3d& p) const {
  const auto s = sample(p);
  if (!s) return std::nullopt;
  return s->gradient;
}

}  // namespace harmex::field
