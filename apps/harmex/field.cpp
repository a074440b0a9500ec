// `harmex field`: solve the harmonic field (paper section IV) on a real OctoMap and follow the
// streamline of max flow from a sensor position to a frontier; print what the solver did.
#include <Eigen/Core>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/field/solve.hpp"
#include "harmex/io/config.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/plan/harmonic_plan.hpp"

namespace harmex::cli {

namespace {

using Json = nlohmann::ordered_json;

struct FieldOptions {
  std::string map;
  std::vector<double> sensor;  // x y z
  std::vector<double> bounds;  // x0 y0 z0 x1 y1 z1
  int coarsen = 0;
  std::string solver = "multigrid";
  double tol = 1e-6;
  int threads = 0;
  bool json = false;
  SettingsOptions settings;  ///< --config, --set: the harmonic planner's solver and streamline
};

/// The solve's settings: SolverParams' defaults (tolerance 1e-6, field's --tol default, not
/// the planner's 1e-10), then --config, --set, then --solver, --tol and --threads if given.
io::RunConfig field_config(const FieldOptions& o, const CLI::App& cmd) {
  io::RunConfig c;
  c.planners.harmonic.solver = field::SolverParams{};
  // field uses these keys: a --set outside them is an error; a --config file's other
  // sections are checked but unused, so that one file serves explore and field.
  apply_settings_options(o.settings, c,
                         {"planners.harmonic.solver", "planners.harmonic.streamline"});
  field::SolverParams& sp = c.planners.harmonic.solver;
  if (cmd.count("--solver") > 0) sp.type = field::parse_solver_type(o.solver);
  if (cmd.count("--tol") > 0) sp.tolerance = o.tol;
  if (cmd.count("--threads") > 0) sp.threads = o.threads;
  sp.validate();
  return c;
}

Json vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

/// What the solve and the streamline did, as `--json` prints it.
Json field_json(const std::string& map_file, const map::DenseGrid& grid, const map::CellIndex& cell,
                const plan::HarmonicPlan& plan) {
  const field::SolveSummary& s = plan.summary;
  const plan::Streamline& sl = plan.streamline;
  Json j;
  j["map"] = map_file;
  j["grid"] = Json::array({grid.nx(), grid.ny(), grid.nz()});
  j["resolution_m"] = grid.cell_m();
  j["origin_m"] = vec(grid.origin_m());
  j["sensor_cell"] = Json::array({cell.x(), cell.y(), cell.z()});
  j["domain_cells"] = s.domain_cells;
  j["interior_cells"] = s.interior_cells;
  j["frontier_cells"] = s.frontier_cells;
  j["cut_off_free_cells"] = s.cut_off_free_cells;
  j["solver"] = field::to_string(s.solver);
  j["status"] = field::to_string(s.status);
  j["stop_rule"] = field::to_string(s.stop_rule);
  j["iterations"] = s.iterations;
  j["work_units"] = s.work_units;
  j["setup_work_units"] = s.setup_work_units;
  j["voxel_updates"] = s.voxel_updates;
  j["levels"] = s.levels;
  j["threads"] = s.threads;
  j["time_s"] = s.time_s;
  j["setup_time_s"] = s.setup_time_s;
  j["relative_residual"] = s.relative_residual;
  j["max_relative_change"] = s.max_relative_change;
  j["solves"] = plan.solves;
  Json js;
  js["status"] = plan::to_string(sl.status);
  js["reached_frontier"] = sl.reached_frontier;
  js["length_m"] = sl.length_m;
  js["points"] = sl.points.size();
  js["end"] = vec(sl.points.back());
  js["end_view_direction"] = vec(sl.end_view_direction);
  js["target_cell"] = Json::array({sl.target_cell.x(), sl.target_cell.y(), sl.target_cell.z()});
  js["fallbacks"] = plan.total_fallbacks;
  js["corner_turns"] = sl.corner_turns;
  j["streamline"] = js;
  return j;
}

int run_field(const FieldOptions& o, const CLI::App& cmd) {
  const Eigen::Vector3d sensor(o.sensor[0], o.sensor[1], o.sensor[2]);
  if (!sensor.allFinite()) throw InvalidArgument("field: --sensor has a NaN");
  map::GridParams gp;
  gp.coarsen_levels = o.coarsen;
  if (!o.bounds.empty()) {
    gp.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(o.bounds[0], o.bounds[1], o.bounds[2]),
                                    Eigen::Vector3d(o.bounds[3], o.bounds[4], o.bounds[5]));
  }
  const io::RunConfig config = field_config(o, cmd);

