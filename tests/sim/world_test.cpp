// sim::World: ray casting against boxes, OctoMap cubes and meshes with analytic answers.
#include "harmex/sim/world.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <unistd.h>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/sim/depth_camera.hpp"

namespace harmex::sim {
namespace {

namespace fs = std::filesystem;

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("harmex_sim_world_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

WorldSpec spec_with(std::vector<Solid> solids, const Eigen::Vector3d& start,
                    double resolution = 0.2) {
  WorldSpec spec;
  spec.name = "test";
  spec.resolution_m = resolution;
  spec.bounds =
      Eigen::AlignedBox3d(Eigen::Vector3d::Constant(-4.0), Eigen::Vector3d::Constant(4.0));
  spec.solids = std::move(solids);
  spec.start.position = start;
  return spec;
}

BoxSolid box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  return BoxSolid{Eigen::AlignedBox3d(lo, hi)};
}

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(World, RayIntoBoxReturnsTheAnalyticDistance) {
  const World world(spec_with({box({2.0, -1.0, -1.0}, {3.0, 1.0, 1.0})}, {0.1, 0.1, 0.1}));
  const auto t = world.raycast({0, 0, 0}, {1, 0, 0}, kInf);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0, 1e-5);
  // Oblique: the face x = 2 is reached after 2 / dx along the unit ray.
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.3, -0.2).normalized();
  const auto t2 = world.raycast({0, 0, 0}, d, kInf);
  ASSERT_TRUE(t2.has_value());
  EXPECT_NEAR(*t2, 2.0 / d.x(), 1e-5);
  // From behind the box, the far face x = 3 is hit first.
  const auto t3 = world.raycast({5, 0.5, 0.5}, {-1, 0, 0}, kInf);
  ASSERT_TRUE(t3.has_value());
  EXPECT_NEAR(*t3, 2.0, 1e-5);
  EXPECT_FALSE(world.raycast({0, 0, 0}, {-1, 0, 0}, kInf).has_value());
  EXPECT_FALSE(world.raycast({0, 0, 0}, {0, 1, 0}, kInf).has_value());
  EXPECT_EQ(world.stats().boxes, 1u);
  EXPECT_EQ(world.stats().primitives, 6u);
}

TEST(World, RaysBeyondMaxRangeReturnNoHit) {
  const World world(spec_with({box({2.0, -1.0, -1.0}, {3.0, 1.0, 1.0})}, {0.1, 0.1, 0.1}));
  EXPECT_FALSE(world.raycast({0, 0, 0}, {1, 0, 0}, 1.5).has_value());
  EXPECT_FALSE(world.raycast({0, 0, 0}, {1, 0, 0}, 1.999).has_value());
  const auto t = world.raycast({0, 0, 0}, {1, 0, 0}, 2.5);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 2.0, 1e-5);
}

TEST(World, RaysAlongSharedEdgesDoNotLeak) {
  // Rays through the quad diagonals and along cube edges of a grid-aligned wall: the
  // robust (watertight) scene must never let them through.
  const World world(spec_with({box({1.0, -2.0, -2.0}, {1.2, 2.0, 2.0})}, {0.1, 0.1, 0.1}));
  int hits = 0, total = 0;
  for (int i = -10; i <= 10; ++i) {
    for (int j = -10; j <= 10; ++j) {
      const Eigen::Vector3d target(1.0, 0.2 * i, 0.2 * j);  // lattice points on the face
      const Eigen::Vector3d d = target.normalized();
      ++total;
      const auto t = world.raycast({0, 0, 0}, d, kInf);
      hits += (t && std::abs(*t - target.norm()) < 1e-4) ? 1 : 0;
    }
  }
  EXPECT_EQ(hits, total);
}

TEST(World, IsInsideSolidForBoxes) {
  const World world(spec_with({box({2.0, -1.0, -1.0}, {3.0, 1.0, 1.0})}, {0.1, 0.1, 0.1}));
  EXPECT_TRUE(world.is_inside_solid({2.5, 0.0, 0.0}));
  EXPECT_TRUE(world.is_inside_solid({2.0, 1.0, 1.0}));  // closed
  EXPECT_FALSE(world.is_inside_solid({1.9, 0.0, 0.0}));
  EXPECT_FALSE(world.is_inside_solid({0.0, 0.0, 0.0}));
}

TEST(World, StartInsideABoxIsAnErrorNamingTheKey) {
  try {
    World world(spec_with({box({-1.0, -1.0, -1.0}, {1.0, 1.0, 1.0})}, {0.1, 0.1, 0.1}));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("start.position"), std::string::npos) << e.what();
  }
}

