// `harmex world`: check a world file (its size, reachable free volume and observable
// surface, paper section VII-A's ground truth), render what the camera sees from a pose,
// and generate worlds nobody tuned on (sim/world_generator.hpp).
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/io/world_writer.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sim/world_generator.hpp"

namespace harmex::cli {

namespace {

struct WorldOptions {
  std::string world;
  std::vector<double> pose;  // x y z yaw pitch
  std::string out = "depth.png";
  bool mm16 = false;
  std::uint64_t seed = 0;
};

struct GenerateOptions {
  std::string kind;
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::vector<double> size;  // X Y Z
  std::string out;
  std::string set;
  std::string out_dir;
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

/// Rethrows a library InvalidArgument about `key` ("kind: expected ...") as one about the
/// flag that set it ("--kind: expected ...").
[[noreturn]] void rethrow_for_flag(const InvalidArgument& e, const std::string& key,
                                   const std::string& flag) {
  const std::string what = e.what();
  if (what.rfind(key, 0) == 0) throw InvalidArgument(flag + what.substr(key.size()));
  throw InvalidArgument(flag + ": " + what);
}

/// Writes one generated world, reads it back as `world check` does and prints one line.
void write_generated(const sim::WorldGenParams& params, const std::string& path) {
  const sim::WorldSpec spec = sim::generate_world(params);
  io::save_world(spec, path);
  const sim::WorldSpec loaded = io::load_world(path);
  const sim::World world(loaded);
  const sim::GroundTruth truth(world);
  std::cout << "wrote " << path << ": " << sim::to_string(params.kind) << ", seed " << params.seed
            << ", " << loaded.solids.size() << " boxes, " << truth.reachable_cells()
            << " reachable cells\n";
}

/// "rooms, maze, ..." from the library's list.
std::string kind_list() {
  std::string list;
  for (sim::WorldKind k : sim::world_kinds()) {
    list += (list.empty() ? "" : ", ") + std::string(sim::to_string(k));
  }
  return list;
}

/// --set S --out-dir DIR: every kind with each of the set's seeds, default sizes.
int run_generate_set(const GenerateOptions& o) {
  if (!o.kind.empty()) throw InvalidArgument("--kind: not with --set (a set holds every kind)");
  if (o.seed_given) throw InvalidArgument("--seed: not with --set (the set fixes the seeds)");
  if (!o.size.empty()) throw InvalidArgument("--size: not with --set (sets use the default sizes)");
  if (!o.out.empty())
    throw InvalidArgument("--out: not with --set; name the folder with --out-dir");
  if (o.out_dir.empty())
    throw InvalidArgument("--out-dir: expected the folder to write the set to");
  std::vector<std::uint64_t> seeds;
  try {
    seeds = sim::world_set_seeds(o.set);
  } catch (const InvalidArgument& e) {
    rethrow_for_flag(e, "set", "--set");
  }
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw IoError(o.out_dir + ": cannot create the folder (" + ec.message() + ")");
  for (sim::WorldKind kind : sim::world_kinds()) {
    for (std::uint64_t seed : seeds) {
      sim::WorldGenParams params;
      params.kind = kind;
      params.seed = seed;
      const std::string file = std::string(sim::to_string(kind)) + "-" + std::to_string(seed);
      write_generated(params, (std::filesystem::path(o.out_dir) / (file + ".yaml")).string());
    }
  }
  return 0;
}

/// --kind K --seed N [--size X Y Z] --out FILE: one world.
int run_generate_one(const GenerateOptions& o) {
  if (o.kind.empty()) {
    throw InvalidArgument("--kind: expected a world kind (" + kind_list() +
                          "), or --set tuning|test");
  }
  if (!o.out_dir.empty())
    throw InvalidArgument("--out-dir: only with --set; name the file with --out");
  if (!o.seed_given) throw InvalidArgument("--seed: expected the seed (a whole number >= 0)");
  if (o.out.empty()) throw InvalidArgument("--out: expected the world file to write (FILE.yaml)");
  sim::WorldGenParams params;
  try {
    params.kind = sim::parse_world_kind(o.kind);
  } catch (const InvalidArgument& e) {
    rethrow_for_flag(e, "kind", "--kind");
  }
  params.seed = o.seed;
  if (!o.size.empty()) params.size_m = Eigen::Vector3d(o.size[0], o.size[1], o.size[2]);
  try {
    params.validate();
  } catch (const InvalidArgument& e) {
    const std::string what = e.what();
    for (const auto& [key, flag] :
         {std::pair{"size_m.x", "--size X"}, std::pair{"size_m.y", "--size Y"},
          std::pair{"size_m.z", "--size Z"}}) {
      if (what.rfind(key, 0) == 0) rethrow_for_flag(e, key, flag);
    }
    rethrow_for_flag(e, "size_m", "--size");
  }
  write_generated(params, o.out);
  return 0;
}

}  // namespace

void add_world_command(CLI::App& app, int& exit_code) {
  CLI::App* world =
      app.add_subcommand("world", "Check a world file, render its camera view or generate worlds");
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

  auto gen = std::make_shared<GenerateOptions>();
  CLI::App* generate = world->add_subcommand(
      "generate", "Write procedural worlds: one (--kind, --seed) or a whole set (--set)");
  generate->add_option("--kind", gen->kind, "One world of this kind: " + kind_list());
  generate
      ->add_option("--seed", gen->seed, "The world's seed, a whole number >= 0 (with --kind)")
      // CLI11 would wrap -3 round to 2^64 - 3: refuse a sign before converting.
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.find_first_not_of("0123456789") == std::string::npos && !v.empty()
                       ? std::string()
                       : "expected a whole number >= 0, got '" + v + "'";
          },
          "N"))
      ->each([gen](const std::string&) { gen->seed_given = true; });
  generate->add_option("--size", gen->size, "The bounds' size X Y Z in m (0: the kind's default)")
      ->expected(3);
  generate->add_option("--out", gen->out, "The world file to write (with --kind)");
  generate->add_option("--set", gen->set,
                       "tuning (seeds 0-19) or test (seeds 1000-1019): every kind x seed");
  generate->add_option("--out-dir", gen->out_dir,
                       "The folder for a set's worlds, <kind>-<seed>.yaml (with --set)");
  generate->callback([gen, &exit_code] {
    exit_code = gen->set.empty() ? run_generate_one(*gen) : run_generate_set(*gen);
  });
}

}  // namespace harmex::cli
