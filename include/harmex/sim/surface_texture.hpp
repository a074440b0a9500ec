// The procedural texture the stereo camera sees on solids (issue 8): a grey level that is a
// function of the 3D surface point only, so that the left and right views agree and a
// surface looks the same from any pose (what stereo matching and visual odometry rely on).
//
// Multi-octave value noise, piecewise constant: octave k cuts space into cubes of edge
// finest_cell_m * 2^(octaves-1-k), turned by its own (seeded) rotation, and gives each cube
// a hashed value; the grey level is their weighted sum, contrast-stretched. Rotating the
// lattices keeps cube boundaries off the world's grid-aligned faces (a face on a boundary
// would flip between two cubes with float rounding), and a plane cuts rotated cubes into
// polygons whose corners FAST/ORB finds at the same surface point from any viewpoint; the
// octaves give texture from a few centimetres to a metre, so SAD windows and ORB find
// texture at the camera's scale from 0.5 m to 5 m.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>

namespace harmex::sim {

struct SurfaceTextureParams {
  std::uint64_t seed = 0x5EED;  ///< selects the lattice rotations and cube values
  double finest_cell_m = 0.02;  ///< edge of the finest octave's cubes, metres (> 0)
  int octaves = 6;              ///< 1 .. kMaxOctaves; the coarsest cube is 2^(octaves-1) finer
  double persistence = 0.75;    ///< amplitude ratio of an octave to the next coarser, (0, 1]
  double contrast = 1.0;        ///< spread of the grey levels: 1 gives a std of about 48

  /// Throws InvalidArgument naming the field ("texture.octaves: ...").
  void validate() const;
  static constexpr int kMaxOctaves = 12;
};

class SurfaceTexture {
 public:
  /// Throws InvalidArgument for bad params.
  explicit SurfaceTexture(const SurfaceTextureParams& params = {});

  /// Grey level in [0, 255] of the surface point p (world frame, metres).
  float grey(const Eigen::Vector3d& p) const;

  /// The grey level of a blank (texture: none) surface.
  static constexpr float kBlankGrey = 140.0f;

  const SurfaceTextureParams& params() const { return params_; }

 private:
  struct Octave {
    Eigen::Matrix3d rotation_per_cell;  ///< R / cell_m
    Eigen::Vector3d offset;             ///< in cells, so the origin is not a cube corner
    double amplitude = 1.0;
    std::uint64_t key = 0;
  };
  SurfaceTextureParams params_;
  std::array<Octave, SurfaceTextureParams::kMaxOctaves> octaves_;
  double scale_ = 1.0;   ///< weighted sum -> grey
  double offset_ = 0.0;  ///< the weighted sum's mean
};

}  // namespace harmex::sim
