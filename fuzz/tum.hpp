// The TUM trajectory reader (sense::read_tum, `harmex vo --gt`) and the scores that use what
// it reads (path length, ATE and RPE of the trajectory against itself) on one input: accepted
// or rejected with a harmex::Error.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/sense/trajectory.hpp"

namespace harmex::fuzz {

inline Outcome tum(const std::uint8_t* data, std::size_t size) {
  return run_reader([&] {
    std::istringstream in(std::string(reinterpret_cast<const char*>(data), size));
    const sense::Trajectory t = sense::read_tum(in, "fuzz.txt");
    for (const sense::StampedPose& p : t) {
      require(p.T_world_camera.matrix().allFinite(), "a pose that reads is finite");
    }
    (void)sense::path_length_m(t);
    (void)sense::absolute_trajectory_error(t, t);
    sense::RpeParams rpe;
    rpe.segment_length_m = 0.5;
    (void)sense::relative_pose_error(t, t, rpe);
  });
}

}  // namespace harmex::fuzz
