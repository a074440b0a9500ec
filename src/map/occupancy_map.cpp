#include "harmex/map/occupancy_map.hpp"

#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "harmex/core/error.hpp"

namespace harmex::map {

namespace {

std::string extension_of(const std::string& path) {
  return std::filesystem::path(path).extension().string();
}

bool finite(const Eigen::Vector3d& v) { return v.allFinite(); }

octomap::point3d to_octo(const Eigen::Vector3d& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}

/// A beam o + t d, t in [0, 1], as holds_chord reads it: per axis the inverse of d (0 where
/// d is 0: the traversal never steps along that axis) and the length |d|, once per beam.
struct Beam {
  Eigen::Vector3d origin;
  Eigen::Vector3d inverse_direction;
  double length_m = 0.0;
};

Beam beam_of(const octomap::point3d& o, const octomap::point3d& end) {
  Beam b;
  b.origin = Eigen::Vector3d(o.x(), o.y(), o.z());
  const Eigen::Vector3d d = Eigen::Vector3d(end.x(), end.y(), end.z()) - b.origin;
  for (int a = 0; a < 3; ++a) b.inverse_direction[a] = d[a] != 0.0 ? 1.0 / d[a] : 0.0;
  b.length_m = d.norm();
  return b;
}

/// Whether the beam runs at least min_chord_m metres through the voxel `key`, which OctoMap's
/// traversal entered from `before` (one key step away) and left for `after` (the next key, or
/// the end voxel). A voxel entered and left along the same axis holds a chord of at least a
/// voxel's edge; one where the beam turns may be touched only at an edge or corner.
bool holds_chord(const octomap::OcTree& tree, const Beam& beam, const octomap::OcTreeKey& before,
                 const octomap::OcTreeKey& key, const octomap::OcTreeKey& after,
                 double min_chord_m) {
  auto axis_of = [](const octomap::OcTreeKey& a, const octomap::OcTreeKey& b) {
    return a[0] != b[0] ? 0 : (a[1] != b[1] ? 1 : 2);
  };
  const int in = axis_of(before, key);
  const int out = axis_of(key, after);
  if (in == out) return true;
  int steps = 0;
  for (int a = 0; a < 3; ++a) steps += std::abs(int(key[a]) - int(after[a]));
  // The traversal stopped short of the end voxel (OctoMap's float rounding): no face to cross.
  if (steps != 1) return true;
  // Where along the beam (t) it crosses the face two voxels share.
  auto crossing = [&](int axis, const octomap::OcTreeKey& from, const octomap::OcTreeKey& to) {
    const double face = 0.5 * (tree.keyToCoord(from[axis]) + tree.keyToCoord(to[axis]));
    return (face - beam.origin[axis]) * beam.inverse_direction[axis];
  };
  return (crossing(out, key, after) - crossing(in, before, key)) * beam.length_m >= min_chord_m;
}

/// OctoMap's OccupancyOcTreeBase::computeUpdate (no bounding box), with the voxels that a
/// beam only touches at an edge or corner (chord under min_chord_m) not cleared; with
/// min_chord_m = 0 the same sets as OctoMap's. Occupied wins over free within a scan (Eq. 13).
void compute_update(const octomap::OcTree& tree, const octomap::Pointcloud& cloud,
                    const octomap::point3d& origin, double max_range_m, double min_chord_m,
                    octomap::KeySet& free_cells, octomap::KeySet& occupied_cells) {
  octomap::KeyRay ray;
  for (const octomap::point3d& p : cloud) {
    const bool within = max_range_m < 0.0 || (p - origin).norm() <= max_range_m;
    const octomap::point3d end =
        within ? p : origin + (p - origin).normalized() * static_cast<float>(max_range_m);
    if (tree.computeRayKeys(origin, end, ray)) {
      octomap::OcTreeKey end_key;
      const bool has_end = tree.coordToKeyChecked(end, end_key);
      const Beam beam = beam_of(origin, end);
      const auto first = ray.begin();
      const auto last = ray.end();
      for (auto it = first; it != last; ++it) {
        const auto next = std::next(it);
        const bool keep = min_chord_m <= 0.0 || it == first || (next == last && !has_end) ||
                          holds_chord(tree, beam, *std::prev(it), *it,
                                      next == last ? end_key : *next, min_chord_m);
        if (keep) free_cells.insert(*it);
      }
    }
    octomap::OcTreeKey key;
    if (within && tree.coordToKeyChecked(p, key)) occupied_cells.insert(key);
  }
  for (auto it = free_cells.begin(); it != free_cells.end();) {
    it = occupied_cells.count(*it) != 0 ? free_cells.erase(it) : std::next(it);
  }
}

/// OctoMap's header reader (protected in AbstractOcTree): "id", "size", "res" up to "data".
struct OctreeHeader : octomap::AbstractOcTree {
  using octomap::AbstractOcTree::readHeader;
};

/// Walks the nodes of an OctoMap file's data the way OctoMap's readers will, counting them.
/// Those readers recurse into every child the bytes announce with no bound on the depth and
/// none at the end of the data (fuzz/fuzz_octomap found an .ot whose bytes give every node
/// children run for minutes, and reads past the end leave the child masks uninitialised), so
/// the walk stops at OctoMap's 16 levels, the end of the bytes and the header's node count.
class OctreeLayout {
 public:
  OctreeLayout(const std::string& bytes, std::size_t pos, std::uint64_t max_nodes)
      : bytes_(bytes), pos_(pos), max_nodes_(max_nodes) {}

