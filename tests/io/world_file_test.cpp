// io::load_world: every shipped world loads, builds and is closed and sane; each bad input
// gives an error naming the file and the key.
#include "harmex/io/world_file.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;

const fs::path kWorlds = fs::path(HARMEX_SOURCE_DIR) / "worlds";

std::vector<fs::path> shipped_worlds() {
  std::vector<fs::path> out;
  for (const auto& entry : fs::directory_iterator(kWorlds)) {
    if (entry.path().extension() == ".yaml") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedWorlds, TheIssueListIsThere) {
  for (const char* name :
       {"paper_room", "paper_room_51", "office", "two_floors", "maze", "pillars", "geb079"}) {
    EXPECT_TRUE(fs::is_regular_file(kWorlds / (std::string(name) + ".yaml"))) << name;
  }
  // geb079's map ships with the repository's real data, its licence beside it.
  const fs::path data = kWorlds.parent_path() / "data" / "octomap";
  EXPECT_TRUE(fs::is_regular_file(data / "geb079.bt"));
  EXPECT_TRUE(fs::is_regular_file(data / "LICENSE-geb079.md"));
}

// What `harmex world check` does, for every worlds/*.yaml: loads, builds the scene and the
// ground truth, and checks the numbers are sane and the world is closed (no camera ray
// from reachable free space escapes to infinity).
TEST(ShippedWorlds, EveryWorldPassesCheck) {
  const auto worlds = shipped_worlds();
  ASSERT_GE(worlds.size(), 6u);
  for (const fs::path& path : worlds) {
    SCOPED_TRACE(path.string());
    const sim::WorldSpec spec = load_world(path.string());
    EXPECT_EQ(spec.name, path.stem().string());
    const sim::World world(spec);
    const sim::GroundTruth gt(world);
    const double bounds_volume = spec.bounds.volume();
    EXPECT_GT(gt.reachable_cells(), 1000u);
    EXPECT_GT(gt.surface_cells(), 500u);
    EXPECT_LT(gt.reachable_volume_m3(), bounds_volume);
    EXPECT_LE(gt.surface_cells(), gt.solid_cells());
    EXPECT_TRUE(gt.flags(gt.start_index()) & sim::GroundTruth::kReachable);
    EXPECT_FALSE(world.is_inside_solid(spec.start.position));

    // Closed: rays from random reachable cells in random directions all hit something.
    std::mt19937_64 rng(11);
    std::uniform_int_distribution<int> cx(0, gt.dims().x() - 1), cy(0, gt.dims().y() - 1),
        cz(0, gt.dims().z() - 1);
    std::normal_distribution<double> normal;
    int rays = 0, escaped = 0;
    for (int tries = 0; tries < 200000 && rays < 5000; ++tries) {
      const Eigen::Vector3i k = gt.min_index() + Eigen::Vector3i(cx(rng), cy(rng), cz(rng));
      if (!(gt.flags(k) & sim::GroundTruth::kReachable)) continue;
      const Eigen::Vector3d d = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      ++rays;
      if (!world.raycast(gt.center(k), d, std::numeric_limits<double>::infinity())) ++escaped;
    }
    EXPECT_EQ(rays, 5000);
    EXPECT_EQ(escaped, 0);

    // The camera at the start sees surfaces in front of it.
    sim::DepthCamera camera(world, spec.camera, 1);
    const DepthImage image =
        camera.render(camera_pose(spec.start.position, spec.start.yaw_deg, spec.start.pitch_deg));
    for (float z : image.depth_m) ASSERT_TRUE(DepthImage::is_valid(z));
  }
}

TEST(ShippedWorlds, PaperRoomIsThePapersVolume) {
  const sim::WorldSpec spec = load_world((kWorlds / "paper_room.yaml").string());
  const sim::GroundTruth gt{sim::World(spec)};
  EXPECT_EQ(gt.dims(), Eigen::Vector3i(23, 23, 23));  // 4.6 m a side: 97 m^3 (paper: 100 m^3)
  EXPECT_DOUBLE_EQ(spec.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(spec.camera.hfov_deg, 65.0);
  // 21^3 inside the outer walls, less the slab (21^2 - 6^2) and two walls with doorways
  // (21 * 10 - 6 * 8 each).
  EXPECT_EQ(gt.reachable_cells(), 21u * 21 * 21 - (21 * 21 - 36) - 2 * (21 * 10 - 48));
}

TEST(ShippedWorlds, PaperRoom51IsThePapersGrid) {
  const sim::WorldSpec spec = load_world((kWorlds / "paper_room_51.yaml").string());
  const sim::GroundTruth gt{sim::World(spec)};
  EXPECT_EQ(gt.dims(), Eigen::Vector3i(51, 51, 51));  // 132651 cells, paper section VII-A
  EXPECT_DOUBLE_EQ(spec.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(spec.camera.hfov_deg, 65.0);
  // 49^3 inside the outer walls, less the slab (49^2 - 10^2) and two walls with doorways
  // (49 * 24 - 6 * 12 each).
  EXPECT_EQ(gt.reachable_cells(), 49u * 49 * 49 - (49 * 49 - 100) - 2 * (49 * 24 - 72));
}

TEST(ShippedWorlds, OfficeIsTwoDimensional) {
  const sim::WorldSpec spec = load_world((kWorlds / "office.yaml").string());
  EXPECT_TRUE(spec.mode_2d);
  const sim::GroundTruth gt{sim::World(spec)};
  EXPECT_EQ(gt.dims().z(), 1);
}

TEST(ShippedWorlds, Geb079ExploresTheCorridorInsideTheBuilding) {
  const sim::WorldSpec spec = load_world((kWorlds / "geb079.yaml").string());
  const sim::World world(spec);
  ASSERT_EQ(world.voxel_sets().size(), 1u);
  EXPECT_GT(world.stats().octomap_cubes, 40000u);  // 185673 voxels of 0.08 m, at 0.16 m
  const sim::GroundTruth gt(world);
  // The corridor is about 34.6 m x 2.3 m x 2.6 m; door recesses add a little.
  EXPECT_GT(gt.reachable_volume_m3(), 150.0);
  EXPECT_LT(gt.reachable_volume_m3(), 260.0);
}

// ---- Bad input ------------------------------------------------------------------------

class BadWorlds : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("harmex_world_file_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  static std::string valid(const std::string& replace_key = "", const std::string& with = "") {
    std::string s =
        "name: t\n"
        "resolution_m: 0.2\n"
        "bounds: {min: [0, 0, 0], max: [4, 4, 4]}\n"
        "solids:\n"
        "  - box: {min: [0, 0, 0], max: [4, 4, 0.2]}\n"
        "start: {position: [1.1, 1.1, 1.1], yaw_deg: 0, pitch_deg: 0}\n"
        "camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 5.0, depth_noise: 0.0}\n"
        "scan_spacing_m: 0.5\n";
    if (!replace_key.empty()) {
      const auto at = s.find(replace_key + ":");
      const auto end = s.find('\n', at);
      s.replace(at, end - at, with);
    }
    return s;
  }

  std::string write(const std::string& text, const std::string& name = "x.yaml") {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }

  /// The message of the Error that loading `text` throws.
  template <typename E = ParseError>
  std::string error(const std::string& text) {
    const std::string path = write(text);
    try {
      load_world(path);
    } catch (const E& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ":", 0), 0u) << "message should start with the file: " << m;
      return m;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "wrong exception type: " << e.what();
      return "";
    }
    ADD_FAILURE() << "no error for:\n" << text;
    return "";
  }

  fs::path dir_;
};

