// sim::GroundTruth: analytic cell counts of box rooms, flood fill through doors only, the
// 2D layer, mesh rasterisation agreeing with boxes, and coverage of real map integrations.
#include "harmex/sim/ground_truth.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/sim/depth_camera.hpp"

namespace harmex::sim {
namespace {

namespace fs = std::filesystem;
using V = Eigen::Vector3d;

BoxSolid box(const V& lo, const V& hi) { return BoxSolid{Eigen::AlignedBox3d(lo, hi)}; }

/// A closed room with inside [0, n * 0.2]^3 and 0.2 m walls; bounds hug the walls.
WorldSpec room(int n) {
  const double e = n * 0.2, lo = -0.2, hi = e + 0.2;
  WorldSpec spec;
  spec.name = "room";
  spec.resolution_m = 0.2;
  spec.bounds = Eigen::AlignedBox3d(V::Constant(lo), V::Constant(hi));
  for (int axis = 0; axis < 3; ++axis) {
    V a = V::Constant(lo), b = V::Constant(hi);
    b[axis] = 0.0;
    spec.solids.push_back(box(a, b));
    a = V::Constant(lo);
    a[axis] = e;
    spec.solids.push_back(box(a, V::Constant(hi)));
  }
  spec.start.position = V::Constant(0.5 * e + 0.1);
  return spec;
}

TEST(GroundTruth, ClosedRoomHasTheAnalyticCounts) {
  const World world(room(20));
  const GroundTruth gt(world);
  EXPECT_EQ(gt.dims(), Eigen::Vector3i(22, 22, 22));
  EXPECT_EQ(gt.min_index(), Eigen::Vector3i(-1, -1, -1));
  EXPECT_EQ(gt.reachable_cells(), 20u * 20 * 20);
  EXPECT_EQ(gt.solid_cells(), 22u * 22 * 22 - 20 * 20 * 20);
  // 6-adjacency: the wall cells facing the inside, not the edges or corners.
  EXPECT_EQ(gt.surface_cells(), 6u * 20 * 20);
  EXPECT_NEAR(gt.reachable_volume_m3(), 4.0 * 4.0 * 4.0, 1e-9);
  EXPECT_EQ(gt.flags({0, 0, 0}), GroundTruth::kReachable);
  EXPECT_EQ(gt.flags({-1, 5, 5}), GroundTruth::kSolid | GroundTruth::kSurface);
  EXPECT_EQ(gt.flags({-1, -1, 5}), GroundTruth::kSolid);
  EXPECT_EQ(gt.flags({40, 0, 0}), 0);
}

TEST(GroundTruth, FloodFillPassesDoorsAndNotWalls) {
  WorldSpec spec = room(20);
  // A wall at x in [2.0, 2.2) splits the room into 10 + 9 columns.
  spec.solids.push_back(box({2.0, 0.0, 0.0}, {2.2, 4.0, 4.0}));
  spec.start.position = {1.1, 2.1, 2.1};
  {
    const GroundTruth gt{World(spec)};
    EXPECT_EQ(gt.reachable_cells(), 10u * 20 * 20);
    // Its left face and the walls of the left half.
    EXPECT_EQ(gt.surface_cells(), 400u + 400 + 4 * 10 * 20);
  }
  // A doorway 0.6 x 1.0 m (3 x 5 cells) through that wall: remove those cells from it.
  spec.solids.pop_back();
  spec.solids.push_back(box({2.0, 0.0, 0.0}, {2.2, 1.0, 4.0}));
  spec.solids.push_back(box({2.0, 1.6, 0.0}, {2.2, 4.0, 4.0}));
  spec.solids.push_back(box({2.0, 1.0, 1.0}, {2.2, 1.6, 4.0}));
  const GroundTruth gt{World(spec)};
  EXPECT_EQ(gt.reachable_cells(), 19u * 20 * 20 + 3 * 5);
}

TEST(GroundTruth, CellsOutsideTheBoundsAreExcluded) {
  WorldSpec spec = room(20);
  spec.solids.erase(spec.solids.begin() + 1);  // open the x = 4 wall
  spec.bounds.max().x() = 3.0;                 // ... and cut the room at x = 3
  const GroundTruth gt{World(spec)};
  EXPECT_EQ(gt.dims().x(), 16);
  EXPECT_EQ(gt.reachable_cells(), 15u * 20 * 20);
  EXPECT_EQ(gt.surface_cells(), 400u + 4 * 15 * 20);  // no wall where the bounds cut
}

TEST(GroundTruth, TwoDimensionalModeCountsTheStartLayer) {
  WorldSpec spec = room(20);
  spec.mode_2d = true;
  const GroundTruth gt{World(spec)};
  EXPECT_TRUE(gt.is_2d());
  EXPECT_EQ(gt.dims(), Eigen::Vector3i(22, 22, 1));
  EXPECT_EQ(gt.min_index().z(), 10);
  EXPECT_EQ(gt.reachable_cells(), 400u);
  EXPECT_EQ(gt.surface_cells(), 80u);
}

std::string write_cube_obj(const fs::path& path) {
  std::ofstream f(path);
  f << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
       "f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
  return path.string();
}

TEST(GroundTruth, GridAlignedMeshRasterisesLikeTheSameBox) {
  const fs::path dir = fs::temp_directory_path() / ("harmex_gt_mesh_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string obj = write_cube_obj(dir / "cube.obj");
  WorldSpec with_box = room(20), with_mesh = room(20);
  with_box.solids.push_back(box({0.6, 0.6, 0.6}, {1.4, 1.4, 1.4}));
  with_mesh.solids.push_back(MeshSolid{obj, 0.8, V(0.6, 0.6, 0.6)});
  const GroundTruth a{World(with_box)}, b{World(with_mesh)};
  EXPECT_EQ(a.reachable_cells(), 8000u - 64);
  EXPECT_EQ(b.reachable_cells(), a.reachable_cells());
  EXPECT_EQ(b.surface_cells(), a.surface_cells());
  // Same reachable and surface cells; the mesh's 2x2x2 inside cells are not marked (no
  // triangle passes through them) but are sealed off, so they do not count either way.
  EXPECT_EQ(b.solid_cells(), a.solid_cells() - 8);
  constexpr std::uint8_t kSeen = GroundTruth::kReachable | GroundTruth::kSurface;
  for (int z = -1; z <= 20; ++z) {
    for (int y = -1; y <= 20; ++y) {
      for (int x = -1; x <= 20; ++x) {
        ASSERT_EQ(a.flags({x, y, z}) & kSeen, b.flags({x, y, z}) & kSeen)
            << x << " " << y << " " << z;
      }
    }
  }
  // A tilted tetrahedron marks every cell its triangles pass through: each point sampled
  // on a triangle lies in a solid cell.
  const std::string tet = (dir / "tet.obj").string();
  std::ofstream(tet) << "v 0.3 0.3 0.3\nv 1.5 0.4 0.5\nv 0.5 1.4 0.6\nv 0.6 0.5 1.7\n"
                        "f 1 3 2\nf 1 2 4\nf 2 3 4\nf 3 1 4\n";
  WorldSpec tilted = room(20);
  tilted.solids.push_back(MeshSolid{tet, 1.0, V::Zero()});
  const World tilted_world(tilted);
  const GroundTruth t(tilted_world);
  const TriangleMesh& mesh = tilted_world.meshes().at(0);
  int samples = 0;
  for (const auto& tri : mesh.triangles) {
    for (int i = 0; i <= 40; ++i) {
      for (int j = 0; i + j <= 40; ++j) {
        const V p = mesh.vertices[tri[0]] +
                    i / 40.0 * (mesh.vertices[tri[1]] - mesh.vertices[tri[0]]) +
                    j / 40.0 * (mesh.vertices[tri[2]] - mesh.vertices[tri[0]]);
        // Points on a cell face (a vertex at 1.4) may go to either cell: skip them.
        const V f = (p / 0.2).array() - (p / 0.2).array().round();
        if (f.cwiseAbs().minCoeff() < 1e-3) continue;
        ASSERT_TRUE(t.flags(t.index_of(p)) & GroundTruth::kSolid) << p.transpose();
        ++samples;
      }
    }
  }
  EXPECT_GT(samples, 3000);
  EXPECT_GT(t.solid_cells(), 22u * 22 * 22 - 8000 + 20);
  EXPECT_LT(t.solid_cells(), 22u * 22 * 22 - 8000 + 300);
  fs::remove_all(dir);
}

TEST(GroundTruth, OctomapAtAFinerResolutionMarksTheCellsItOverlaps) {
  const fs::path dir = fs::temp_directory_path() / ("harmex_gt_oct_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  octomap::OcTree tree(0.1);
  // One 0.1 m voxel at [0.3, 0.4) x [0.5, 0.6) x [0.1, 0.2): inside one 0.2 m cell (1, 2, 0).
  tree.updateNode(octomap::point3d(0.35f, 0.55f, 0.15f), true);
  // One at [1.0, 1.1): its 0.2 m cell is (5, ...).
  tree.updateNode(octomap::point3d(1.05f, 0.55f, 0.15f), true);
  const std::string bt = (dir / "v.bt").string();
  ASSERT_TRUE(tree.writeBinary(bt));
  WorldSpec spec = room(20);
  spec.solids.push_back(OctomapSolid{bt});
  const GroundTruth gt{World(spec)};
  EXPECT_EQ(gt.solid_cells(), 22u * 22 * 22 - 8000 + 2);
  EXPECT_TRUE(gt.flags({1, 2, 0}) & GroundTruth::kSurface);
  EXPECT_TRUE(gt.flags({5, 2, 0}) & GroundTruth::kSolid);
  EXPECT_FALSE(gt.flags({4, 2, 0}) & GroundTruth::kSolid);
  fs::remove_all(dir);
}

TEST(GroundTruth, StartCellOverlappingAMeshIsAnError) {
  const fs::path dir =
      fs::temp_directory_path() / ("harmex_gt_start_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  WorldSpec spec = room(20);
  // The mesh cube's face x = 2.05 cuts through the start cell [2.0, 2.2) without
  // enclosing the start point (2.1, ...).
  spec.solids.push_back(MeshSolid{write_cube_obj(dir / "c.obj"), 1.0, V(1.05, 1.5, 1.5)});
  spec.source_path = "w.yaml";
  const World world(spec);
  try {
    GroundTruth gt(world);
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("w.yaml: start.position"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

// ---- Coverage against maps built with map::OccupancyMap ----------------------------------

/// Six 90-degree cameras facing +-x, +-y, +-z from `eye`: together the full sphere.
std::vector<std::pair<Eigen::Isometry3d, DepthImage>> full_sphere_scan(const World& world,
                                                                       const V& eye) {
  CameraParams cube_face;
  cube_face.width = cube_face.height = 160;
  cube_face.hfov_deg = 90.0;
  DepthCamera camera(world, cube_face, 1);
  std::vector<std::pair<Eigen::Isometry3d, DepthImage>> views;
  for (const auto& [yaw, pitch] : std::vector<std::pair<double, double>>{
           {0, 0}, {90, 0}, {180, 0}, {270, 0}, {0, 90}, {0, -90}}) {
    const Eigen::Isometry3d pose = camera_pose(eye, yaw, pitch);
    views.emplace_back(pose, camera.render(pose));
  }
  return views;
}

std::vector<V> to_points(const Eigen::Isometry3d& pose, const DepthImage& image,
                         const PinholeIntrinsics& k) {
  std::vector<V> points;
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const float z = image.at(u, v);
      if (DepthImage::is_valid(z)) points.push_back(pose * (k.ray(u, v) * z));
    }
  }
  return points;
}

TEST(Coverage, EmptyMapHasSeenNothing) {
  const World world(room(10));
  const GroundTruth gt(world);
  const Coverage c = gt.coverage(map::OccupancyMap());
  EXPECT_EQ(c.surface_seen, 0u);
  EXPECT_EQ(c.free_seen, 0u);
  EXPECT_EQ(c.surface_cells, 600u);
  EXPECT_EQ(c.free_cells, 1000u);
  EXPECT_EQ(c.surface_fraction, 0.0);
}

TEST(Coverage, FullSphereScanFromTheCentreSeesTheWholeConvexRoom) {
  const World world(room(20));
  const GroundTruth gt(world);
  map::OccupancyMap map;  // 0.2 m, the paper's parameters
  CameraParams cube_face;
  cube_face.width = cube_face.height = 160;
  cube_face.hfov_deg = 90.0;
  const PinholeIntrinsics k = cube_face.intrinsics();
  for (const auto& [pose, image] : full_sphere_scan(world, V(2.1, 2.1, 2.1))) {
    map.integrate_depth(image, k, pose, 10.0);
  }
  const Coverage c = gt.coverage(map);
  EXPECT_EQ(c.surface_seen, c.surface_cells);
  EXPECT_DOUBLE_EQ(c.surface_fraction, 1.0);
  EXPECT_GT(c.volume_fraction, 0.99);
  EXPECT_TRUE(gt.unseen_surface(map).empty());
}

TEST(Coverage, MapOfHalfTheRoomSeesAboutHalf) {
  const World world(room(20));
  const GroundTruth gt(world);
  map::OccupancyMap map;
  CameraParams cube_face;
  cube_face.width = cube_face.height = 160;
  cube_face.hfov_deg = 90.0;
  const PinholeIntrinsics k = cube_face.intrinsics();
  const V eye(2.1, 2.1, 2.1);
  for (const auto& [pose, image] : full_sphere_scan(world, eye)) {
    std::vector<V> half;
    for (const V& p : to_points(pose, image, k)) {
      if (p.x() < 2.0) half.push_back(p);  // the half x < 2: 10 of the 20 columns
    }
    map.integrate_cloud(half, eye, 10.0);
  }
  const Coverage c = gt.coverage(map);
  // The x = 0 wall and half of the four side walls: (400 + 4 * 200) / 2400.
  EXPECT_NEAR(c.surface_fraction, 0.5, 0.02);
  EXPECT_NEAR(c.volume_fraction, 0.5, 0.06);
  EXPECT_EQ(gt.unseen_surface(map).size(), c.surface_cells - c.surface_seen);
}

TEST(Coverage, LeafWalkAgreesWithAStateQueryPerCell) {
  // Random free and occupied cells, some in pruned 2x2x2 blocks, in a room with a wall.
  WorldSpec spec = room(16);
  spec.solids.push_back(box({1.6, 0.0, 0.0}, {1.8, 3.2, 2.0}));
  spec.start.position = {1.1, 1.1, 1.1};
  const GroundTruth gt{World(spec)};
  map::OccupancyMap map;
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> cell(-3, 18);
  for (int i = 0; i < 3000; ++i) {
    const Eigen::Vector3i k(cell(rng), cell(rng), cell(rng));
    const bool occupied = rng() % 3 == 0;
    const int block = rng() % 10 == 0 ? 2 : 1;
    for (int z = 0; z < block; ++z) {
      for (int y = 0; y < block; ++y) {
        for (int x = 0; x < block; ++x) {
          const V p =
              gt.center(Eigen::Vector3i(k.x() / 2 * 2 + x, k.y() / 2 * 2 + y, k.z() / 2 * 2 + z));
          map.tree().updateNode(octomap::point3d(p.x(), p.y(), p.z()), occupied);
        }
      }
    }
  }
  map.tree().prune();
  std::size_t surface_seen = 0, free_seen = 0;
  for (int z = -1; z <= 16; ++z) {
    for (int y = -1; y <= 16; ++y) {
      for (int x = -1; x <= 16; ++x) {
        const Eigen::Vector3i k(x, y, z);
        const std::uint8_t f = gt.flags(k);
        const map::CellState s = map.state_at(gt.center(k));
        if ((f & GroundTruth::kSurface) && s == map::CellState::kOccupied) ++surface_seen;
        if ((f & GroundTruth::kReachable) && s == map::CellState::kFree) ++free_seen;
      }
    }
  }
  const Coverage c = gt.coverage(map);
  EXPECT_GT(surface_seen, 10u);
  EXPECT_GT(free_seen, 100u);
  EXPECT_EQ(c.surface_seen, surface_seen);
  EXPECT_EQ(c.free_seen, free_seen);
}

TEST(Coverage, MapAtAnotherResolutionIsRejected) {
  const GroundTruth gt{World(room(10))};
  map::MapParams params;
  params.resolution_m = 0.1;
  EXPECT_THROW(gt.coverage(map::OccupancyMap(params)), InvalidArgument);
}

}  // namespace
}  // namespace harmex::sim
