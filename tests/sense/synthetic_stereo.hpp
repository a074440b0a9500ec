// Test-only renderer of rectified stereo pairs with exactly known poses: a closed box room
// whose six walls carry a deterministic procedural texture fixed to the surface. Each
// pixel's ray is intersected analytically with the six planes and the nearest hit is
// shaded; nothing is random between runs.
//
// The texture: layers of square cells of halving size, each layer turned by its own angle,
// each cell a hashed grey level; their weighted sum, contrast-stretched. It is evaluated
// once per wall on a fine grid of texels (texel_m) and sampled bilinearly, so that
// rendering costs a few lookups per pixel. Piecewise constant at the cell scale, its
// corners are sharp at every scale and ORB finds them at the same surface point from any
// viewpoint.
#pragma once

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <opencv2/core.hpp>
#include <vector>

#include "harmex/sense/stereo_rig.hpp"

namespace harmex::testing {

struct SyntheticStereoParams {
  int width = 512;
  int height = 384;
  double fx = 400.0;  ///< fy = fx; principal point at the image centre
  double baseline_m = 0.12;
  /// The room, world frame (z up for camera_pose(); the renderer needs no "up").
  Eigen::Vector3d room_min{-4.0, -1.6, -1.2};
  Eigen::Vector3d room_max{4.0, 1.6, 1.3};
  std::uint32_t seed = 7;
  double finest_cell_m = 0.04;  ///< finest texture cell (5 pixels at 3 m with fx 400)
  int octaves = 4;
  double texel_m = 0.005;  ///< texture grid step
  int supersample = 2;     ///< samples per pixel along each axis (anti-aliasing)
};

class SyntheticStereo {
 public:
  explicit SyntheticStereo(const SyntheticStereoParams& params = {}) : p_(params) {
    for (int wall = 0; wall < 6; ++wall) build_wall(wall);
  }

  const SyntheticStereoParams& params() const { return p_; }

  sense::StereoRig rig() const {
    return sense::StereoRig{p_.fx, p_.fx, 0.5 * (p_.width - 1), 0.5 * (p_.height - 1),
                            p_.baseline_m};
  }

  /// The left (T_world_left) and right (baseline_m along its +x) rectified images.
  void render_pair(const Eigen::Isometry3d& T_world_left, cv::Mat& left, cv::Mat& right) const {
    left = render(T_world_left);
    Eigen::Isometry3d T_world_right = T_world_left;
    T_world_right.translation() += T_world_left.linear() * Eigen::Vector3d(p_.baseline_m, 0.0, 0.0);
    right = render(T_world_right);
  }

  /// One 8-bit grey image seen from T_world_camera (optical frame: x right, y down, z fwd).
  cv::Mat render(const Eigen::Isometry3d& T_world_camera) const {
    cv::Mat image(p_.height, p_.width, CV_8UC1);
    const Eigen::Matrix3d r = T_world_camera.linear();
    const Eigen::Vector3d o = T_world_camera.translation();
    const double cx = 0.5 * (p_.width - 1), cy = 0.5 * (p_.height - 1);
    const int n = std::max(1, p_.supersample);
    for (int v = 0; v < p_.height; ++v) {
      auto* row = image.ptr<std::uint8_t>(v);
      for (int u = 0; u < p_.width; ++u) {
        double sum = 0.0;
        for (int sy = 0; sy < n; ++sy) {
          for (int sx = 0; sx < n; ++sx) {
            const double pu = u + (sx + 0.5) / n - 0.5;
            const double pv = v + (sy + 0.5) / n - 0.5;
            sum += shade(o, r * Eigen::Vector3d((pu - cx) / p_.fx, (pv - cy) / p_.fx, 1.0));
          }
        }
        row[u] = static_cast<std::uint8_t>(std::clamp(sum / (n * n) + 0.5, 0.0, 255.0));
      }
    }
    return image;
  }

  /// Distance along the optical axis to the wall seen at pixel (u, v), metres.
  double depth_m(const Eigen::Isometry3d& T_world_camera, double u, double v) const {
    const Eigen::Vector3d d =
        T_world_camera.linear() * Eigen::Vector3d((u - 0.5 * (p_.width - 1)) / p_.fx,
                                                  (v - 0.5 * (p_.height - 1)) / p_.fx, 1.0);
    int wall = 0;
    return hit(T_world_camera.translation(), d, wall);  // d has unit optical z
  }

 private:
  struct Wall {
    int axis = 0;           // the plane is normal to this world axis
    double s0 = 0, t0 = 0;  // surface coordinates of texel (0, 0)'s centre
    int ns = 0, nt = 0;
    std::vector<std::uint8_t> texels;  // row-major, nt rows of ns
  };

