// The flux streamline (Pollock tracing through the cell-face fluxes): exact paths in fields
// whose flow is known, and over seeded random worlds and the real geb079 map, from many
// starts: it ends in a frontier cell, never enters an occupied or unknown cell, phi falls
// strictly from cell to cell, and no guard fires on a converged field.
#include "harmex/plan/flux_streamline.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "field/worlds.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/harmonic_plan.hpp"
#include "harmex/plan/path_utils.hpp"
#include "test_data.hpp"

namespace harmex::plan {
namespace {

using field::CellRole;
using field::NeumannForm;
using map::CellIndex;
using map::CellState;
using map::DenseGrid;

// A box of free cells whose x = 0 layer is the source (phi 1) and last x layer a frontier
// (phi 0), with phi linear in x between them: the exact solution of both Neumann forms.
field::HarmonicField uniform_flow(const DenseGrid& g) {
  field::HarmonicField f(g);
  const int last = g.nx() - 1;
  for (std::size_t i = 0; i < g.size(); ++i) {
    const CellIndex c = g.unlinear(i);
    if (g.state(c) != CellState::kFree) continue;
    const double phi = 1.0 - static_cast<double>(c.x()) / last;
    const CellRole role = c.x() == 0      ? CellRole::kSource
                          : c.x() == last ? CellRole::kFrontier
                                          : CellRole::kInterior;
    f.set(c, role, phi);
  }
  return f;
}

// The cells a path passes through, in order (segment midpoints: a segment lies in one cell).
std::vector<CellIndex> cells_along(const DenseGrid& g, const Streamline& s) {
  std::vector<CellIndex> cells;
  for (std::size_t k = 1; k < s.points.size(); ++k) {
    const auto c = g.cell_of(0.5 * (s.points[k - 1] + s.points[k]));
    if (c && (cells.empty() || *c != cells.back())) cells.push_back(*c);
  }
  return cells;
}

// The trace's promises on a converged field.
void expect_a_good_trace(const DenseGrid& g, const field::HarmonicField& f, const Streamline& s,
                         const std::string& where) {
  ASSERT_EQ(s.status, StreamlineStatus::kReachedFrontier) << where << ": " << s.message;
  EXPECT_TRUE(map::is_frontier(g, s.target_cell)) << where;
  EXPECT_EQ(s.fallbacks, 0) << where;
  std::string why;
  EXPECT_TRUE(path_is_free(g, s.points, &why)) << where << ": " << why;
  const std::vector<CellIndex> cells = cells_along(g, s);
  for (std::size_t k = 1; k < cells.size(); ++k) {
    EXPECT_LT(f.phi(cells[k]), f.phi(cells[k - 1])) << where << " at cell " << k;
  }
}

TEST(FluxStreamline, UniformFlowGivesTheStraightPath) {
  for (const bool two_d : {false, true}) {
    const DenseGrid g({12, 7, two_d ? 1 : 5}, Eigen::Vector3d(-1.0, 2.0, 0.5), 0.2,
                      CellState::kFree);
    const field::HarmonicField f = uniform_flow(g);
    for (const NeumannForm form : {NeumannForm::kMirror, NeumannForm::kFace}) {
      // Off-centre, and exactly on a wall's face (y and z at the box's faces).
      for (const Eigen::Vector3d& start : std::vector<Eigen::Vector3d>{
               g.center(CellIndex(0, 3, two_d ? 0 : 2)) + Eigen::Vector3d(0.013, 0.031, 0.0),
               Eigen::Vector3d(-0.95, 2.0, 0.5 + (two_d ? 0.1 : 0.0))}) {
        const Streamline s = trace_flux_streamline(g, f, start, form);
        ASSERT_TRUE(s.reached_frontier) << s.message;
        EXPECT_EQ(s.fallbacks, 0);
        EXPECT_EQ(s.target_cell.x(), g.nx() - 1);
        // Every face crossing keeps y and z: the path runs along x.
        for (std::size_t k = 0; k + 1 < s.points.size(); ++k) {
          EXPECT_NEAR(s.points[k].y(), start.y(), 1e-12) << k;
          EXPECT_NEAR(s.points[k].z(), start.z(), 1e-12) << k;
        }
        EXPECT_EQ(static_cast<int>(s.points.size()), g.nx() + 1);  // start, 11 faces, centre
      }
    }
  }
}

TEST(FluxStreamline, FlowAroundAWallPassesThroughItsGap) {
  // A 2D channel, source at the left, frontier at the right, a wall across the middle with a
  // two-cell gap at the top: the flow must go round.
  DenseGrid g({30, 20, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {15, 0, 0}, {15, 17, 0}, CellState::kOccupied);
  testing::fill_box(g, {29, 0, 0}, {29, 19, 0}, CellState::kUnknown);
  for (const NeumannForm form : {NeumannForm::kMirror, NeumannForm::kFace}) {
    field::HarmonicField f;
    ASSERT_TRUE(
        field::solve_harmonic(g, CellIndex(3, 2, 0), testing::converged_solver(), f).converged());
    const Streamline s = trace_flux_streamline(g, f, g.center(CellIndex(3, 2, 0)), form);
    expect_a_good_trace(g, f, s, field::to_string(form));
    bool through_gap = false;
    for (const CellIndex& c : cells_along(g, s)) through_gap |= c.x() == 15 && c.y() >= 18;
    EXPECT_TRUE(through_gap);
  }
}

TEST(FluxStreamline, AWallAdjacentStartLeavesTheWall) {
  // The sensor's cell touches the floor of a room whose frontier is its far wall. From the
  // cell's centre (the plane where Eq. (9)'s mirror puts the wall, on which the interpolated
  // gradient has no normal component) the flux path rises into the room. From the floor's
  // face itself, where the wall-normal flux is zero, it runs along the floor (the wall is a
  // streamline) and still ends in the frontier.
  DenseGrid g({24, 16, 10}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  testing::fill_box(g, {23, 0, 0}, {23, 15, 9}, CellState::kUnknown);
  const CellIndex sensor(3, 8, 0);
  field::HarmonicField f;
  ASSERT_TRUE(field::solve_harmonic(g, sensor, testing::converged_solver(), f).converged());
  const Streamline centre = trace_flux_streamline(g, f, g.center(sensor), NeumannForm::kMirror);
  expect_a_good_trace(g, f, centre, "centre start");
  double highest = 0.0;
  for (const auto& p : centre.points) highest = std::max(highest, p.z());
  EXPECT_GT(highest, 0.15);  // up into the room, out of the wall-adjacent layer
  const Eigen::Vector3d on_floor = g.center(sensor) - Eigen::Vector3d(0.0, 0.0, 0.05);
  const Streamline floor = trace_flux_streamline(g, f, on_floor, NeumannForm::kMirror);
  expect_a_good_trace(g, f, floor, "floor start");
}

TEST(FluxStreamline, RandomWorldsFromManyStartsEndInAFrontierWithoutAGuard) {
  int traced = 0;
  for (std::uint64_t seed = 0; seed < 12; ++seed) {
    const bool two_d = seed % 3 == 0;
    const DenseGrid g = testing::random_world(
        seed, two_d ? Eigen::Vector3i(40, 30, 1) : Eigen::Vector3i(18, 14, 10));
    for (std::uint64_t k = 0; k < 6; ++k) {
      const auto sc = testing::random_free_cell(g, 100 * seed + k);
      if (!sc) continue;
      field::HarmonicField f;
      const field::SolveSummary sum = field::solve_harmonic(g, *sc, testing::converged_solver(), f);
      if (sum.status == field::SolveStatus::kNoFrontier) continue;
      ASSERT_TRUE(sum.converged()) << seed;
      const Eigen::Vector3d start = g.center(*sc) + Eigen::Vector3d(0.011, -0.017, 0.0);
      for (const NeumannForm form : {NeumannForm::kMirror, NeumannForm::kFace}) {
        const Streamline s = trace_flux_streamline(g, f, start, form);
        expect_a_good_trace(g, f, s,
                            "seed " + std::to_string(seed) + " start " + std::to_string(k) + " " +
                                field::to_string(form));
        ++traced;
      }
    }
  }
  EXPECT_GT(traced, 100);
}

TEST(FluxStreamline, RealMapFromManyStartsEndsInAFrontierWithoutAGuard) {
  const std::string path = harmex::testing::shared_data("octomap/geb079.bt");
  HARMEX_REQUIRE_FILE(path);
  const DenseGrid g = testing::real_map_grid(path, testing::sanitized() ? 2 : 1);
  int traced = 0;
  for (std::uint64_t k = 0; k < (testing::sanitized() ? 3u : 12u); ++k) {
    const auto sc = testing::random_free_cell(g, 7 + k);
    ASSERT_TRUE(sc);
    field::HarmonicField f;
    const field::SolveSummary sum = field::solve_harmonic(g, *sc, testing::converged_solver(), f);
    if (sum.status == field::SolveStatus::kNoFrontier) continue;
    ASSERT_TRUE(sum.converged());
    const Streamline s = trace_flux_streamline(g, f, g.center(*sc), NeumannForm::kMirror);
    expect_a_good_trace(g, f, s, "start " + std::to_string(k));
    ++traced;
  }
  EXPECT_GE(traced, 2);
}

TEST(FluxStreamline, ALocalMinimumOfAnUnconvergedFieldStallsInsideTheDomain) {
  DenseGrid g({6, 3, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  field::HarmonicField f(g);
  // 1 (source) - 0.5 - 0.2 (a pit) - 0.6 - ... - 0 (frontier): the pit has no outflow.
  const double phi[6] = {1.0, 0.5, 0.2, 0.6, 0.3, 0.0};
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 6; ++x) {
      const CellRole r = x == 0   ? CellRole::kSource
                         : x == 5 ? CellRole::kFrontier
                                  : CellRole::kInterior;
      f.set(CellIndex(x, y, 0), r, phi[x]);
    }
  }
  const Streamline s =
      trace_flux_streamline(g, f, g.center(CellIndex(0, 1, 0)), NeumannForm::kFace);
  EXPECT_EQ(s.status, StreamlineStatus::kStalled);
  EXPECT_FALSE(s.reached_frontier);
  // Every segment still lies in the domain: the path stops in the pit.
  EXPECT_TRUE(path_is_free(g, s.points));
  EXPECT_EQ(g.cell_of(s.points.back())->x(), 2);
}

TEST(FluxStreamline, ThePlannerUsesItAndCountsNoFallbackOnAConvergedField) {
  const DenseGrid g = testing::paper_room(23);
  const CellIndex sensor = testing::paper_room_sensor(23);
  const HarmonicPlan plan = plan_harmonic_path(g, g.center(sensor), testing::converged_solver());
  ASSERT_TRUE(plan.streamline.reached_frontier) << plan.streamline.message;
  EXPECT_EQ(plan.total_fallbacks, 0);
  EXPECT_EQ(plan.solves, 1);
  EXPECT_TRUE(path_is_free(g, plan.streamline.points));
}

TEST(FluxStreamline, BadInputsThrow) {
  const DenseGrid g({10, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  const field::HarmonicField f = uniform_flow(g);
  const DenseGrid other({11, 10, 1}, Eigen::Vector3d::Zero(), 0.1, CellState::kFree);
  EXPECT_THROW(
      trace_flux_streamline(other, f, other.center(CellIndex(1, 1, 0)), NeumannForm::kMirror),
      InvalidArgument);
  EXPECT_THROW(trace_flux_streamline(g, f, Eigen::Vector3d(5.0, 0.5, 0.05), NeumannForm::kMirror),
               InvalidArgument);
  EXPECT_THROW(
      trace_flux_streamline(g, f, Eigen::Vector3d::Constant(std::nan("")), NeumannForm::kMirror),
      InvalidArgument);
}

}  // namespace
}  // namespace harmex::plan
