// sim::generate_world: every kind, over several seeds, keeps the header's guarantees,
// checked here through the public ground truth (not the generator's own check): the spec
// validates, boxes lie on the lattice, every free cell is reachable, the start is clear,
// the envelope is whole (the ground, outdoors); then each kind's own shape (storeys and a
// shaft, 1-cell maze walls and 1 m corridors, pillars, the wing's corridor, the open sky);
// determinism, sizes, resolutions, the sets and the parameter errors.
#include "harmex/sim/world_generator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <variant>

#include "harmex/core/error.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::sim {
namespace {

using V3i = Eigen::Vector3i;

WorldGenParams params_for(WorldKind kind, std::uint64_t seed) {
  WorldGenParams p;
  p.kind = kind;
  p.seed = seed;
  return p;
}

bool whole_cells(double v, double res) { return std::abs(v / res - std::round(v / res)) < 1e-9; }

/// The world's cells, with accessors by grid index (the grid starts at lattice 0).
struct Cells {
  explicit Cells(const WorldSpec& spec) : truth(World(spec)) {}
  GroundTruth truth;
  const V3i& dims() const { return truth.dims(); }
  bool solid(const V3i& c) const { return truth.flags(c) & GroundTruth::kSolid; }
  bool reachable(const V3i& c) const { return truth.flags(c) & GroundTruth::kReachable; }
  /// Free cells in a row through c along axis.
  int run(const V3i& c, int axis) const {
    int n = 1;
    for (int s : {-1, 1}) {
      V3i k = c;
      for (k[axis] += s; k[axis] >= 0 && k[axis] < dims()[axis] && !solid(k); k[axis] += s) ++n;
    }
    return n;
  }
};

/// The guarantees of world_generator.hpp, for any kind.
void expect_guarantees(const WorldSpec& spec, WorldKind kind, std::uint64_t seed) {
  SCOPED_TRACE(spec.name);
  ASSERT_NO_THROW(spec.validate());
  EXPECT_EQ(spec.name, std::string(to_string(kind)) + "-" + std::to_string(seed));
  const double res = spec.resolution_m;
  EXPECT_EQ(spec.bounds.min(), Eigen::Vector3d::Zero());
  for (int a = 0; a < 3; ++a) EXPECT_TRUE(whole_cells(spec.bounds.max()[a], res));
  EXPECT_LT(spec.solids.size(), 1000u);  // hundreds at most, even for a cave
  for (const Solid& s : spec.solids) {
    const auto* box = std::get_if<BoxSolid>(&s);
    ASSERT_NE(box, nullptr);
    EXPECT_EQ(box->texture, Texture::kNoise);
    for (int a = 0; a < 3; ++a) {
      EXPECT_TRUE(whole_cells(box->box.min()[a], res)) << box->box.min().transpose();
      EXPECT_TRUE(whole_cells(box->box.max()[a], res)) << box->box.max().transpose();
    }
  }
  const CameraParams defaults;
  EXPECT_EQ(spec.camera.width, defaults.width);
  EXPECT_EQ(spec.camera.hfov_deg, defaults.hfov_deg);
  EXPECT_EQ(spec.camera.max_range_m, defaults.max_range_m);
  EXPECT_EQ(spec.scan_spacing_m, 0.5);
  EXPECT_FALSE(spec.mode_2d);
  EXPECT_EQ(spec.start.pitch_deg, 0.0);
  EXPECT_EQ(spec.start.yaw_deg, std::round(spec.start.yaw_deg));
  EXPECT_GE(spec.start.yaw_deg, 0.0);
  EXPECT_LT(spec.start.yaw_deg, 360.0);

  const Cells w(spec);
  const GroundTruth& gt = w.truth;
  const V3i& d = w.dims();
  EXPECT_EQ(gt.min_index(), V3i::Zero());
  for (int a = 0; a < 3; ++a) EXPECT_EQ(d[a], std::lround(spec.bounds.max()[a] / res));
  // Every free cell is reachable, and that is a fair share of the world.
  EXPECT_EQ(gt.reachable_cells(), gt.num_cells() - gt.solid_cells());
  EXPECT_GE(static_cast<double>(gt.reachable_cells()),
            kMinReachableShare * static_cast<double>(gt.num_cells()));
  // The start: a cell centre, clear by two cells, a camera height above the floor.
  const V3i s = gt.start_index();
  EXPECT_TRUE(gt.center(s).isApprox(spec.start.position, 1e-12));
  const int r = kStartClearanceCells;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        EXPECT_TRUE(w.reachable(s + V3i(x, y, z))) << "start + " << V3i(x, y, z).transpose();
      }
    }
  }
  int below = 0;
  while (s.z() - below - 1 >= 0 && !w.solid(s - V3i(0, 0, below + 1))) ++below;
  EXPECT_LE((below + 0.5) * res, kStartMaxHeight_m + 1e-9);
  EXPECT_GT(s.z() - below - 1, -1) << "no floor under the start";

  // Watertight: no reachable cell in the outermost layer (outdoors: in the ground layer).
  std::size_t sky = 0, side = 0;
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const V3i c(x, y, z);
        const bool outer_xy = x == 0 || y == 0 || x == d.x() - 1 || y == d.y() - 1;
        const bool outer = outer_xy || z == 0 || z == d.z() - 1;
        if (kind == WorldKind::kOutdoor) {
          if (z == 0) {
            EXPECT_TRUE(w.solid(c)) << "a hole in the ground at " << c.transpose();
          }
          sky += z == d.z() - 1 && w.reachable(c);
          side += outer_xy && z > 0 && w.reachable(c);
        } else if (outer) {
          ASSERT_FALSE(w.reachable(c)) << "a hole in the envelope at " << c.transpose();
        }
      }
    }
  }
  if (kind == WorldKind::kOutdoor) {
    EXPECT_GT(sky, 0u) << "the sky should be open";
    EXPECT_GT(side, 0u) << "the sides should be open";
  }
  // A camera fits on every ground floor: 1.6 m free above each free cell on it.
  if (kind != WorldKind::kCave) {
    const int headroom = static_cast<int>(std::lround(1.6 / res));
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        if (w.solid({x, y, 1})) continue;
        for (int z = 1; z <= headroom; ++z) ASSERT_FALSE(w.solid({x, y, z})) << x << " " << y;
      }
    }
  }
}

