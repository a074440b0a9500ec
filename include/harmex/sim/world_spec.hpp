// A simulated world as plain data (paper section VII-A: the simulated environment the
// quantitative results come from): ground-truth solids, the bounds to explore, the start
// pose, the camera and the scan spacing. io::load_world reads it from YAML; sim::World
// builds the ray-casting scene from it.
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <variant>
#include <vector>

#include "harmex/sim/camera_params.hpp"

namespace harmex::sim {

/// What a solid's surface looks like to the stereo camera (sim/surface_texture.hpp).
enum class Texture {
  kNoise,  ///< the procedural texture fixed to the surface (default)
  kNone,   ///< one flat grey: a blank wall, the paper's poorly textured surface
};

/// "noise" or "none" (the world-file spelling).
const char* to_string(Texture t);

/// An axis-aligned solid box (a wall, a floor, a pillar).
struct BoxSolid {
  Eigen::AlignedBox3d box;
  Texture texture = Texture::kNoise;
};

/// An OctoMap file (.bt or .ot) whose occupied leaves become solid cubes.
struct OctomapSolid {
  std::string file;  ///< absolute (io::load_world resolves it against the world file)
  Texture texture = Texture::kNoise;
};

/// A triangle mesh (OBJ or PLY), placed by world = scale * model + translation.
struct MeshSolid {
  std::string file;  ///< absolute (io::load_world resolves it against the world file)
  double scale = 1.0;
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Texture texture = Texture::kNoise;
};

using Solid = std::variant<BoxSolid, OctomapSolid, MeshSolid>;

/// Where the camera starts.
struct StartPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw_deg = 0.0;    ///< about world +z, from +x
  double pitch_deg = 0.0;  ///< up from the horizontal, in [-90, 90]
};

struct WorldSpec {
  std::string name;
  double resolution_m = 0.2;   ///< map voxel edge; ground truth uses the same lattice
  Eigen::AlignedBox3d bounds;  ///< the part to explore (cells whose centre lies inside)
  std::vector<Solid> solids;
  StartPose start;
  CameraParams camera;
  double scan_spacing_m = 0.5;  ///< take a scan every this much path
  bool mode_2d = false;         ///< explore the plane through the start (mode: 2d)
  std::string source_path;      ///< the world file, for messages; empty if built in code

  /// Checks every field without loading files: throws InvalidArgument whose message
  /// starts with the world-file key ("bounds: ...", "solids[2].box: ..."). Also rejects a
  /// start whose cell overlaps a box solid (octomap and mesh solids are checked when
  /// World loads them).
  void validate() const;
};

/// "box", "octomap" or "mesh".
const char* solid_kind(const Solid& solid);
/// The solid's texture.
Texture solid_texture(const Solid& solid);

}  // namespace harmex::sim
