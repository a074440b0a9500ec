// The subcommands of the `harmex` tool, one file each. Each add_*_command registers its
// subcommand on the app; its callback runs the command and stores the exit code. Library
// errors (harmex::Error) propagate to main, which prints one line and exits with code 2.
#pragma once

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "harmex/io/config.hpp"
#include "harmex/io/data_dirs.hpp"

namespace harmex::cli {

void add_field_command(CLI::App& app, int& exit_code);
void add_world_command(CLI::App& app, int& exit_code);
void add_explore_command(CLI::App& app, int& exit_code);
void add_bench_command(CLI::App& app, int& exit_code);
void add_stereo_command(CLI::App& app, int& exit_code);
void add_vo_command(CLI::App& app, int& exit_code);
void add_config_command(CLI::App& app, int& exit_code);
void add_view_command(CLI::App& app, int& exit_code);

/// The bench report's 3D pages: per world, BENCH/view_<world>.html with the first run folder
/// (in name order) of each planner overlaid. A page that cannot be written is a message on
/// stderr, not an error.
void write_bench_views(const std::string& bench_dir);
void add_oracle_command(CLI::App& app, int& exit_code);

/// A command's run settings from the command line (io/config.hpp).
struct SettingsOptions {
  std::string preset;            ///< --preset NAME or FILE (resolve_preset)
  std::string config_file;       ///< --config FILE
  std::vector<std::string> set;  ///< --set KEY=VALUE, repeatable, in order
};

/// Adds --preset NAME, --config FILE and --set KEY=VALUE to `cmd`.
void add_settings_options(CLI::App& cmd, SettingsOptions& o);

/// Applies --preset, then --config, then --set, onto `config` (which holds the defaults and
/// the world's values), so that each later layer overrides the earlier. With `only_sections`, a
/// --set key outside them is refused (a file's other sections are checked but left unused: one file
/// can serve several commands). Returns the keys the layers named, in order. Throws
/// io::ConfigError, or InvalidArgument for an unknown preset.
std::vector<std::string> apply_settings_options(const SettingsOptions& o, io::RunConfig& config,
                                                const std::vector<std::string>& only_sections = {});

// Shipped worlds, presets and scripts by name (io/data_dirs.hpp).
using io::configs_dir;
using io::preset_names;
using io::resolve_preset;
using io::resolve_world;
using io::scripts_dir;
using io::worlds_dir;

}  // namespace harmex::cli