constexpr std::uint64_t kSeeds[] = {0, 1, 7, 1000};

TEST(WorldGenerator, EveryKindKeepsTheGuarantees) {
  for (WorldKind kind : world_kinds()) {
    for (std::uint64_t seed : kSeeds) {
      const WorldSpec spec = generate_world(params_for(kind, seed));
      expect_guarantees(spec, kind, seed);
    }
  }
}

/// All box coordinates, in order: two specs with equal ones are the same world.
std::vector<double> coordinates(const WorldSpec& spec) {
  std::vector<double> out;
  for (const Solid& s : spec.solids) {
    const auto& b = std::get<BoxSolid>(s).box;
    out.insert(out.end(),
               {b.min().x(), b.min().y(), b.min().z(), b.max().x(), b.max().y(), b.max().z()});
  }
  for (int a = 0; a < 3; ++a) out.push_back(spec.bounds.max()[a]);
  for (int a = 0; a < 3; ++a) out.push_back(spec.start.position[a]);
  out.push_back(spec.start.yaw_deg);
  return out;
}

TEST(WorldGenerator, TheSameParamsGiveTheSameWorldAndOtherSeedsAnother) {
  for (WorldKind kind : world_kinds()) {
    SCOPED_TRACE(to_string(kind));
    const std::vector<double> a = coordinates(generate_world(params_for(kind, 7)));
    EXPECT_EQ(coordinates(generate_world(params_for(kind, 7))), a);
    EXPECT_NE(coordinates(generate_world(params_for(kind, 8))), a);
    EXPECT_NE(coordinates(generate_world(params_for(kind, 1007))), a);
  }
}

