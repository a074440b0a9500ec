#include "harmex/sim/world_spec.hpp"

#include <cmath>
#include <string>
#include <variant>

#include "harmex/core/error.hpp"
#include "sim/format.hpp"
#include "sim/lattice.hpp"

namespace harmex::sim {

using detail::fmt;

namespace {

bool finite(const Eigen::AlignedBox3d& b) { return b.min().allFinite() && b.max().allFinite(); }

/// How far from 0 a coordinate may lie, in cells: the lattice indices of world files are
/// ints (detail::lattice_index, overlap_range), and 2^30 leaves room for their +-1.
constexpr double kMaxLatticeCells = 1 << 30;

/// Empty, inverted or NaN boxes fail, and boxes too far out for the lattice's int indices
/// (fuzz/fuzz_world_yaml: a ceiling at 2e88 m overflowed the cast); the message names the key.
void check_box(const Eigen::AlignedBox3d& b, double resolution_m, const std::string& key) {
  if (!finite(b)) {
    throw InvalidArgument(key + ": expected finite min and max, got min " + fmt(b.min()) + " max " +
                          fmt(b.max()));
  }
  if (!(b.min().array() < b.max().array()).all()) {
    throw InvalidArgument(key + ": expected min < max in x, y and z (an empty or inverted box)," +
                          " got min " + fmt(b.min()) + " max " + fmt(b.max()));
  }
  const double reach_m = kMaxLatticeCells * resolution_m;
  if (!((b.min().array().abs() <= reach_m).all() && (b.max().array().abs() <= reach_m).all())) {
    throw InvalidArgument(key + ": expected coordinates within 2^30 cells of 0 (" + fmt(reach_m) +
                          " m at resolution_m " + fmt(resolution_m) + "), got min " + fmt(b.min()) +
                          " max " + fmt(b.max()));
  }
}

/// True if the cell holding p overlaps the box with positive volume.
bool cell_overlaps(const Eigen::Vector3d& p, double res, const Eigen::AlignedBox3d& b) {
  const Eigen::Vector3i k = detail::lattice_index(p, 1.0 / res);
  for (int a = 0; a < 3; ++a) {
    int first = 0, last = 0;
    detail::overlap_range(b.min()[a], b.max()[a], res, first, last);
    if (k[a] < first || k[a] > last) return false;
  }
  return true;
}

}  // namespace

const char* solid_kind(const Solid& solid) {
  switch (solid.index()) {
    case 0:
      return "box";
    case 1:
      return "octomap";
    default:
      return "mesh";
  }
}

const char* to_string(Texture t) { return t == Texture::kNone ? "none" : "noise"; }

Texture solid_texture(const Solid& solid) {
  return std::visit([](const auto& s) { return s.texture; }, solid);
}

void WorldSpec::validate() const {
  if (name.empty()) throw InvalidArgument("name: expected a non-empty string");
  if (!(std::isfinite(resolution_m) && resolution_m > 0.0)) {
    throw InvalidArgument("resolution_m: expected a positive number, got " + fmt(resolution_m));
  }
  check_box(bounds, resolution_m, "bounds");
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const std::string key = "solids[" + std::to_string(i) + "]." + solid_kind(solids[i]);
    if (const auto* box = std::get_if<BoxSolid>(&solids[i])) {
      check_box(box->box, resolution_m, key);
    } else if (const auto* oct = std::get_if<OctomapSolid>(&solids[i])) {
      if (oct->file.empty()) throw InvalidArgument(key + ".file: expected a file name");
    } else if (const auto* mesh = std::get_if<MeshSolid>(&solids[i])) {
      if (mesh->file.empty()) throw InvalidArgument(key + ".file: expected a file name");
      if (!(std::isfinite(mesh->scale) && mesh->scale > 0.0)) {
        throw InvalidArgument(key + ".scale: expected a positive number, got " + fmt(mesh->scale));
      }
      if (!mesh->translation.allFinite()) {
        throw InvalidArgument(key + ".translation: expected three finite numbers, got " +
                              fmt(mesh->translation));
      }
    }
  }
  if (!start.position.allFinite()) {
    throw InvalidArgument("start.position: expected three finite numbers, got " +
                          fmt(start.position));
  }
  if (!bounds.contains(start.position)) {
    throw InvalidArgument("start.position: expected a point inside bounds (min " +
                          fmt(bounds.min()) + ", max " + fmt(bounds.max()) + "), got " +
                          fmt(start.position));
  }
  if (!std::isfinite(start.yaw_deg)) {
    throw InvalidArgument("start.yaw_deg: expected a finite number, got " + fmt(start.yaw_deg));
  }
  if (!(start.pitch_deg >= -90.0 && start.pitch_deg <= 90.0)) {
    throw InvalidArgument("start.pitch_deg: expected a number in [-90, 90], got " +
                          fmt(start.pitch_deg));
  }
  // The ground truth flood-fills from the start's cell, so that cell must be free.
  for (std::size_t i = 0; i < solids.size(); ++i) {
    const auto* box = std::get_if<BoxSolid>(&solids[i]);
    if (box != nullptr && cell_overlaps(start.position, resolution_m, box->box)) {
      throw InvalidArgument("start.position: " + fmt(start.position) +
                            " is inside a solid: its cell overlaps solids[" + std::to_string(i) +
                            "].box (min " + fmt(box->box.min()) + ", max " + fmt(box->box.max()) +
                            ")");
    }
  }
  camera.validate();
  if (!(std::isfinite(scan_spacing_m) && scan_spacing_m > 0.0)) {
    throw InvalidArgument("scan_spacing_m: expected a positive number, got " + fmt(scan_spacing_m));
  }
}

}  // namespace harmex::sim
