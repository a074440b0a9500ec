// The world generator's tools: the draws the standard fixes, the greedy box merging (exact
// cover, analytic counts), the start's clearance and the free components.
#include "sim/world_gen_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <vector>

#include "sim/world_gen_random.hpp"

namespace harmex::sim::detail {
namespace {

using V3i = Eigen::Vector3i;

// [rand.predef]: the 10000th output of a default-constructed std::mt19937_64. The
// generator's worlds rest on this sequence being the same everywhere.
TEST(WorldGenRandom, TheEngineIsTheStandardOne) {
  Rng rng;
  for (int i = 1; i < 10000; ++i) rng();
  EXPECT_EQ(rng(), 9981545732273789042ULL);
}

TEST(WorldGenRandom, UniformIntCoversItsRangeEvenly) {
  Rng rng(3);
  std::map<int, int> counts;
  constexpr int kDraws = 60000;
  for (int i = 0; i < kDraws; ++i) ++counts[uniform_int(rng, -2, 3)];
  ASSERT_EQ(counts.size(), 6u);
  EXPECT_EQ(counts.begin()->first, -2);
  EXPECT_EQ(counts.rbegin()->first, 3);
  for (const auto& [value, n] : counts) EXPECT_NEAR(n, kDraws / 6, 400) << value;  // ~5 sigma
  EXPECT_EQ(uniform_int(rng, 7, 7), 7);
  // The whole int range (a span of 2^32, which overflows int): both halves come up.
  int negative = 0;
  for (int i = 0; i < 1000; ++i) {
    negative +=
        uniform_int(rng, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()) < 0;
  }
  EXPECT_NEAR(negative, 500, 80);
}

TEST(WorldGenRandom, DrawsArePinned) {
  // Golden values: these follow from the engine and the helpers alone, so they hold on any
  // standard library; a change here changes every generated world.
  Rng rng(42);
  std::vector<int> ints;
  for (int i = 0; i < 8; ++i) ints.push_back(uniform_int(rng, 0, 9));
  EXPECT_EQ(ints, (std::vector<int>{6, 4, 0, 2, 1, 8, 6, 4}));
  const double u = uniform01(rng);
  EXPECT_GE(u, 0.0);
  EXPECT_LT(u, 1.0);
  EXPECT_EQ(derived_seed(0, 0), 0xe220a8397b1dcdafULL);  // SplitMix64's first output for 0
  EXPECT_NE(derived_seed(1, 0), derived_seed(0, 1));
}

/// Each cell covered by how many boxes.
std::vector<int> coverage(const CellGrid& grid, const std::vector<CellBox>& boxes) {
  std::vector<int> n(grid.size(), 0);
  for (const CellBox& b : boxes) {
    EXPECT_FALSE(b.empty());
    for (int z = b.lo.z(); z < b.hi.z(); ++z) {
      for (int y = b.lo.y(); y < b.hi.y(); ++y) {
        for (int x = b.lo.x(); x < b.hi.x(); ++x) {
          EXPECT_TRUE(grid.inside({x, y, z}));
          ++n[grid.linear({x, y, z})];
        }
      }
    }
  }
  return n;
}

TEST(MergeSolidBoxes, AFullGridIsOneBoxAnEmptyOneNone) {
  CellGrid grid({7, 5, 3});
  EXPECT_TRUE(merge_solid_boxes(grid).empty());
  grid.fill({{0, 0, 0}, {7, 5, 3}}, true);
  const auto boxes = merge_solid_boxes(grid);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].lo, V3i(0, 0, 0));
  EXPECT_EQ(boxes[0].hi, V3i(7, 5, 3));
}

TEST(MergeSolidBoxes, AClosedRoomIsSixSlabs) {
  // Floor, the -y wall (with the ceiling's edge above it), -x, +x, +y walls, the ceiling.
  CellGrid grid({12, 9, 6});
  grid.fill_envelope(true);
  const auto boxes = merge_solid_boxes(grid);
  EXPECT_EQ(boxes.size(), 6u);
  for (int n : coverage(grid, boxes)) EXPECT_LE(n, 1);
  // Without the ceiling the walls rise to the top and there is no sixth slab.
  CellGrid open({12, 9, 6});
  open.fill_envelope(false);
  EXPECT_EQ(merge_solid_boxes(open).size(), 5u);
}

TEST(MergeSolidBoxes, RandomGridsAreCoveredExactlyOnce) {
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    Rng rng(seed);
    const V3i dims(uniform_int(rng, 1, 12), uniform_int(rng, 1, 12), uniform_int(rng, 1, 12));
    CellGrid grid(dims);
    const double p = uniform01(rng);
    for (std::size_t i = 0; i < grid.size(); ++i) grid.set(i, chance(rng, p));
    const auto boxes = merge_solid_boxes(grid);
    const std::vector<int> n = coverage(grid, boxes);
    for (std::size_t i = 0; i < grid.size(); ++i) {
      ASSERT_EQ(n[i], grid.solid(i) ? 1 : 0) << "seed " << seed << " cell " << i;
    }
    EXPECT_LE(boxes.size(), grid.count_solid());
  }
}

TEST(ClearCells, AreThoseAtLeastRFromEveryWall) {
  CellGrid grid({10, 10, 10});
  grid.fill_envelope(true);  // free inside [1, 9)^3
  for (int r = 0; r <= 4; ++r) {
    const auto clear = clear_cells(grid, r);
    std::size_t n = 0;
    for (std::size_t i = 0; i < grid.size(); ++i) {
      const V3i c = grid.cell(i);
      const bool expected = (c.array() >= 1 + r).all() && (c.array() <= 8 - r).all();
      EXPECT_EQ(clear[i] != 0, expected) << "r " << r << " cell " << c.transpose();
      n += clear[i];
    }
    const std::size_t side = static_cast<std::size_t>(std::max(0, 8 - 2 * r));
    EXPECT_EQ(n, side * side * side) << r;
  }
  // One solid cell in the middle clears nothing within r of it (a cube, not a ball).
  grid.set({4, 4, 4}, true);
  const auto clear = clear_cells(grid, 1);
  EXPECT_FALSE(clear[grid.linear({3, 3, 3})]);
  EXPECT_FALSE(clear[grid.linear({5, 5, 5})]);
  EXPECT_TRUE(clear[grid.linear({6, 6, 6})]);
}

TEST(FreeComponents, AWallSplitsAndADoorJoins) {
  CellGrid grid({12, 6, 6});
  grid.fill_envelope(true);
  grid.fill({{5, 0, 0}, {6, 6, 6}}, true);  // a wall at x = 5: rooms 4 and 5 cells long
  FreeComponents c = free_components(grid);
  ASSERT_EQ(c.size.size(), 2u);
  EXPECT_EQ(c.size[0], 64u);
  EXPECT_EQ(c.size[1], 80u);
  EXPECT_EQ(c.largest(), 1);
  EXPECT_EQ(c.label[grid.linear({0, 0, 0})], -1);
  grid.set({5, 2, 1}, false);  // a one-cell door
  c = free_components(grid);
  ASSERT_EQ(c.size.size(), 1u);
  EXPECT_EQ(c.size[0], 64u + 80u + 1u);
  EXPECT_EQ(c.first[0], grid.linear({1, 1, 1}));
}

}  // namespace
}  // namespace harmex::sim::detail