// Pinned: the test set's first world of each kind. These follow from the standard's
// engine and integer arithmetic only, so they hold on any machine and standard library; a
// change to a layout changes them, and with them every reported result (README: "Generated
// worlds"), so it should be a deliberate one.
TEST(WorldGenerator, TheTestSetsFirstWorldsArePinned) {
  struct Pin {
    WorldKind kind;
    std::size_t boxes, reachable;
    Eigen::Vector3d start;
    double yaw_deg;
  };
  for (const Pin& pin : {
           Pin{WorldKind::kRooms, 77, 44248, {3.3, 1.5, 0.9}, 66},
           Pin{WorldKind::kMaze, 63, 20075, {7.9, 0.9, 0.7}, 29},
           Pin{WorldKind::kCave, 247, 21654, {3.7, 1.1, 0.9}, 316},
           Pin{WorldKind::kHall, 48, 31805, {9.7, 3.3, 1.5}, 351},
           Pin{WorldKind::kCorridors, 33, 26304, {10.3, 2.9, 0.9}, 47},
           Pin{WorldKind::kOutdoor, 34, 40217, {7.5, 3.9, 1.3}, 192},
       }) {
    SCOPED_TRACE(to_string(pin.kind));
    const WorldSpec spec = generate_world(params_for(pin.kind, 1000));
    EXPECT_EQ(spec.solids.size(), pin.boxes);
    EXPECT_EQ(GroundTruth(World(spec)).reachable_cells(), pin.reachable);
    EXPECT_EQ(spec.start.position, pin.start);
    EXPECT_EQ(spec.start.yaw_deg, pin.yaw_deg);
  }
}

TEST(WorldGenerator, RoomsHaveOneOrTwoStoreysJoinedByAShaft) {
  int one = 0, two = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    const WorldSpec spec = generate_world(params_for(WorldKind::kRooms, seed));
    const Cells w(spec);
    const V3i& d = w.dims();
    // A storey is at most 3.0 m with its slab: more than that is two.
    if (d.z() <= 16) {
      ++one;
      continue;
    }
    ++two;
    // The slab between the storeys: a layer with a few reachable cells (the shaft), and
    // reachable cells both under and over it.
    int slab = -1;
    std::size_t shaft = 0;
    for (int z = 2; z < d.z() - 2 && slab < 0; ++z) {
      std::size_t n = 0;
      for (int y = 0; y < d.y(); ++y) {
        for (int x = 0; x < d.x(); ++x) n += w.reachable({x, y, z});
      }
      if (n > 0 && n < static_cast<std::size_t>(d.x() * d.y() / 10)) {
        slab = z;
        shaft = n;
      }
    }
    ASSERT_GT(slab, 0) << spec.name << ": no slab with a shaft";
    EXPECT_GE(shaft, 36u) << spec.name;  // at least 1.2 m square
    bool above = false;
    for (int y = 0; y < d.y() && !above; ++y) {
      for (int x = 0; x < d.x() && !above; ++x) above = w.reachable({x, y, d.z() - 2});
    }
    EXPECT_TRUE(above) << spec.name << ": the upper storey is not reachable";
  }
  EXPECT_GT(one, 0);
  EXPECT_GT(two, 0);
}

TEST(WorldGenerator, MazeWallsAreOneCellAndCorridorsOneMetre) {
  for (std::uint64_t seed : kSeeds) {
    const WorldSpec spec = generate_world(params_for(WorldKind::kMaze, seed));
    SCOPED_TRACE(spec.name);
    const Cells w(spec);
    const V3i& d = w.dims();
    const int z = d.z() / 2;
    for (int y = 1; y + 2 < d.y(); ++y) {
      for (int x = 1; x + 2 < d.x(); ++x) {
        const V3i c(x, y, z);
        // No 2 x 2 square of wall inside the envelope: every wall is one cell thick.
        const bool block = w.solid(c) && w.solid(c + V3i(1, 0, 0)) && w.solid(c + V3i(0, 1, 0)) &&
                           w.solid(c + V3i(1, 1, 0));
        ASSERT_FALSE(block) << c.transpose();
        // A corridor is 1.0 m (5 cells) across whichever way it is crossed.
        if (!w.solid(c)) {
          ASSERT_GE(w.run(c, 0), 5) << c.transpose();
          ASSERT_GE(w.run(c, 1), 5) << c.transpose();
        }
      }
    }
    EXPECT_LE(d.z() * spec.resolution_m, 3.2 + 1e-9);  // one storey and its ceiling
  }
}

