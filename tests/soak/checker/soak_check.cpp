// The soak's checker (issue #19, scripts/soak.py): what one world's runs did, measured against
// the true world rather than the map. For a world (its mode as the runs explored it) and the
// run folders explored on it, one JSON line per run on stdout:
// - path_in_solid: path.csv samples inside a true solid (sim::World::is_inside_solid, and
//   not on its surface: path_on_surface counts the samples that touch a face or edge);
// - map_free_in_solid: cells of the ground truth's grid inside a true solid that map.bt
//   holds free (a beam that cleared a wall's voxel; the path can follow such a cell);
// - the observable surface: the ground truth's surface cells some candidate view of the
//   offline oracle sees (oracle/visibility.hpp: the camera's rays cast from the reachable
//   free cells, every yaw and pitch of the fan), and the fraction of them map.bt holds
//   occupied (observable_fraction; metrics.json's explored_surface_fraction counts every
//   surface cell, seen or not);
// - given_up_observable: the cells of given_up_cells.csv still unknown in map.bt that were
//   observable: a surface cell some candidate view sees, or a reachable free cell in clear
//   line of sight, within the camera's max_range_m, of a candidate view's position.
// The candidate views are a subsample (view_spacing_m, ray_stride_px), so "observable" can
// only err towards unobservable: a cell it calls observable is.
#include <Eigen/Core>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/oracle/candidates.hpp"
#include "harmex/oracle/visibility.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace {

using harmex::IoError;
using harmex::sim::GroundTruth;

// The rows of a CSV file whose first three columns are x, y, z (the header skipped).
std::vector<Eigen::Vector3d> read_points(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open");
  std::vector<Eigen::Vector3d> points;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    std::istringstream row(line);
    Eigen::Vector3d p;
    char comma = 0;
    if (!(row >> p.x() >> comma >> p.y() >> comma >> p.z())) {
      throw IoError(path + ": expected x,y,z in '" + line + "'");
    }
    points.push_back(p);
  }
  return points;
}

// Inside a solid and not on its surface: is_inside_solid counts the closed solid, and a
// streamline that crosses a cell face at a solid's edge touches it there. A point of a face
// or edge has a corner of the cube of +-kTouch_m around it outside every solid.
bool strictly_inside(const harmex::sim::World& world, const Eigen::Vector3d& p) {
  constexpr double kTouch_m = 1e-6;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d d((corner & 1) ? kTouch_m : -kTouch_m,
                            (corner & 2) ? kTouch_m : -kTouch_m,
                            (corner & 4) ? kTouch_m : -kTouch_m);
    if (!world.is_inside_solid(p + d)) return false;
  }
  return true;
}

struct Options {
  std::string world;
  bool mode_2d = false;
  double view_spacing_m = 0.4;
  int ray_stride_px = 4;  // 2 degrees between rays: under a cell at the 5 m range
  std::vector<std::string> runs;
};

Options parse(int argc, char** argv) {
  Options o;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) throw harmex::InvalidArgument(a + ": expected a value");
      return argv[++i];
    };
    if (a == "--world") {
      o.world = value();
    } else if (a == "--2d") {
      o.mode_2d = true;
    } else if (a == "--view-spacing") {
      o.view_spacing_m = std::stod(value());
    } else if (a == "--ray-stride") {
      o.ray_stride_px = std::stoi(value());
    } else if (!a.empty() && a[0] == '-') {
      throw harmex::InvalidArgument(a +
                                    ": unknown option (--world W [--2d] [--view-spacing M] "
                                    "[--ray-stride K] RUN_DIR...)");
    } else {
      o.runs.push_back(a);
    }
  }
  if (o.world.empty()) throw harmex::InvalidArgument("--world: required");
  return o;
}

