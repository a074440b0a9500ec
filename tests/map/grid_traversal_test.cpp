// The grid walk against a brute-force cell list: the segment sampled finely, plus every cell
// touching each exact crossing point (a point where the segment meets a cell face), on seeded
// random segments and on the corner cases: segments exactly through cell corners and edges,
// along cell faces, of zero length, leaving the grid, in 2D grids and in metres.
#include "harmex/map/grid_traversal.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace harmex::map {
namespace {

using Eigen::Vector3d;
using Key = std::array<int, 3>;

Key key(const CellIndex& c) { return {c.x(), c.y(), c.z()}; }

std::vector<CellVisit> walk(const GridRay& ray, CornerRule rule) {
  std::vector<CellVisit> out;
  EXPECT_TRUE(traverse(ray, rule, [&](const CellVisit& v) {
    out.push_back(v);
    return out.size() < 100000;  // a runaway walk fails instead of hanging
  }));
  return out;
}

std::set<Key> cells_of(const std::vector<CellVisit>& visits) {
  std::set<Key> s;
  for (const CellVisit& v : visits) s.insert(key(v.cell));
  return s;
}

bool moves(const GridRay& ray, int a) { return std::abs(ray.direction[a]) >= ray.min_direction; }
Vector3d point_at(const GridRay& ray, double t) {
  return ray.start + t * ray.direction / ray.cell_length;
}
double end_of(const GridRay& ray) { return ray.t_end - ray.tie_t; }

// The faces the segment crosses along axis a, with the t of each, computed directly (not by
// the walk's running sums): beyond the start cell, up to the end.
struct Crossing {
  double t;
  int axis;
  int face;  // the face's coordinate
};
std::vector<Crossing> crossings(const GridRay& ray) {
  std::vector<Crossing> out;
  for (int a = 0; a < 3; ++a) {
    if (!moves(ray, a)) continue;
    const double d = ray.direction[a] / ray.cell_length;
    const int first = static_cast<int>(std::floor(ray.start[a])) + (d > 0 ? 1 : 0);
    for (int k = first;; k += d > 0 ? 1 : -1) {
      const double t = (k - ray.start[a]) / d;
      if (t >= end_of(ray)) break;
      out.push_back({t, a, k});
    }
  }
  return out;
}

// True if axis b crosses face m at (about) this point of the segment.
bool crosses_face(const GridRay& ray, int b, double coordinate, int* m) {
  if (!moves(ray, b)) return false;
  const double r = std::round(coordinate);
  if (std::abs(coordinate - r) > 1e-9) return false;
  *m = static_cast<int>(r);
  const int first = static_cast<int>(std::floor(ray.start[b]));
  return ray.direction[b] > 0 ? *m > first : *m <= first;
}

// Brute force for kAllCellsAtCorner: the start cell, the cells of fine samples, and at each
// crossing point every cell touching it (both sides of every face crossed there).
std::set<Key> brute_force(const GridRay& ray) {
  std::set<Key> out = {key(GridGeometry::floor_cell(ray.start))};
  const double end = end_of(ray);
  const int samples = 4000;
  for (int i = 0; i < samples && std::isfinite(end); ++i) {
    out.insert(key(GridGeometry::floor_cell(point_at(ray, end * (i + 0.5) / samples))));
  }
  for (const Crossing& x : crossings(ray)) {
    Vector3d p = point_at(ray, x.t);
    p[x.axis] = x.face;
    std::array<std::vector<int>, 3> options;
    for (int b = 0; b < 3; ++b) {
      int m = 0;
      if (b == x.axis || crosses_face(ray, b, p[b], &m)) {
        const int face = b == x.axis ? x.face : m;
        options[b] = {face - 1, face};
      } else {
        options[b] = {static_cast<int>(std::floor(p[b]))};
      }
    }
    for (int i : options[0])
      for (int j : options[1])
        for (int k : options[2]) out.insert({i, j, k});
  }
  return out;
}

// The kOneCell reference: the crossings in order of t (exact ties by axis), one face each.
std::vector<Key> one_cell_reference(const GridRay& ray) {
  std::vector<Crossing> xs = crossings(ray);
  std::stable_sort(xs.begin(), xs.end(), [](const Crossing& a, const Crossing& b) {
    return a.t < b.t || (a.t == b.t && a.axis < b.axis);
  });
  CellIndex c = GridGeometry::floor_cell(ray.start);
  std::vector<Key> out = {key(c)};
  for (const Crossing& x : xs) {
    c[x.axis] += ray.direction[x.axis] > 0 ? 1 : -1;
    out.push_back(key(c));
  }
  return out;
}

// Every check on one ray: both rules against the brute force and each other.
void check_ray(const GridRay& ray, const std::string& what) {
  SCOPED_TRACE(what);
  const std::vector<CellVisit> all = walk(ray, CornerRule::kAllCellsAtCorner);
  const std::vector<CellVisit> one = walk(ray, CornerRule::kOneCell);
  const std::set<Key> expected = brute_force(ray);
  EXPECT_EQ(cells_of(all), expected);
  EXPECT_EQ(cells_of(all).size(), all.size()) << "a cell visited twice";
  std::vector<Key> one_keys;
  for (const CellVisit& v : one) one_keys.push_back(key(v.cell));
  EXPECT_EQ(one_keys, one_cell_reference(ray));
  for (const std::vector<CellVisit>* w : {&all, &one}) {
    const std::vector<CellVisit>& visits = *w;
    ASSERT_FALSE(visits.empty());
    EXPECT_EQ(visits.front().cell, GridGeometry::floor_cell(ray.start));
    EXPECT_EQ(visits.front().crossed, 0);
    EXPECT_EQ(visits.front().t_enter, 0.0);
    for (std::size_t i = 1; i < visits.size(); ++i) {
      EXPECT_GE(visits[i].t_enter, visits[i - 1].t_enter);
      EXPECT_LT(visits[i].t_enter, end_of(ray));
      EXPECT_GE(visits[i].t_exit, visits[i].t_enter);
      EXPECT_LE(visits[i].t_exit, ray.t_end);
      EXPECT_NE(visits[i].crossed, 0);
    }
  }
  // One face at a time: each cell shares a face with the one before.
  for (std::size_t i = 1; i < one.size(); ++i) {
    EXPECT_EQ((one[i].cell - one[i - 1].cell).cwiseAbs().sum(), 1);
    EXPECT_EQ(one[i].crossed, 1 << one[i].axis());
  }
}

GridRay segment(const Vector3d& a, const Vector3d& b) {
  GridRay ray;
  ray.start = a;
  ray.direction = b - a;
  return ray;
}

std::string describe(const GridRay& ray) {
  std::ostringstream s;
  s << "start (" << ray.start.transpose() << ") direction (" << ray.direction.transpose() << ")";
  return s.str();
}

TEST(GridTraversal, RandomSegmentsMatchTheBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 13.0);
  for (int trial = 0; trial < 300; ++trial) {
    const Vector3d a(u(rng), u(rng), u(rng));
    const Vector3d b = trial % 3 == 0 ? a + 0.3 * Vector3d(u(rng), u(rng), u(rng))
                                      : Vector3d(u(rng), u(rng), u(rng));
    check_ray(segment(a, b), describe(segment(a, b)));
  }
}

