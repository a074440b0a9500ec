// World files (worlds/*.yaml): the YAML description of a simulated world, read in this
// one place with errors that name the file, the key and what was expected. The format:
//
//   name: paper_room                       # optional, default: the file's stem
//   resolution_m: 0.2                      # map voxel edge, > 0
//   bounds: {min: [0, 0, 0], max: [10.2, 10.2, 10.2]}   # the part to explore
//   solids:                                # ground-truth geometry
//     - box: {min: [0, 0, 0], max: [10.2, 10.2, 0.2]}
//     - octomap: {file: geb079.bt}         # occupied leaves become solid cubes
//     - mesh: {file: chair.obj, scale: 1.0, translation: [1, 2, 0]}   # OBJ or PLY
//     - box: {min: [4, 0, 0], max: [4.2, 3, 2], texture: none}   # a blank wall
//                                          # texture: noise (default) or none, any solid
//   start: {position: [1.1, 1.1, 1.1], yaw_deg: 0, pitch_deg: 0}      # angles optional
//   camera: {width: 128, height: 96, hfov_deg: 65, max_range_m: 5.0, depth_noise: 0.0,
//            baseline_m: 0.12, stereo_width: 512, stereo_height: 384, image_noise_grey: 0}
//                                          # all optional; the stereo ones are the
//                                          # Bumblebee2's (sim::StereoCamera)
//   scan_spacing_m: 0.5                    # optional
//   mode: 3d                               # optional: 2d or 3d
//
// Relative file paths resolve against the world file's folder. Unknown keys are errors.
#pragma once

#include <string>

#include "harmex/sim/world_spec.hpp"

namespace harmex::io {

/// Reads and validates a world file. Throws IoError (the file, or a file it names, cannot
/// be read) or ParseError ("<file>: <key path>: <what was expected>", e.g.
/// "worlds/x.yaml: camera.hfov_deg: expected a number in (0, 180), got -3").
sim::WorldSpec load_world(const std::string& path);

/// The same from YAML text; source_path names it in messages and relative paths resolve
/// against base_dir.
sim::WorldSpec parse_world(const std::string& yaml_text, const std::string& source_path,
                           const std::string& base_dir);

}  // namespace harmex::io
