// Writing world files (the format io/world_file.hpp reads), for worlds built in code such
// as sim::generate_world's. The text is deterministic and every number is written in the
// shortest form that reads back as the same double, so parse_world(world_yaml(spec))
// equals spec (source_path aside) and the same spec always gives the same bytes.
#pragma once

#include <string>

#include "harmex/sim/world_spec.hpp"

namespace harmex::io {

/// The world as world-file YAML: every key, the camera's too, one solid per line. Octomap
/// and mesh files are written as the spec holds them (absolute after load_world). Throws
/// InvalidArgument if the spec does not validate.
std::string world_yaml(const sim::WorldSpec& spec);

/// Writes world_yaml(spec) to path, replacing it. Throws IoError naming the file if it
/// cannot be written.
void save_world(const sim::WorldSpec& spec, const std::string& path);

}  // namespace harmex::io