/// A hollow cube of OctoMap voxels (edge 0.1) whose inside spans [-0.5, 0.5)^3, plus a
/// solid 4x4x4 block (pruned to one leaf when written) further out.
std::string write_shell_octomap(const fs::path& dir) {
  octomap::OcTree tree(0.1);
  for (int x = -6; x <= 5; ++x) {
    for (int y = -6; y <= 5; ++y) {
      for (int z = -6; z <= 5; ++z) {
        const bool inside = x >= -5 && x <= 4 && y >= -5 && y <= 4 && z >= -5 && z <= 4;
        if (!inside)
          tree.updateNode(octomap::point3d((x + 0.5f) * 0.1f, (y + 0.5f) * 0.1f, (z + 0.5f) * 0.1f),
                          true);
      }
    }
  }
  for (int x = 20; x < 24; ++x) {
    for (int y = 0; y < 4; ++y) {
      for (int z = 0; z < 4; ++z) {
        tree.updateNode(octomap::point3d((x + 0.5f) * 0.1f, (y + 0.5f) * 0.1f, (z + 0.5f) * 0.1f),
                        true);
      }
    }
  }
  const std::string path = (dir / "shell.bt").string();
  EXPECT_TRUE(tree.writeBinary(path));
  return path;
}

TEST(World, OctomapCubesBecomeSolidWithSharedFacesCulled) {
  const fs::path dir = temp_dir("octomap");
  WorldSpec spec = spec_with({OctomapSolid{write_shell_octomap(dir)}}, {0.05, 0.05, 0.05}, 0.1);
  const World world(spec);
  ASSERT_EQ(world.voxel_sets().size(), 1u);
  EXPECT_EQ(world.stats().octomap_cubes, 12u * 12 * 12 - 10 * 10 * 10 + 64);
  // Outer 6 * 12^2, inner 6 * 10^2, block 6 * 4^2 faces: none between two solid cubes.
  EXPECT_EQ(world.stats().octomap_faces, 6u * 144 + 6 * 100 + 6 * 16);
  EXPECT_TRUE(world.is_inside_solid({0.55, 0.0, 0.0}));
  EXPECT_TRUE(world.is_inside_solid({2.2, 0.2, 0.2}));  // inside the pruned block
  EXPECT_FALSE(world.is_inside_solid({0.45, 0.0, 0.0}));
  EXPECT_FALSE(world.is_inside_solid({0.65, 0.0, 0.0}));
  fs::remove_all(dir);
}

TEST(World, CameraInsideAnOctomapWorldSeesTheCubeFacesAtTheRightDepth) {
  const fs::path dir = temp_dir("octomap_rays");
  const World world(spec_with({OctomapSolid{write_shell_octomap(dir)}}, {0.05, 0.05, 0.05}, 0.1));
  // From the centre, each inner face of the shell is 0.5 m away along its axis, and a ray
  // at an angle meets it at 0.5 / cos.
  const Eigen::Vector3d o(0.0, 0.0, 0.0);
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {-1, 1}) {
      Eigen::Vector3d d = Eigen::Vector3d::Zero();
      d[axis] = sign;
      const auto t = world.raycast(o, d, kInf);
      ASSERT_TRUE(t.has_value());
      EXPECT_NEAR(*t, 0.5, 1e-5);
    }
  }
  const Eigen::Vector3d d = Eigen::Vector3d(1.0, 0.37, -0.61).normalized();
  const auto t = world.raycast({0.1, 0.05, 0.0}, d, kInf);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 0.4 / d.x(), 1e-5);
  fs::remove_all(dir);
}

TEST(World, DepthCameraInsideAnOctomapWorldSeesTheCubeFaces) {
  const fs::path dir = temp_dir("octomap_camera");
  const World world(spec_with({OctomapSolid{write_shell_octomap(dir)}}, {0.05, 0.05, 0.05}, 0.1));
  CameraParams params;
  params.width = params.height = 33;
  params.hfov_deg = 60.0;  // every ray meets the inner face ahead, 0.5 m away
  DepthCamera camera(world, params, 1);
  for (const double yaw : {0.0, 90.0, 180.0, -90.0}) {
    const DepthImage image = camera.render(camera_pose(Eigen::Vector3d::Zero(), yaw, 0.0));
    for (int v = 0; v < image.height; ++v) {
      for (int u = 0; u < image.width; ++u) {
        const double cos_angle = 1.0 / camera.intrinsics().ray(u, v).norm();
        ASSERT_NEAR(image.at(u, v), 0.5 + kSurfaceBias_m * cos_angle, 1e-5) << yaw;
      }
    }
  }
  // Looking down from 0.3 m above the inside floor (z = -0.5).
  const DepthImage down = camera.render(camera_pose({0.0, 0.0, -0.2}, 0.0, -90.0));
  EXPECT_NEAR(down.at(16, 16), 0.3 + kSurfaceBias_m, 1e-5);
  fs::remove_all(dir);
}