  /// A .bt node: two bytes of 2-bit child codes (01 occupied leaf, 10 free leaf, 11 inner
  /// node, 00 none), then the inner children in order. Returns what is wrong, or "".
  std::string binary_node(int depth) {
    if (pos_ + 2 > bytes_.size()) return truncated();
    const unsigned codes =
        static_cast<unsigned char>(bytes_[pos_]) |
        (static_cast<unsigned>(static_cast<unsigned char>(bytes_[pos_ + 1])) << 8);
    pos_ += 2;
    for (int i = 0; i < 8; ++i) {
      if (((codes >> (2 * i)) & 3U) != 0U && ++nodes_ > max_nodes_) return too_many();
    }
    for (int i = 0; i < 8; ++i) {
      if (((codes >> (2 * i)) & 3U) != 3U) continue;
      if (depth + 1 >= kTreeDepth) return too_deep();
      if (std::string why = binary_node(depth + 1); !why.empty()) return why;
    }
    return {};
  }

  /// An .ot node of an OcTree: its float log-odds, a byte with a bit per child, then the
  /// children in order.
  std::string full_node(int depth) {
    if (++nodes_ > max_nodes_) return too_many();
    if (pos_ + sizeof(float) + 1 > bytes_.size()) return truncated();
    const auto children = static_cast<unsigned char>(bytes_[pos_ + sizeof(float)]);
    pos_ += sizeof(float) + 1;
    for (int i = 0; i < 8; ++i) {
      if ((children & (1U << i)) == 0U) continue;
      if (depth >= kTreeDepth) return too_deep();
      if (std::string why = full_node(depth + 1); !why.empty()) return why;
    }
    return {};
  }

  std::uint64_t nodes() const { return nodes_; }

 private:
  static constexpr int kTreeDepth = 16;  // OctoMap's tree depth: leaves at depth 16

  std::string truncated() const {
    return "the node data ends at byte " + std::to_string(bytes_.size()) +
           " in the middle of a node";
  }
  std::string too_many() const {
    return "the node data holds more nodes than the header's size " + std::to_string(max_nodes_);
  }
  static std::string too_deep() { return "a node lies deeper than OctoMap's 16 levels"; }

