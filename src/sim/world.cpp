#include "harmex/sim/world.hpp"

#include <embree3/rtcore.h>

#include <octomap/OcTree.h>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "harmex/core/error.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "sim/format.hpp"
#include "sim/lattice.hpp"

namespace harmex::sim {

using detail::fmt;

bool VoxelSet::contains(const Eigen::Vector3i& k) const {
  const Eigen::Vector3i d = k - min_index;
  if ((d.array() < 0).any() || (d.array() >= dims.array()).any()) return false;
  return occupied[(static_cast<std::size_t>(d.z()) * dims.y() + d.y()) * dims.x() + d.x()] != 0;
}

Eigen::Vector3i VoxelSet::index_of(const Eigen::Vector3d& p) const {
  return detail::lattice_index(p, 1.0 / resolution_m);
}

namespace {

constexpr int kOctomapKeyOffset = 32768;  // octomap::OcTree's tree_max_val at depth 16
constexpr std::size_t kMaxVoxelSetBytes = std::size_t{1} << 30;

/// Vertex and index buffers of one Embree geometry, filled before it is created.
struct QuadSoup {
  std::vector<float> vertices;  // x y z per vertex
  std::vector<unsigned> quads;  // 4 vertex indices per quad
  void add(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
           const Eigen::Vector3d& d) {
    const auto base = static_cast<unsigned>(vertices.size() / 3);
    for (const Eigen::Vector3d* p : {&a, &b, &c, &d}) {
      for (int i = 0; i < 3; ++i) vertices.push_back(static_cast<float>((*p)[i]));
    }
    for (unsigned i = 0; i < 4; ++i) quads.push_back(base + i);
  }
  /// The face of the box [lo, hi] on side `axis` (0..2) at its min (positive = false) or max.
  void add_face(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int axis, bool positive) {
    const int u = (axis + 1) % 3, v = (axis + 2) % 3;
    Eigen::Vector3d p[4];
    for (int i = 0; i < 4; ++i) {
      p[i][axis] = positive ? hi[axis] : lo[axis];
      p[i][u] = (i == 1 || i == 2) ? hi[u] : lo[u];
      p[i][v] = (i >= 2) ? hi[v] : lo[v];
    }
    add(p[0], p[1], p[2], p[3]);
  }
  std::size_t size() const { return quads.size() / 4; }
};

[[noreturn]] void rethrow_with(const std::string& prefix, const Error& e) {
  if (dynamic_cast<const IoError*>(&e) != nullptr) throw IoError(prefix + e.what());
  if (dynamic_cast<const ParseError*>(&e) != nullptr) throw ParseError(prefix + e.what());
  throw InvalidArgument(prefix + e.what());
}

/// OctoMap's readers talk on std::cerr ("Reading binary octree type OcTree", warnings):
/// capture that while reading, so a tool's output stays one line per error, and quote it
/// when the read fails.
class CerrCapture {
 public:
  CerrCapture() : old_(std::cerr.rdbuf(captured_.rdbuf())) {}
  ~CerrCapture() { std::cerr.rdbuf(old_); }
  CerrCapture(const CerrCapture&) = delete;
  CerrCapture& operator=(const CerrCapture&) = delete;
  std::string text() const {
    std::string t = captured_.str();
    while (!t.empty() && (t.back() == '\n' || t.back() == ' ')) t.pop_back();
    for (std::size_t i = t.find('\n'); i != std::string::npos; i = t.find('\n', i))
      t.replace(i, 1, "; ");
    return t.empty() ? t : " (OctoMap: " + t + ")";
  }

 private:
  std::ostringstream captured_;
  std::streambuf* old_;
};

/// The octree of an octomap solid, through the map module's checked reader (the layout is
/// walked before OctoMap parses it: see OccupancyMap::load).
map::OccupancyMap read_octree(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError("cannot open '" + path + "' (no such file)");
  }
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext != ".bt" && ext != ".ot") {
    throw ParseError("'" + path + "': expected an OctoMap file ending in .bt or .ot");
  }
  CerrCapture capture;
  try {
    return map::OccupancyMap::load(path);
  } catch (const ParseError& e) {
    throw ParseError(e.what() + capture.text());
  }
}

