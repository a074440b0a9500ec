// harmex Python module, field part: one planning step of the harmonic planner (paper
// section IV), the solve of Laplace's equation over a grid's free space and the streamline
// of max flow from the sensor (plan::plan_harmonic_path), with phi as an array.
#include <pybind11/stl.h>

#include <limits>

#include "bindings.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/config.hpp"
#include "harmex/plan/harmonic_plan.hpp"

namespace harmex::python {

namespace {

using namespace pybind11::literals;

/// The harmonic planner's solver and streamline settings, with `settings` ({"solver.tolerance":
/// 1e-8, "streamline.tracer": "gradient"}: the planners.harmonic keys of a settings file)
/// applied over the planner's defaults.
plan::HarmonicPlannerParams harmonic_params(const py::object& settings) {
  io::RunConfig c;
  if (!settings.is_none()) {
    std::vector<std::string> kv;
    for (const auto item : settings.cast<py::dict>()) {
      kv.push_back("planners.harmonic." + item.first.cast<std::string>() + "=" +
                   setting_text(item.second));
    }
    io::apply_settings(c, kv, "settings",
                       {"planners.harmonic.solver", "planners.harmonic.streamline"});
  }
  return c.planners.harmonic;
}

py::dict summary_dict(const field::SolveSummary& s) {
  return py::dict("status"_a = field::to_string(s.status), "message"_a = s.message,
                  "solver"_a = field::to_string(s.solver), "iterations"_a = s.iterations,
                  "work_units"_a = s.work_units, "voxel_updates"_a = s.voxel_updates,
                  "time_s"_a = s.time_s, "relative_residual"_a = s.relative_residual,
                  "max_relative_change"_a = s.max_relative_change,
                  "domain_cells"_a = s.domain_cells, "interior_cells"_a = s.interior_cells,
                  "frontier_cells"_a = s.frontier_cells, "levels"_a = s.levels);
}

}  // namespace

void init_field(py::module_& m) {
  m.attr("ROLE_WALL") = static_cast<int>(field::CellRole::kWall);
  m.attr("ROLE_UNKNOWN") = static_cast<int>(field::CellRole::kUnknown);
  m.attr("ROLE_INTERIOR") = static_cast<int>(field::CellRole::kInterior);
  m.attr("ROLE_FRONTIER") = static_cast<int>(field::CellRole::kFrontier);
  m.attr("ROLE_SOURCE") = static_cast<int>(field::CellRole::kSource);

  py::class_<plan::HarmonicPlan>(m, "HarmonicPlan",
                                 "The harmonic field solved for a grid and sensor, and the "
                                 "streamline of max flow from the sensor.")
      .def_property_readonly(
          "phi",
          [](const plan::HarmonicPlan& p) {
            const field::HarmonicField& f = p.field;
            py::array_t<double, py::array::f_style> a({static_cast<py::ssize_t>(f.nx()),
                                                       static_cast<py::ssize_t>(f.ny()),
                                                       static_cast<py::ssize_t>(f.nz())});
            double* out = a.mutable_data();
            for (std::size_t i = 0; i < f.size(); ++i) {
              out[i] =
                  field::in_domain(f.role(i)) ? f.phi(i) : std::numeric_limits<double>::quiet_NaN();
            }
            return a;
          },
          "phi over the grid, (nx, ny, nz) float64: 1 at the sensor cell, 0 at frontier cells "
          "of the sensor's free space, NaN outside the domain (walls, unknown, other free "
          "components).")
      .def_property_readonly(
          "roles",
          [](const plan::HarmonicPlan& p) {
            const field::HarmonicField& f = p.field;
            py::array_t<std::uint8_t, py::array::f_style> a({static_cast<py::ssize_t>(f.nx()),
                                                             static_cast<py::ssize_t>(f.ny()),
                                                             static_cast<py::ssize_t>(f.nz())});
            std::uint8_t* out = a.mutable_data();
            for (std::size_t i = 0; i < f.size(); ++i)
              out[i] = static_cast<std::uint8_t>(f.role(i));
            return a;
          },
          "Each cell's part in the problem, (nx, ny, nz) uint8: ROLE_WALL, ROLE_UNKNOWN, "
          "ROLE_INTERIOR, ROLE_FRONTIER, ROLE_SOURCE.")
      .def_property_readonly(
          "streamline",
          [](const plan::HarmonicPlan& p) { return points_array(p.streamline.points); },
          "The streamline's points from the sensor to the frontier cell it reaches, (N, 3).")
      .def_property_readonly(
          "streamline_cells",
          [](const plan::HarmonicPlan& p) { return cells_array(p.streamline.cells); },
          "The cells the flux streamline passes, in order, (M, 3) int32 (the last the target).")
      .def_property_readonly(
          "status",
          [](const plan::HarmonicPlan& p) { return plan::to_string(p.streamline.status); },
          "The streamline's status: reached-frontier, no-frontier, stalled or max-steps.")
      .def_property_readonly(
          "reached_frontier",
          [](const plan::HarmonicPlan& p) { return p.streamline.reached_frontier; })
      .def_property_readonly(
          "target_cell",
          [](const plan::HarmonicPlan& p) -> py::object {
            if (!p.streamline.reached_frontier) return py::none();
            const map::CellIndex& c = p.streamline.target_cell;
            return py::make_tuple(c.x(), c.y(), c.z());
          },
          "The frontier cell the streamline reached, (x, y, z), or None.")
      .def_property_readonly("length_m",
                             [](const plan::HarmonicPlan& p) { return p.streamline.length_m; })
      .def_property_readonly(
          "view_direction",
          [](const plan::HarmonicPlan& p) { return vector_array(p.streamline.end_view_direction); })
      .def_property_readonly("fallbacks",
                             [](const plan::HarmonicPlan& p) { return p.total_fallbacks; })
      .def_property_readonly("solves", [](const plan::HarmonicPlan& p) { return p.solves; })
      .def_property_readonly(
          "summary", [](const plan::HarmonicPlan& p) { return summary_dict(p.summary); },
          "The last solve's SolveSummary as a dict.")
      .def(
          "phi_at",
          [](const plan::HarmonicPlan& p, const py::handle& point) -> py::object {
            const auto v = p.field.value(to_vector3(point, "point"));
            if (!v) return py::none();
            return py::float_(*v);
          },
          "point"_a, "phi interpolated at a world point, or None outside the domain.");

  m.def(
      "harmonic_plan",
      [](const map::DenseGrid& grid, const py::handle& sensor_position,
         const py::object& settings) {
        const Eigen::Vector3d sensor = to_vector3(sensor_position, "sensor_position");
        const plan::HarmonicPlannerParams params = harmonic_params(settings);
        py::gil_scoped_release release;
        return plan::plan_harmonic_path(grid, sensor, params.solver, params.streamline);
      },
      "grid"_a, "sensor_position"_a, "settings"_a = py::none(),
      "Solves the harmonic field over the grid's free space connected to the sensor (frontier "
      "cells phi = 0, the sensor's cell phi = 1, walls reflecting) and follows the streamline "
      "from sensor_position, as the harmonic planner does. settings: the planner's keys, e.g. "
      "{'solver.tolerance': 1e-10, 'streamline.tracer': 'gradient'} (see `harmex config "
      "dump`, section planners.harmonic).");
}

}  // namespace harmex::python