TEST(World, PacketRaysAgreeWithSingleRays) {
  const fs::path dir = temp_dir("octomap_fan");
  const World world(spec_with({OctomapSolid{write_shell_octomap(dir)}}, {0.05, 0.05, 0.05}, 0.1));
  std::mt19937_64 rng(5);
  std::normal_distribution<double> normal;
  for (const Eigen::Vector3d& origin :
       {Eigen::Vector3d(0.0, 0.1, -0.2), Eigen::Vector3d(3, 0.2, 0.2)}) {
    std::vector<Eigen::Vector3d> dirs(29);  // not a multiple of the packet size
    for (auto& d : dirs) d = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    std::vector<double> fan(dirs.size());
    world.raycast_fan(origin, dirs.data(), dirs.size(), fan.data());
    int misses = 0;
    for (std::size_t i = 0; i < dirs.size(); ++i) {
      const auto one = world.raycast(origin, dirs[i], kInf);
      ASSERT_EQ(one.has_value(), std::isfinite(fan[i])) << i;
      if (one) {
        EXPECT_NEAR(*one, fan[i], 1e-5);
      }
      misses += one ? 0 : 1;
    }
    // Inside the shell nothing escapes; outside most rays miss.
    EXPECT_EQ(misses == 0, origin.x() == 0.0);
  }
  fs::remove_all(dir);
}

TEST(World, StartInsideAnOctomapCubeIsAnError) {
  const fs::path dir = temp_dir("octomap_start");
  try {
    World world(spec_with({OctomapSolid{write_shell_octomap(dir)}}, {0.55, 0.05, 0.05}, 0.1));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("start.position"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(World, MissingFilesAreIoErrorsNamingTheKey) {
  WorldSpec spec =
      spec_with({box({2, 2, 2}, {3, 3, 3}), OctomapSolid{"/nonexistent/x.bt"}}, {0.1, 0.1, 0.1});
  spec.source_path = "w.yaml";
  try {
    World world(spec);
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: solids[1].octomap.file"), std::string::npos)
        << e.what();
  }
  spec.solids = {MeshSolid{"/nonexistent/chair.obj"}};
  EXPECT_THROW(World{spec}, IoError);
}

TEST(World, CorruptFilesAreParseErrorsNamingTheKey) {
  const fs::path dir = temp_dir("corrupt");
  const std::string bt = (dir / "junk.bt").string();
  std::ofstream(bt) << "# Octomap OcTree binary file\nthis is not an octree\n";
  WorldSpec spec = spec_with({OctomapSolid{bt}}, {0.1, 0.1, 0.1});
  spec.source_path = "w.yaml";
  try {
    World world(spec);
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: solids[0].octomap.file: "), std::string::npos)
        << e.what();
  }
  const std::string obj = (dir / "junk.obj").string();
  std::ofstream(obj) << "v 0 0 0\nf 1 2 3\n";
  spec.solids = {MeshSolid{obj}};
  try {
    World world(spec);
    FAIL() << "expected ParseError";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: solids[0].mesh.file: "), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("junk.obj:2: f"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

TEST(World, MeshSolidsAreCastAgainstAndEnclosePoints) {
  const fs::path dir = temp_dir("mesh");
  const std::string obj = (dir / "cube.obj").string();
  {
    // The unit cube, outward counter-clockwise quads.
    std::ofstream f(obj);
    f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
         "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  }
  MeshSolid mesh{obj, 0.4, Eigen::Vector3d(0.6, 0.6, 0.6)};  // spans [0.6, 1.0]^3
  const World world(spec_with({mesh}, {0.1, 0.1, 0.1}));
  EXPECT_EQ(world.stats().mesh_triangles, 12u);
  const auto t = world.raycast({0.0, 0.8, 0.8}, {1, 0, 0}, kInf);
  ASSERT_TRUE(t.has_value());
  EXPECT_NEAR(*t, 0.6, 1e-5);
  EXPECT_TRUE(world.is_inside_solid({0.8, 0.8, 0.8}));
  EXPECT_TRUE(world.is_inside_solid({0.61, 0.99, 0.7}));
  EXPECT_FALSE(world.is_inside_solid({0.5, 0.8, 0.8}));
  EXPECT_FALSE(world.is_inside_solid({1.2, 0.8, 0.8}));
  fs::remove_all(dir);
}

TEST(World, InvalidSpecsAreRejectedWithTheKey) {
  WorldSpec spec = spec_with({}, {0.1, 0.1, 0.1});
  spec.resolution_m = -0.2;
  try {
    World world(spec);
    FAIL();
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("resolution_m"), std::string::npos);
  }
  spec.resolution_m = 0.2;
  spec.start.position = {10, 0, 0};
  EXPECT_THROW(World{spec}, InvalidArgument);
}

TEST(World, IsMovable) {
  World a(spec_with({box({2.0, -1.0, -1.0}, {3.0, 1.0, 1.0})}, {0.1, 0.1, 0.1}));
  World b = std::move(a);
  EXPECT_TRUE(b.raycast({0, 0, 0}, {1, 0, 0}, kInf).has_value());
}

}  // namespace
}  // namespace harmex::sim
