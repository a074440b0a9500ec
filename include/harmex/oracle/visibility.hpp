// Which ground-truth surface cells each candidate view sees (the offline oracle's
// visibility, design/exploration-planners.md): the camera's rays are cast through the world's
// Embree scene exactly as sim::DepthCamera renders them, each hit pushed kSurfaceBias_m into
// the solid along its ray, and the cell it lands in counts as seen if it is a surface cell
// (GroundTruth::kSurface) and the hit is within the camera's max_range_m (the map marks
// nothing occupied beyond it: OctoMap's insertPointCloud with a max range).
//
// Ray subsampling: ray_stride_px = k casts the rays of pixels u, v = k/2 (rounded down), then
// every k-th, the centre of each k x k block; 1 is the camera's full pixel grid, what the
// explorer's scans integrate. A cell seen by fewer than about k^2 pixels of a view can be
// missed by the subsample, so a view's set can only shrink with k.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "harmex/oracle/candidates.hpp"
#include "harmex/sim/camera_params.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::oracle {

struct VisibilityParams {
  /// Cast every ray_stride_px-th pixel's ray in u and in v (1: every pixel), >= 1.
  int ray_stride_px = 1;
  /// Threads casting views (0: std::thread::hardware_concurrency). The result does not
  /// depend on it.
  int threads = 0;
  /// Throws InvalidArgument naming the field ("visibility.ray_stride_px: ...").
  void validate() const;
};

/// The ground truth's surface cells, numbered 0.. in the grid's order (x fastest).
class SurfaceCells {
 public:
  explicit SurfaceCells(const sim::GroundTruth& truth);
  std::size_t size() const { return cells_.size(); }
  /// Lattice index of surface cell `id`.
  const Eigen::Vector3i& cell(std::size_t id) const { return cells_[id]; }
  /// The id of the surface cell with this lattice index, or -1 if it is not one.
  std::int32_t id_of(const Eigen::Vector3i& lattice_index) const;

 private:
  Eigen::Vector3i min_index_, dims_;
  std::vector<std::int32_t> id_;  ///< per grid cell, -1 if not surface
  std::vector<Eigen::Vector3i> cells_;
};

/// Casts a view's (subsampled) rays. Thread-safe; the world, truth and cells must outlive it.
class ViewCaster {
 public:
  ViewCaster(const sim::World& world, const sim::GroundTruth& truth, const SurfaceCells& cells,
             const sim::CameraParams& camera, int ray_stride_px);
  /// The ids of the surface cells the view sees, ascending, each once.
  std::vector<std::uint32_t> cells_seen(const Eigen::Vector3d& position_m, double yaw_deg,
                                        double pitch_deg) const;
  std::size_t rays_per_view() const { return unit_rays_.size(); }
  const SurfaceCells& cells() const { return *cells_; }

 private:
  const sim::World* world_;
  const sim::GroundTruth* truth_;
  const SurfaceCells* cells_;
  double max_range_m_;
  std::vector<Eigen::Vector3d> unit_rays_;  ///< camera frame, unit length
};

struct Visibility {
  /// Per candidate view: the ids (SurfaceCells) of the surface cells it sees, ascending.
  std::vector<std::vector<std::uint32_t>> seen;
  /// Per surface cell: the number of candidate views that see it (0: unobservable by them).
  std::vector<std::uint32_t> seen_by;
  std::uint64_t rays_cast = 0;
};

/// What every view sees, cast in parallel (params.threads), the same whatever the threads.
Visibility compute_visibility(const ViewCaster& caster, const std::vector<ViewPose>& views,
                              const VisibilityParams& params);

}  // namespace harmex::oracle