  const std::string& bytes_;
  std::size_t pos_;
  std::uint64_t max_nodes_;
  std::uint64_t nodes_ = 0;
};

constexpr double kMinFileResolution_m = 1e-4;
constexpr double kMaxFileResolution_m = 1e3;

/// Checks an OctoMap file's first line, header and node layout before OctoMap reads it.
/// Throws ParseError "<file>: <what is wrong> (expected ...)".
void check_octree_layout(const std::string& path, const std::string& bytes, bool binary) {
  const std::string first_line = binary ? "# Octomap OcTree binary file" : "# Octomap OcTree file";
  const std::string kind = binary ? "binary OctoMap (.bt)" : "OctoMap (.ot)";
  auto fail = [&](const std::string& what) {
    throw ParseError(path + ": not a valid " + kind + " file: " + what);
  };
  std::istringstream s(bytes);
  std::string line;
  std::getline(s, line);
  if (line.compare(0, first_line.size(), first_line) != 0) {
    fail("the first line must start with '" + first_line + "'");
  }
  std::string id;
  unsigned size = 0;
  double res = 0.0;
  if (!OctreeHeader::readHeader(s, id, size, res)) {
    fail("the header must give id, size and res, then 'data'");
  }
  // OctoMap only asks for a positive res; a cell of 1e-300 m or 1e300 m gives coordinates
  // whose conversions to keys and lattice indices overflow an int.
  if (!(res >= kMinFileResolution_m && res <= kMaxFileResolution_m)) {
    std::ostringstream r;
    r << "res must be in [" << kMinFileResolution_m << ", " << kMaxFileResolution_m << "] m, got "
      << res;
    fail(r.str());
  }
  if (!binary && id != "OcTree") fail("tree type '" + id + "' is not an occupancy OcTree");
  const std::streamoff data = s.tellg();
  if (data < 0) fail("the header must end with a 'data' line");
  OctreeLayout layout(bytes, static_cast<std::size_t>(data), size);
  // OctoMap reads a .bt's root only for a nonzero size, an .ot's always.
  const std::string why =
      binary ? (size > 0 ? layout.binary_node(0) : std::string()) : layout.full_node(0);
  if (!why.empty()) fail(why);
  if (binary && layout.nodes() + (size > 0 ? 1 : 0) != size) {
    fail("the header's size " + std::to_string(size) + " does not match the " +
         std::to_string(layout.nodes() + (size > 0 ? 1 : 0)) + " nodes of the data");
  }
  if (!binary && layout.nodes() != size) {
    fail("the header's size " + std::to_string(size) + " does not match the " +
         std::to_string(layout.nodes()) + " nodes of the data");
  }
}

}  // namespace

IntegrationStats& IntegrationStats::operator+=(const IntegrationStats& other) {
  rays += other.rays;
  skipped += other.skipped;
  traced_rays += other.traced_rays;
  ray_steps += other.ray_steps;
  free_updates += other.free_updates;
  occupied_updates += other.occupied_updates;
  return *this;
}

const char* to_string(CellState s) {
  switch (s) {
    case CellState::kUnknown:
      return "unknown";
    case CellState::kFree:
      return "free";
    case CellState::kOccupied:
      return "occupied";
  }
  return "invalid";
}

void MapParams::validate() const {
  auto in_unit = [](double p) { return std::isfinite(p) && p > 0.0 && p < 1.0; };
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw InvalidArgument("map: resolution_m must be positive, got " +
                          std::to_string(resolution_m));
  }
  if (!in_unit(prob_hit) || prob_hit <= 0.5) {
    throw InvalidArgument("map: prob_hit must be in (0.5, 1)");
  }
  if (!in_unit(prob_miss) || prob_miss >= 0.5) {
    throw InvalidArgument("map: prob_miss must be in (0, 0.5)");
  }
  if (!in_unit(clamp_min) || !in_unit(clamp_max) || clamp_min >= clamp_max) {
    throw InvalidArgument("map: clamping thresholds must satisfy 0 < clamp_min < clamp_max < 1");
  }
  if (!in_unit(occupancy_threshold)) {
    throw InvalidArgument("map: occupancy_threshold must be in (0, 1)");
  }
  if (!(std::isfinite(min_clear_chord_fraction) && min_clear_chord_fraction >= 0.0 &&
        min_clear_chord_fraction < 0.5)) {
    throw InvalidArgument("map: min_clear_chord_fraction must be in [0, 0.5)");
  }
}

