#include "harmex/oracle/visibility.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>
#include <thread>

#include "harmex/core/camera.hpp"
#include "harmex/core/error.hpp"

namespace harmex::oracle {

void VisibilityParams::validate() const {
  if (ray_stride_px < 1) {
    throw InvalidArgument("visibility.ray_stride_px: must be >= 1, got " +
                          std::to_string(ray_stride_px));
  }
  if (threads < 0) {
    throw InvalidArgument("visibility.threads: must be >= 0 (0: all cores), got " +
                          std::to_string(threads));
  }
}

SurfaceCells::SurfaceCells(const sim::GroundTruth& truth)
    : min_index_(truth.min_index()), dims_(truth.dims()), id_(truth.num_cells(), -1) {
  std::size_t i = 0;
  for (int z = 0; z < dims_.z(); ++z) {
    for (int y = 0; y < dims_.y(); ++y) {
      for (int x = 0; x < dims_.x(); ++x, ++i) {
        const Eigen::Vector3i k = min_index_ + Eigen::Vector3i(x, y, z);
        if (truth.flags(k) & sim::GroundTruth::kSurface) {
          id_[i] = static_cast<std::int32_t>(cells_.size());
          cells_.push_back(k);
        }
      }
    }
  }
}

std::int32_t SurfaceCells::id_of(const Eigen::Vector3i& lattice_index) const {
  const Eigen::Vector3i g = lattice_index - min_index_;
  if ((g.array() < 0).any() || (g.array() >= dims_.array()).any()) return -1;
  return id_[(static_cast<std::size_t>(g.z()) * dims_.y() + g.y()) * dims_.x() + g.x()];
}

ViewCaster::ViewCaster(const sim::World& world, const sim::GroundTruth& truth,
                       const SurfaceCells& cells, const sim::CameraParams& camera,
                       int ray_stride_px)
    : world_(&world), truth_(&truth), cells_(&cells), max_range_m_(camera.max_range_m) {
  camera.validate();
  if (ray_stride_px < 1) {
    throw InvalidArgument("visibility.ray_stride_px: must be >= 1, got " +
                          std::to_string(ray_stride_px));
  }
  const PinholeIntrinsics in = camera.intrinsics();
  const int offset = (ray_stride_px - 1) / 2;
  for (int v = offset; v < in.height; v += ray_stride_px) {
    for (int u = offset; u < in.width; u += ray_stride_px) {
      unit_rays_.push_back(in.ray(u, v).normalized());
    }
  }
}

std::vector<std::uint32_t> ViewCaster::cells_seen(const Eigen::Vector3d& position_m, double yaw_deg,
                                                  double pitch_deg) const {
  const Eigen::Isometry3d T = camera_pose(position_m, yaw_deg, pitch_deg);
  const Eigen::Matrix3d R = T.linear();
  const std::size_t n = unit_rays_.size();
  std::vector<Eigen::Vector3d> dirs(n);
  for (std::size_t i = 0; i < n; ++i) dirs[i] = R * unit_rays_[i];
  std::vector<double> t(n);
  world_->raycast_fan(position_m, dirs.data(), n, t.data());
  std::vector<std::uint32_t> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) continue;
    // The endpoint the depth camera reports and the map marks occupied: the hit pushed
    // into the solid, kept only within the sensor's range.
    const double range = t[i] + sim::kSurfaceBias_m;
    if (range > max_range_m_) continue;
    const std::int32_t id = cells_->id_of(truth_->index_of(position_m + range * dirs[i]));
    if (id >= 0) out.push_back(static_cast<std::uint32_t>(id));
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  out.shrink_to_fit();
  return out;
}

Visibility compute_visibility(const ViewCaster& caster, const std::vector<ViewPose>& views,
                              const VisibilityParams& params) {
  params.validate();
  Visibility vis;
  vis.seen.resize(views.size());
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t threads =
      std::min<std::size_t>(params.threads > 0 ? static_cast<std::size_t>(params.threads) : hw,
                            std::max<std::size_t>(1, views.size()));
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t i = next++; i < views.size(); i = next++) {
      const ViewPose& v = views[i];
      vis.seen[i] = caster.cells_seen(v.position_m, v.yaw_deg, v.pitch_deg);
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (auto& th : pool) th.join();
  vis.seen_by.assign(caster.cells().size(), 0);
  for (const auto& seen : vis.seen) {
    for (std::uint32_t id : seen) ++vis.seen_by[id];
  }
  vis.rays_cast = static_cast<std::uint64_t>(views.size()) * caster.rays_per_view();
  return vis;
}

}  // namespace harmex::oracle