int run(const Options& o) {
  harmex::sim::WorldSpec spec = harmex::io::load_world(o.world);
  spec.mode_2d = o.mode_2d;
  const harmex::sim::World world(spec);
  const GroundTruth truth(world);
  const harmex::oracle::SurfaceCells cells(truth);
  harmex::oracle::CandidateParams cp;
  cp.view_spacing_m = o.view_spacing_m;
  cp.clearance_cells = 0;  // the explorer's robot is a point (robot_radius_m 0)
  cp.validate();
  const std::vector<harmex::oracle::ViewPose> views =
      harmex::oracle::candidate_views(truth, spec.start.position, cp);
  const harmex::oracle::ViewCaster caster(world, truth, cells, spec.camera, o.ray_stride_px);
  harmex::oracle::VisibilityParams vp;
  vp.ray_stride_px = o.ray_stride_px;
  vp.threads = 1;
  const harmex::oracle::Visibility vis = harmex::oracle::compute_visibility(caster, views, vp);
  std::size_t observable = 0;
  for (const auto n : vis.seen_by) observable += n > 0 ? 1 : 0;
  std::vector<Eigen::Vector3d> positions;  // each candidate position once
  for (const auto& v : views) {
    if (positions.empty() || (positions.back() - v.position_m).norm() > 1e-9) {
      positions.push_back(v.position_m);
    }
  }
  const double max_range_m = spec.camera.max_range_m;
  auto free_cell_in_sight = [&](const Eigen::Vector3d& target) {
    for (const auto& p : positions) {
      const Eigen::Vector3d d = target - p;
      const double dist = d.norm();
      if (dist > max_range_m) continue;
      if (dist < 1e-9) return true;
      const auto hit = world.raycast(p, d / dist, dist);
      if (!hit || !std::isfinite(*hit) || *hit >= dist) return true;
    }
    return false;
  };

  for (const auto& dir : o.runs) {
    std::size_t samples = 0, in_solid = 0, on_surface = 0;
    std::string first_in_solid = "null";  // [row, x, y, z] of the first such sample
    for (const auto& p : read_points(dir + "/path.csv")) {
      ++samples;
      if (!world.is_inside_solid(p)) continue;
      if (!strictly_inside(world, p)) {
        ++on_surface;
        continue;
      }
      if (in_solid++ == 0) {
        char buf[128];
        std::snprintf(buf, sizeof buf, "[%zu, %.6f, %.6f, %.6f]", samples, p.x(), p.y(), p.z());
        first_in_solid = buf;
      }
    }
    const harmex::map::OccupancyMap map = harmex::map::OccupancyMap::load(dir + "/map.bt");
    const std::size_t free_in_solid = truth.solid_cells_held_free(map);
    std::size_t observable_unseen = 0;
    for (const auto& c : truth.unseen_surface(map)) {
      const std::int32_t id = cells.id_of(truth.index_of(c));
      if (id >= 0 && vis.seen_by[static_cast<std::size_t>(id)] > 0) ++observable_unseen;
    }
    std::size_t given_up = 0, still_unknown = 0, interior = 0, observable_given_up = 0;
    std::set<std::tuple<int, int, int>> done;
    for (const auto& c : read_points(dir + "/given_up_cells.csv")) {
      const Eigen::Vector3i k = truth.index_of(c);
      if (!done.insert({k.x(), k.y(), k.z()}).second) continue;
      ++given_up;
      if (map.state_at(c) != harmex::map::CellState::kUnknown) continue;
      ++still_unknown;
      const std::uint8_t f = truth.flags(k);
      bool seen = false;
      if (f & GroundTruth::kSurface) {
        const std::int32_t id = cells.id_of(k);
        seen = id >= 0 && vis.seen_by[static_cast<std::size_t>(id)] > 0;
      } else if (f & GroundTruth::kReachable) {
        seen = free_cell_in_sight(truth.center(k));
      } else {
        ++interior;
      }
      if (seen) ++observable_given_up;
    }
    const double fraction = observable == 0 ? 1.0
                                            : static_cast<double>(observable - observable_unseen) /
                                                  static_cast<double>(observable);
    std::printf(
        "{\"run\": \"%s\", \"path_samples\": %zu, \"path_in_solid\": %zu, \"path_on_surface\": "
        "%zu, "
        "\"surface_cells\": %zu, \"observable_surface\": %zu, \"observable_unseen\": %zu, "
        "\"observable_fraction\": %.6f, \"given_up\": %zu, \"given_up_unknown\": %zu, "
        "\"given_up_unobservable_solid\": %zu, \"given_up_observable\": %zu, "
        "\"candidate_views\": %zu, \"first_in_solid\": %s, \"map_free_in_solid\": %zu}\n",
        dir.c_str(), samples, in_solid, on_surface, truth.surface_cells(), observable,
        observable_unseen, fraction, given_up, still_unknown, interior, observable_given_up,
        views.size(), first_in_solid.c_str(), free_in_solid);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(parse(argc, argv));
  } catch (const harmex::InvalidArgument& e) {
    std::cerr << "harmex_soak_check: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "harmex_soak_check: " << e.what() << "\n";
    return 1;
  }
}
