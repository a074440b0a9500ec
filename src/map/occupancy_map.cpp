#include "harmex/map/occupancy_map.hpp"

#include <octomap/OcTree.h>
#include <octomap/octomap.h>

#include <cmath>
#include <filesystem>
#include <fstream>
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
  if (ext == ".bt") {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open for reading");
    // Read the whole file first: OctoMap's reader does not detect a truncated body, so we
    // check that the parser consumed a complete stream.
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string bytes = buffer.str();
    std::istringstream stream(bytes);
    auto tree = std::make_unique<octomap::OcTree>(0.1);
    const bool ok = tree->readBinary(stream);
    if (!ok || stream.fail() || tree->getResolution() <= 0.0) {
      throw ParseError(path + ": not a valid or complete OctoMap binary (.bt) file");
    }
    return OccupancyMap(std::move(tree));
  }
  if (ext == ".ot") {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open for reading");
    std::unique_ptr<octomap::AbstractOcTree> abstract(octomap::AbstractOcTree::read(in));
    if (!abstract || in.fail()) {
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
  throw IoError(path + ": unknown map extension '" + ext + "', expected .bt or .ot");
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
  IntegrationStats stats;
  // The rays to trace: one per valid point, or with discretize one per end voxel, to its
  // centre, exactly as OctoMap's computeDiscreteUpdate builds them (so that the result
  // matches graph2tree -discretize). A point outside the tree's key range has no voxel to
  // merge into and is traced as it is (computeUpdate then skips it, as it would anyway).
  octomap::Pointcloud cloud;
  cloud.reserve(points_world.size());
  octomap::KeySet end_voxels;
  for (const auto& p : points_world) {
    ++stats.rays;
    if (!finite(p)) {
      ++stats.skipped;
      continue;
    }
    const octomap::point3d q = to_octo(p);
    octomap::OcTreeKey key;
    if (!params_.discretize || !tree_->coordToKeyChecked(q, key)) {
      cloud.push_back(q);
    } else if (end_voxels.insert(key).second) {
      cloud.push_back(tree_->keyToCoord(key));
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
  tree_->computeUpdate(cloud, to_octo(origin), free_cells, occupied_cells,
                       max_range_m > 0.0 ? max_range_m : -1.0);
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