OccupancyMap::OccupancyMap(const MapParams& params) : params_(params) {
  params_.validate();
  tree_ = std::make_unique<octomap::OcTree>(params_.resolution_m);
  apply_params();
}

OccupancyMap::OccupancyMap(std::unique_ptr<octomap::OcTree> tree) : tree_(std::move(tree)) {
  params_.resolution_m = tree_->getResolution();
  params_.prob_hit = tree_->getProbHit();
  params_.prob_miss = tree_->getProbMiss();
  params_.clamp_min = tree_->getClampingThresMin();
  params_.clamp_max = tree_->getClampingThresMax();
  params_.occupancy_threshold = tree_->getOccupancyThres();
}

OccupancyMap::~OccupancyMap() = default;
OccupancyMap::OccupancyMap(OccupancyMap&&) noexcept = default;
OccupancyMap& OccupancyMap::operator=(OccupancyMap&&) noexcept = default;

OccupancyMap::OccupancyMap(const OccupancyMap& other)
    : params_(other.params_),
      tree_(std::make_unique<octomap::OcTree>(*other.tree_)),
      integration_totals_(other.integration_totals_) {}

OccupancyMap& OccupancyMap::operator=(const OccupancyMap& other) {
  if (this != &other) {
    params_ = other.params_;
    tree_ = std::make_unique<octomap::OcTree>(*other.tree_);
    integration_totals_ = other.integration_totals_;
  }
  return *this;
}

void OccupancyMap::apply_params() {
  tree_->setProbHit(params_.prob_hit);
  tree_->setProbMiss(params_.prob_miss);
  tree_->setClampingThresMin(params_.clamp_min);
  tree_->setClampingThresMax(params_.clamp_max);
  tree_->setOccupancyThres(params_.occupancy_threshold);
}

OccupancyMap OccupancyMap::load(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError(path + ": no such file");
  }
  const std::string ext = extension_of(path);
  if (ext != ".bt" && ext != ".ot") {
    throw IoError(path + ": unknown map extension '" + ext + "', expected .bt or .ot");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open for reading");
  // Read the whole file first: OctoMap's reader does not detect a truncated body, so the
  // layout is checked on the bytes before OctoMap parses them.
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw IoError(path + ": read failed");
  const std::string bytes = buffer.str();
  check_octree_layout(path, bytes, ext == ".bt");
  std::istringstream stream(bytes);
  if (ext == ".bt") {
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    const bool ok = tree->readBinary(stream);
    if (!ok || stream.fail() || !(tree->getResolution() > 0.0)) {
      throw ParseError(path + ": not a valid or complete OctoMap binary (.bt) file");
    }
    return OccupancyMap(std::move(tree));
  }
  std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(stream));
  if (!abstract || stream.fail()) {
    throw ParseError(path + ": not a valid or complete OctoMap (.ot) file");
  }
  auto* octree = dynamic_cast<octomap::OcTree*>(abstract.get());
  if (octree == nullptr) {
    throw ParseError(path + ": tree type '" + abstract->getTreeType() +
                     "' is not an occupancy OcTree");
  }
  abstract.release();
  return OccupancyMap(std::unique_ptr<octomap::OcTree>(octree));
}

void OccupancyMap::save(const std::string& path) const {
  const std::string ext = extension_of(path);
  bool ok = false;
  if (ext == ".bt") {
    ok = tree_->writeBinaryConst(path);
  } else if (ext == ".ot") {
    ok = tree_->write(path);
  } else {
    throw IoError(path + ": unknown map extension '" + ext + "', expected .bt or .ot");
  }
  if (!ok) throw IoError(path + ": cannot write map");
}

