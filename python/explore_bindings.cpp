// harmex Python module, explore part: the paper's loop on a simulated world
// (io::SimulatedRun, as `harmex explore` runs it) with a C++ planner by name or a planner
// written in Python, and what the run measured. The loop runs without the GIL; a Python
// planner, a progress callback and the check for Ctrl-C take it back for their call.
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/data_dirs.hpp"
#include "harmex/io/run_folder.hpp"
#include "harmex/io/simulated_run.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/plan/astar.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/plan/nearest_frontier_planner.hpp"
#include "harmex/plan/path_utils.hpp"
#include "sim_world.hpp"

namespace harmex::python {

std::vector<std::string> plan_names() { return plan::planner_names(); }

namespace {

using namespace pybind11::literals;
using map::CellIndex;
using map::DenseGrid;

/// What a Python planner is given at each plan: the planning grid and the sensor, with the
/// frontier cells its free space reaches (the cases every grid planner shares, plan::
/// begin_plan, are decided before: a sensor on a frontier cell looks into it, no reachable
/// frontier ends the run).
struct PyPlanRequest {
  std::shared_ptr<const DenseGrid> grid;
  Eigen::Vector3d sensor_position;
  CellIndex sensor_cell;
  double yaw_deg = 0.0;
  double pitch_deg = 0.0;
  std::vector<std::uint8_t> reachable;
  std::vector<CellIndex> frontier;  ///< reachable frontier cells, linear order
};

/// The path A* finds from the sensor's cell to `goal`, as waypoints from the sensor's exact
/// position; nullopt if there is none.
std::optional<std::vector<Eigen::Vector3d>> path_to(const PyPlanRequest& r, const CellIndex& goal,
                                                    std::uint64_t* expansions = nullptr) {
  const plan::AStarResult a = plan::astar(*r.grid, r.sensor_cell, goal);
  if (expansions != nullptr) *expansions = a.expansions;
  if (!a.found()) return std::nullopt;
  return plan::waypoints(*r.grid, a.cells, r.sensor_position);
}

/// A plan::Planner that asks a Python callable where to go. It returns a target cell (3
/// integers: the planner goes there by A* and looks into its unknown side), a path ((N, 3)
/// floats from the sensor, every segment in free cells), or None (no target: the run ends
/// with unreachable_frontiers).
class PythonPlanner : public plan::Planner {
 public:
  PythonPlanner(py::object fn, std::string name) : fn_(std::move(fn)), name_(std::move(name)) {}
  // The callable is released under the GIL.
  ~PythonPlanner() override {
    py::gil_scoped_acquire gil;
    fn_ = py::object();
  }
  PythonPlanner(const PythonPlanner&) = delete;
  PythonPlanner& operator=(const PythonPlanner&) = delete;

  std::string name() const override { return name_; }

  plan::PlanResult plan(const plan::PlanRequest& request) override {
    const auto t0 = std::chrono::steady_clock::now();
    plan::PlanningStart ps = plan::begin_plan(request, name_);
    if (ps.done) return *ps.done;
    PyPlanRequest r;
    r.grid = std::make_shared<const DenseGrid>(request.grid);
    r.sensor_position = request.sensor_position;
    r.sensor_cell = ps.cell;
    r.yaw_deg = request.sensor_yaw_deg;
    r.pitch_deg = request.sensor_pitch_deg;
    r.reachable = ps.free_space.reachable;
    for (std::size_t i = 0; i < request.grid.size(); ++i) {
      if (ps.free_space.reachable_frontier(i)) r.frontier.push_back(request.grid.unlinear(i));
    }
    plan::PlanResult result;
    {
      py::gil_scoped_acquire gil;
      const py::object out = fn_(r);
      result = interpret(r, out);
    }
    result.plan_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return result;
  }

 private:
  [[noreturn]] void refuse(const std::string& why) const {
    throw InvalidArgument("python planner '" + name_ + "': " + why);
  }