bool has(const std::string& message, const std::string& part) {
  return message.find(part) != std::string::npos;
}

TEST_F(BadWorlds, TheValidBaseLoadsWithItsValues) {
  const sim::WorldSpec spec = load_world(write(valid()));
  EXPECT_EQ(spec.name, "t");
  EXPECT_EQ(spec.solids.size(), 1u);
  EXPECT_EQ(spec.camera.width, 128);
  EXPECT_FALSE(spec.mode_2d);
  EXPECT_TRUE(spec.start.position.isApprox(Eigen::Vector3d(1.1, 1.1, 1.1)));
}

TEST_F(BadWorlds, OptionalKeysTakeTheirDefaults) {
  const sim::WorldSpec spec =
      load_world(write("resolution_m: 0.2\nbounds: {min: [0, 0, 0], max: [4, 4, 4]}\nsolids: []\n"
                       "start: {position: [1.1, 1.1, 1.1]}\nmode: 2d\n",
                       "defaults.yaml"));
  EXPECT_EQ(spec.name, "defaults");
  const sim::CameraParams c;
  EXPECT_EQ(spec.camera.width, c.width);
  EXPECT_EQ(spec.camera.height, c.height);
  EXPECT_DOUBLE_EQ(spec.camera.hfov_deg, 65.0);
  EXPECT_DOUBLE_EQ(spec.camera.max_range_m, 5.0);
  EXPECT_DOUBLE_EQ(spec.scan_spacing_m, 0.5);
  EXPECT_DOUBLE_EQ(spec.start.yaw_deg, 0.0);
  EXPECT_TRUE(spec.mode_2d);
}