TEST(GridTraversal, SegmentsThroughCellCornersAndEdges) {
  // Quarter-cell coordinates and power-of-two steps: every crossing t is exact, so crossings
  // of two or three faces at once are exact ties.
  std::mt19937_64 rng(12);
  const double steps[] = {0.0, 0.5, 1.0, 2.0, 4.0, 8.0, -0.5, -1.0, -2.0, -4.0, -8.0};
  int corners = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Vector3d a, d;
    for (int k = 0; k < 3; ++k) {
      a[k] = static_cast<double>(static_cast<int>(rng() % 49) - 8) / 4.0;
      d[k] = steps[rng() % 11];
    }
    const GridRay ray = segment(a, a + d);
    check_ray(ray, describe(ray));
    const auto all = walk(ray, CornerRule::kAllCellsAtCorner);
    for (const CellVisit& v : all) corners += (v.crossed & (v.crossed - 1)) != 0 ? 1 : 0;
  }
  EXPECT_GT(corners, 100);  // the family does cross edges and corners exactly
}

TEST(GridTraversal, ADiagonalThroughACornerVisitsBothSideCellsOrTheXOneFirst) {
  const GridRay ray = segment(Vector3d(0.5, 0.5, 0.5), Vector3d(1.5, 1.5, 0.5));
  const auto all = walk(ray, CornerRule::kAllCellsAtCorner);
  ASSERT_EQ(all.size(), 4u);
  EXPECT_EQ(all[1].cell, CellIndex(1, 0, 0));
  EXPECT_EQ(all[2].cell, CellIndex(0, 1, 0));
  EXPECT_EQ(all[3].cell, CellIndex(1, 1, 0));
  EXPECT_EQ(all[3].crossed, 3);
  EXPECT_EQ(all[1].t_exit, all[1].t_enter);  // touched at the corner only
  EXPECT_EQ(all[3].t_enter, 0.5);
  EXPECT_EQ(all[3].t_exit, 1.0);
  const auto one = walk(ray, CornerRule::kOneCell);
  ASSERT_EQ(one.size(), 3u);
  EXPECT_EQ(one[1].cell, CellIndex(1, 0, 0));
  EXPECT_EQ(one[2].cell, CellIndex(1, 1, 0));
  // Through a 3D corner: all 7 cells of the little cube beyond it.
  const auto cube = walk(segment(Vector3d(0.5, 0.5, 0.5), Vector3d(1.5, 1.5, 1.5)),
                         CornerRule::kAllCellsAtCorner);
  EXPECT_EQ(cube.size(), 8u);
}