TEST(WorldGenerator, HallsHavePillarsAndWingsALongCorridor) {
  for (std::uint64_t seed : kSeeds) {
    const WorldSpec hall = generate_world(params_for(WorldKind::kHall, seed));
    const Cells h(hall);
    const V3i& d = h.dims();
    // Pillars: floor-to-ceiling solid columns inside the envelope (no furniture is that
    // tall); at least one, of at least 2 x 2 cells.
    int pillar_cells = 0;
    for (int y = 1; y + 1 < d.y(); ++y) {
      for (int x = 1; x + 1 < d.x(); ++x) {
        pillar_cells += h.solid({x, y, 1}) && h.solid({x, y, d.z() - 2});
      }
    }
    EXPECT_GE(pillar_cells, 4) << hall.name;

    const WorldSpec wing = generate_world(params_for(WorldKind::kCorridors, seed));
    const Cells c(wing);
    int longest = 0;
    for (int y = 1; y + 1 < c.dims().y(); ++y) {
      if (!c.solid({1, y, 1})) longest = std::max(longest, c.run({1, y, 1}, 0));
    }
    EXPECT_EQ(longest, c.dims().x() - 2) << wing.name << ": no corridor along the wing";
  }
}

TEST(WorldGenerator, CavesAreIrregularButFewBoxes) {
  for (std::uint64_t seed : kSeeds) {
    const WorldSpec spec = generate_world(params_for(WorldKind::kCave, seed));
    EXPECT_GT(spec.solids.size(), 50u) << spec.name;  // not a box room
    EXPECT_LT(spec.solids.size(), 1000u) << spec.name;
    const GroundTruth gt{World(spec)};
    // Irregular: more surface than a box room of the same free volume would have.
    const double side = std::cbrt(static_cast<double>(gt.reachable_cells()));
    EXPECT_GT(static_cast<double>(gt.surface_cells()), 1.5 * 6.0 * side * side) << spec.name;
  }
}

TEST(WorldGenerator, AskedSizesAndResolutionsAreKept) {
  for (WorldKind kind : world_kinds()) {
    SCOPED_TRACE(to_string(kind));
    WorldGenParams p = params_for(kind, 3);
    p.size_m = Eigen::Vector3d(6, 7.14, 3);  // 7.14 m: 35.7 cells, rounded
    const WorldSpec spec = generate_world(p);
    EXPECT_EQ(spec.bounds.max(), Eigen::Vector3d(6, 7.2, 3));
    expect_guarantees(spec, kind, 3);
    // The smallest size each kind takes, a few seeds.
    for (std::uint64_t seed = 0; seed < 3; ++seed) {
      WorldGenParams small = params_for(kind, seed);
      small.size_m = Eigen::Vector3d(4, 4, kind == WorldKind::kOutdoor ? 3 : 2);
      expect_guarantees(generate_world(small), kind, seed);
    }
    // Other lattices: every coordinate a whole number of their cells.
    for (double res : {0.1, 0.25}) {
      WorldGenParams q = params_for(kind, 5);
      q.resolution_m = res;
      q.size_m = Eigen::Vector3d(5, 5, 3);
      const WorldSpec s = generate_world(q);
      EXPECT_EQ(s.resolution_m, res);
      expect_guarantees(s, kind, 5);
    }
  }
  // An asked height holds as many storeys of at least 2.4 m as fit.
  WorldGenParams tall = params_for(WorldKind::kRooms, 2);
  tall.size_m = Eigen::Vector3d(8, 8, 7.4);  // 37 cells: 3 storeys of 12
  const Cells w(generate_world(tall));
  ASSERT_EQ(w.dims().z(), 37);
  std::vector<int> slabs;  // layers nine tenths solid: the floor, two slabs, the ceiling
  for (int z = 0; z < w.dims().z(); ++z) {
    int solid = 0;
    for (int y = 0; y < w.dims().y(); ++y) {
      for (int x = 0; x < w.dims().x(); ++x) solid += w.solid({x, y, z});
    }
    if (solid * 10 > 9 * w.dims().x() * w.dims().y()) slabs.push_back(z);
  }
  EXPECT_EQ(slabs, (std::vector<int>{0, 12, 24, 36}));
}

