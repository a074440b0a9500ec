// The paper's depth pipeline as the exploration loop's DepthSource (section V-1, issue 8):
// the simulator renders a rectified stereo pair at the true pose, a stereo matcher (SAD5 by
// default) computes the disparity, z = f b / d gives depth (invalid disparities stay NaN,
// never 0 or a wall at maximum range; pixels beside a disparity jump, where correlation
// windows fatten the foreground, are dropped too), and the depth is brought down to the resolution
// the loop integrates (the world camera's width x height; a plane fitted to each block's valid
// depths) so that integration costs what it costs with the depth camera. The pose is the
// true one; vo_stereo_source.hpp estimates it from the same images instead.
#pragma once

#include <memory>

#include "harmex/explore/depth_source.hpp"
#include "harmex/sense/depth_image_tools.hpp"
#include "harmex/sense/disparity_filter.hpp"
#include "harmex/sense/matcher_factory.hpp"
#include "harmex/sense/stereo_rig.hpp"
#include "harmex/sim/stereo_camera.hpp"

namespace harmex::sources {

struct StereoDepthParams {
  /// The matcher (kind, disparity range). 96 disparities reach down to 0.5 m with the
  /// Bumblebee2 (f 402 px, b 0.12 m): the loop can take a scan close to a wall, and a wall
  /// nearer than the range gives no match (or, rarely, a wrong one) instead of its depth.
  sense::StereoMatcherParams matcher = [] {
    sense::StereoMatcherParams m;
    m.num_disparities = 96;
    return m;
  }();
  /// With image noise (camera.image_noise_grey = sigma), SAD5's texture test rejects windows
  /// whose mean |Sobel dI/dx| is below this times sigma (or sad5.min_texture if larger):
  /// on a blank wall the noise's random matches would otherwise pass the uniqueness test as
  /// false depth. Measured at sigma 2 (tests/sources/stereo_depth_source_test.cpp): 0 lets
  /// 3% of a blank wall through, 2 none, while 2 keeps 53% of a textured view (3: 24%).
  double noise_texture_factor = 2.0;
  /// Pixels beside a disparity jump are dropped (the matcher's border errors would put
  /// occupied cells in the free space beside an edge); radius_px 0 disables it.
  sense::DiscontinuityFilterParams discontinuities;
  /// Disparities at or below this are invalid (z beyond f b / min = 48 m at 1 px).
  double min_disparity_px = 1.0;
  /// Bring the depth to the integration resolution (false: integrate at the stereo size).
  bool downsample = true;
  /// A block of the downsampled image is valid when at least this share of its pixels is.
  double min_valid_fraction = 0.75;
  /// ... and when a plane fits its valid inverse depths within this fraction: a block on a
  /// silhouette (a door jamb before the far wall) would put the jamb's depth on the block's
  /// centre ray, which passes beside the jamb, into free space.
  double max_block_spread = 0.03;
  /// Each depth is pushed this far along its ray (metres). The worlds' faces lie on map
  /// cell faces and stereo depth scatters on both sides of them (about 1% of the range):
  /// half a 0.2 m cell puts the scatter in the wall's cell, not in the free cell before it
  /// (the depth camera does the same with 1 mm for float rounding, kSurfaceBias_m).
  double surface_bias_m = 0.1;

  /// Throws InvalidArgument naming the field.
  void validate() const;
};

class StereoDepthSource : public explore::DepthSource {
 public:
  /// `camera` renders the pair (its params' stereo fields); the depth is integrated at
  /// depth_width x depth_height (the world camera's width and height) unless
  /// params.downsample is false, with max_range_m. The camera must outlive the source.
  StereoDepthSource(sim::StereoCamera& camera, int depth_width, int depth_height,
                    double max_range_m, const StereoDepthParams& params = {});
  ~StereoDepthSource() override;

  PinholeIntrinsics intrinsics() const override { return intrinsics_; }
  double max_range_m() const override { return max_range_m_; }
  /// Renders at the true pose, matches, returns the depth at that (true) pose.
  explore::Scan capture(const Eigen::Isometry3d& T_world_camera) override;

  /// The depth of a rendered pair at the integration resolution (what capture() returns).
  DepthImage measure(const sim::GreyImage& left, const sim::GreyImage& right);
  /// The depth at the stereo resolution, before downsampling and the surface bias.
  DepthImage stereo_depth(const sim::GreyImage& left, const sim::GreyImage& right);

  const sense::StereoRig& rig() const { return rig_; }
  sim::StereoCamera& camera() { return camera_; }
  /// The last frame capture() rendered (its true depth, for measuring the pipeline).
  const sim::StereoFrame& last_frame() const { return last_frame_; }
  const StereoDepthParams& params() const { return params_; }

 private:
  sim::StereoCamera& camera_;
  StereoDepthParams params_;
  sense::StereoRig rig_;
  std::unique_ptr<sense::StereoMatcher> matcher_;
  PinholeIntrinsics intrinsics_;  ///< of the integrated image
  double max_range_m_;
  std::vector<double> inverse_ray_norm_;  ///< per integrated pixel, z / range
  sim::StereoFrame last_frame_;
};

}  // namespace harmex::sources
