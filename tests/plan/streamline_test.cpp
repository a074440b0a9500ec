// The streamline of max flow: it reaches a frontier, stays in known free space, is smooth on
// open ground, looks into the unknown at its end, survives long corridors where phi and its
// gradient are tiny, and its guard handles an inexact field.
#include "harmex/plan/streamline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "field/worlds.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/harmonic_plan.hpp"
#include "test_data.hpp"

namespace harmex::plan {
namespace {

using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// Every point, and every segment sampled finely, lies in free cells of the grid.
void expect_stays_in_free_space(const DenseGrid& g, const Streamline& s) {
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    const auto c = g.cell_of(s.points[k]);
    ASSERT_TRUE(c) << "point " << k << " outside the grid";
    ASSERT_EQ(g.state(*c), CellState::kFree) << "point " << k;
    if (k == 0) continue;
    EXPECT_LE((s.points[k] - s.points[k - 1]).norm(),
              0.5 * g.cell_m() * (1.0 + 1e-9) * std::sqrt(3.0));
    for (int t = 1; t < 16; ++t) {
      const Eigen::Vector3d q = s.points[k - 1] + (s.points[k] - s.points[k - 1]) * (t / 16.0);
      const auto cq = g.cell_of(q);
      ASSERT_TRUE(cq);
      ASSERT_EQ(g.state(*cq), CellState::kFree) << "segment " << k << " at " << t << "/16";
    }
  }
}

// The interpolated-gradient tracer these tests are about (the planner's default is the flux
// tracer, tests/plan/flux_streamline_test.cpp).
StreamlineParams gradient_tracer() {
  StreamlineParams p;
  p.tracer = StreamlineTracer::kGradient;
  return p;
}

bool is_frontier_cell(const DenseGrid& g, const CellIndex& c) { return map::is_frontier(g, c); }

TEST(Streamline, ReachesTheFrontierSmoothlyAndLooksIntoTheUnknown) {
  // An open 2D room, unknown space beyond its right wall segment.
  DenseGrid g({40, 30, 1}, Eigen::Vector3d(-2.0, 1.0, 0.0), 0.1, CellState::kFree);
  testing::fill_box(g, {39, 5, 0}, {39, 24, 0}, CellState::kUnknown);
  const Eigen::Vector3d start = g.center(CellIndex(5, 8, 0)) + Eigen::Vector3d(0.013, 0.021, 0);
  const HarmonicPlan plan =
      plan_harmonic_path(g, start, testing::converged_solver(), gradient_tracer());
  const Streamline& s = plan.streamline;
  ASSERT_TRUE(s.reached_frontier) << s.message;
  EXPECT_EQ(s.status, StreamlineStatus::kReachedFrontier);
  EXPECT_TRUE(is_frontier_cell(g, s.target_cell));
  EXPECT_EQ(s.fallbacks, 0);
  expect_stays_in_free_space(g, s);
  // Smooth: on open ground the heading turns little from one half-cell step to the next.
  double worst = 0.0;
  for (std::size_t k = 2; k < s.points.size(); ++k) {
    const Eigen::Vector3d a = (s.points[k - 1] - s.points[k - 2]).normalized();
    const Eigen::Vector3d b = (s.points[k] - s.points[k - 1]).normalized();
    worst = std::max(worst, std::acos(std::clamp(a.dot(b), -1.0, 1.0)));
  }
  EXPECT_LT(worst * 180.0 / M_PI, 15.0);
  EXPECT_GT(s.length_m, 2.5);
  EXPECT_NEAR(s.end_view_direction.norm(), 1.0, 1e-9);
  // The view points toward the unknown neighbour(s) of the target.
  EXPECT_GT(s.end_view_direction.x(), 0.7);
}

TEST(Streamline, RandomWorldsEndInAFrontierWithoutEnteringOccupiedOrUnknownCells) {
  const int count = testing::sanitized() ? 4 : 10;
  int tested = 0;
  for (int seed = 0; tested < count; ++seed) {
    const Eigen::Vector3i dims =
        seed % 3 == 0 ? Eigen::Vector3i(40, 34, 1) : Eigen::Vector3i(20, 18, 14);
    const DenseGrid g = testing::random_world(2000 + seed, dims);
    const auto sc = testing::random_free_cell(g, seed);
    if (!sc) continue;
    field::ProblemStats st;
    field::make_exploration_problem(g, *sc, &st);
    if (st.frontier_cells == 0) continue;
    ++tested;
    const HarmonicPlan plan =
        plan_harmonic_path(g, g.center(*sc), testing::converged_solver(), gradient_tracer());
    const Streamline& s = plan.streamline;
    ASSERT_TRUE(s.reached_frontier) << "seed " << seed << ": " << s.message;
    EXPECT_TRUE(is_frontier_cell(g, s.target_cell)) << "seed " << seed;
    // No guard fired (total_fallbacks also counts this tracer's corner turns).
    EXPECT_EQ(s.fallbacks, 0) << "seed " << seed;
    EXPECT_EQ(plan.total_fallbacks, s.corner_turns) << "seed " << seed;
    EXPECT_EQ(plan.solves, 1);
    expect_stays_in_free_space(g, s);
    // The path descends: phi at the end is below phi at the start.
    EXPECT_LT(*plan.field.value(s.points.back()), *plan.field.value(s.points.front()));
  }
}

TEST(Streamline, FollowsALongWindingCorridorPastItsSideRooms) {
  const testing::Corridor c = testing::winding_corridor();
  const HarmonicPlan plan = plan_harmonic_path(c.grid, c.grid.center(c.sensor),
                                               testing::converged_solver(), gradient_tracer());
  const Streamline& s = plan.streamline;
  ASSERT_TRUE(s.reached_frontier) << s.message;
  EXPECT_EQ(s.fallbacks, 0);
  EXPECT_EQ(plan.total_fallbacks, s.corner_turns);
  EXPECT_GE(s.length_m, 1000.0 * c.grid.cell_m());
  EXPECT_LE((s.target_cell - c.far_end).cwiseAbs().maxCoeff(), 1);
  expect_stays_in_free_space(c.grid, s);
  // The path descends into small phi near the far end and still finds its way (the floor
  // is relative), and it never detours into a side room: it is no longer than the corridor.
  EXPECT_LT(s.min_phi, 0.05);
  EXPECT_LT(s.length_m, 1.2 * (10 * 100 + 9 * 8) * c.grid.cell_m());
}

// True if p lies on the free side of the mirror plane (the centre plane, Eq. (9)) of every
// wall beside its cell.
bool inside_mirror_planes(const DenseGrid& g, const Eigen::Vector3d& p) {
  const Eigen::Vector3d u = (p - g.origin_m()) / g.cell_m();
  const CellIndex c(static_cast<int>(std::floor(u.x())), static_cast<int>(std::floor(u.y())),
                    static_cast<int>(std::floor(u.z())));
  for (int a = 0; a < 3; ++a) {
    const double frac = u[a] - c[a];
    CellIndex up = c, down = c;
    ++up[a];
    --down[a];
    const bool wall_up = !g.contains(up) || g.state(up) == CellState::kOccupied;
    const bool wall_down = !g.contains(down) || g.state(down) == CellState::kOccupied;
    if ((wall_up && frac > 0.5 + 1e-9) || (wall_down && frac < 0.5 - 1e-9)) return false;
  }
  return true;
}

TEST(Streamline, SlidesAlongAFloorAndIntoAnEdgeWithoutCrossingTheMirrorPlanes) {
  // A long low hall whose only frontier is a low gap in the far corner by one side wall. The
  // camera starts 2 cm above the floor and 2 cm from the side wall (where a walk along an
  // earlier path may leave it): the path must come onto the mirror planes at once, stay on
  // their free side all along the floor-wall edge, and not stall.
  DenseGrid g({40, 10, 8}, Eigen::Vector3d::Zero(), 0.2, CellState::kFree);
  testing::fill_box(g, {0, 0, 0}, {39, 9, 0}, CellState::kOccupied);   // floor
  testing::fill_box(g, {0, 0, 0}, {39, 0, 7}, CellState::kOccupied);   // side wall y-
  testing::fill_box(g, {39, 1, 1}, {39, 9, 7}, CellState::kOccupied);  // end wall
  testing::fill_box(g, {39, 1, 1}, {39, 2, 2}, CellState::kUnknown);   // ... with a low gap
  const Eigen::Vector3d start(1.1, 0.22, 0.22);
  ASSERT_FALSE(inside_mirror_planes(g, start));
  const HarmonicPlan plan =
      plan_harmonic_path(g, start, testing::converged_solver(), gradient_tracer());
  const Streamline& s = plan.streamline;
  ASSERT_TRUE(s.reached_frontier) << s.message;
  EXPECT_EQ(plan.total_fallbacks, 0);
  expect_stays_in_free_space(g, s);
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    EXPECT_TRUE(inside_mirror_planes(g, s.points[k])) << k << ": " << s.points[k].transpose();
  }
  EXPECT_LE(s.target_cell.z(), 2);
  EXPECT_LE(s.target_cell.y(), 2);
}