TEST_F(BadWorlds, RelativeFilesResolveAgainstTheWorldFolder) {
  fs::create_directories(dir_ / "models");
  std::ofstream(dir_ / "models" / "tri.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::string text = valid();
  text.replace(text.find("solids:\n"), 8,
               "solids:\n  - mesh: {file: models/tri.obj, scale: 0.5, translation: [2, 2, 2]}\n");
  const std::string cwd_before = fs::current_path().string();
  const sim::WorldSpec with_mesh = load_world(write(text));
  const auto& mesh = std::get<sim::MeshSolid>(with_mesh.solids.at(0));
  EXPECT_EQ(fs::path(mesh.file), fs::absolute(dir_ / "models" / "tri.obj").lexically_normal());
  EXPECT_DOUBLE_EQ(mesh.scale, 0.5);
  EXPECT_TRUE(mesh.translation.isApprox(Eigen::Vector3d(2, 2, 2)));
  EXPECT_EQ(fs::current_path().string(), cwd_before);
}

TEST_F(BadWorlds, UnknownKeysAreErrors) {
  EXPECT_TRUE(has(error(valid() + "colour: red\n"), ": colour: unknown key"));
  const std::string m = error(valid("camera", "camera: {width: 128, hfvo_deg: 65}"));
  EXPECT_TRUE(has(m, ": camera.hfvo_deg: unknown key (expected one of: width, height, hfov_deg"))
      << m;
  EXPECT_TRUE(has(error(valid("start", "start: {position: [1.1, 1.1, 1.1], roll_deg: 3}")),
                  "start.roll_deg: unknown key"));
  std::string text = valid();
  text.replace(text.find("  - box"), 7, "  - bax");
  EXPECT_TRUE(has(error(text), "solids[0].bax: unknown key (expected one of: box, octomap, mesh)"));
}

TEST_F(BadWorlds, MissingFilesAreIoErrors) {
  EXPECT_THROW(load_world((dir_ / "nope.yaml").string()), IoError);
  std::string text = valid();
  text.replace(text.find("solids:\n"), 8, "solids:\n  - octomap: {file: missing.bt}\n");
  const std::string m = error<IoError>(text);
  EXPECT_TRUE(has(m, ": solids[0].octomap.file: no such file")) << m;
  EXPECT_TRUE(has(m, "missing.bt")) << m;
}

TEST_F(BadWorlds, StartInsideASolidOrOutsideTheBounds) {
  std::string m = error(valid("start", "start: {position: [1.1, 1.1, 0.1]}"));
  EXPECT_TRUE(has(m, ": start.position: [1.1, 1.1, 0.1] is inside a solid")) << m;
  EXPECT_TRUE(has(m, "solids[0].box")) << m;
  m = error(valid("start", "start: {position: [5, 1, 1]}"));
  EXPECT_TRUE(has(m, ": start.position: expected a point inside bounds")) << m;
}

TEST_F(BadWorlds, EmptyOrInvertedBoxes) {
  std::string m = error(valid("bounds", "bounds: {min: [0, 0, 4], max: [4, 4, 4]}"));
  EXPECT_TRUE(has(m, ": bounds: expected min < max")) << m;
  m = error(valid("bounds", "bounds: {min: [4, 0, 0], max: [0, 4, 4]}"));
  EXPECT_TRUE(has(m, ": bounds: expected min < max")) << m;
  std::string text = valid();
  text.replace(text.find("max: [4, 4, 0.2]"), 16, "max: [4, 4, -1]");
  m = error(text);
  EXPECT_TRUE(has(m, ": solids[0].box: expected min < max")) << m;
}

TEST_F(BadWorlds, NonPositiveResolutionAndFieldOfView) {
  std::string m = error(valid("resolution_m", "resolution_m: -0.2"));
  EXPECT_TRUE(has(m, ": resolution_m: expected a positive number, got -0.2")) << m;
  m = error(valid("resolution_m", "resolution_m: 0"));
  EXPECT_TRUE(has(m, ": resolution_m: expected a positive number, got 0")) << m;
  const std::string path = write(valid("camera", "camera: {hfov_deg: -3}"));
  try {
    load_world(path);
    FAIL();
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()),
              path + ": camera.hfov_deg: expected a number in (0, 180), got -3");
  }
  EXPECT_TRUE(has(error(valid("camera", "camera: {hfov_deg: 180}")), "camera.hfov_deg"));
  EXPECT_TRUE(
      has(error(valid("camera", "camera: {width: 0}")), "camera.width: expected an integer"));
  EXPECT_TRUE(has(error(valid("camera", "camera: {width: 12.5}")),
                  "camera.width: expected an integer, got '12.5'"));
  EXPECT_TRUE(has(error(valid("camera", "camera: {max_range_m: 0}")), "camera.max_range_m"));
  EXPECT_TRUE(has(error(valid("camera", "camera: {depth_noise: -1}")), "camera.depth_noise"));
  EXPECT_TRUE(has(error(valid("scan_spacing_m", "scan_spacing_m: 0")), "scan_spacing_m"));
}

