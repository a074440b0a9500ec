// The gain-field planner: the ascent ends on a frontier cell through free cells from random
// starts on random worlds, large kappa picks the geodesically nearest cluster (Varadhan's
// limit), small kappa the larger one, and the planner completes a small room.
#include "harmex/plan/gain_field_planner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/geodesic.hpp"
#include "harmex/plan/nearest_frontier_planner.hpp"
#include "harmex/plan/path_utils.hpp"
#include "test_worlds.hpp"

namespace harmex::plan {
namespace {

using explore::Termination;
using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// A 2D room of 0.2 m cells with two frontier openings: a small one (3 cells) in the left
// wall and a large one (21 cells, the whole right wall). A wall from the top down to a 1-cell
// gap stands between the sensor and the large opening, so the large opening is nearer in a
// straight line (3.0 m) but farther by path (4.5 m) than the small one (3.8 m).
struct TwoFrontiers {
  DenseGrid grid;
  Eigen::Vector3d sensor;
  int small_x = 1, large_x = 0;
};

TwoFrontiers two_frontiers() {
  TwoFrontiers w;
  const int nx = 36, ny = 23;
  w.grid = DenseGrid({nx, ny, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  DenseGrid& g = w.grid;
  for (int x = 0; x < nx; ++x) {
    g.set(CellIndex(x, 0, 0), CellState::kOccupied);
    g.set(CellIndex(x, ny - 1, 0), CellState::kOccupied);
  }
  for (int y = 0; y < ny; ++y) {
    g.set(CellIndex(0, y, 0), y >= 10 && y <= 12 ? CellState::kUnknown : CellState::kOccupied);
    g.set(CellIndex(nx - 1, y, 0),
          y >= 1 && y < ny - 1 ? CellState::kUnknown : CellState::kOccupied);
  }
  // The wall x = 28 from y = 2 up to the top: the way right goes through the gap at y = 1.
  for (int y = 2; y < ny - 1; ++y) g.set(CellIndex(28, y, 0), CellState::kOccupied);
  w.large_x = nx - 2;
  w.sensor = g.center(CellIndex(19, 14, 0));
  return w;
}

GainFieldPlannerParams one_cluster_per_opening(double kappa_per_m) {
  GainFieldPlannerParams p;
  p.kappa_per_m = kappa_per_m;
  p.clusters.max_extent_m = 10.0;  // each opening one cluster
  return p;
}

TEST(GainFieldPlanner, LargeKappaGoesToTheGeodesicallyNearestClusterSmallKappaToTheLarger) {
  const TwoFrontiers w = two_frontiers();
  // The hand-made distances hold: by path the small opening is the nearer, by air the large.
  const auto sensor_cell = *w.grid.cell_of(w.sensor);
  std::vector<int> side(w.grid.size(), -1);
  for (std::size_t i = 0; i < w.grid.size(); ++i) {
    const CellIndex c = w.grid.unlinear(i);
    if (map::is_frontier(w.grid, c)) side[i] = c.x() == w.small_x ? 0 : 1;
  }
  const GroupDistances d = nearest_in_groups(w.grid, sensor_cell, side, 2);
  ASSERT_LT(d.distance_m[0], d.distance_m[1]);
  double air[2] = {1e9, 1e9};  // the straight-line distance to each opening
  for (std::size_t i = 0; i < w.grid.size(); ++i) {
    if (side[i] >= 0)
      air[side[i]] = std::min(air[side[i]], (w.grid.center(w.grid.unlinear(i)) - w.sensor).norm());
  }
  ASSERT_GT(air[0], air[1]);
  const PlanResult nearest = NearestFrontierPlanner(PlannerConfig{}).plan({w.grid, w.sensor});
  ASSERT_EQ(nearest.target->x(), w.small_x);

  for (const double kappa : {4.0, 8.0}) {
    SCOPED_TRACE("kappa " + std::to_string(kappa));
    GainFieldPlanner planner(one_cluster_per_opening(kappa));
    const PlanResult r = planner.plan({w.grid, w.sensor});
    ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
    EXPECT_EQ(r.fallbacks, 0) << r.message;  // the field resolved it, not Varadhan's limit
    EXPECT_EQ(r.target->x(), w.small_x) << r.message;
  }
  for (const double kappa : {0.02, 0.1}) {
    SCOPED_TRACE("kappa " + std::to_string(kappa));
    GainFieldPlanner planner(one_cluster_per_opening(kappa));
    const PlanResult r = planner.plan({w.grid, w.sensor});
    ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
    EXPECT_EQ(r.fallbacks, 0) << r.message;
    EXPECT_EQ(r.target->x(), w.large_x) << r.message;
  }
}

TEST(GainFieldPlanner, AscentsFromRandomStartsEndOnAFrontierThroughFreeCells) {
  for (const bool two_d : {true, false}) {
    for (int seed = 0; seed < 6; ++seed) {
      const testworlds::RandomWorld w = testworlds::random_partial_world(seed, two_d);
      const CellIndex s0 = *w.grid.cell_of(w.sensor);
      const std::vector<std::uint8_t> reach = reachable_mask(w.grid, s0);
      std::vector<CellIndex> starts;
      for (std::size_t i = 0; i < w.grid.size(); ++i) {
        const CellIndex c = w.grid.unlinear(i);
        if (reach[i] && w.grid.state(i) == CellState::kFree && !map::is_frontier(w.grid, c)) {
          starts.push_back(c);
        }
      }
      std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
      for (const double kappa : {0.3, 1.0, 4.0}) {
        GainFieldPlanner planner(one_cluster_per_opening(kappa));
        for (int k = 0; k < 5 && !starts.empty(); ++k) {
          const CellIndex c = starts[rng() % starts.size()];
          const Eigen::Vector3d start = w.grid.center(c) + Eigen::Vector3d(0.03, -0.02, 0.01);
          const PlanResult r = planner.plan({w.grid, start});
          SCOPED_TRACE((two_d ? "2D seed " : "3D seed ") + std::to_string(seed) + " kappa " +
                       std::to_string(kappa) + ": " + r.message);
          ASSERT_EQ(r.status, PlanStatus::kPath);
          EXPECT_EQ(r.fallbacks, 0);
          ASSERT_TRUE(r.target.has_value());
          EXPECT_TRUE(map::is_frontier(w.grid, *r.target));
          EXPECT_EQ(w.grid.cell_of(r.path.back()), r.target);
          std::string why;
          EXPECT_TRUE(path_is_free(w.grid, r.path, &why)) << why;
        }
      }
    }
  }
}

TEST(GainFieldPlanner, AFarSensorUnresolvedByTheSolveTakesVaradhansLimit) {
  // A 1-cell corridor 60 m long with a frontier at its end: at kappa 20 per metre phi at
  // the sensor would be exp(-1200), below any double; the planner goes by the limit.
  DenseGrid g({302, 3, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kOccupied);
  for (int x = 1; x < 301; ++x) g.set(CellIndex(x, 1, 0), CellState::kFree);
  g.set(CellIndex(301, 1, 0), CellState::kUnknown);
  GainFieldPlanner planner(one_cluster_per_opening(20.0));
  const PlanResult r = planner.plan({g, g.center(CellIndex(1, 1, 0))});
  ASSERT_EQ(r.status, PlanStatus::kPath) << r.message;
  EXPECT_EQ(r.fallbacks, 1);
  EXPECT_EQ(*r.target, CellIndex(300, 1, 0));
  std::string why;
  EXPECT_TRUE(path_is_free(g, r.path, &why)) << why;
}

TEST(GainFieldPlanner, NoFrontierSensorOnAFrontierAndBadParams) {
  DenseGrid closed({8, 8, 1}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  GainFieldPlanner planner;
  EXPECT_EQ(planner.plan({closed, closed.center(CellIndex(3, 3, 0))}).status,
            PlanStatus::kNoFrontier);
  closed.set(CellIndex(7, 3, 0), CellState::kUnknown);
  const PlanResult on = planner.plan({closed, closed.center(CellIndex(6, 3, 0))});
  EXPECT_EQ(on.status, PlanStatus::kPath);
  EXPECT_EQ(*on.target, CellIndex(6, 3, 0));
  GainFieldPlannerParams bad;
  bad.kappa_per_m = -1.0;
  EXPECT_THROW(GainFieldPlanner{bad}, InvalidArgument);
  bad = GainFieldPlannerParams{};
  bad.gain_exponent = -0.5;
  EXPECT_THROW(GainFieldPlanner{bad}, InvalidArgument);
  bad = GainFieldPlannerParams{};
  bad.clusters.max_extent_m = 0.0;
  EXPECT_THROW(GainFieldPlanner{bad}, InvalidArgument);
}

TEST(GainFieldPlanner, CompletesASmallRoomWithTheExplorer) {
  for (const bool two_d : {false, true}) {
    SCOPED_TRACE(two_d ? "2D" : "3D");
    GainFieldPlanner planner;
    const explore::ExplorationResult r = testworlds::explore_small_room(planner, two_d);
    EXPECT_EQ(r.termination, Termination::kComplete) << r.message;
    if (!two_d) {
      EXPECT_GE(r.explored_surface_fraction, 0.99);
    }
    for (const explore::PathPose& p : r.path) {
      EXPECT_EQ(r.map.state_at(p.position), CellState::kFree) << p.position.transpose();
    }
  }
}

}  // namespace
}  // namespace harmex::plan
