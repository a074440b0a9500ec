// `harmex world`: check a world file (its size, reachable free volume and observable
// surface, paper section VII-A's ground truth) and render what the camera sees from a pose.
#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::cli {

namespace {

struct WorldOptions {
  std::string world;
  std::vector<double> pose;  // x y z yaw pitch
  std::string out = "depth.png";
  bool mm16 = false;
  std::uint64_t seed = 0;
};

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

std::string vec(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(6);
  s << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return s.str();
}

/// True if v is a whole number of cells (the design rule that lets coverage reach 100%).
bool on_grid(double v, double res) { return std::abs(v / res - std::round(v / res)) < 1e-6; }
bool on_grid(const Eigen::Vector3d& v, double res) {
  return on_grid(v.x(), res) && on_grid(v.y(), res) && on_grid(v.z(), res);
}

int run_check(const WorldOptions& o) {
  const std::string file = resolve_world(o.world);
  const sim::WorldSpec spec = io::load_world(file);
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  const double res = spec.resolution_m;
  const Eigen::Vector3d size = spec.bounds.sizes();
  std::size_t boxes = 0, octomaps = 0, meshes = 0;
  std::vector<std::string> notes;
  if (!on_grid(spec.bounds.min(), res) || !on_grid(spec.bounds.max(), res)) {
    notes.push_back("bounds are not on the " + num(res) +
                    " m grid: cells whose centre is "
                    "inside them count");
  }
  for (std::size_t i = 0; i < spec.solids.size(); ++i) {
    if (const auto* b = std::get_if<sim::BoxSolid>(&spec.solids[i])) {
      ++boxes;
      if (!on_grid(b->box.min(), res) || !on_grid(b->box.max(), res)) {
        notes.push_back("solids[" + std::to_string(i) + "].box is not on the " + num(res) +
                        " m grid: a cell it fills in part is harder to see whole");
      }
    } else if (std::holds_alternative<sim::OctomapSolid>(spec.solids[i])) {
      ++octomaps;
    } else {
      ++meshes;
    }
  }
  auto row = [](const std::string& k, const std::string& v) {
    std::cout << "  " << std::left << std::setw(20) << k << v << "\n";
  };
  const sim::WorldStats& st = world.stats();
  const Eigen::Vector3i& d = truth.dims();
  std::cout << "world " << spec.name << " (" << file << "): ok\n";
  row("resolution", num(res) + " m, mode " + (spec.mode_2d ? "2d" : "3d"));
  row("bounds", vec(spec.bounds.min()) + " to " + vec(spec.bounds.max()) + " (" + num(size.x()) +
                    " x " + num(size.y()) + " x " + num(size.z()) + " m)");
  row("cells", std::to_string(d.x()) + " x " + std::to_string(d.y()) + " x " +
                   std::to_string(d.z()) + " = " + std::to_string(truth.num_cells()) +
                   (spec.mode_2d ? " (the start's layer)" : ""));
  row("solids", std::to_string(spec.solids.size()) + ": " + std::to_string(boxes) + " boxes, " +
                    std::to_string(octomaps) + " octomaps (" + std::to_string(st.octomap_cubes) +
                    " cubes), " + std::to_string(meshes) + " meshes (" +
                    std::to_string(st.mesh_triangles) + " triangles)");
  row("scene", std::to_string(st.primitives) + " Embree primitives");
  row("solid cells", std::to_string(truth.solid_cells()));
  row("reachable free", std::to_string(truth.reachable_cells()) + " cells, " +
                            num(truth.reachable_volume_m3()) + " m^3");
  row("observable surface", std::to_string(truth.surface_cells()) + " cells");
  const Eigen::Vector3i& s = truth.start_index();
  row("start", vec(spec.start.position) + ", yaw " + num(spec.start.yaw_deg) + " deg, pitch " +
                   num(spec.start.pitch_deg) + " deg (cell " + std::to_string(s.x()) + ", " +
                   std::to_string(s.y()) + ", " + std::to_string(s.z()) + ")");
  const sim::CameraParams& c = spec.camera;
  row("camera", std::to_string(c.width) + " x " + std::to_string(c.height) + ", hfov " +
                    num(c.hfov_deg) + " deg, max range " + num(c.max_range_m) + " m, depth noise " +
                    num(c.depth_noise));
  row("scan spacing", num(spec.scan_spacing_m) + " m");
  for (const auto& n : notes) std::cout << "  note: " << n << "\n";
  return 0;
}

int run_render(const WorldOptions& o) {
  const std::string file = resolve_world(o.world);
  const sim::WorldSpec spec = io::load_world(file);
  const sim::World world(spec);
  if (o.pose.size() != 5) throw InvalidArgument("--pose: expected X Y Z YAW PITCH");
  for (double v : o.pose) {
    if (!std::isfinite(v)) throw InvalidArgument("--pose: expected finite numbers");
  }
  if (!(o.pose[4] >= -90.0 && o.pose[4] <= 90.0)) {
    throw InvalidArgument("--pose: PITCH must be in [-90, 90] degrees, got " + num(o.pose[4]));
  }
  const Eigen::Vector3d position(o.pose[0], o.pose[1], o.pose[2]);
  sim::DepthCamera camera(world, spec.camera, o.seed);
  const DepthImage depth = camera.render(camera_pose(position, o.pose[3], o.pose[4]));
  const double range = spec.camera.max_range_m;
  cv::Mat image(depth.height, depth.width, o.mm16 ? CV_16UC1 : CV_8UC1);
  std::size_t hits = 0;
  double near = std::numeric_limits<double>::infinity(), far = 0.0;
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const float z = depth.at(u, v);
      const bool valid = DepthImage::is_valid(z);
      if (valid) {
        ++hits;
        near = std::min(near, static_cast<double>(z));
        far = std::max(far, static_cast<double>(z));
      }
      if (o.mm16) {
        // Millimetres, the usual depth-PNG convention; 0 = no measurement.
        image.at<std::uint16_t>(v, u) =
            valid ? static_cast<std::uint16_t>(std::clamp(std::lround(1000.0 * z), 1L, 65535L)) : 0;
      } else {
        // Near is bright: 255 at 0 m down to 1 at max range and beyond; 0 = no hit.
        image.at<std::uint8_t>(v, u) = valid
                                           ? static_cast<std::uint8_t>(std::clamp(
                                                 std::lround(255.0 * (1.0 - z / range)), 1L, 255L))
                                           : 0;
      }
    }
  }
  bool written = false;
  try {
    written = cv::imwrite(o.out, image);
  } catch (const cv::Exception& e) {
    throw IoError(o.out + ": cannot write the PNG (" + e.what() + ")");
  }
  if (!written) throw IoError(o.out + ": cannot write the PNG");
  std::cout << "wrote " << o.out << ": " << depth.width << " x " << depth.height << ", "
            << (o.mm16 ? "16-bit millimetres (0 = no hit)"
                       : "8-bit, 255 = 0 m to 1 = " + num(range) + " m or more, 0 = no hit")
            << "; " << hits << " hits";
  if (hits > 0) std::cout << ", depth " << num(near) << " to " << num(far) << " m";
  std::cout << "\n";
  return 0;
}

}  // namespace

void add_world_command(CLI::App& app, int& exit_code) {
  CLI::App* world = app.add_subcommand("world", "Check a world file or render its camera view");
  world->require_subcommand(1);
  auto opts = std::make_shared<WorldOptions>();

  CLI::App* check = world->add_subcommand(
      "check", "Validate a world; print its size, reachable free volume and observable surface");
  check->add_option("world", opts->world, "World file, or the name of a shipped world")->required();
  check->callback([opts, &exit_code] { exit_code = run_check(*opts); });

  CLI::App* render =
      world->add_subcommand("render", "Write the camera's depth image from a pose as a PNG");
  render->add_option("world", opts->world, "World file, or the name of a shipped world")
      ->required();
  render->add_option("--pose", opts->pose, "Camera pose: X Y Z (m) YAW PITCH (deg)")
      ->expected(5)
      ->required();
  render->add_option("--out", opts->out, "PNG to write")->capture_default_str();
  render->add_flag("--mm", opts->mm16, "16-bit PNG in millimetres instead of 8-bit grey");
  render->add_option("--seed", opts->seed, "Seed of the depth noise")->capture_default_str();
  render->callback([opts, &exit_code] { exit_code = run_render(*opts); });
}

}  // namespace harmex::cli
