// `harmex oracle`: the offline oracle on a shipped or given world (issue #18): the fewest
// views that see the surface, found on the true world, and the oracle's tour through them.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/oracle/oracle.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::cli {

namespace {

using Json = nlohmann::ordered_json;

struct OracleOptions {
  std::string world;
  std::vector<double> start;                 ///< --start X Y Z
  std::optional<double> yaw_deg, pitch_deg;  ///< --yaw, --pitch
  bool mode_2d = false;
  bool mode_3d = false;
  bool json = false;
  oracle::OracleParams params;
  bool no_start_scan = false;
};

/// The flags' values, checked here so that the message names the flag.
void check_options(const OracleOptions& o, const CLI::App& cmd) {
  const oracle::OracleParams& p = o.params;
  auto fail = [](const std::string& flag, const std::string& what) {
    throw InvalidArgument(flag + ": " + what);
  };
  if (cmd.count("--view-spacing") &&
      !(std::isfinite(p.candidates.view_spacing_m) && p.candidates.view_spacing_m > 0.0)) {
    fail("--view-spacing", "must be a number of metres > 0");
  }
  if (cmd.count("--coverage") &&
      !(p.cover.coverage_fraction > 0.0 && p.cover.coverage_fraction <= 1.0)) {
    fail("--coverage", "must be a fraction in (0, 1]");
  }
  if (cmd.count("--time-limit") &&
      !(std::isfinite(p.cover.time_limit_s) && p.cover.time_limit_s > 0.0)) {
    fail("--time-limit", "must be a number of seconds > 0");
  }
  if (cmd.count("--lp-time-limit") &&
      !(std::isfinite(p.cover.lp_time_limit_s) && p.cover.lp_time_limit_s > 0.0)) {
    fail("--lp-time-limit", "must be a number of seconds > 0");
  }
  if (cmd.count("--ray-stride") && p.visibility.ray_stride_px < 1) {
    fail("--ray-stride", "must be a whole number of pixels >= 1");
  }
  if (cmd.count("--yaw-step") &&
      !(std::isfinite(p.candidates.yaw_step_deg) && p.candidates.yaw_step_deg > 0.0 &&
        p.candidates.yaw_step_deg <= 360.0)) {
    fail("--yaw-step", "must be in (0, 360] degrees");
  }
  if (o.pitch_deg && !(std::isfinite(*o.pitch_deg) && std::abs(*o.pitch_deg) <= 90.0)) {
    fail("--pitch", "must be in [-90, 90] degrees");
  }
  if (o.yaw_deg && !std::isfinite(*o.yaw_deg)) fail("--yaw", "must be a number of degrees");
}

/// The world's start pose, or --start, --yaw and --pitch: inside the bounds, not in a solid
/// and in the free space reachable from the world's start (as `harmex explore` checks it).
sim::StartPose start_pose(const OracleOptions& o, const sim::World& world,
                          const sim::GroundTruth& truth) {
  sim::StartPose start = world.spec().start;
  if (o.yaw_deg) start.yaw_deg = *o.yaw_deg;
  if (o.pitch_deg) start.pitch_deg = *o.pitch_deg;
  if (o.start.empty()) return start;
  const Eigen::Vector3d p(o.start[0], o.start[1], o.start[2]);
  std::ostringstream at;
  at << "--start: (" << p.x() << ", " << p.y() << ", " << p.z() << ")";
  if (!p.allFinite() || !world.spec().bounds.contains(p)) {
    throw InvalidArgument(at.str() + " is outside the world's bounds");
  }
  if (world.is_inside_solid(p)) throw InvalidArgument(at.str() + " is inside a solid");
  if ((truth.flags(truth.index_of(p)) & sim::GroundTruth::kReachable) == 0) {
    throw InvalidArgument(at.str() + " is in free space not connected to the world's start");
  }
  start.position = p;
  return start;
}

Json number_or_null(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json oracle_json(const std::string& world_file, const sim::WorldSpec& spec,
                 const sim::StartPose& start, const oracle::OracleParams& p,
                 const oracle::OracleResult& r) {
  Json j;
  j["world"] = spec.name;
  j["world_file"] = world_file;
  j["mode"] = spec.mode_2d ? "2d" : "3d";
  j["start"] = {{"x", start.position.x()},
                {"y", start.position.y()},
                {"z", start.position.z()},
                {"yaw_deg", start.yaw_deg},
                {"pitch_deg", spec.mode_2d ? 0.0 : start.pitch_deg}};
  j["view_spacing_m"] = p.candidates.view_spacing_m;
  j["ray_stride_px"] = p.visibility.ray_stride_px;
  j["coverage_fraction"] = p.cover.coverage_fraction;
  j["time_limit_s"] = p.cover.time_limit_s;
  j["lp_time_limit_s"] = p.cover.lp_time_limit_s;
  j["candidate_positions"] = r.candidate_positions;
  j["candidates"] = r.candidates;
  j["candidates_seeing"] = r.candidates_seeing;
  j["candidates_undominated"] = r.cover.columns;
  j["surface_cells"] = r.surface_cells;
  j["unobservable_cells"] = r.unobservable_cells;
  j["observable_cells"] = r.observable_cells;
  j["start_scan_cells"] = r.start_scan_cells;
  j["covered_cells"] = r.covered_cells;
  j["views"] = r.cover.chosen.size();
  j["lp_bound_views"] = number_or_null(r.cover.lp_bound);
  j["lower_bound_views"] = number_or_null(r.cover.lower_bound);
  j["greedy_views"] = r.cover.greedy_views;
  j["rounding_views"] = r.cover.rounding_views;
  j["ilp_status"] = oracle::to_string(r.cover.status);
  j["ilp_gap"] = number_or_null(r.cover.gap);
  j["lp_columns"] = r.cover.lp_columns;
  j["ilp_columns"] = r.cover.ilp_columns;
  j["ilp_rows"] = r.cover.rows;
  j["ilp_nonzeros"] = r.cover.nonzeros;
  j["ilp_message"] = r.cover.message;
  j["tour_length_m"] = r.tour_length_m;
  j["tour_lower_bound_m"] = r.tour_lower_bound_m;
  j["nearest_neighbour_length_m"] = r.nearest_neighbour_length_m;
  Json tour = Json::array();
  for (const oracle::OracleView& v : r.views) {
    tour.push_back({{"x", v.pose.position_m.x()},
                    {"y", v.pose.position_m.y()},
                    {"z", v.pose.position_m.z()},
                    {"yaw", v.pose.yaw_deg},
                    {"pitch", v.pose.pitch_deg},
                    {"cells_seen", v.cells_seen},
                    {"new_cells", v.new_cells},
                    {"path_m", v.path_m}});
  }
  j["tour"] = tour;
  j["rays_cast"] = r.rays_cast;
  j["time_s"] = r.time.total_s;
  j["times_s"] = {{"candidates", r.time.candidates_s},
                  {"visibility", r.time.visibility_s},
                  {"cover", r.time.cover_s},
                  {"tour", r.time.tour_s}};
  return j;
}

void print_summary(std::ostream& out, const sim::WorldSpec& spec, const sim::StartPose& start,
                   const oracle::OracleParams& p, const oracle::OracleResult& r) {
  const oracle::CoverResult& c = r.cover;
  auto pct = [](std::size_t a, std::size_t b) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(2) << (b == 0 ? 100.0 : 100.0 * double(a) / double(b))
      << " %";
    return s.str();
  };
  out << std::fixed << std::setprecision(2);
  out << "oracle on " << spec.name << " (" << (spec.mode_2d ? "2d" : "3d") << "), start ("
      << start.position.x() << ", " << start.position.y() << ", " << start.position.z() << "), yaw "
      << start.yaw_deg << "\n";
  out << "candidates   " << r.candidates << " views at " << r.candidate_positions
      << " positions (spacing " << p.candidates.view_spacing_m << " m); " << r.candidates_seeing
      << " see surface, " << c.columns << " undominated; " << r.rays_cast << " rays (stride "
      << p.visibility.ray_stride_px << " px)\n";
  out << "surface      " << r.surface_cells << " cells; " << r.unobservable_cells
      << " unobservable by any candidate (left out); " << r.observable_cells
      << " observable; the start scan sees " << r.start_scan_cells << "\n";
  out << "cover        " << c.chosen.size() << " views"
      << (p.start_scan ? " after the start scan" : "") << ", covering " << r.covered_cells << " of "
      << r.observable_cells << " (" << pct(r.covered_cells, r.observable_cells) << "; asked "
      << p.cover.coverage_fraction * 100.0 << " %)\n";
  out << "             ILP " << oracle::to_string(c.status) << ", LP bound " << c.lp_bound
      << " views, proven >= " << c.lower_bound << ", gap " << c.gap * 100.0 << " %, greedy "
      << c.greedy_views << ", LP rounding " << c.rounding_views << "\n"
      << "             " << c.message << "; " << c.rows << " rows, the LP's last master "
      << c.lp_columns << " columns, the ILP " << c.ilp_columns << " columns\n";
  out << "tour         " << r.tour_length_m << " m (nearest neighbour "
      << r.nearest_neighbour_length_m << " m); lower bound " << r.tour_lower_bound_m
      << " m (spanning tree over the start and the views' cells)\n";
  out << "time         " << r.time.total_s << " s (candidates " << r.time.candidates_s
      << ", visibility " << r.time.visibility_s << ", cover " << r.time.cover_s << ", tour "
      << r.time.tour_s << ")\n";
  out << "views in tour order:\n";
  out << "     #        x        y        z     yaw   pitch   seen    new   path m\n";
  std::size_t k = 0;
  for (const oracle::OracleView& v : r.views) {
    out << std::setw(6) << ++k << std::setw(9) << v.pose.position_m.x() << std::setw(9)
        << v.pose.position_m.y() << std::setw(9) << v.pose.position_m.z() << std::setw(8)
        << std::setprecision(0) << v.pose.yaw_deg << std::setw(8) << v.pose.pitch_deg
        << std::setw(7) << v.cells_seen << std::setw(7) << v.new_cells << std::setprecision(2)
        << std::setw(9) << v.path_m << "\n";
  }
}

int run_oracle_command(OracleOptions o, const CLI::App& cmd) {
  check_options(o, cmd);
  o.params.start_scan = !o.no_start_scan;
  const std::string world_file = resolve_world(o.world);
  sim::WorldSpec spec = io::load_world(world_file);
  if (o.mode_2d) spec.mode_2d = true;
  if (o.mode_3d) spec.mode_2d = false;
  const sim::World world = sim::World::build(spec);
  const sim::GroundTruth truth(world);
  const sim::StartPose start = start_pose(o, world, truth);
  const oracle::OracleResult r = oracle::run_oracle(world, truth, start, o.params);
  if (o.json) {
    std::cout << oracle_json(world_file, spec, start, o.params, r).dump() << "\n";
  } else {
    print_summary(std::cout, spec, start, o.params, r);
  }
  return 0;
}

}  // namespace

