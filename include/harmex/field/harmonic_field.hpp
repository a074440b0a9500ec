// The harmonic field phi over the known free space (paper section IV): one double per cell of
// a regular grid, with each cell's role in the boundary value problem. Queries at a world
// point interpolate between cell centres and treat walls as mirrors (Eq. (4), (5), (9)), so
// the gradient near a wall is tangential to it; the per-cell stencil and gradient also take
// the finite-volume face form (see neumann_form.hpp).
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "harmex/field/neumann_form.hpp"
#include "harmex/map/dense_grid.hpp"

namespace harmex::field {

/// A cell's part in the boundary value problem (an explicit enum, never two booleans).
enum class CellRole : std::uint8_t {
  kWall = 0,      ///< occupied or outside the grid: Neumann, mirrors its neighbour (Eq. (9))
  kUnknown = 1,   ///< unexplored space, or free space not in the domain: no value, no mirror
  kInterior = 2,  ///< free cell of the domain: phi solves Eq. (8) (Eq. (7) in 2D)
  kFrontier = 3,  ///< Dirichlet sink, phi fixed (0 in the exploration problem, Eq. (3))
  kSource = 4,    ///< Dirichlet source, phi fixed (1 at the sensor cell)
};

const char* to_string(CellRole role);

/// True for the cells that carry a value: interior and Dirichlet cells.
inline bool in_domain(CellRole r) { return r >= CellRole::kInterior; }
inline bool is_dirichlet(CellRole r) { return r >= CellRole::kFrontier; }

/// phi and the cell roles over a GridGeometry (the grid's own: its indexing and point maps).
class HarmonicField : public map::GridGeometry {
 public:
  HarmonicField() = default;
  /// A field over dims cells of edge cell_m whose first cell's min corner is origin_m; every
  /// cell starts as kUnknown with phi 0. Throws InvalidArgument for bad geometry.
  HarmonicField(const Eigen::Vector3i& dims, const Eigen::Vector3d& origin_m, double cell_m);
  /// The same geometry as a grid (cells all kUnknown, phi 0).
  explicit HarmonicField(const map::DenseGrid& grid);

  /// Takes grid's geometry with every cell kUnknown and phi 0, reusing this field's memory
  /// (a planner re-solving at every scan keeps its arrays instead of faulting in new ones).
  void reset(const map::DenseGrid& grid);

  const map::GridGeometry& geometry() const { return *this; }
  bool empty() const { return phi_.empty(); }

  /// Role of a cell; anything outside the grid is a wall.
  CellRole role(const map::CellIndex& c) const {
    return contains(c) ? roles_[linear(c)] : CellRole::kWall;
  }
  CellRole role(std::size_t i) const { return roles_[i]; }
  /// phi at a cell (0 for cells outside the domain).
  double phi(const map::CellIndex& c) const { return phi_[linear(c)]; }
  double phi(std::size_t i) const { return phi_[i]; }
  void set(const map::CellIndex& c, CellRole role, double phi = 0.0);
  void set_phi(std::size_t i, double phi) { phi_[i] = phi; }
  void set_role(std::size_t i, CellRole role) { roles_[i] = role; }
  const std::vector<double>& values() const { return phi_; }
  const std::vector<CellRole>& roles() const { return roles_; }
  std::size_t count(CellRole role) const;

  /// The stencil's prediction for a domain cell from its neighbours: Eq. (8) (Eq. (7) in 2D)
  /// weighted by field::face_weights. Under kMirror a wall neighbour is replaced by the
  /// mirror of the opposite one (Eq. (9)): per axis, two domain neighbours add phi+ + phi-,
  /// one adds twice its value, none drops the axis; under kFace it is the mean of the domain
  /// neighbours (a wall face carries no flux). A converged interior cell equals this.
  /// Unknown neighbours (only next to Dirichlet cells) count as walls. NaN if the cell has
  /// no domain neighbour.
  double stencil_average(const map::CellIndex& c, NeumannForm form = NeumannForm::kMirror) const;

  /// Gradient of phi (per metre) at a domain cell's centre by central differences with a
  /// wall neighbour's fictitious value: under kMirror the mirror of the opposite one (so
  /// that component is 0, Eq. (4), (9)), under kFace the cell's own (zero gradient on the
  /// wall face, half the one-sided difference at the centre); an unknown neighbour gives the
  /// one-sided difference toward it.
  Eigen::Vector3d cell_gradient(const map::CellIndex& c,
                                NeumannForm form = NeumannForm::kMirror) const;

  /// Trilinear interpolation between the centres around p of the domain cells connected to
  /// p's cell inside that 2x2x2 block (walls and cells across a wall corner drop out and the
  /// weights renormalise). nullopt if p is not in a domain cell.
  std::optional<double> value(const Eigen::Vector3d& p) const;
  /// The same interpolation of cell_gradient (continuous, tangential along walls).
  std::optional<Eigen::Vector3d> gradient(const Eigen::Vector3d& p) const;

  /// Gradient and value in one pass, plus the largest |phi| among the cells used: the scale
  /// that makes a gradient floor relative (phi may be 1e-12 far from the sensor).
  struct Sample {
    double value = 0.0;
    Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
    double scale = 0.0;
  };
  std::optional<Sample> sample(const Eigen::Vector3d& p) const;

 private:
  std::vector<CellRole> roles_;
  std::vector<double> phi_;
};

}  // namespace harmex::field
