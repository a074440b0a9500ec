#include "harmex/io/config.hpp"

#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "config_table.hpp"
#include "harmex/io/atomic_file.hpp"
#include "yaml_text.hpp"

namespace harmex::io {

using detail::describe;
using detail::Setting;

namespace {

/// One value to set, from a file or --set.
struct Assignment {
  std::string key;
  std::string value;
};

[[noreturn]] void fail(const std::string& source, const std::string& key, const std::string& what) {
  throw ConfigError(source + ": " + key + ": " + what);
}

const Setting* find_setting(const std::string& key) {
  for (const Setting& s : detail::settings()) {
    if (s.key == key) return &s;
  }
  return nullptr;
}

/// Whether some key lies below `prefix` ("" is the top level).
bool is_section(const std::string& prefix) {
  if (prefix.empty()) return true;
  for (const Setting& s : detail::settings()) {
    if (s.key.size() > prefix.size() && s.key.compare(0, prefix.size(), prefix) == 0 &&
        s.key[prefix.size()] == '.') {
      return true;
    }
  }
  return false;
}

/// The names one level below a section, in table order: "camera, explorer, ...".
std::string children_of(const std::string& prefix) {
  const std::size_t from = prefix.empty() ? 0 : prefix.size() + 1;
  std::vector<std::string> names;
  for (const Setting& s : detail::settings()) {
    if (from > 0 && !(s.key.size() > from && s.key.compare(0, from, prefix + ".") == 0)) continue;
    const std::string name = s.key.substr(from, s.key.find('.', from) - from);
    if (names.empty() || names.back() != name) names.push_back(name);
  }
  std::string list;
  for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
  return list;
}

std::string join(const std::string& prefix, const std::string& name) {
  return prefix.empty() ? name : prefix + "." + name;
}

/// Fails for a key that is not a setting, naming what the nearest known section holds.
void check_known(const std::string& source, const std::string& key) {
  if (find_setting(key) != nullptr) return;
  if (is_section(key)) {
    fail(source, key, "is a section, not a setting (its keys: " + children_of(key) + ")");
  }
  std::string known;  // the longest prefix of key that is a section
  for (std::size_t dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
    if (!is_section(key.substr(0, dot))) break;
    known = key.substr(0, dot);
  }
  fail(source, key, "unknown key (expected one of: " + children_of(known) + ")");
}

bool is_valid(const RunConfig& config) {
  try {
    config.validate();
    return true;
  } catch (const InvalidArgument&) {
    return false;
  }
}

/// A validate() refusal after `list` was applied to `before`: names the key whose value,
/// put back, makes the config valid again (the last such, as a later value is more
/// likely the new one); without one, the message names only the source.
[[noreturn]] void fail_validation(const RunConfig& before, const RunConfig& after,
                                  const std::vector<Assignment>& list, const std::string& source,
                                  const std::string& why) {
  for (auto a = list.rbegin(); a != list.rend(); ++a) {
    const Setting& s = *find_setting(a->key);
    RunConfig trial = after;
    s.set(trial, s.get(before));
    if (is_valid(trial)) fail(source, a->key, "'" + a->value + "' refused: " + why);
  }
  throw ConfigError(source + ": " + why);
}

/// Sets every assignment (all keys known), then validates once; `config` changes only if
/// all of it is good.
void apply_all(RunConfig& config, const std::vector<Assignment>& list, const std::string& source) {
  RunConfig next = config;
  for (const Assignment& a : list) {
    const Setting& s = *find_setting(a.key);
    if (!s.set(next, a.value)) {
      fail(source, a.key, "expected " + s.expected + ", got '" + a.value + "'");
    }
  }
  try {
    next.validate();
  } catch (const InvalidArgument& e) {
    fail_validation(config, next, list, source, e.what());
  }
  config = std::move(next);
}

/// The leaves of a settings file's maps, as assignments; every key checked.
void collect(const YAML::Node& node, const std::string& prefix, const std::string& source,
             std::vector<Assignment>& out) {
  if (node.IsNull()) return;  // an empty section ("explorer:" with nothing below)
  if (!node.IsMap()) {
    fail(source, prefix.empty() ? "top level" : prefix,
         "expected a map of " + children_of(prefix) + ", got " + describe(node));
  }
  for (const auto& item : node) {
    const std::string name = item.first.IsScalar() ? item.first.Scalar() : "?";
    const std::string key = join(prefix, name);
    if (const Setting* s = find_setting(key)) {
      if (!item.second.IsScalar()) {
        fail(source, key, "expected " + s->expected + ", got " + describe(item.second));
      }
      out.push_back({key, item.second.Scalar()});
    } else if (is_section(key)) {
      collect(item.second, key, source, out);
    } else {
      fail(source, key, "unknown key (expected one of: " + children_of(prefix) + ")");
    }
  }
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

bool in_sections(const std::string& key, const std::vector<std::string>& sections) {
  for (const std::string& s : sections) {
    if (key.compare(0, s.size() + 1, s + ".") == 0) return true;
  }
  return false;
}

}  // namespace

explore::ExplorerParams run_explorer_defaults() {
  explore::ExplorerParams p;
  p.snapshot_every = 10;
  return p;
}

void RunConfig::validate() const {
  planners.validate();
  // ExplorerParams::validate also checks the bounds, which come from the world (and are
  // checked with it): stand in a unit box to check the settings alone.
  explore::ExplorerParams e = explorer;
  e.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d::Ones());
  e.validate();
  camera.validate();
  stereo.validate();
  sources::VoStereoParams v = vo;
  v.depth = stereo;
  v.validate();
  faults.validate();
}

std::vector<std::string> config_keys() {
  std::vector<std::string> keys;
  for (const Setting& s : detail::settings()) keys.push_back(s.key);
  return keys;
}

bool is_world_key(const std::string& key) {
  return key.rfind("camera.", 0) == 0 || key == "explorer.scan_spacing_m" ||
         key == "explorer.mode_2d";
}

void apply_world(RunConfig& config, const sim::WorldSpec& world) {
  config.camera = world.camera;
  config.explorer.scan_spacing_m = world.scan_spacing_m;
  config.explorer.mode_2d = world.mode_2d;
}

void apply_config_text(RunConfig& config, const std::string& yaml_text, const std::string& source) {
  const YAML::Node root = detail::load_yaml<ConfigError>(yaml_text, source);
  std::vector<Assignment> list;
  collect(root, "", source, list);
  apply_all(config, list, source);
}

void apply_config_file(RunConfig& config, const std::string& path) {
  apply_config_text(config, detail::read_text_file(path, "settings file"), path);
}

RunConfig load_config(const std::string& path) {
  RunConfig config;
  apply_config_file(config, path);
  return config;
}

void apply_settings(RunConfig& config, const std::vector<std::string>& key_values,
                    const std::string& source, const std::vector<std::string>& only_sections) {
  std::vector<Assignment> list;
  for (const std::string& kv : key_values) {
    const auto eq = kv.find('=');
    const std::string key = trim(kv.substr(0, eq));
    if (eq == std::string::npos || key.empty()) {
      throw ConfigError(source + ": expected KEY=VALUE (e.g. explorer.max_scans=100), got '" + kv +
                        "'");
    }
    check_known(source, key);
    if (!only_sections.empty() && !in_sections(key, only_sections)) {
      std::string list_text;
      for (const std::string& s : only_sections) list_text += (list_text.empty() ? "" : ", ") + s;
      fail(source, key, "not used by this command (it takes the keys under: " + list_text + ")");
    }
    list.push_back({key, trim(kv.substr(eq + 1))});
  }
  apply_all(config, list, source);
}

void apply_setting(RunConfig& config, const std::string& key_value, const std::string& source) {
  apply_settings(config, {key_value}, source);
}

namespace {

std::vector<std::string> split_key(const std::string& key) {
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t dot = key.find('.', from);
    parts.push_back(key.substr(from, dot - from));
    if (dot == std::string::npos) return parts;
    from = dot + 1;
  }
}

}  // namespace