void add_oracle_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<OracleOptions>();
  CLI::App* cmd = app.add_subcommand(
      "oracle",
      "The offline oracle on the true world: the fewest views that see the surface (an "
      "integer programme, Cbc) and the shortest tour through them");
  cmd->add_option("--world", o->world, "World file, or the name of a shipped world")->required();
  cmd->add_option("--start", o->start, "Start position X Y Z (m; default: the world's)")
      ->expected(3);
  cmd->add_option("--yaw", o->yaw_deg, "Start yaw (deg; default: the world's)");
  cmd->add_option("--pitch", o->pitch_deg, "Start pitch (deg; default: the world's)");
  auto* flag_2d = cmd->add_flag("--2d", o->mode_2d, "The horizontal plane of the start only");
  cmd->add_flag("--3d", o->mode_3d, "In 3D even if the world file says mode: 2d")
      ->excludes(flag_2d);
  cmd->add_flag("--json", o->json, "Print one JSON object");
  cmd->add_option("--view-spacing", o->params.candidates.view_spacing_m,
                  "Lattice spacing of the candidate positions (m)")
      ->capture_default_str();
  cmd->add_option("--yaw-step", o->params.candidates.yaw_step_deg,
                  "Yaw step of the candidate views (deg)")
      ->capture_default_str();
  cmd->add_option("--coverage", o->params.cover.coverage_fraction,
                  "Share of the observable surface to see, in (0, 1]")
      ->capture_default_str();
  cmd->add_option("--time-limit", o->params.cover.time_limit_s,
                  "The set cover's time limit (CPU s); a stopped solve reports its gap")
      ->capture_default_str();
  cmd->add_option("--lp-time-limit", o->params.cover.lp_time_limit_s,
                  "The LP relaxation's time limit (CPU s); stopped, it reports Farley's bound")
      ->capture_default_str();
  cmd->add_option("--max-ilp-nonzeros", o->params.cover.max_ilp_nonzeros,
                  "The largest integer programme, in matrix entries (0: no limit); beyond it, "
                  "the views of least reduced cost, and no proof")
      ->capture_default_str();
  cmd->add_option("--ray-stride", o->params.visibility.ray_stride_px,
                  "Cast every k-th pixel's ray in u and v (1: every pixel)")
      ->capture_default_str();
  cmd->add_option("--threads", o->params.visibility.threads,
                  "Threads casting the views (0: all cores)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-start-scan", o->no_start_scan,
                "Do not count what the scan at the start pose sees");
  cmd->callback([o, cmd, &exit_code] { exit_code = run_oracle_command(*o, *cmd); });
}

}  // namespace harmex::cli