  plan::PlanResult interpret(const PyPlanRequest& r, const py::object& out) const {
    const DenseGrid& grid = *r.grid;
    plan::PlanResult result;
    if (out.is_none()) {
      result.status = plan::PlanStatus::kUnreachable;
      result.message = "python planner '" + name_ + "' chose no target";
      return result;
    }
    const py::array a = py::array::ensure(out);
    if (!a) refuse("expected a target cell (3 integers), a path ((N, 3) floats) or None");
    const char kind = a.dtype().kind();
    if ((kind == 'i' || kind == 'u') && a.ndim() == 1 && a.shape(0) == 3) {
      const CellIndex goal = to_cell(a, "target");
      if (!grid.contains(goal) || r.reachable[grid.linear(goal)] == 0) {
        std::ostringstream s;
        s << "target cell (" << goal.x() << ", " << goal.y() << ", " << goal.z()
          << ") is not a free cell reachable from the sensor";
        refuse(s.str());
      }
      std::uint64_t expansions = 0;
      auto path = path_to(r, goal, &expansions);
      result.search_expansions = expansions;
      result.planning_ops = expansions;
      if (!path) refuse("A* found no path to the target cell");
      result.path = std::move(*path);
      result.target = goal;
      result.ends_in_target = true;
      result.goal_view_direction = plan::NearestFrontierPlanner::view_direction(grid, goal);
      result.status = plan::PlanStatus::kPath;
      result.message = "python planner: target cell";
      return result;
    }
    if (kind != 'f' || a.ndim() != 2 || a.shape(1) != 3 || a.shape(0) < 1) {
      refuse(
          "expected a target cell (3 integers), a path ((N, 3) floats) or None, got an array "
          "of shape " +
          shape_text(a) + " and dtype kind '" + std::string(1, kind) + "'");
    }
    std::vector<Eigen::Vector3d> path = to_points(a, "path");
    // The path starts where the sensor is.
    if ((path.front() - r.sensor_position).norm() > 1e-9)
      path.insert(path.begin(), r.sensor_position);
    std::string why;
    if (!plan::path_is_free(grid, path, &why)) refuse("the path leaves free space: " + why);
    const std::optional<CellIndex> end = grid.cell_of(path.back());
    if (end && map::is_frontier(grid, *end)) {
      result.target = *end;
      result.ends_in_target = true;
      result.goal_view_direction = plan::NearestFrontierPlanner::view_direction(grid, *end);
    } else if (path.size() > 1 && (path.back() - path[path.size() - 2]).norm() > 1e-9) {
      result.goal_view_direction = (path.back() - path[path.size() - 2]).normalized();
    }
    result.path = std::move(path);
    result.status = plan::PlanStatus::kPath;
    result.message = "python planner: path";
    return result;
  }