TEST(GridTraversal, SegmentsAlongFacesStayOnTheUpperSide) {
  // On the plane y = 2 (a face between rows 1 and 2), moving along x: row 2 only.
  const GridRay along = segment(Vector3d(0.25, 2.0, 0.5), Vector3d(3.75, 2.0, 0.5));
  for (CornerRule rule : {CornerRule::kAllCellsAtCorner, CornerRule::kOneCell}) {
    const auto v = walk(along, rule);
    ASSERT_EQ(v.size(), 4u);
    for (int i = 0; i < 4; ++i) EXPECT_EQ(v[i].cell, CellIndex(i, 2, 0));
  }
  // On an edge (y = 2, z = 1) along x; and from a face moving down it crosses at once.
  check_ray(segment(Vector3d(0.25, 2.0, 1.0), Vector3d(3.75, 2.0, 1.0)), "edge");
  const auto down =
      walk(segment(Vector3d(0.5, 2.0, 0.5), Vector3d(0.5, 1.5, 0.5)), CornerRule::kOneCell);
  ASSERT_EQ(down.size(), 2u);
  EXPECT_EQ(down[1].cell, CellIndex(0, 1, 0));
  EXPECT_EQ(down[1].t_enter, 0.0);
  // Ending exactly on a face: the cell beyond is not entered.
  const auto to_face = walk(segment(Vector3d(0.0, 0.5, 0.5), Vector3d(2.0, 0.5, 0.5)),
                            CornerRule::kAllCellsAtCorner);
  EXPECT_EQ(to_face.size(), 2u);
}

TEST(GridTraversal, AZeroLengthSegmentVisitsItsCellAlone) {
  for (const Vector3d& p : {Vector3d(0.3, 0.4, 0.5), Vector3d(1.0, 2.0, 3.0)}) {
    for (CornerRule rule : {CornerRule::kAllCellsAtCorner, CornerRule::kOneCell}) {
      const auto v = walk(segment(p, p), rule);
      ASSERT_EQ(v.size(), 1u);
      EXPECT_EQ(v[0].cell, GridGeometry::floor_cell(p));
      EXPECT_EQ(v[0].t_exit, 1.0);
    }
  }
  // An infinite ray of no direction ends too.
  GridRay still;
  still.t_end = std::numeric_limits<double>::infinity();
  EXPECT_EQ(walk(still, CornerRule::kOneCell).size(), 1u);
}