TEST_F(BadWorlds, NaNAnywhereIsAnError) {
  for (const char* nan : {".nan", "nan", ".NaN", ".inf"}) {
    const std::string n(nan);
    EXPECT_TRUE(has(error(valid("resolution_m", "resolution_m: " + n)),
                    ": resolution_m: expected a finite number"))
        << n;
    EXPECT_TRUE(has(error(valid("camera", "camera: {hfov_deg: " + n + "}")),
                    ": camera.hfov_deg: expected a finite number"))
        << n;
    EXPECT_TRUE(has(error(valid("start", "start: {position: [1, " + n + ", 1]}")),
                    ": start.position[1]: expected a finite number"))
        << n;
    EXPECT_TRUE(has(error(valid("start", "start: {position: [1, 1, 1], yaw_deg: " + n + "}")),
                    ": start.yaw_deg: expected a finite number"))
        << n;
    EXPECT_TRUE(has(error(valid("bounds", "bounds: {min: [0, 0, 0], max: [4, " + n + ", 4]}")),
                    ": bounds.max[1]: expected a finite number"))
        << n;
  }
}

TEST_F(BadWorlds, WrongShapesAndTypes) {
  EXPECT_TRUE(has(error(valid("bounds", "bounds: [0, 0, 0]")), ": bounds: expected a map"));
  EXPECT_TRUE(has(error(valid("bounds", "bounds: {min: [0, 0], max: [4, 4, 4]}")),
                  ": bounds.min: expected a list of three numbers"));
  EXPECT_TRUE(has(error(valid("resolution_m", "resolution_m: fine")),
                  ": resolution_m: expected a number, got 'fine'"));
  EXPECT_TRUE(has(error(valid("resolution_m", "")), ": resolution_m: missing"));
  EXPECT_TRUE(has(error(valid("start", "")), ": start: missing"));
  EXPECT_TRUE(has(error(valid() + "mode: 4d\n"), ": mode: expected 2d or 3d, got '4d'"));
  std::string text = valid();
  text.replace(text.find("  - box"), 0, "  - {box: {min: [0, 0, 0], max: [1, 1, 1]}, mesh: {}}\n");
  EXPECT_TRUE(has(error(text), ": solids[0]: expected exactly one of box, octomap or mesh"));
  EXPECT_TRUE(has(error("- just\n- a list\n"), ": expected a map of world keys"));
  EXPECT_TRUE(has(error(""), ": expected a map of world keys"));
}

TEST_F(BadWorlds, YamlSyntaxErrorsNameTheLine) {
  const std::string m = error(valid() + "camera: {width: 128\n");
  EXPECT_TRUE(has(m, "invalid YAML")) << m;
  EXPECT_TRUE(has(m, ".yaml:")) << m;
}

TEST_F(BadWorlds, StartInsideAnOctomapSolidIsCaughtWhenTheWorldIsBuilt) {
  std::string text = valid();
  const std::string bt = (kWorlds.parent_path() / "data" / "octomap" / "geb079.bt").string();
  text =
      "name: g\nresolution_m: 0.16\nbounds: {min: [-6.72, -1.6, -0.16], max: [28.16, 1.44, 2.88]}\n"
      "solids:\n  - octomap: {file: " +
      bt +
      "}\n"
      "start: {position: [0.4, -0.08, -0.1]}\n";  // in the floor
  const sim::WorldSpec spec = load_world(write(text));
  try {
    sim::World world(spec);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_TRUE(has(e.what(), "x.yaml: start.position")) << e.what();
  }
}

}  // namespace
}  // namespace harmex::io
