#include "harmex/sim/surface_texture.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "sim/format.hpp"

namespace harmex::sim {

using detail::fmt;

namespace {

/// SplitMix64's finaliser: a well-mixed 64-bit hash.
std::uint64_t mix(std::uint64_t h) {
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ULL;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBULL;
  h ^= h >> 31;
  return h;
}

double unit(std::uint64_t h) { return static_cast<double>(h >> 11) * 0x1.0p-53; }

}  // namespace

void SurfaceTextureParams::validate() const {
  if (!(std::isfinite(finest_cell_m) && finest_cell_m > 0.0)) {
    throw InvalidArgument("texture.finest_cell_m: expected a positive number, got " +
                          fmt(finest_cell_m));
  }
  if (octaves < 1 || octaves > kMaxOctaves) {
    throw InvalidArgument("texture.octaves: expected an integer in [1, " +
                          std::to_string(kMaxOctaves) + "], got " + std::to_string(octaves));
  }
  if (!(persistence > 0.0 && persistence <= 1.0)) {
    throw InvalidArgument("texture.persistence: expected a number in (0, 1], got " +
                          fmt(persistence));
  }
  if (!(std::isfinite(contrast) && contrast > 0.0)) {
    throw InvalidArgument("texture.contrast: expected a positive number, got " + fmt(contrast));
  }
}

SurfaceTexture::SurfaceTexture(const SurfaceTextureParams& params) : params_(params) {
  params_.validate();
  double amplitude = 1.0, sum_sq = 0.0, sum = 0.0;
  for (int k = 0; k < params_.octaves; ++k) {
    // Coarse to fine: octave k's cube is 2^(octaves-1-k) finest cells.
    const double cell_m = params_.finest_cell_m * std::ldexp(1.0, params_.octaves - 1 - k);
    Octave& o = octaves_[static_cast<std::size_t>(k)];
    const std::uint64_t base = mix(params_.seed ^ (0x9E3779B97F4A7C15ULL * (k + 1)));
    // A uniformly random rotation from a uniformly random unit quaternion (Shoemake).
    const double u1 = unit(mix(base + 1)), u2 = unit(mix(base + 2)), u3 = unit(mix(base + 3));
    const double two_pi = 6.283185307179586;
    const Eigen::Quaterniond q(
        std::sqrt(u1) * std::cos(two_pi * u3), std::sqrt(1 - u1) * std::sin(two_pi * u2),
        std::sqrt(1 - u1) * std::cos(two_pi * u2), std::sqrt(u1) * std::sin(two_pi * u3));
    o.rotation_per_cell = q.normalized().toRotationMatrix() / cell_m;
    o.offset = Eigen::Vector3d(unit(mix(base + 4)), unit(mix(base + 5)), unit(mix(base + 6)));
    o.amplitude = amplitude;
    o.key = mix(base + 7);
    sum += amplitude;
    sum_sq += amplitude * amplitude;
    amplitude *= params_.persistence;
  }
  // Uniform cube values have variance 1/12: the weighted sum's std is sqrt(sum_sq / 12).
  // Stretch it to a std of 48 grey levels about mid-grey (of the weighted mean, sum / 2).
  scale_ = params_.contrast * 48.0 / std::sqrt(sum_sq / 12.0);
  offset_ = sum / 2.0;
}

float SurfaceTexture::grey(const Eigen::Vector3d& p) const {
  double v = 0.0;
  for (int k = 0; k < params_.octaves; ++k) {
    const Octave& o = octaves_[static_cast<std::size_t>(k)];
    const Eigen::Vector3d c = o.rotation_per_cell * p + o.offset;
    const auto ix = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c.x())));
    const auto iy = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c.y())));
    const auto iz = static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(c.z())));
    const std::uint64_t h = mix(o.key ^ (ix * 0x9E3779B97F4A7C15ULL) ^
                                (iy * 0xC2B2AE3D27D4EB4FULL) ^ (iz * 0x165667B19E3779F9ULL));
    v += o.amplitude * unit(h);
  }
  return static_cast<float>(std::clamp(127.5 + scale_ * (v - offset_), 0.0, 255.0));
}

}  // namespace harmex::sim