TEST(GridTraversal, LeavingTheGridIsTheVisitorsCall) {
  const GridGeometry g({4, 3, 2}, Vector3d(-1.0, 0.5, 2.0), 0.25);
  const Vector3d a = g.center({1, 1, 0});
  const Vector3d b = a + Vector3d(-0.9, 0.07, 0.02);  // out through x = 0 and beyond
  const GridRay ray = segment_ray(g, a, b);
  check_ray(ray, "leaving");
  const auto v = walk(ray, CornerRule::kOneCell);
  EXPECT_LT(v.back().cell.x(), 0);  // the walk goes on past the grid's edge
  std::vector<CellIndex> inside;
  const bool reached = traverse(ray, CornerRule::kOneCell, [&](const CellVisit& c) {
    if (!g.contains(c.cell)) return false;
    inside.push_back(c.cell);
    return true;
  });
  EXPECT_FALSE(reached);
  ASSERT_EQ(inside.size(), 2u);
  EXPECT_EQ(inside.back(), CellIndex(0, 1, 0));
}

TEST(GridTraversal, TwoDimensionalGridsWalkInTheirLayer) {
  const GridGeometry g({12, 9, 1}, Vector3d(0.3, -0.2, 5.0), 0.2);
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-0.5, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector3d a(u(rng), u(rng), 10.0 * u(rng));
    const Vector3d b(u(rng), u(rng), -10.0 * u(rng));
    const GridRay ray = segment_ray(g, a, b);
    EXPECT_EQ(ray.direction.z(), 0.0);
    check_ray(ray, describe(ray));
    for (const CellVisit& v : walk(ray, CornerRule::kAllCellsAtCorner)) EXPECT_EQ(v.cell.z(), 0);
    // The same cells as the segment at the layer's own height.
    Vector3d a0 = a, b0 = b;
    a0.z() = b0.z() = 5.1;
    EXPECT_EQ(
        cells_of(walk(segment(g.grid_units(a0), g.grid_units(b0)), CornerRule::kAllCellsAtCorner)),
        cells_of(walk(ray, CornerRule::kAllCellsAtCorner)));
  }
}

TEST(GridTraversal, RaysInMetresOutToARange) {
  // A unit ray with t in metres (cell_length = the cell size) out to 1.3 m, and the same as
  // a segment in grid units.
  std::mt19937_64 rng(14);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = 0.2;
  for (int trial = 0; trial < 100; ++trial) {
    GridRay metres;
    metres.start = Vector3d(2.0 + n(rng), 3.0 + n(rng), n(rng));
    metres.direction = Vector3d(n(rng), n(rng), n(rng)).normalized();
    metres.cell_length = h;
    metres.t_end = 1.3;
    check_ray(metres, describe(metres));
    const GridRay units = segment(metres.start, metres.start + metres.direction * 1.3 / h);
    EXPECT_EQ(cells_of(walk(metres, CornerRule::kOneCell)),
              cells_of(walk(units, CornerRule::kOneCell)));
    // Open-ended, stopped by the visitor at the range: the same cells.
    GridRay open = metres;
    open.t_end = std::numeric_limits<double>::infinity();
    std::set<Key> seen;
    EXPECT_FALSE(traverse(open, CornerRule::kOneCell, [&](const CellVisit& v) {
      if (v.t_enter >= 1.3) return false;
      seen.insert(key(v.cell));
      return true;
    }));
    EXPECT_EQ(seen, cells_of(walk(metres, CornerRule::kOneCell)));
  }
}

TEST(GridTraversal, TiesWithinTieTCountAsOneCrossing) {
  // Crossings 1e-12 apart: one corner with tie_t, two faces (the x cell first) without.
  GridRay ray = segment(Vector3d(0.5, 0.5 + 1e-12, 0.5), Vector3d(1.5, 1.5 + 1e-12, 0.5));
  EXPECT_EQ(walk(ray, CornerRule::kAllCellsAtCorner).size(), 3u);
  ray.tie_t = 1e-9;
  EXPECT_EQ(walk(ray, CornerRule::kAllCellsAtCorner).size(), 4u);
  // And an end within tie_t of a face does not cross it.
  GridRay short_of = segment(Vector3d(0.5, 0.5, 0.5), Vector3d(2.0 + 1e-12, 0.5, 0.5));
  EXPECT_EQ(walk(short_of, CornerRule::kAllCellsAtCorner).size(), 3u);
  short_of.tie_t = 1e-9;
  EXPECT_EQ(walk(short_of, CornerRule::kAllCellsAtCorner).size(), 2u);
}

}  // namespace
}  // namespace harmex::map