/// The occupied leaves of an octree, pruned ones expanded to the finest resolution.
VoxelSet voxelise(const octomap::OcTree& tree, const std::string& path) {
  VoxelSet set;
  set.resolution_m = tree.getResolution();
  const int depth = static_cast<int>(tree.getTreeDepth());
  Eigen::Vector3i lo = Eigen::Vector3i::Constant(std::numeric_limits<int>::max());
  Eigen::Vector3i hi = Eigen::Vector3i::Constant(std::numeric_limits<int>::min());
  struct Leaf {
    Eigen::Vector3i min;
    int size;
  };
  std::vector<Leaf> leaves;
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    const octomap::OcTreeKey key = it.getIndexKey();
    Leaf leaf{{key[0] - kOctomapKeyOffset, key[1] - kOctomapKeyOffset, key[2] - kOctomapKeyOffset},
              1 << (depth - static_cast<int>(it.getDepth()))};
    lo = lo.cwiseMin(leaf.min);
    hi = hi.cwiseMax(leaf.min + Eigen::Vector3i::Constant(leaf.size - 1));
    leaves.push_back(leaf);
  }
  if (leaves.empty()) return set;
  set.min_index = lo;
  set.dims = hi - lo + Eigen::Vector3i::Ones();
  const std::size_t total = static_cast<std::size_t>(set.dims.x()) * set.dims.y() * set.dims.z();
  if (total > kMaxVoxelSetBytes) {
    throw InvalidArgument("'" + path + "': its occupied voxels span " + fmt(set.dims) +
                          " cells, too many to hold densely");
  }
  set.occupied.assign(total, 0);
  for (const Leaf& leaf : leaves) {
    for (int z = 0; z < leaf.size; ++z) {
      for (int y = 0; y < leaf.size; ++y) {
        for (int x = 0; x < leaf.size; ++x) {
          const Eigen::Vector3i d = leaf.min + Eigen::Vector3i(x, y, z) - lo;
          set.occupied[(static_cast<std::size_t>(d.z()) * set.dims.y() + d.y()) * set.dims.x() +
                       d.x()] = 1;
        }
      }
    }
  }
  set.num_occupied = static_cast<std::size_t>(
      std::count(set.occupied.begin(), set.occupied.end(), std::uint8_t{1}));
  return set;
}

/// The voxel set on the world's lattice: a cell is solid if it overlaps an occupied voxel
/// (positive volume). Solid faces then lie on the map's grid, so a surface cell is solid
/// all through and a ray cannot cross it and clear it; at the OctoMap's own resolution a
/// coarser map cell would be solid in part only.
VoxelSet on_lattice(VoxelSet set, double resolution_m) {
  if (std::abs(set.resolution_m - resolution_m) <= 1e-9 * resolution_m || set.num_occupied == 0) {
    set.resolution_m = resolution_m;
    return set;
  }
  const double r = set.resolution_m;
  auto range = [&](const Eigen::Vector3i& k, Eigen::Vector3i& first, Eigen::Vector3i& last) {
    for (int a = 0; a < 3; ++a) {
      detail::overlap_range(k[a] * r, (k[a] + 1) * r, resolution_m, first[a], last[a]);
    }
  };
  Eigen::Vector3i lo, hi, unused;
  range(set.min_index, lo, unused);
  range(set.min_index + set.dims - Eigen::Vector3i::Ones(), unused, hi);
  VoxelSet out;
  out.resolution_m = resolution_m;
  out.min_index = lo;
  out.dims = hi - lo + Eigen::Vector3i::Ones();
  const std::size_t total = static_cast<std::size_t>(out.dims.x()) * out.dims.y() * out.dims.z();
  if (total > kMaxVoxelSetBytes) {
    throw InvalidArgument("its occupied voxels span " + fmt(out.dims) + " cells at " +
                          fmt(resolution_m) + " m, too many to hold densely");
  }
  out.occupied.assign(total, 0);
  for (int z = 0; z < set.dims.z(); ++z) {
    for (int y = 0; y < set.dims.y(); ++y) {
      for (int x = 0; x < set.dims.x(); ++x) {
        const Eigen::Vector3i k = set.min_index + Eigen::Vector3i(x, y, z);
        if (!set.occupied[(static_cast<std::size_t>(z) * set.dims.y() + y) * set.dims.x() + x]) {
          continue;
        }
        Eigen::Vector3i first, last;
        range(k, first, last);
        for (int cz = first.z(); cz <= last.z(); ++cz) {
          for (int cy = first.y(); cy <= last.y(); ++cy) {
            for (int cx = first.x(); cx <= last.x(); ++cx) {
              const Eigen::Vector3i d = Eigen::Vector3i(cx, cy, cz) - lo;
              out.occupied[(static_cast<std::size_t>(d.z()) * out.dims.y() + d.y()) * out.dims.x() +
                           d.x()] = 1;
            }
          }
        }
      }
    }
  }
  out.num_occupied = static_cast<std::size_t>(
      std::count(out.occupied.begin(), out.occupied.end(), std::uint8_t{1}));
  return out;
}

