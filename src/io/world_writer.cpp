#include "harmex/io/world_writer.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <string>
#include <variant>

#include "harmex/core/error.hpp"

namespace harmex::io {

namespace {

/// The shortest text that reads back as v (std::to_chars, which the standard fixes to
/// the shortest round-trip form, so it is the same on every machine): 0.2, 10.4, 1e-07.
std::string num(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return ec == std::errc() ? std::string(buf.data(), end) : std::string("nan");
}

// The text is built by appending: GCC 12 warns falsely (-Wrestrict) on chains of
// "literal" + std::string.
void vec(std::string& out, const Eigen::Vector3d& v) {
  out += '[';
  out += num(v.x());
  out += ", ";
  out += num(v.y());
  out += ", ";
  out += num(v.z());
  out += ']';
}

/// A YAML double-quoted scalar: any name or path reads back as written.
void quoted(std::string& out, const std::string& s) {
  static const char* const kHex = "0123456789abcdef";
  out += '"';
  for (const char c : s) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (u < 0x20 || u == 0x7f) {
      out += "\\x";
      out += kHex[u >> 4];
      out += kHex[u & 15];
    } else {
      out += c;
    }
  }
  out += '"';
}

void texture(std::string& out, sim::Texture t) {
  if (t == sim::Texture::kNoise) return;  // the default
  out += ", texture: ";
  out += sim::to_string(t);
}

void solid(std::string& out, const sim::Solid& s) {
  if (const auto* b = std::get_if<sim::BoxSolid>(&s)) {
    out += "box: {min: ";
    vec(out, b->box.min());
    out += ", max: ";
    vec(out, b->box.max());
    texture(out, b->texture);
  } else if (const auto* o = std::get_if<sim::OctomapSolid>(&s)) {
    out += "octomap: {file: ";
    quoted(out, o->file);
    texture(out, o->texture);
  } else {
    const auto& m = std::get<sim::MeshSolid>(s);
    out += "mesh: {file: ";
    quoted(out, m.file);
    out += ", scale: ";
    out += num(m.scale);
    out += ", translation: ";
    vec(out, m.translation);
    texture(out, m.texture);
  }
  out += '}';
}

}  // namespace

std::string world_yaml(const sim::WorldSpec& spec) {
  spec.validate();
  const sim::CameraParams& c = spec.camera;
  std::string out;
  auto key = [&out](const char* k, const std::string& v) {
    out += k;
    out += v;
  };
  out += "name: ";
  quoted(out, spec.name);
  key("\nresolution_m: ", num(spec.resolution_m));
  out += "\nbounds: {min: ";
  vec(out, spec.bounds.min());
  out += ", max: ";
  vec(out, spec.bounds.max());
  out += spec.solids.empty() ? "}\nsolids: []\n" : "}\nsolids:\n";
  for (const sim::Solid& s : spec.solids) {
    out += "  - ";
    solid(out, s);
    out += '\n';
  }
  out += "start: {position: ";
  vec(out, spec.start.position);
  key(", yaw_deg: ", num(spec.start.yaw_deg));
  key(", pitch_deg: ", num(spec.start.pitch_deg));
  key("}\ncamera: {width: ", std::to_string(c.width));
  key(", height: ", std::to_string(c.height));
  key(", hfov_deg: ", num(c.hfov_deg));
  key(", max_range_m: ", num(c.max_range_m));
  key(", depth_noise: ", num(c.depth_noise));
  key(",\n         baseline_m: ", num(c.baseline_m));
  key(", stereo_width: ", std::to_string(c.stereo_width));
  key(", stereo_height: ", std::to_string(c.stereo_height));
  key(", image_noise_grey: ", num(c.image_noise_grey));
  key("}\nscan_spacing_m: ", num(spec.scan_spacing_m));
  key("\nmode: ", spec.mode_2d ? "2d\n" : "3d\n");
  return out;
}

void save_world(const sim::WorldSpec& spec, const std::string& path) {
  const std::string text = world_yaml(spec);
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw IoError(path + ": cannot write world file (cannot open it)");
  out << text;
  out.flush();
  if (!out) throw IoError(path + ": cannot write world file");
}

}  // namespace harmex::io
