// Parameters of the simulated depth camera (paper section VII-A: a pinhole with the
// Bumblebee2's 65-degree horizontal field of view; 128x96 rays give the paper's order of
// integration ops per scan, Table I).
#pragma once

#include "harmex/core/camera.hpp"

namespace harmex::sim {

/// The simulated camera. Depths are reported beyond max_range_m (the map integration
/// clears free space up to the range for longer beams and marks nothing occupied).
struct CameraParams {
  int width = 128;           ///< image width, pixels
  int height = 96;           ///< image height, pixels
  double hfov_deg = 65.0;    ///< horizontal field of view, in (0, 180)
  double max_range_m = 5.0;  ///< the sensor's useful range (used when integrating)
  double depth_noise = 0.0;  ///< stereo-like noise: sigma_z = depth_noise * z^2 (1/m)

  // --- The stereo camera (sim::StereoCamera; paper section VII-A: a Bumblebee2, 65 degrees,
  // 512x384, 12 cm baseline). Same hfov_deg; its depth is brought to width x height for
  // integration by the stereo depth source.
  double baseline_m = 0.12;     ///< right camera this far along the left camera's +x
  int stereo_width = 512;       ///< stereo image width, pixels
  int stereo_height = 384;      ///< stereo image height, pixels
  double image_noise_grey = 0;  ///< Gaussian image noise, sigma in grey levels (of 255)

  /// Square pixels, principal point at the image centre.
  PinholeIntrinsics intrinsics() const;
  /// The same for the stereo images (stereo_width x stereo_height).
  PinholeIntrinsics stereo_intrinsics() const;

  /// Throws InvalidArgument naming the field as a world-file key ("camera.hfov_deg: ...").
  void validate() const;
};

}  // namespace harmex::sim