/// Faces between a solid voxel and a non-solid neighbour.
void emit_exposed_faces(const VoxelSet& set, QuadSoup& soup) {
  const double r = set.resolution_m;
  for (int z = 0; z < set.dims.z(); ++z) {
    for (int y = 0; y < set.dims.y(); ++y) {
      for (int x = 0; x < set.dims.x(); ++x) {
        const Eigen::Vector3i k = set.min_index + Eigen::Vector3i(x, y, z);
        if (!set.contains(k)) continue;
        const Eigen::Vector3d lo = k.cast<double>() * r;
        const Eigen::Vector3d hi = (k + Eigen::Vector3i::Ones()).cast<double>() * r;
        for (int axis = 0; axis < 3; ++axis) {
          for (int sign : {-1, 1}) {
            Eigen::Vector3i n = k;
            n[axis] += sign;
            if (!set.contains(n)) soup.add_face(lo, hi, axis, sign > 0);
          }
        }
      }
    }
  }
}

}  // namespace

struct World::Embree {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<RTCScene> mesh_scenes;  // one per mesh, for the inside (parity) test
  std::vector<Texture> texture_of;    // by geometry ID of the main scene

  Embree() {
    // Two build threads: the machines this runs on are small and shared.
    device = rtcNewDevice("threads=2");
    if (device == nullptr) throw Error("Embree: cannot create a device");
  }
  ~Embree() {
    for (RTCScene s : mesh_scenes) rtcReleaseScene(s);
    if (scene != nullptr) rtcReleaseScene(scene);
    if (device != nullptr) rtcReleaseDevice(device);
  }
  Embree(const Embree&) = delete;
  Embree& operator=(const Embree&) = delete;

  void check(const char* what) const {
    const RTCError err = rtcGetDeviceError(device);
    if (err != RTC_ERROR_NONE) {
      throw Error(std::string("Embree: ") + what + " failed with error " +
                  std::to_string(static_cast<int>(err)));
    }
  }

  RTCScene new_scene() const {
    RTCScene s = rtcNewScene(device);
    rtcSetSceneFlags(s, RTC_SCENE_FLAG_ROBUST);  // watertight: rays never slip between faces
    rtcSetSceneBuildQuality(s, RTC_BUILD_QUALITY_HIGH);
    return s;
  }

  /// Attaches the quads (if any) and returns their geometry ID (RTC_INVALID_GEOMETRY_ID if
  /// there were none).
  unsigned attach_quads(RTCScene s, const QuadSoup& soup) const {
    if (soup.size() == 0) return RTC_INVALID_GEOMETRY_ID;
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_QUAD);
    auto* v =
        static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                                    3 * sizeof(float), soup.vertices.size() / 3));
    std::copy(soup.vertices.begin(), soup.vertices.end(), v);
    auto* q = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT4, 4 * sizeof(unsigned), soup.size()));
    std::copy(soup.quads.begin(), soup.quads.end(), q);
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
    return id;
  }

  unsigned attach_mesh(RTCScene s, const TriangleMesh& mesh) const {
    RTCGeometry g = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(
        g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i) {
      for (int a = 0; a < 3; ++a) v[3 * i + a] = static_cast<float>(mesh.vertices[i][a]);
    }
    auto* t = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0,
                                                             RTC_FORMAT_UINT3, 3 * sizeof(unsigned),
                                                             mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      for (int a = 0; a < 3; ++a) t[3 * i + a] = static_cast<unsigned>(mesh.triangles[i][a]);
    }
    rtcCommitGeometry(g);
    const unsigned id = rtcAttachGeometry(s, g);
    rtcReleaseGeometry(g);
    return id;
  }

  /// Records the texture of a main-scene geometry.
  void set_texture(unsigned geometry_id, Texture texture) {
    if (geometry_id == RTC_INVALID_GEOMETRY_ID) return;
    if (texture_of.size() <= geometry_id) texture_of.resize(geometry_id + 1, Texture::kNoise);
    texture_of[geometry_id] = texture;
  }

  /// Nearest hit distance along the ray in (tnear, tfar], or a negative number.
  static float intersect(RTCScene s, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                         float tnear, float tfar) {
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(d.x());
    rh.ray.dir_y = static_cast<float>(d.y());
    rh.ray.dir_z = static_cast<float>(d.z());
    rh.ray.tnear = tnear;
    rh.ray.tfar = tfar;
    rh.ray.time = 0.0f;
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.id = 0;
    rh.ray.flags = 0;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(s, &context, &rh);
    return rh.hit.geomID == RTC_INVALID_GEOMETRY_ID ? -1.0f : rh.ray.tfar;
  }
};