  py::object fn_;
  std::string name_;
};

/// A finished run: what it measured and what it was.
struct PyExploration {
  io::RunInfo info;
  io::RunConfig config;
  explore::ExplorationResult result;
};

py::object json_object(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

PyExploration run_explore(const py::object& world_arg, const py::object& planner,
                          const std::string& planner_name, std::uint64_t seed,
                          const std::vector<std::string>& settings, const std::string& preset,
                          const std::string& config_file, const std::string& sensor,
                          const std::string& pose, const py::object& start,
                          const std::optional<double>& yaw_deg,
                          const std::optional<double>& pitch_deg, const py::object& progress) {
  // The world: a World (its loaded spec) or a file or shipped world's name.
  sim::WorldSpec spec;
  std::string world_file;
  if (py::isinstance<PyWorld>(world_arg)) {
    const PyWorld& w = world_arg.cast<const PyWorld&>();
    spec = w.spec;
    world_file = w.file;
  } else {
    world_file = io::resolve_world(path_text(world_arg, "world"));
    spec = io::load_world(world_file);
  }
  // The settings as `harmex explore` layers them: the defaults, the world's, the preset, the
  // file, then each setting.
  io::RunConfig config;
  io::apply_world(config, spec);
  if (!preset.empty()) io::apply_config_file(config, io::resolve_preset(preset));
  if (!config_file.empty()) io::apply_config_file(config, config_file);
  io::apply_settings(config, settings, "settings");
  config.validate();

  std::unique_ptr<plan::Planner> cxx_planner;
  std::unique_ptr<PythonPlanner> py_planner;
  std::string name = planner_name;
  const bool by_name = py::isinstance<py::str>(planner);
  if (by_name) name = planner.cast<std::string>();
  std::optional<Eigen::Vector3d> start_position;
  if (!start.is_none()) start_position = to_vector3(start, "start");

  PyExploration out;
  out.config = config;
  {
    std::optional<io::SimulatedRun> run;
    {
      py::gil_scoped_release release;
      run.emplace(spec, config, io::RunSetup{name, seed, sensor, pose});
      run->set_start(start_position, yaw_deg, pitch_deg, "start");
      if (by_name) cxx_planner = plan::make_planner(name, run->planner_config(), config.planners);
    }
    if (!by_name) py_planner = std::make_unique<PythonPlanner>(planner, name);
    plan::Planner& p = by_name ? *cxx_planner : static_cast<plan::Planner&>(*py_planner);

    explore::ProgressCallback on_progress;
    if (!progress.is_none()) {
      on_progress = [&progress](const explore::ExplorationResult& r) {
        py::gil_scoped_acquire gil;
        progress(py::dict("scans"_a = r.scans, "path_length_m"_a = r.path_length_m,
                          "frontier_cells_left"_a = r.frontier_cells_left,
                          "explored_surface_fraction"_a = r.explored_surface_fraction,
                          "explored_volume_fraction"_a = r.explored_volume_fraction,
                          "time_s"_a = r.time_s.total));
      };
    }
    // Ctrl-C: Python's handler runs at the check between scans and raises KeyboardInterrupt
    // there; the run stops, and the exception, kept aside meanwhile (no Python call may run
    // with it set), is raised once the loop is done.
    std::shared_ptr<py::error_already_set> interrupted;
    const auto stop = [&interrupted] {
      if (interrupted) return true;
      py::gil_scoped_acquire gil;
      if (PyErr_CheckSignals() != 0) interrupted = std::make_shared<py::error_already_set>();
      return interrupted != nullptr;
    };
    {
      py::gil_scoped_release release;
      out.result = run->run(p, on_progress, stop);
      out.info = run->info(world_file);
    }
    if (interrupted) throw *interrupted;
  }
  return out;
}

void write_folder(const PyExploration& e, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError(dir + ": cannot create the run folder: " + ec.message());
  io::save_config(dir + "/config.yaml", e.config);
  io::write_run_folder(dir, e.info, e.result);
}

}  // namespace

void init_explore(py::module_& m) {
  py::class_<PyPlanRequest>(m, "PlanRequest",
                            "What a Python planner sees at each plan: the planning grid (obstacles "
                            "inflated, given-up frontiers walled off) and the sensor.")
      .def_property_readonly(
          "grid", [](const PyPlanRequest& r) { return DenseGrid(*r.grid); },
          "The planning grid (a DenseGrid copy).")
      .def_property_readonly(
          "states", [](const PyPlanRequest& r) { return states_array(*r.grid); },
          "grid.states: (nx, ny, nz) uint8.")
      .def_property_readonly(
          "reachable", [](const PyPlanRequest& r) { return mask_array(*r.grid, r.reachable); },
          "(nx, ny, nz) bool: the free cells connected to the sensor's cell.")
      .def_property_readonly(
          "frontier", [](const PyPlanRequest& r) { return cells_array(r.frontier); },
          "The frontier cells the sensor's free space reaches, (N, 3) int32 "
          "(N >= 1).")
      .def_property_readonly(
          "frontier_centers",
          [](const PyPlanRequest& r) {
            std::vector<Eigen::Vector3d> c;
            for (const CellIndex& f : r.frontier) c.push_back(r.grid->center(f));
            return points_array(c);
          },
          "Their centres, (N, 3) metres.")
      .def_property_readonly("sensor_position",
                             [](const PyPlanRequest& r) { return vector_array(r.sensor_position); })
      .def_property_readonly("sensor_cell",
                             [](const PyPlanRequest& r) {
                               return py::make_tuple(r.sensor_cell.x(), r.sensor_cell.y(),
                                                     r.sensor_cell.z());
                             })
      .def_readonly("yaw_deg", &PyPlanRequest::yaw_deg)
      .def_readonly("pitch_deg", &PyPlanRequest::pitch_deg)
      .def_property_readonly(
          "origin_m", [](const PyPlanRequest& r) { return vector_array(r.grid->origin_m()); })
      .def_property_readonly("cell_m", [](const PyPlanRequest& r) { return r.grid->cell_m(); })
      .def(
          "center",
          [](const PyPlanRequest& r, const py::handle& c) {
            return vector_array(r.grid->center(to_cell(c, "cell")));
          },
          "cell"_a)
      .def(
          "path_to",
          [](const PyPlanRequest& r, const py::handle& cell) -> py::object {
            const auto path = path_to(r, to_cell(cell, "cell"));
            if (!path) return py::none();
            return points_array(*path);
          },
          "cell"_a,
          "A* from the sensor to a cell: waypoints (N, 3) from the sensor's position, or None.");

  py::class_<PyExploration>(m, "Exploration", "A finished exploration run.")
      .def_property_readonly(
          "metrics",
          [](const PyExploration& e) { return json_object(io::metrics_json(e.info, e.result)); },
          "The run's metrics.json as a dict (the same keys).")
      .def_property_readonly(
          "path",
          [](const PyExploration& e) {
            std::vector<Eigen::Vector3d> p;
            for (const explore::PathPose& q : e.result.path) p.push_back(q.position);
            return points_array(p);
          },
          "The travelled path, (N, 3) metres: every pose the camera was moved to.")
      .def_property_readonly(
          "scan_positions",
          [](const PyExploration& e) {
            std::vector<Eigen::Vector3d> p;
            for (const explore::PathPose& q : e.result.path) {
              if (q.scan) p.push_back(q.position);
            }
            return points_array(p);
          },
          "Where the scans were taken, (M, 3).")
      .def_property_readonly(
          "termination",
          [](const PyExploration& e) { return explore::to_string(e.result.termination); })
      .def_property_readonly(
          "map", [](const PyExploration& e) { return e.result.map; },
          "The final occupancy map (a copy).")
      .def_property_readonly(
          "config", [](const PyExploration& e) { return io::dump_config(e.config); },
          "The settings used, as a settings file (config.yaml).")
      .def(
          "write",
          [](const PyExploration& e, const py::handle& dir) {
            write_folder(e, path_text(dir, "dir"));
          },
          "dir"_a,
          "Writes the run folder as `harmex explore --out` does (metrics.json, path.csv, "
          "trace.csv, map.bt, cloud.ply, scans.bin, config.yaml).")
      .def("__repr__", [](const PyExploration& e) {
        std::ostringstream s;
        s << "Exploration(world='" << e.info.world << "', planner='" << e.info.planner
          << "', termination='" << explore::to_string(e.result.termination)
          << "', scans=" << e.result.scans << ", path_length_m=" << e.result.path_length_m << ")";
        return s.str();
      });

  m.def("_explore", &run_explore, "world"_a, "planner"_a, "planner_name"_a, "seed"_a, "settings"_a,
        "preset"_a, "config"_a, "sensor"_a, "pose"_a, "start"_a, "yaw_deg"_a, "pitch_deg"_a,
        "progress"_a);
}

}  // namespace harmex::python
