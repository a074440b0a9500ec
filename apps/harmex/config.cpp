// `harmex config dump`: every run setting as a settings file (io/config.hpp): the defaults,
// or with --world, --preset, --config and --set what a run would take, in the order a run
// applies them. The output is a valid --config file, so dump doubles as a check of one.
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/world_file.hpp"

namespace harmex::cli {

namespace {

struct DumpOptions {
  std::string world;
  SettingsOptions settings;
};

int run_dump(const DumpOptions& o) {
  io::RunConfig config;
  if (!o.world.empty()) io::apply_world(config, io::load_world(resolve_world(o.world)));
  const std::vector<std::string> named = apply_settings_options(o.settings, config);
  // Without a world, the world's keys at their defaults are left to each world: a dumped
  // file passed to explore (or bench, over every world) must not turn office's mode: 2d
  // into 3D nor give every world the default camera. Those the settings named (a preset's
  // scan_spacing_m of 0.5, say) are set for every world, at their default or not.
  const bool world_given = !o.world.empty();
  std::cout << io::dump_config(
      config, world_given ? io::WorldKeys::kSet : io::WorldKeys::kDefaultsAsComments, named);
  return 0;
}

}  // namespace

void add_config_command(CLI::App& app, int& exit_code) {
  CLI::App* cmd =
      app.add_subcommand("config", "Run settings: the keys --config FILE and --set KEY=VALUE take");
  cmd->require_subcommand(1);
  auto o = std::make_shared<DumpOptions>();
  CLI::App* dump = cmd->add_subcommand(
      "dump",
      "Print every run setting as YAML (the defaults; with --world, --preset, --config, "
      "--set: what a run would use)");
  dump->add_option("--world", o->world,
                   "Apply this world's camera, scan_spacing_m and mode (a file or a shipped name)");
  add_settings_options(*dump, o->settings);
  dump->callback([o, &exit_code] { exit_code = run_dump(*o); });
}

}  // namespace harmex::cli
