#include "harmex/io/data_dirs.hpp"

#include <algorithm>
#include <filesystem>

#include "harmex/core/error.hpp"

namespace harmex::io {

namespace fs = std::filesystem;

namespace {
std::string first_existing(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::is_directory(a, ec)) return a.string();
  return b.string();
}
}  // namespace

std::string worlds_dir() {
  return first_existing(fs::path(HARMEX_SOURCE_DIR) / "worlds",
                        fs::path(HARMEX_INSTALL_DATADIR) / "worlds");
}

std::string scripts_dir() {
  return first_existing(fs::path(HARMEX_SOURCE_DIR) / "scripts",
                        fs::path(HARMEX_INSTALL_DATADIR) / "scripts");
}

std::string configs_dir() {
  return first_existing(fs::path(HARMEX_SOURCE_DIR) / "configs",
                        fs::path(HARMEX_INSTALL_DATADIR) / "configs");
}

std::vector<std::string> preset_names() {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(configs_dir(), ec)) {
    if (entry.path().extension() == ".yaml" && entry.is_regular_file(ec)) {
      names.push_back(entry.path().stem().string());
    }
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::string resolve_preset(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const fs::path shipped = fs::path(configs_dir()) / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(shipped, ec)) {
    return shipped.string();
  }
  std::string list;
  for (const std::string& n : preset_names()) list += (list.empty() ? "" : ", ") + n;
  throw InvalidArgument("--preset: '" + name_or_path +
                        "' is neither a settings file nor a preset (the presets in " +
                        configs_dir() + ": " + (list.empty() ? "none" : list) + ")");
}

std::string resolve_world(const std::string& name_or_path) {
  std::error_code ec;
  if (fs::is_regular_file(name_or_path, ec)) return name_or_path;
  const fs::path shipped = fs::path(worlds_dir()) / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && fs::is_regular_file(shipped, ec)) {
    return shipped.string();
  }
  throw IoError(name_or_path + ": no such world file, and no shipped world of that name in " +
                worlds_dir());
}

}  // namespace harmex::io
