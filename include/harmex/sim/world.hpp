// The ground-truth geometry of a simulated world as an Intel Embree 3 scene, for casting
// camera rays (paper section VII-A). Boxes, OctoMap cubes and meshes all become Embree
// quads or triangles; of an OctoMap's cubes only the faces between a solid cube and a
// non-solid neighbour are emitted, which keeps the scene small. An OctoMap whose
// resolution differs from the world's is first put on the world's lattice (a cell is solid
// if it overlaps an occupied leaf), so its faces lie on the map's grid like every other
// solid's.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "harmex/sim/mesh.hpp"
#include "harmex/sim/world_spec.hpp"

namespace harmex::sim {

/// How far a reported camera hit is pushed into the surface along its ray. World geometry
/// is grid-aligned, so a hit lies exactly on a cell face and float rounding could put the
/// endpoint in either cell; the push puts it in the solid cell.
inline constexpr double kSurfaceBias_m = 1e-3;

/// An OctoMap's occupied leaves on the world's lattice, as a dense voxel set over their
/// bounding box. Voxel k spans [k * resolution_m, (k + 1) * resolution_m) per axis
/// (OctoMap's key lattice, key = k + 32768).
struct VoxelSet {
  double resolution_m = 0.0;
  Eigen::Vector3i min_index = Eigen::Vector3i::Zero();  ///< index of the first voxel
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> occupied;  ///< 1 = solid, x fastest
  std::size_t num_occupied = 0;

  bool contains(const Eigen::Vector3i& k) const;
  Eigen::Vector3i index_of(const Eigen::Vector3d& p) const;
};

/// What the scene holds.
struct WorldStats {
  std::size_t boxes = 0;
  std::size_t octomap_cubes = 0;  ///< solid cubes of all octomap solids (world lattice)
  std::size_t octomap_faces = 0;  ///< their faces emitted (shared faces culled)
  std::size_t mesh_triangles = 0;
  std::size_t primitives = 0;  ///< quads + triangles in the Embree scene
};

/// The first surface along a camera ray (World::raycast_fan with hits).
struct SurfaceHit {
  double distance = 0.0;                             ///< along the ray; +inf for a miss
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< the face's normal, not unit, either side
  Texture texture = Texture::kNoise;                 ///< the hit solid's
};

class World {
 public:
  /// Loads the octomap and mesh files and builds the scene. Throws IoError / ParseError
  /// for a bad file and InvalidArgument for a bad spec or a start inside a solid; the
  /// message starts with spec.source_path and the key ("solids[1].octomap.file: ...").
  explicit World(const WorldSpec& spec);
  static World build(const WorldSpec& spec) { return World(spec); }
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Distance along unit_dir to the first surface within max_dist (may be infinity), or
  /// nullopt. Thread-safe.
  std::optional<double> raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                double max_dist) const;

  /// Casts n rays from one origin (a camera's) to infinity, in packets of 8 (coherent rays
  /// share BVH traversal): distances[i] is the hit distance along unit_dirs[i], or +inf for a
  /// miss. Thread-safe.
  void raycast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, std::size_t n,
                   double* distances) const;
  /// The same with the face normal and the solid's texture of every hit (for shading).
  void raycast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, std::size_t n,
                   SurfaceHit* hits) const;

  /// True if the point lies in a box (closed), an occupied octomap cube, or inside a
  /// closed mesh (ray parity).
  bool is_inside_solid(const Eigen::Vector3d& point) const;

  const WorldSpec& spec() const { return spec_; }
  const WorldStats& stats() const { return stats_; }

  /// The loaded geometry in world coordinates, in spec order within each kind; the
  /// ground truth rasterises these.
  const std::vector<Eigen::AlignedBox3d>& boxes() const { return boxes_; }
  const std::vector<VoxelSet>& voxel_sets() const { return voxel_sets_; }
  const std::vector<TriangleMesh>& meshes() const { return meshes_; }

 private:
  struct Embree;
  template <typename Store>
  void cast_packets(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs, std::size_t n,
                    Store&& store) const;
  bool inside_mesh(std::size_t mesh_index, const Eigen::Vector3d& point) const;

  WorldSpec spec_;
  WorldStats stats_;
  std::vector<Eigen::AlignedBox3d> boxes_;
  std::vector<VoxelSet> voxel_sets_;
  std::vector<TriangleMesh> meshes_;
  std::unique_ptr<Embree> embree_;
};

}  // namespace harmex::sim