std::string dump_config(const RunConfig& config, WorldKeys world_keys) {
  std::ostringstream out;
  out << "# harmex run settings, for --config. Keys are RunConfig's member paths\n"
         "# (include/harmex/io/config.hpp); a file sets only the keys it names.\n";
  const bool comment_world = world_keys == WorldKeys::kDefaultsAsComments;
  if (comment_world) {
    out << "# The keys commented out are the world file's (camera:, scan_spacing_m, mode), at\n"
           "# their defaults: a run takes them from its world unless a settings file sets them.\n";
  }
  const RunConfig defaults;
  std::vector<std::string> open;  // the sections the previous key was in
  for (const Setting& s : detail::settings()) {
    std::vector<std::string> parts = split_key(s.key);
    const std::string leaf = parts.back();
    parts.pop_back();
    std::size_t common = 0;
    while (common < open.size() && common < parts.size() && open[common] == parts[common]) {
      ++common;
    }
    for (std::size_t i = common; i < parts.size(); ++i) {
      out << std::string(2 * i, ' ') << parts[i] << ":\n";
    }
    out << std::string(2 * parts.size(), ' ')
        << (comment_world && is_world_key(s.key) && s.get(config) == s.get(defaults) ? "# " : "")
        << leaf << ": " << s.get(config);
    if (!s.choices.empty()) out << "  # " << s.choices;
    out << "\n";
    open = std::move(parts);
  }
  return out.str();
}

void save_config(const std::string& path, const RunConfig& config) {
  write_file_atomically(path, dump_config(config));
}

}  // namespace harmex::io