IntegrationStats OccupancyMap::integrate_cloud(const std::vector<Eigen::Vector3d>& points_world,
                                               const Eigen::Vector3d& origin, double max_range_m) {
  if (!finite(origin)) throw InvalidArgument("integrate: sensor origin has a NaN");
  // OctoMap turns coordinates into keys with an int cast that overflows (undefined
  // behaviour) far outside the tree's extent, +-32768 cells from 0, and computes beams in
  // float (found by fuzz/fuzz_scan_graph: a pose at 1e17 m). So the sensor must lie inside
  // the extent, and a point outside it, which OctoMap cannot store, is handled before it gets
  // there: without a range it ends no ray (skipped, as OctoMap skips it); with one it is
  // moved along its beam to the range plus a cell, so that OctoMap clears the beam up to the
  // range and marks nothing, as for any return beyond the range.
  const double extent_m = tree_->getResolution() * 32768.0;
  auto in_tree = [&](const Eigen::Vector3d& v) { return (v.array().abs() < extent_m).all(); };
  if (!in_tree(origin)) {
    std::ostringstream s;
    s << "integrate: sensor origin (" << origin.x() << " " << origin.y() << " " << origin.z()
      << ") lies outside the map's extent "
      << "(|x|, |y|, |z| < " << extent_m << " m at " << tree_->getResolution() << " m cells)";
    throw InvalidArgument(s.str());
  }
  IntegrationStats stats;
  // The rays to trace: one per valid point, or with discretize one per end voxel, to its
  // centre, exactly as OctoMap's computeDiscreteUpdate builds them (so that the result
  // matches graph2tree -discretize). A point moved to the range has no voxel to merge into
  // and is traced as it is (computeUpdate clears its beam up to the range).
  octomap::Pointcloud cloud;
  cloud.reserve(points_world.size());
  octomap::KeySet end_voxels;
  // OctoMap's traversal (computeRayKeys) divides by the beam's length in float: a beam of a
  // few 1e-20 m that crosses a cell face gets an infinite direction and steps on until it
  // overruns its 100000-key buffer (an assert, or a write past the end without one; found by
  // fuzz/fuzz_scan_graph). No sensor measures such a beam: one shorter than 1 um is skipped,
  // as a depth of 0 is.
  constexpr double kMinBeamLength_m = 1e-6;
  const octomap::point3d o = to_octo(origin);
  auto too_short = [&](const octomap::point3d& q) {
    const Eigen::Vector3d d(double(q.x()) - o.x(), double(q.y()) - o.y(), double(q.z()) - o.z());
    return d.norm() < kMinBeamLength_m;
  };
  for (const auto& p : points_world) {
    ++stats.rays;
    if (!finite(p) || too_short(to_octo(p))) {
      ++stats.skipped;
      continue;
    }
    if (!in_tree(p)) {
      const Eigen::Vector3d beyond =
          origin + (p - origin).stableNormalized() * (max_range_m + tree_->getResolution());
      if (max_range_m <= 0.0 || !in_tree(beyond)) {
        ++stats.skipped;
      } else {
        cloud.push_back(to_octo(beyond));
      }
      continue;
    }
    const octomap::point3d q = to_octo(p);
    octomap::OcTreeKey key;
    if (!params_.discretize || !tree_->coordToKeyChecked(q, key)) {
      cloud.push_back(q);
    } else if (end_voxels.insert(key).second) {
      cloud.push_back(tree_->keyToCoord(key));  // in the sensor's own cell: no ray (same key)
    }
  }
  stats.traced_rays = cloud.size();
  // OctoMap's traversal (computeRayKeys) steps one key along one axis at a time, so a
  // ray from the origin's cell to its end cell visits 1 + the sum of |key change| cells.
  // A ray beyond max range ends there (and clears free space only).
  octomap::OcTreeKey from;
  if (tree_->coordToKeyChecked(to_octo(origin), from)) {
    const double range = max_range_m > 0.0 ? max_range_m : -1.0;
    for (const octomap::point3d& q : cloud) {
      Eigen::Vector3d end(q.x(), q.y(), q.z());
      const double length = (end - origin).norm();
      if (range > 0.0 && length > range) end = origin + (end - origin) * (range / length);
      octomap::OcTreeKey to;
      if (!tree_->coordToKeyChecked(to_octo(end), to)) continue;
      std::uint64_t steps = 1;
      for (int a = 0; a < 3; ++a) {
        steps += static_cast<std::uint64_t>(std::abs(int(from[a]) - int(to[a])));
      }
      stats.ray_steps += steps;
    }
  }
  // The same update as OctoMap's insertPointCloud (so results match graph2tree exactly),
  // split so that the voxel updates can be counted: Eq. (13), occupied wins over free
  // within one scan, and beams beyond max range clear free space only.
  octomap::KeySet free_cells;
  octomap::KeySet occupied_cells;
  compute_update(*tree_, cloud, to_octo(origin), max_range_m > 0.0 ? max_range_m : -1.0,
                 params_.min_clear_chord_fraction * tree_->getResolution(), free_cells,
                 occupied_cells);
  for (const auto& key : free_cells) tree_->updateNode(key, false);
  for (const auto& key : occupied_cells) tree_->updateNode(key, true);
  stats.free_updates = free_cells.size();
  stats.occupied_updates = occupied_cells.size();
  integration_totals_ += stats;
  return stats;
}

