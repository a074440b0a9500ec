// Where harmex finds its shipped data: the worlds, the settings presets and the plot
// scripts, in the source tree it was built from or, when that is gone, in the installed
// copy (share/harmex). Names resolve here, so the CLI and the Python bindings agree on what
// `--world office` and `preset="paper"` mean.
#pragma once

#include <string>
#include <vector>

namespace harmex::io {

/// The folder of shipped worlds (the source tree's worlds/, or the installed copy).
std::string worlds_dir();

/// The folder of shipped presets (the source tree's configs/, or the installed copy).
std::string configs_dir();

/// The folder of the plot scripts (scripts/ in the source tree, or the installed copy).
std::string scripts_dir();

/// The shipped presets' names (configs/*.yaml without the extension), sorted.
std::vector<std::string> preset_names();

/// Resolves a world argument: an existing file path, or the name of a shipped world
/// (`office` -> <worlds dir>/office.yaml). Throws IoError if neither exists.
std::string resolve_world(const std::string& name_or_path);

/// Resolves a preset argument: an existing settings file, or the name of a shipped preset
/// (`paper` -> <configs dir>/paper.yaml). Throws InvalidArgument, one line naming --preset
/// and the shipped presets, if neither exists.
std::string resolve_preset(const std::string& name_or_path);

}  // namespace harmex::io