  // Ray parameter of the nearest wall hit (the room is closed: there always is one).
  double hit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, int& wall) const {
    double t_hit = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) continue;
      const double plane = d[a] > 0.0 ? p_.room_max[a] : p_.room_min[a];
      const double t = (plane - o[a]) / d[a];
      if (t > 0.0 && t < t_hit) {
        t_hit = t;
        wall = 2 * a + (d[a] > 0.0 ? 1 : 0);
      }
    }
    return t_hit;
  }

  double shade(const Eigen::Vector3d& o, const Eigen::Vector3d& d) const {
    int wall = 0;
    const double t = hit(o, d, wall);
    if (!std::isfinite(t)) return 128.0;
    const Eigen::Vector3d h = o + t * d;
    const int a = wall / 2;
    return sample(walls_[static_cast<std::size_t>(wall)], h[(a + 1) % 3], h[(a + 2) % 3]);
  }

  double sample(const Wall& w, double s, double t) const {
    const double x = std::clamp((s - w.s0) / p_.texel_m, 0.0, w.ns - 1.001);
    const double y = std::clamp((t - w.t0) / p_.texel_m, 0.0, w.nt - 1.001);
    const int i = static_cast<int>(x), j = static_cast<int>(y);
    const double ax = x - i, ay = y - j;
    const std::uint8_t* r0 = &w.texels[static_cast<std::size_t>(j) * w.ns + i];
    const std::uint8_t* r1 = r0 + w.ns;
    return (r0[0] * (1 - ax) + r0[1] * ax) * (1 - ay) + (r1[0] * (1 - ax) + r1[1] * ax) * ay;
  }

  void build_wall(int wall) {
    Wall w;
    w.axis = wall / 2;
    const int as = (w.axis + 1) % 3, at = (w.axis + 2) % 3;
    w.s0 = p_.room_min[as] - p_.texel_m;
    w.t0 = p_.room_min[at] - p_.texel_m;
    w.ns = static_cast<int>(std::ceil((p_.room_max[as] - p_.room_min[as]) / p_.texel_m)) + 3;
    w.nt = static_cast<int>(std::ceil((p_.room_max[at] - p_.room_min[at]) / p_.texel_m)) + 3;
    struct Layer {
      double cos_a, sin_a, inv_cell_m, amplitude;
      int id;
    };
    std::vector<Layer> layers;
    double amplitude = 1.0, weight = 0.0;
    double cell = p_.finest_cell_m * std::ldexp(1.0, p_.octaves - 1);
    for (int k = 0; k < p_.octaves; ++k) {
      const int id = wall * 16 + k;
      const double angle = 6.283185307179586 * lattice(id, -7, 13);
      layers.push_back({std::cos(angle), std::sin(angle), 1.0 / cell, amplitude, id});
      weight += amplitude;
      amplitude *= 0.7;
      cell *= 0.5;
    }
    w.texels.resize(static_cast<std::size_t>(w.ns) * w.nt);
    for (int j = 0; j < w.nt; ++j) {
      const double t = w.t0 + j * p_.texel_m;
      for (int i = 0; i < w.ns; ++i) {
        const double s = w.s0 + i * p_.texel_m;
        double sum = 0.0;
        for (const Layer& l : layers) {
          const double x = (l.cos_a * s - l.sin_a * t) * l.inv_cell_m;
          const double y = (l.sin_a * s + l.cos_a * t) * l.inv_cell_m;
          sum += l.amplitude * lattice(l.id, static_cast<std::int64_t>(std::floor(x)),
                                       static_cast<std::int64_t>(std::floor(y)));
        }
        // The weighted mean of uniform values has a standard deviation of about 0.16.
        w.texels[static_cast<std::size_t>(j) * w.ns + i] = static_cast<std::uint8_t>(
            std::clamp(128.5 + 95.0 * (sum / weight - 0.5) / 0.16, 0.0, 255.0));
      }
    }
    walls_[static_cast<std::size_t>(wall)] = std::move(w);
  }

  /// A hashed lattice value in [0, 1) (SplitMix64 finaliser of the cell's coordinates).
  double lattice(int layer, std::int64_t ix, std::int64_t iy) const {
    std::uint64_t h = static_cast<std::uint64_t>(ix) * 0x9E3779B97F4A7C15ULL ^
                      static_cast<std::uint64_t>(iy) * 0xC2B2AE3D27D4EB4FULL ^
                      (static_cast<std::uint64_t>(layer) << 32) ^ p_.seed;
    h ^= h >> 30;
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 27;
    h *= 0x94D049BB133111EBULL;
    h ^= h >> 31;
    return static_cast<double>(h >> 11) * 0x1.0p-53;
  }

  SyntheticStereoParams p_;
  std::array<Wall, 6> walls_;
};

}  // namespace harmex::testing
