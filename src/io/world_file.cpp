#include "harmex/io/world_file.hpp"

#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"
#include "yaml_text.hpp"

namespace harmex::io {

namespace fs = std::filesystem;
using detail::describe;

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

/// Reads typed values out of the YAML tree; every error names the file and the key path.
class Reader {
 public:
  Reader(std::string source, fs::path base_dir)
      : source_(std::move(source)), base_dir_(std::move(base_dir)) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ParseError(source_ + ": " + key + ": " + what);
  }

  void expect_map(const YAML::Node& node, const std::string& key, const char* shape) const {
    if (!node.IsMap())
      fail(key, std::string("expected a map ") + shape + ", got " + describe(node));
  }

  /// Unknown keys are errors: they are usually typos.
  void check_keys(const YAML::Node& map, const std::string& key,
                  std::initializer_list<const char*> allowed) const {
    for (const auto& item : map) {
      const std::string name = item.first.IsScalar() ? item.first.Scalar() : std::string("?");
      bool known = false;
      std::string list;
      for (const char* a : allowed) {
        known = known || name == a;
        list += (list.empty() ? "" : ", ") + std::string(a);
      }
      if (!known) {
        fail(join(key, name), "unknown key (expected one of: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& key, const std::string& child) {
    return key.empty() ? child : key + "." + child;
  }

  YAML::Node required(const YAML::Node& map, const std::string& key, const char* child,
                      const char* shape) const {
    const YAML::Node node = map[child];
    if (!node) fail(join(key, child), std::string("missing (expected ") + shape + ")");
    return node;
  }

  double number(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a number, got " + describe(node));
    const std::string& s = node.Scalar();
    double v = 0.0;
    if (!YAML::convert<double>::decode(node, v)) {
      errno = 0;
      char* end = nullptr;
      v = std::strtod(s.c_str(), &end);
      if (s.empty() || errno != 0 || end != s.c_str() + s.size()) {
        fail(key, "expected a number, got '" + s + "'");
      }
    }
    if (!std::isfinite(v)) fail(key, "expected a finite number, got " + fmt(v));
    return v;
  }

  double number_or(const YAML::Node& map, const std::string& key, const char* child,
                   double fallback) const {
    const YAML::Node node = map[child];
    return node ? number(node, join(key, child)) : fallback;
  }

  int integer(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected an integer, got " + describe(node));
    const std::string& s = node.Scalar();
    errno = 0;
    char* end = nullptr;
    const long v = std::strtol(s.c_str(), &end, 10);
    if (s.empty() || errno != 0 || end != s.c_str() + s.size() || v < -(1L << 30) ||
        v > (1L << 30)) {
      fail(key, "expected an integer, got '" + s + "'");
    }
    return static_cast<int>(v);
  }

  std::string string(const YAML::Node& node, const std::string& key) const {
    if (!node.IsScalar()) fail(key, "expected a string, got " + describe(node));
    return node.Scalar();
  }

  Eigen::Vector3d vec3(const YAML::Node& node, const std::string& key) const {
    if (!node.IsSequence() || node.size() != 3) {
      fail(key, "expected a list of three numbers [x, y, z], got " + describe(node));
    }
    Eigen::Vector3d v;
    for (std::size_t i = 0; i < 3; ++i)
      v[static_cast<int>(i)] = number(node[i], key + "[" + std::to_string(i) + "]");
    return v;
  }

  Eigen::AlignedBox3d box(const YAML::Node& node, const std::string& key) const {
    constexpr const char* kShape = "{min: [x, y, z], max: [x, y, z]}";
    expect_map(node, key, kShape);
    check_keys(node, key, {"min", "max"});
    return corners(node, key);
  }

  /// The min and max of a box map whose keys were checked.
  Eigen::AlignedBox3d corners(const YAML::Node& node, const std::string& key) const {
    const Eigen::Vector3d lo = vec3(required(node, key, "min", "[x, y, z]"), join(key, "min"));
    const Eigen::Vector3d hi = vec3(required(node, key, "max", "[x, y, z]"), join(key, "max"));
    return {lo, hi};
  }

  /// A file named in the world: relative to the world file's folder; must exist.
  std::string file(const YAML::Node& node, const std::string& key) const {
    const std::string name = string(node, key);
    if (name.empty()) fail(key, "expected a file name");
    fs::path p(name);
    if (p.is_relative()) p = base_dir_ / p;
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) {
      throw IoError(source_ + ": " + key + ": no such file '" + p.string() + "'");
    }
    return p.string();
  }

  /// A solid's optional `texture: noise | none` (default noise).
  sim::Texture texture(const YAML::Node& body, const std::string& key) const {
    const YAML::Node node = body["texture"];
    if (!node) return sim::Texture::kNoise;
    const std::string k = join(key, "texture");
    if (!node.IsScalar()) fail(k, "expected noise or none, got " + describe(node));
    const std::string t = node.Scalar();
    if (t == "noise") return sim::Texture::kNoise;
    if (t == "none") return sim::Texture::kNone;
    fail(k, "expected noise or none, got '" + t + "'");
  }

  sim::Solid solid(const YAML::Node& node, const std::string& key) const {
    constexpr const char* kShape = "with one key: box, octomap or mesh";
    expect_map(node, key, kShape);
    if (node.size() != 1) {
      fail(key, "expected exactly one of box, octomap or mesh, got " + std::to_string(node.size()) +
                    " keys");
    }
    check_keys(node, key, {"box", "octomap", "mesh"});
    const std::string kind = node.begin()->first.Scalar();
    const YAML::Node body = node.begin()->second;
    const std::string k = join(key, kind);
    if (kind == "box") {
      expect_map(body, k, "{min: [x, y, z], max: [x, y, z], texture: noise|none}");
      check_keys(body, k, {"min", "max", "texture"});
      return sim::BoxSolid{corners(body, k), texture(body, k)};
    }
    if (kind == "octomap") {
      expect_map(body, k, "{file: <.bt or .ot file>, texture: noise|none}");
      check_keys(body, k, {"file", "texture"});
      return sim::OctomapSolid{
          file(required(body, k, "file", "a .bt or .ot file"), join(k, "file")), texture(body, k)};
    }
    constexpr const char* kMeshShape =
        "{file: <.obj or .ply>, scale: s, translation: [x, y, z], texture: noise|none}";
    expect_map(body, k, kMeshShape);
    check_keys(body, k, {"file", "scale", "translation", "texture"});
    sim::MeshSolid mesh;
    mesh.texture = texture(body, k);
    mesh.file = file(required(body, k, "file", "an .obj or .ply file"), join(k, "file"));
    mesh.scale = number_or(body, k, "scale", 1.0);
    if (body["translation"]) mesh.translation = vec3(body["translation"], join(k, "translation"));
    return mesh;
  }

  sim::WorldSpec world(const YAML::Node& root) const {
    if (!root.IsMap()) {
      throw ParseError(source_ + ": expected a map of world keys (resolution_m, bounds, solids, " +
                       "start, ...), got " + describe(root));
    }
    check_keys(
        root, "",
        {"name", "resolution_m", "bounds", "solids", "start", "camera", "scan_spacing_m", "mode"});
    sim::WorldSpec spec;
    spec.source_path = source_;
    spec.name = root["name"] ? string(root["name"], "name") : fs::path(source_).stem().string();
    spec.resolution_m =
        number(required(root, "", "resolution_m", "a positive number"), "resolution_m");
    spec.bounds = box(required(root, "", "bounds", "{min: [x, y, z], max: [x, y, z]}"), "bounds");

    const YAML::Node solids = required(root, "", "solids", "a list of box, octomap or mesh");
    if (!solids.IsSequence()) {
      fail("solids", "expected a list of box, octomap or mesh, got " + describe(solids));
    }
    for (std::size_t i = 0; i < solids.size(); ++i) {
      spec.solids.push_back(solid(solids[i], "solids[" + std::to_string(i) + "]"));
    }

    const YAML::Node start = required(root, "", "start", "{position: [x, y, z]}");
    expect_map(start, "start", "{position: [x, y, z], yaw_deg: a, pitch_deg: b}");
    check_keys(start, "start", {"position", "yaw_deg", "pitch_deg"});
    spec.start.position = vec3(required(start, "start", "position", "[x, y, z]"), "start.position");
    spec.start.yaw_deg = number_or(start, "start", "yaw_deg", 0.0);
    spec.start.pitch_deg = number_or(start, "start", "pitch_deg", 0.0);

    if (const YAML::Node camera = root["camera"]) {
      expect_map(camera, "camera",
                 "{width, height, hfov_deg, max_range_m, depth_noise, baseline_m, stereo_width, "
                 "stereo_height, image_noise_grey} (all optional)");
      check_keys(camera, "camera",
                 {"width", "height", "hfov_deg", "max_range_m", "depth_noise", "baseline_m",
                  "stereo_width", "stereo_height", "image_noise_grey"});
      sim::CameraParams& c = spec.camera;
      if (camera["width"]) c.width = integer(camera["width"], "camera.width");
      if (camera["height"]) c.height = integer(camera["height"], "camera.height");
      c.hfov_deg = number_or(camera, "camera", "hfov_deg", c.hfov_deg);
      c.max_range_m = number_or(camera, "camera", "max_range_m", c.max_range_m);
      c.depth_noise = number_or(camera, "camera", "depth_noise", c.depth_noise);
      c.baseline_m = number_or(camera, "camera", "baseline_m", c.baseline_m);
      if (camera["stereo_width"]) {
        c.stereo_width = integer(camera["stereo_width"], "camera.stereo_width");
      }
      if (camera["stereo_height"]) {
        c.stereo_height = integer(camera["stereo_height"], "camera.stereo_height");
      }
      c.image_noise_grey = number_or(camera, "camera", "image_noise_grey", c.image_noise_grey);
    }
    spec.scan_spacing_m = number_or(root, "", "scan_spacing_m", spec.scan_spacing_m);
    if (const YAML::Node mode = root["mode"]) {
      const std::string m = string(mode, "mode");
      if (m != "2d" && m != "3d") fail("mode", "expected 2d or 3d, got '" + m + "'");
      spec.mode_2d = m == "2d";
    }

    try {
      spec.validate();
    } catch (const InvalidArgument& e) {
      throw ParseError(source_ + ": " + e.what());
    }
    return spec;
  }

 private:
  std::string source_;
  fs::path base_dir_;
};

}  // namespace

sim::WorldSpec parse_world(const std::string& yaml_text, const std::string& source_path,
                           const std::string& base_dir) {
  const std::string source = source_path.empty() ? std::string("<world>") : source_path;
  const YAML::Node root = detail::load_yaml<ParseError>(yaml_text, source);
  const Reader reader(source, base_dir.empty() ? fs::current_path() : fs::path(base_dir));
  try {
    return reader.world(root);
  } catch (const YAML::Exception& e) {  // a conversion yaml-cpp refused: still name the file
    throw ParseError(source + ": " + e.what());
  }
}

sim::WorldSpec load_world(const std::string& path) {
  const std::string text = detail::read_text_file(path, "world file");
  const fs::path dir = fs::absolute(fs::path(path)).parent_path();
  return parse_world(text, path, dir.string());
}

}  // namespace harmex::io