  const map::OccupancyMap m = map::OccupancyMap::load(o.map);
  const map::DenseGrid grid = map::extract_grid(m, gp);
  const auto cell = grid.cell_of(sensor);
  if (!cell) {
    std::ostringstream s;
    s << "field: --sensor " << sensor.transpose() << " is outside the map's grid (box "
      << grid.box().min().transpose() << " to " << grid.box().max().transpose() << ")";
    throw InvalidArgument(s.str());
  }
  if (grid.state(*cell) != map::CellState::kFree) {
    throw InvalidArgument("field: --sensor lies in " +
                          std::string(map::to_string(grid.state(*cell))) +
                          " space; it must be in a free cell");
  }
  const plan::HarmonicPlan plan = plan::plan_harmonic_path(
      grid, sensor, config.planners.harmonic.solver, config.planners.harmonic.streamline);
  const field::SolveSummary& s = plan.summary;
  const plan::Streamline& sl = plan.streamline;
  if (o.json) {
    std::cout << field_json(o.map, grid, *cell, plan).dump() << "\n";
  } else {
    std::cout << "grid " << grid.nx() << " x " << grid.ny() << " x " << grid.nz() << " cells of "
              << grid.cell_m() << " m; domain " << s.domain_cells << " cells (" << s.frontier_cells
              << " frontier, " << s.cut_off_free_cells << " free cells cut off)\n"
              << field::to_string(s.solver) << ": " << field::to_string(s.status) << ", "
              << s.iterations << " iterations, " << s.work_units << " work units, " << s.time_s
              << " s, relative residual " << s.relative_residual << ", max relative change "
              << s.max_relative_change << "\n"
              << "streamline: " << plan::to_string(sl.status) << ", " << sl.length_m << " m to "
              << sl.points.back().transpose() << ", looking " << sl.end_view_direction.transpose()
              << ", " << plan.total_fallbacks << " fallbacks\n";
  }
  const bool ok = sl.reached_frontier || sl.status == plan::StreamlineStatus::kNoFrontier;
  return ok ? 0 : 1;
}

}  // namespace

void add_field_command(CLI::App& app, int& exit_code) {
  auto o = std::make_shared<FieldOptions>();
  CLI::App* cmd = app.add_subcommand(
      "field", "Solve the harmonic field on an OctoMap and follow the streamline to a frontier");
  cmd->add_option("--map", o->map, "OctoMap file (.bt or .ot)")->required();
  cmd->add_option("--sensor", o->sensor, "Sensor position X Y Z (m), in free space")
      ->expected(3)
      ->required();
  cmd->add_option("--bounds", o->bounds, "Grid box X0 Y0 Z0 X1 Y1 Z1 (m); default: the map's")
      ->expected(6);
  cmd->add_option("--coarsen", o->coarsen, "Grid cell = resolution x 2^K")->capture_default_str();
  cmd->add_option("--solver", o->solver, "gauss-seidel, sor or multigrid")
      ->check(CLI::IsMember({"gauss-seidel", "sor", "multigrid"}))
      ->capture_default_str();
  cmd->add_option("--tol", o->tol, "Relative residual target (sor, multigrid)")
      ->capture_default_str();
  cmd->add_option("--threads", o->threads, "OpenMP threads (0: default)")->capture_default_str();
  cmd->add_flag("--json", o->json, "Print one JSON object");
  add_settings_options(*cmd, o->settings);
  cmd->callback([o, cmd, &exit_code] { exit_code = run_field(*o, *cmd); });
}

}  // namespace harmex::cli