TEST(WorldGenerator, EveryWorldOfTheTuningSetGenerates) {
  // generate_world checks its guarantees on every world it returns and throws if a seed
  // cannot meet them; the sets must never hit that (the test set: tests/apps, which writes
  // it with the CLI).
  for (WorldKind kind : world_kinds()) {
    for (std::uint64_t seed : world_set_seeds("tuning")) {
      EXPECT_NO_THROW(generate_world(params_for(kind, seed))) << to_string(kind) << " " << seed;
    }
  }
}

TEST(WorldGenerator, KindsAndSets) {
  ASSERT_EQ(world_kinds().size(), 6u);
  for (WorldKind kind : world_kinds()) EXPECT_EQ(parse_world_kind(to_string(kind)), kind);
  EXPECT_STREQ(to_string(WorldKind::kCorridors), "corridors");
  try {
    parse_world_kind("castle");
    ADD_FAILURE() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_STREQ(e.what(),
                 "kind: expected one of rooms, maze, cave, hall, corridors, outdoor, got 'castle'");
  }
  EXPECT_EQ(world_set_names(), (std::vector<std::string>{"tuning", "test"}));
  const std::vector<std::uint64_t> tuning = world_set_seeds("tuning"),
                                   test = world_set_seeds("test");
  ASSERT_EQ(tuning.size(), 20u);
  ASSERT_EQ(test.size(), 20u);
  for (std::uint64_t i = 0; i < 20; ++i) {
    EXPECT_EQ(tuning[i], i);
    EXPECT_EQ(test[i], 1000 + i);
  }
  EXPECT_THROW(world_set_seeds("train"), InvalidArgument);
}

TEST(WorldGenerator, BadParamsNameTheField) {
  struct Case {
    WorldGenParams params;
    std::string expected;
  };
  auto with = [](auto change) {
    WorldGenParams p;
    change(p);
    return p;
  };
  for (const Case& c : {
           Case{with([](WorldGenParams& p) { p.resolution_m = 0; }), "resolution_m: expected"},
           Case{with([](WorldGenParams& p) { p.resolution_m = NAN; }), "resolution_m: expected"},
           Case{with([](WorldGenParams& p) { p.resolution_m = 0.6; }), "resolution_m: expected"},
           Case{with([](WorldGenParams& p) { p.resolution_m = 0.2000004; }),
                "resolution_m: expected a whole number of micrometres"},
           Case{with([](WorldGenParams& p) { p.size_m.x() = -1; }), "size_m.x: expected 0"},
           Case{with([](WorldGenParams& p) { p.size_m.y() = 3.9; }), "size_m.y: expected 0"},
           Case{with([](WorldGenParams& p) { p.size_m.z() = 1.8; }), "size_m.z: expected 0"},
           Case{with([](WorldGenParams& p) { p.size_m.z() = INFINITY; }), "size_m.z: expected"},
           Case{with([](WorldGenParams& p) {
                  p.kind = WorldKind::kOutdoor;
                  p.size_m.z() = 2.5;
                }),
                "size_m.z: expected 0 (the kind's default) or a size in [3, 100] m for outdoor"},
           Case{with([](WorldGenParams& p) { p.size_m = Eigen::Vector3d(100, 100, 100); }),
                "size_m: "},
           Case{with([](WorldGenParams& p) { p.kind = static_cast<WorldKind>(17); }), "kind: "},
       }) {
    try {
      c.params.validate();
      ADD_FAILURE() << "expected InvalidArgument: " << c.expected;
    } catch (const InvalidArgument& e) {
      EXPECT_EQ(std::string(e.what()).rfind(c.expected, 0), 0u) << e.what();
    }
    EXPECT_THROW(generate_world(c.params), InvalidArgument) << c.expected;
  }
}

}  // namespace
}  // namespace harmex::sim