World::World(const WorldSpec& spec) : spec_(spec) {
  const std::string at = detail::prefix(spec_.source_path);
  try {
    spec_.validate();
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(at + e.what());
  }
  embree_ = std::make_unique<Embree>();
  embree_->scene = embree_->new_scene();
  QuadSoup box_faces, blank_box_faces;  // textured and texture: none
  for (std::size_t i = 0; i < spec_.solids.size(); ++i) {
    const std::string key = "solids[" + std::to_string(i) + "]." + solid_kind(spec_.solids[i]);
    if (const auto* box = std::get_if<BoxSolid>(&spec_.solids[i])) {
      boxes_.push_back(box->box);
      QuadSoup& soup = box->texture == Texture::kNone ? blank_box_faces : box_faces;
      for (int axis = 0; axis < 3; ++axis) {
        for (bool positive : {false, true}) {
          soup.add_face(box->box.min(), box->box.max(), axis, positive);
        }
      }
    } else if (const auto* oct = std::get_if<OctomapSolid>(&spec_.solids[i])) {
      try {
        const map::OccupancyMap octree = read_octree(oct->file);
        voxel_sets_.push_back(on_lattice(voxelise(octree.tree(), oct->file), spec_.resolution_m));
      } catch (const Error& e) {
        rethrow_with(at + key + ".file: ", e);
      }
      QuadSoup faces;
      emit_exposed_faces(voxel_sets_.back(), faces);
      stats_.octomap_cubes += voxel_sets_.back().num_occupied;
      stats_.octomap_faces += faces.size();
      embree_->set_texture(embree_->attach_quads(embree_->scene, faces), oct->texture);
    } else if (const auto* mesh_solid = std::get_if<MeshSolid>(&spec_.solids[i])) {
      try {
        meshes_.push_back(load_mesh(mesh_solid->file));
      } catch (const Error& e) {
        rethrow_with(at + key + ".file: ", e);
      }
      TriangleMesh& mesh = meshes_.back();
      mesh.transform(mesh_solid->scale, mesh_solid->translation);
      stats_.mesh_triangles += mesh.triangles.size();
      embree_->set_texture(embree_->attach_mesh(embree_->scene, mesh), mesh_solid->texture);
      RTCScene own = embree_->new_scene();
      embree_->mesh_scenes.push_back(own);
      embree_->attach_mesh(own, mesh);
      rtcCommitScene(own);
    }
  }
  stats_.boxes = boxes_.size();
  embree_->set_texture(embree_->attach_quads(embree_->scene, box_faces), Texture::kNoise);
  embree_->set_texture(embree_->attach_quads(embree_->scene, blank_box_faces), Texture::kNone);
  rtcCommitScene(embree_->scene);
  embree_->check("building the scene");
  stats_.primitives =
      box_faces.size() + blank_box_faces.size() + stats_.octomap_faces + stats_.mesh_triangles;

  // The ground truth flood-fills from the start's cell (boxes were checked by validate()).
  const double res = spec_.resolution_m;
  const Eigen::Vector3i start_cell = detail::lattice_index(spec_.start.position, 1.0 / res);
  const Eigen::Vector3d cell_lo = start_cell.cast<double>() * res;
  for (std::size_t s = 0; s < voxel_sets_.size(); ++s) {
    const VoxelSet& set = voxel_sets_[s];
    Eigen::Vector3i first, last;
    for (int a = 0; a < 3; ++a) {
      detail::overlap_range(cell_lo[a], cell_lo[a] + res, set.resolution_m, first[a], last[a]);
    }
    for (int z = first.z(); z <= last.z(); ++z) {
      for (int y = first.y(); y <= last.y(); ++y) {
        for (int x = first.x(); x <= last.x(); ++x) {
          if (set.contains({x, y, z})) {
            throw InvalidArgument(at + "start.position: " + fmt(spec_.start.position) +
                                  " is inside a solid: its cell overlaps an occupied voxel of " +
                                  "an octomap solid");
          }
        }
      }
    }
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    if (inside_mesh(m, spec_.start.position)) {
      throw InvalidArgument(at + "start.position: " + fmt(spec_.start.position) +
                            " is inside a solid: a mesh solid encloses it");
    }
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

std::optional<double> World::raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& unit_dir,
                                     double max_dist) const {
  const float tfar = std::isfinite(max_dist) ? static_cast<float>(max_dist)
                                             : std::numeric_limits<float>::infinity();
  const float t = Embree::intersect(embree_->scene, origin, unit_dir, 0.0f, tfar);
  if (t < 0.0f) return std::nullopt;
  return static_cast<double>(t);
}

template <typename Store>
void World::cast_packets(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs,
                         std::size_t n, Store&& store) const {
  constexpr int kPacket = 8;
  const float inf = std::numeric_limits<float>::infinity();
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  for (std::size_t first = 0; first < n; first += kPacket) {
    alignas(32) RTCRayHit8 rh;
    alignas(32) int valid[kPacket];
    for (int j = 0; j < kPacket; ++j) {
      const std::size_t i = first + j;
      valid[j] = i < n ? -1 : 0;
      const Eigen::Vector3d& d = unit_dirs[i < n ? i : first];
      rh.ray.org_x[j] = static_cast<float>(origin.x());
      rh.ray.org_y[j] = static_cast<float>(origin.y());
      rh.ray.org_z[j] = static_cast<float>(origin.z());
      rh.ray.dir_x[j] = static_cast<float>(d.x());
      rh.ray.dir_y[j] = static_cast<float>(d.y());
      rh.ray.dir_z[j] = static_cast<float>(d.z());
      rh.ray.tnear[j] = 0.0f;
      rh.ray.tfar[j] = inf;
      rh.ray.time[j] = 0.0f;
      rh.ray.mask[j] = 0xFFFFFFFFu;
      rh.ray.id[j] = static_cast<unsigned>(j);
      rh.ray.flags[j] = 0;
      rh.hit.geomID[j] = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0][j] = RTC_INVALID_GEOMETRY_ID;
    }
    rtcIntersect8(valid, embree_->scene, &context, &rh);
    for (int j = 0; j < kPacket && first + j < n; ++j) store(first + j, rh, j);
  }
}

