// HarmonicField's queries at world points (Eq. (4), (5)): the trilinear value and the
// interpolated central-difference gradient reproduce a linear phi = a + b.x exactly
// (one-sided differences toward unknown cells included), a wall mirrors (zero normal
// derivative, Eq. (9)), and on a smooth phi both converge to second order while the
// gradient agrees with finite differences of the interpolated value.
#include "harmex/field/harmonic_field.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <random>

namespace harmex::field {
namespace {

using Eigen::Vector3d;
using map::CellIndex;

using Phi = std::function<double(const Vector3d&)>;

// A field whose cells hold phi at their centres; the outer shell of cells is kUnknown when
// `unknown_shell`, the rest interior (a few of them Dirichlet, which carry values as well).
HarmonicField field_of(const Eigen::Vector3i& dims, const Vector3d& origin, double h,
                       const Phi& phi, bool unknown_shell) {
  HarmonicField f(dims, origin, h);
  for (std::size_t i = 0; i < f.size(); ++i) {
    const CellIndex c = f.unlinear(i);
    bool shell = false;
    for (int a = 0; a < (f.is_2d() ? 2 : 3); ++a) shell = shell || c[a] == 0 || c[a] == dims[a] - 1;
    CellRole role = i % 17 == 5 ? CellRole::kFrontier : CellRole::kInterior;
    if (i % 29 == 3) role = CellRole::kSource;
    if (shell && unknown_shell) role = CellRole::kUnknown;
    f.set(c, role, in_domain(role) ? phi(f.center(c)) : 0.0);
  }
  return f;
}

// A random world point whose grid units lie in [lo, hi) on every axis (z in the one layer of
// a 2D field).
Vector3d random_point(const HarmonicField& f, std::mt19937_64& rng, double lo, double hi) {
  Vector3d u;
  for (int a = 0; a < 3; ++a) {
    const double top = a == 2 && f.is_2d() ? 1.0 : f.dims()[a] - hi;
    const double bottom = a == 2 && f.is_2d() ? 0.0 : lo;
    u[a] = std::uniform_real_distribution<double>(bottom, top)(rng);
  }
  return f.origin_m() + u * f.cell_m();
}

void expect_linear_reproduced(const Eigen::Vector3i& dims) {
  SCOPED_TRACE(dims.transpose());
  const Vector3d origin(-0.3, 0.7, 1.1);
  const double h = 0.25, a = 0.7;
  Vector3d b(0.9, -1.3, 0.4);
  if (dims.z() == 1) b.z() = 0.0;
  const Phi phi = [&](const Vector3d& x) { return a + b.dot(x); };
  const HarmonicField f = field_of(dims, origin, h, phi, true);
  std::mt19937_64 rng(5);
  for (int k = 0; k < 500; ++k) {
    // Anywhere in the domain (cells 1..n-2): the interpolation cells all have gradient b,
    // those next to the unknown shell by their one-sided difference.
    const Vector3d p = random_point(f, rng, 1.0, 1.0);
    const auto g = f.gradient(p);
    ASSERT_TRUE(g) << p.transpose();
    EXPECT_LT((*g - b).norm(), 1e-12) << p.transpose();
    // Where the whole 2x2x2 block is in the domain, the value is exact too.
    const Vector3d q = random_point(f, rng, 1.5, 2.5);
    const auto v = f.value(q);
    ASSERT_TRUE(v);
    EXPECT_NEAR(*v, phi(q), 1e-12) << q.transpose();
  }
  // No value outside the domain: in the unknown shell, or outside the grid.
  EXPECT_FALSE(f.value(f.center(CellIndex(0, 2, 0))).has_value());
  EXPECT_FALSE(f.gradient(f.origin_m() - Vector3d::Constant(0.01)).has_value());
}

TEST(HarmonicField, ALinearFieldIsReproducedExactly) {
  expect_linear_reproduced({9, 8, 7});
  expect_linear_reproduced({12, 10, 1});
}

TEST(HarmonicField, AWallMirrorsSoTheGradientIsTangential) {
  const Phi phi = [](const Vector3d& x) { return 2.0 * x.x() + 3.0 * x.y(); };
  HarmonicField f = field_of({8, 8, 1}, Vector3d::Zero(), 0.5, phi, false);
  for (int y = 0; y < 8; ++y) f.set(CellIndex(6, y, 0), CellRole::kWall);
  // The cell beside the wall: no x component (Eq. (4), (9)); the y component is intact.
  const Vector3d g = f.cell_gradient(CellIndex(5, 3, 0));
  EXPECT_EQ(g.x(), 0.0);
  EXPECT_NEAR(g.y(), 3.0, 1e-12);
  // A cell further in still sees the full gradient.
  EXPECT_NEAR(f.cell_gradient(CellIndex(3, 3, 0)).x(), 2.0, 1e-12);
  // The wall cell itself carries no value.
  EXPECT_FALSE(f.value(f.center(CellIndex(6, 3, 0))).has_value());
}

struct Errors {
  double value = 0.0;     // |value(p) - phi(p)|
  double gradient = 0.0;  // |gradient(p) - grad phi(p)|
  double fd = 0.0;        // |gradient(p) - finite differences of value(p)|, per h
};

// The smooth phi = exp(x/2) cos(0.7 y) (1 + 0.3 z) on the box [0, 2] m^3 in cells of h, at
// points of the middle [0.6, 1.4] m^3 (away from the box's mirrored walls).
Errors smooth_errors(double h) {
  const Phi phi = [](const Vector3d& x) {
    return std::exp(0.5 * x.x()) * std::cos(0.7 * x.y()) * (1.0 + 0.3 * x.z());
  };
  const auto grad = [](const Vector3d& x) {
    const double e = std::exp(0.5 * x.x()), c = std::cos(0.7 * x.y());
    const double s = std::sin(0.7 * x.y()), w = 1.0 + 0.3 * x.z();
    return Vector3d(0.5 * e * c * w, -0.7 * e * s * w, 0.3 * e * c);
  };
  const int n = static_cast<int>(std::lround(2.0 / h));
  const HarmonicField f = field_of({n, n, n}, Vector3d::Zero(), h, phi, false);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> u(0.6, 1.4);
  Errors e;
  for (int k = 0; k < 300; ++k) {
    const Vector3d p(u(rng), u(rng), u(rng));
    const auto s = f.sample(p);
    if (!s) {
      ADD_FAILURE() << "no sample at " << p.transpose();
      return e;
    }
    e.value = std::max(e.value, std::abs(s->value - phi(p)));
    e.gradient = std::max(e.gradient, (s->gradient - grad(p)).norm());
    const double d = 1e-6 * h;  // within p's interpolation block but for a 1e-6 chance
    Vector3d fd;
    for (int a = 0; a < 3; ++a) {
      const Vector3d step = d * Vector3d::Unit(a);
      fd[a] = (*f.value(p + step) - *f.value(p - step)) / (2.0 * d);
    }
    e.fd = std::max(e.fd, (s->gradient - fd).norm() / h);
  }
  return e;
}

TEST(HarmonicField, ASmoothFieldConvergesAndItsGradientMatchesFiniteDifferences) {
  const Errors coarse = smooth_errors(0.2);
  const Errors mid = smooth_errors(0.1);
  const Errors fine = smooth_errors(0.05);
  // Second order: halving h divides the errors by about 4.
  EXPECT_GT(coarse.value / mid.value, 3.0);
  EXPECT_GT(mid.value / fine.value, 3.0);
  EXPECT_GT(coarse.gradient / mid.gradient, 3.0);
  EXPECT_GT(mid.gradient / fine.gradient, 3.0);
  EXPECT_LT(fine.gradient, 2e-3);
  // The interpolated value's own slope is exact to first order only (a trilinear cell is
  // linear along each axis), within h/2 times phi's second derivatives (below 1.5 here) of
  // the interpolated gradient; a wrong scale or sign would be off by O(1).
  for (const Errors* e : {&coarse, &mid, &fine}) EXPECT_LT(e->fd, 1.0);
  EXPECT_GT(coarse.fd, 0.05);  // the check can tell the two apart
}

}  // namespace
}  // namespace harmex::field
