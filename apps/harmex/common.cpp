#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/data_dirs.hpp"

namespace harmex::cli {

void add_settings_options(CLI::App& cmd, SettingsOptions& o) {
  cmd.add_option("--preset", o.preset,
                 "Named settings (configs/NAME.yaml, e.g. paper) or a settings file; applied "
                 "before --config and --set");
  cmd.add_option("--config", o.config_file,
                 "Settings file (YAML; `harmex config dump` prints every key)");
  cmd.add_option("--set", o.set, "Setting KEY=VALUE, e.g. explorer.scan_spacing_m=0.25; repeatable")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
}

std::vector<std::string> apply_settings_options(const SettingsOptions& o, io::RunConfig& config,
                                                const std::vector<std::string>& only_sections) {
  // Each layer over the last: the preset, the file, then each --set.
  std::vector<std::string> named;
  const auto add = [&named](const std::vector<std::string>& keys) {
    named.insert(named.end(), keys.begin(), keys.end());
  };
  if (!o.preset.empty()) add(io::apply_config_file(config, io::resolve_preset(o.preset)));
  if (!o.config_file.empty()) add(io::apply_config_file(config, o.config_file));
  add(io::apply_settings(config, o.set, "--set", only_sections));
  return named;
}

}  // namespace harmex::cli
