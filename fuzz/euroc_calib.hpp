// The EuRoC calibration reader (sense::load_euroc_camera, a camera's sensor.yaml, read by
// `harmex stereo --calib` and `harmex vo`) on one input: accepted as a valid calibration or
// rejected with a harmex::Error. A calibration that reads is paired with itself moved 0.1 m
// along its x axis and handed to sense::StereoRectifier, as those commands do.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/sense/stereo_rectifier.hpp"

namespace harmex::fuzz {

inline Outcome euroc_calib(const std::uint8_t* data, std::size_t size) {
  const std::string path = scratch().write("sensor.yaml", data, size);
  return run_reader([&] {
    const sense::CameraCalibration left = sense::load_euroc_camera(path);
    // The rectification maps cost 16 bytes a pixel: rectify small images only (the reader
    // itself is fuzzed at any size).
    if (static_cast<long>(left.width) * left.height > (1L << 16)) return;
    sense::StereoCalibration stereo{left, left};
    stereo.right.T_body_camera = left.T_body_camera * Eigen::Translation3d(0.1, 0.0, 0.0);
    const sense::StereoRectifier rectifier(stereo);
    require(rectifier.rig().baseline_m > 0.0, "a rectified rig has a positive baseline");
  });
}

}  // namespace harmex::fuzz
