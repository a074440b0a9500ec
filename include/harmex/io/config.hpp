// Run settings files (`harmex explore --config FILE --set KEY=VALUE`, `harmex config dump`):
// every parameter struct a run takes, addressed by dotted keys that are the members' paths
// in RunConfig (`explorer.scan_spacing_m`, `planners.harmonic.solver.multigrid.krylov`). A
// file is YAML maps nested along those paths:
//
//   explorer:
//     scan_spacing_m: 0.25
//   planners:
//     harmonic:
//       solver: {type: sor, tolerance: 1e-8}
//
// A file sets only the keys it names. Enums take the names to_string writes (`multigrid`,
// `sad5`). Unknown keys, wrong types and values a struct's validate() refuses are errors
// naming the file (or "--set"), the key and what was expected, as world files are checked.
// What a run is (world, planner, sensor, pose, seed, run folder) stays on the command line;
// the world's geometry (resolution, bounds) is not a setting.
#pragma once

#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer_params.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sim/camera_params.hpp"
#include "harmex/sim/world_spec.hpp"
#include "harmex/sources/faulty_depth_source.hpp"
#include "harmex/sources/stereo_depth_source.hpp"
#include "harmex/sources/vo_stereo_source.hpp"

namespace harmex::io {

/// A bad settings file or --set: "<file or --set>: <key>: <what was expected>".
class ConfigError : public ParseError {
 public:
  using ParseError::ParseError;
};

/// `harmex explore`'s explorer settings: ExplorerParams' defaults, with a field snapshot
/// every 10 scans for the report (the CLI's --snapshot-every default).
explore::ExplorerParams run_explorer_defaults();

/// Every setting of a run, with the defaults `harmex explore` runs with.
struct RunConfig {
  plan::PlannerParams planners;  ///< each planner's own (solver, streamline, frontier, ...)
  /// The loop's settings; map.resolution_m and bounds are the world's, not settings (they
  /// have no keys and are left as constructed).
  explore::ExplorerParams explorer = run_explorer_defaults();
  sim::CameraParams camera;           ///< a world file's camera: section sets these too
  sources::StereoDepthParams stereo;  ///< --sensor stereo (and the depth of --pose vo)
  sources::VoStereoParams vo;         ///< --pose vo; vo.depth is not a key: `stereo` is used
  sources::SensorFaultParams faults;  ///< injected sensor faults (off by default)

  /// Throws InvalidArgument naming the field (the world's fields are not checked).
  void validate() const;
};

/// Every key, in the order dump_config writes them (sections contiguous).
std::vector<std::string> config_keys();

/// The world file's settings onto `config`: its camera, scan_spacing_m and mode (a world
/// that leaves them out carries the defaults, so this sets what the world sets).
void apply_world(RunConfig& config, const sim::WorldSpec& world);

/// Reads a settings file onto `config` (keys it does not name keep their values). Throws
/// IoError (cannot read) or ConfigError ("<path>: <key>: ..."); `config` is unchanged then.
void apply_config_file(RunConfig& config, const std::string& path);

/// The defaults with a settings file applied.
RunConfig load_config(const std::string& path);

/// The same from YAML text; `source` names it in messages.
void apply_config_text(RunConfig& config, const std::string& yaml_text, const std::string& source);

/// Applies "key=value" settings in order and validates once after the last (so that a pair
/// such as min_pitch_deg and max_pitch_deg can move together). With `only_sections`
/// non-empty, a known key outside those sections (key prefixes such as
/// "planners.harmonic.solver") is refused as not used by the command. Throws ConfigError
/// naming `source`, the key and what was expected; `config` is unchanged then.
void apply_settings(RunConfig& config, const std::vector<std::string>& key_values,
                    const std::string& source, const std::vector<std::string>& only_sections = {});

/// One "key=value" setting (apply_settings with one entry).
void apply_setting(RunConfig& config, const std::string& key_value, const std::string& source);

/// Whether a key is one a world file sets too (camera.*, explorer.scan_spacing_m,
/// explorer.mode_2d: apply_world's).
bool is_world_key(const std::string& key);

/// How dump_config writes the world keys.
enum class WorldKeys {
  kSet,  ///< as settings: a file that sets them overrides every world's values
  /// Those at their default as comments: the file leaves each world's camera, spacing and
  /// mode be (it still reads back to an equal config, the defaults being the defaults).
  kDefaultsAsComments,
};

/// Every key and its value as a settings file, which apply_config_text reads back to an
/// equal config; enum keys carry their choices as a comment.
std::string dump_config(const RunConfig& config, WorldKeys world_keys = WorldKeys::kSet);

/// Writes dump_config(config) to `path`. Throws IoError naming the file.
void save_config(const std::string& path, const RunConfig& config);

}  // namespace harmex::io