void World::raycast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs,
                        std::size_t n, double* distances) const {
  cast_packets(origin, unit_dirs, n, [&](std::size_t i, const RTCRayHit8& rh, int j) {
    distances[i] = rh.hit.geomID[j] == RTC_INVALID_GEOMETRY_ID
                       ? std::numeric_limits<double>::infinity()
                       : static_cast<double>(rh.ray.tfar[j]);
  });
}

void World::raycast_fan(const Eigen::Vector3d& origin, const Eigen::Vector3d* unit_dirs,
                        std::size_t n, SurfaceHit* hits) const {
  const std::vector<Texture>& texture_of = embree_->texture_of;
  cast_packets(origin, unit_dirs, n, [&](std::size_t i, const RTCRayHit8& rh, int j) {
    SurfaceHit& h = hits[i];
    const unsigned g = rh.hit.geomID[j];
    if (g == RTC_INVALID_GEOMETRY_ID) {
      h.distance = std::numeric_limits<double>::infinity();
      h.normal.setZero();
      h.texture = Texture::kNoise;
      return;
    }
    h.distance = static_cast<double>(rh.ray.tfar[j]);
    h.normal = Eigen::Vector3d(rh.hit.Ng_x[j], rh.hit.Ng_y[j], rh.hit.Ng_z[j]);
    h.texture = g < texture_of.size() ? texture_of[g] : Texture::kNoise;
  });
}

bool World::inside_mesh(std::size_t mesh_index, const Eigen::Vector3d& point) const {
  if (!meshes_[mesh_index].bounds().contains(point)) return false;
  // Parity of surface crossings along a direction unlikely to graze an edge of a
  // grid-aligned mesh.
  const Eigen::Vector3d dir = Eigen::Vector3d(0.5773, 0.5779, 0.5769).normalized();
  RTCScene s = embree_->mesh_scenes[mesh_index];
  int crossings = 0;
  float tnear = 0.0f;
  for (int i = 0; i < 100000; ++i) {
    const float t = Embree::intersect(s, point, dir, tnear, std::numeric_limits<float>::infinity());
    if (t < 0.0f) break;
    ++crossings;
    tnear = std::nextafter(t, std::numeric_limits<float>::infinity()) + 1e-6f;
  }
  return crossings % 2 == 1;
}

bool World::is_inside_solid(const Eigen::Vector3d& point) const {
  for (const auto& box : boxes_) {
    if (box.contains(point)) return true;
  }
  for (const auto& set : voxel_sets_) {
    if (set.contains(set.index_of(point))) return true;
  }
  for (std::size_t m = 0; m < meshes_.size(); ++m) {
    if (inside_mesh(m, point)) return true;
  }
  return false;
}

}  // namespace harmex::sim
