#include "harmex/sense/depth_image_tools.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"

namespace harmex::sense {

PinholeIntrinsics scale_intrinsics(const PinholeIntrinsics& k, int width, int height) {
  const double sx = static_cast<double>(width) / k.width;
  const double sy = static_cast<double>(height) / k.height;
  PinholeIntrinsics out = k;
  out.width = width;
  out.height = height;
  out.fx = k.fx * sx;
  out.fy = k.fy * sy;
  // Pixel centres: u_out + 0.5 = (u_in + 0.5) * sx.
  out.cx = (k.cx + 0.5) * sx - 0.5;
  out.cy = (k.cy + 0.5) * sy - 0.5;
  return out;
}

DepthImage downsample_depth(const DepthImage& depth, int out_width, int out_height,
                            double min_valid_fraction, double max_spread) {
  if (out_width <= 0 || out_height <= 0 || out_width > depth.width || out_height > depth.height) {
    throw InvalidArgument("downsample_depth: cannot bring a " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + " image to " + std::to_string(out_width) +
                          "x" + std::to_string(out_height));
  }
  DepthImage out(out_width, out_height);
  struct Sample {
    double du, dv, w;  // offset from the block's centre (input pixels), inverse depth
  };
  std::vector<Sample> block;
  const double sx = static_cast<double>(depth.width) / out_width;
  const double sy = static_cast<double>(depth.height) / out_height;
  for (int V = 0; V < out_height; ++V) {
    const int v0 = V * depth.height / out_height, v1 = (V + 1) * depth.height / out_height;
    const double vc = (V + 0.5) * sy - 0.5;  // the output pixel centre, input coordinates
    for (int U = 0; U < out_width; ++U) {
      const int u0 = U * depth.width / out_width, u1 = (U + 1) * depth.width / out_width;
      const double uc = (U + 0.5) * sx - 0.5;
      block.clear();
      for (int v = v0; v < v1; ++v) {
        for (int u = u0; u < u1; ++u) {
          const float z = depth.at(u, v);
          if (DepthImage::is_valid(z) && z > 0.0f) block.push_back({u - uc, v - vc, 1.0 / z});
        }
      }
      const double size = static_cast<double>((v1 - v0) * (u1 - u0));
      if (block.size() < 3 || static_cast<double>(block.size()) < min_valid_fraction * size) {
        continue;
      }
      // Inverse depth is linear in the pixel coordinates on a plane (it is disparity / f b):
      // fit w = a + b du + c dv and take a, the plane's depth on the centre ray.
      Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
      Eigen::Vector3d atb = Eigen::Vector3d::Zero();
      for (const Sample& s : block) {
        const Eigen::Vector3d row(1.0, s.du, s.dv);
        ata += row * row.transpose();
        atb += row * s.w;
      }
      const Eigen::Vector3d x = ata.ldlt().solve(atb);
      if (!x.allFinite() || !(x[0] > 0.0)) continue;
      // Not a plane (a silhouette, a corner, a wrong match): no depth.
      double worst = 0.0;
      for (const Sample& s : block) {
        worst = std::max(worst, std::abs(x[0] + x[1] * s.du + x[2] * s.dv - s.w));
      }
      if (worst > max_spread * x[0]) continue;
      out.at(U, V) = static_cast<float>(1.0 / x[0]);
    }
  }
  return out;
}

}  // namespace harmex::sense