IntegrationStats OccupancyMap::integrate_depth(const DepthImage& depth,
                                               const PinholeIntrinsics& intrinsics,
                                               const Eigen::Isometry3d& T_world_camera,
                                               double max_range_m) {
  intrinsics.validate();
  validate_pose(T_world_camera, "integrate_depth");
  if (depth.width != intrinsics.width || depth.height != intrinsics.height ||
      depth.depth_m.size() != static_cast<std::size_t>(depth.width) * depth.height) {
    throw InvalidArgument("integrate_depth: depth image is " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + " but the intrinsics are " +
                          std::to_string(intrinsics.width) + "x" +
                          std::to_string(intrinsics.height));
  }
  std::vector<Eigen::Vector3d> points;
  points.reserve(depth.depth_m.size());
  std::uint64_t skipped = 0;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float d = depth.at(u, v);
      if (!DepthImage::is_valid(d)) {
        ++skipped;
        continue;
      }
      points.push_back(T_world_camera * (intrinsics.ray(u, v) * static_cast<double>(d)));
    }
  }
  IntegrationStats stats = integrate_cloud(points, T_world_camera.translation(), max_range_m);
  stats.rays += skipped;
  stats.skipped += skipped;
  integration_totals_.rays += skipped;
  integration_totals_.skipped += skipped;
  return stats;
}

CellState OccupancyMap::state_at(const Eigen::Vector3d& point) const {
  const octomap::OcTreeNode* node = tree_->search(point.x(), point.y(), point.z());
  if (node == nullptr) return CellState::kUnknown;
  return tree_->isNodeOccupied(node) ? CellState::kOccupied : CellState::kFree;
}

double OccupancyMap::resolution_m() const { return tree_->getResolution(); }

bool OccupancyMap::known_bounds(Eigen::Vector3d& min, Eigen::Vector3d& max) const {
  if (tree_->size() == 0) return false;
  double x0, y0, z0, x1, y1, z1;
  tree_->getMetricMin(x0, y0, z0);
  tree_->getMetricMax(x1, y1, z1);
  min = {x0, y0, z0};
  max = {x1, y1, z1};
  return true;
}

std::size_t OccupancyMap::num_leaves() const { return tree_->getNumLeafNodes(); }

std::vector<Eigen::Vector3d> OccupancyMap::occupied_centers() const {
  std::vector<Eigen::Vector3d> centers;
  const double res = tree_->getResolution();
  for (auto it = tree_->begin_leafs(), end = tree_->end_leafs(); it != end; ++it) {
    if (!tree_->isNodeOccupied(*it)) continue;
    const double size = it.getSize();
    const int n = static_cast<int>(std::lround(size / res));
    const octomap::point3d c = it.getCoordinate();
    const double start = -0.5 * size + 0.5 * res;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          centers.emplace_back(c.x() + start + i * res, c.y() + start + j * res,
                               c.z() + start + k * res);
  }
  return centers;
}

}  // namespace harmex::map