TEST(Streamline, GuardFallsBackOnAFieldWithALocalMinimum) {
  DenseGrid g({30, 20, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {29, 0, 0}, {29, 19, 0}, CellState::kUnknown);
  field::HarmonicField f;
  ASSERT_TRUE(
      field::solve_harmonic(g, CellIndex(2, 10, 0), testing::converged_solver(), f).converged());
  // Spoil the field: a pit a few cells down the path, deeper than its neighbours.
  const CellIndex pit(8, 10, 0);
  f.set_phi(f.linear(pit), 0.5 * f.phi(pit + CellIndex(1, 0, 0)));
  const Streamline s = follow_streamline(g, f, g.center(CellIndex(2, 10, 0)));
  EXPECT_GE(s.fallbacks, 1);
  // The pit is a local minimum: the discrete descent stalls there.
  EXPECT_EQ(s.status, StreamlineStatus::kStalled);
}

TEST(Streamline, RepeatedStallsHandTheRestOfThePathToDiscreteDescent) {
  // A corridor whose field is flattened over a 30-cell band (still strictly falling, by a
  // relative 1e-9 per cell: below the gradient floor) stalls the continuous path at every
  // resume; after max_fallbacks the rest is discrete descent, which reaches the frontier.
  DenseGrid g({60, 5, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {59, 0, 0}, {59, 4, 0}, CellState::kUnknown);
  field::HarmonicField f;
  ASSERT_TRUE(
      field::solve_harmonic(g, CellIndex(2, 2, 0), testing::converged_solver(), f).converged());
  const double base = f.phi(CellIndex(20, 2, 0));
  for (int x = 20; x < 50; ++x)
    for (int y = 0; y < 5; ++y)
      f.set_phi(f.linear(CellIndex(x, y, 0)), base * (1 - 1e-9 * (x - 20)));
  const Eigen::Vector3d start = g.center(CellIndex(2, 2, 0));
  StreamlineParams capped;
  capped.max_fallbacks = 4;
  const Streamline s = follow_streamline(g, f, start, capped);
  ASSERT_TRUE(s.reached_frontier) << s.message;
  EXPECT_EQ(s.fallbacks, 4);
  expect_stays_in_free_space(g, s);
  StreamlineParams uncapped;
  uncapped.max_fallbacks = 1000;
  const Streamline u = follow_streamline(g, f, start, uncapped);
  ASSERT_TRUE(u.reached_frontier) << u.message;
  EXPECT_GT(u.fallbacks, 4);
}

TEST(Streamline, PlannerTightensAnUnconvergedSolveUntilTheStreamlineArrives) {
  DenseGrid g({24, 16, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {23, 0, 0}, {23, 15, 0}, CellState::kUnknown);
  field::SolverParams p;
  p.type = field::SolverType::kGaussSeidel;
  p.max_iterations = 1;  // one sweep from zero: phi is 0 over most of the room
  const HarmonicPlan plan = plan_harmonic_path(g, g.center(CellIndex(20, 8, 0)), p);
  EXPECT_GT(plan.solves, 1);
  ASSERT_TRUE(plan.streamline.reached_frontier) << plan.streamline.message;
  EXPECT_GT(plan.voxel_updates, 0u);
}

TEST(Streamline, SensorOnAFrontierOrNoFrontier) {
  DenseGrid g({10, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  g.set(CellIndex(9, 5, 0), CellState::kUnknown);
  const HarmonicPlan at =
      plan_harmonic_path(g, g.center(CellIndex(8, 5, 0)), testing::converged_solver());
  EXPECT_TRUE(at.streamline.reached_frontier);
  EXPECT_EQ(at.streamline.points.size(), 1u);
  EXPECT_GT(at.streamline.end_view_direction.x(), 0.99);
  DenseGrid closed({10, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  const HarmonicPlan none =
      plan_harmonic_path(closed, closed.center(CellIndex(5, 5, 0)), testing::converged_solver());
  EXPECT_EQ(none.streamline.status, StreamlineStatus::kNoFrontier);
  EXPECT_EQ(none.summary.status, field::SolveStatus::kNoFrontier);
  EXPECT_FALSE(none.streamline.reached_frontier);
}

TEST(Streamline, BadInputsThrow) {
  DenseGrid g({10, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  g.set(CellIndex(9, 5, 0), CellState::kUnknown);
  g.set(CellIndex(3, 3, 0), CellState::kOccupied);
  EXPECT_THROW(plan_harmonic_path(g, Eigen::Vector3d(5.0, 0.5, 0.05), testing::converged_solver()),
               InvalidArgument);
  EXPECT_THROW(plan_harmonic_path(g, g.center(CellIndex(3, 3, 0)), testing::converged_solver()),
               InvalidArgument);
  StreamlineParams sp;
  sp.step_cells = 0.75;
  EXPECT_THROW(sp.validate(), InvalidArgument);
  field::HarmonicField f;
  ASSERT_TRUE(
      field::solve_harmonic(g, CellIndex(1, 1, 0), testing::converged_solver(), f).converged());
  DenseGrid other({11, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  EXPECT_THROW(follow_streamline(other, f, other.center(CellIndex(1, 1, 0))), InvalidArgument);
}

TEST(Streamline, RealMapCorridorReachesAFrontier) {
  const std::string path = harmex::testing::shared_data("octomap/geb079.bt");
  HARMEX_REQUIRE_FILE(path);
  const DenseGrid g = testing::real_map_grid(path, testing::sanitized() ? 2 : 1);
  // The corridor runs along y ~ 0; a free cell with free neighbours near (10, 0, 1).
  const auto sensor = testing::free_cell_near(g, Eigen::Vector3d(10.0, 0.0, 1.0));
  ASSERT_TRUE(sensor);
  const HarmonicPlan plan =
      plan_harmonic_path(g, g.center(*sensor), field::SolverParams{}, gradient_tracer());
  ASSERT_TRUE(plan.streamline.reached_frontier) << plan.streamline.message;
  EXPECT_TRUE(map::is_frontier(g, plan.streamline.target_cell));
  expect_stays_in_free_space(g, plan.streamline);
  EXPECT_GT(plan.streamline.length_m, 0.0);
}

}  // namespace
}  // namespace harmex::plan
