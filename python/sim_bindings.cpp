// harmex Python module, sim part: simulated worlds (a world file loaded and its Embree scene
// built), the depth camera's view from a pose, and ground-truth coverage of a map.
#include "sim_world.hpp"

#include <pybind11/stl.h>

#include <cmath>

#include "bindings.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/data_dirs.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/sim/depth_camera.hpp"

namespace harmex::python {

namespace {
using namespace pybind11::literals;
}  // namespace

PyWorld::PyWorld(const std::string& name_or_path)
    : file(io::resolve_world(name_or_path)),
      spec(io::load_world(file)),
      world(std::make_unique<sim::World>(spec)) {}

const sim::GroundTruth& PyWorld::truth() const {
  if (!truth_) truth_ = std::make_unique<sim::GroundTruth>(*world);
  return *truth_;
}

void init_sim(py::module_& m) {
  py::class_<PyWorld, std::shared_ptr<PyWorld>>(m, "World",
                                                "A simulated world: a world file's solids as an "
                                                "Embree scene, its bounds, start and camera.")
      .def(py::init([](const py::handle& name_or_path) {
             const std::string name = path_text(name_or_path, "world");
             py::gil_scoped_release release;
             return std::make_shared<PyWorld>(name);
           }),
           "name_or_path"_a,
           "Loads a world file (YAML), or a shipped world by name ('paper_room').")
      .def_property_readonly("name", [](const PyWorld& w) { return w.spec.name; })
      .def_property_readonly("file", [](const PyWorld& w) { return w.file; })
      .def_property_readonly("resolution_m", [](const PyWorld& w) { return w.spec.resolution_m; })
      .def_property_readonly("bounds",
                             [](const PyWorld& w) {
                               return py::make_tuple(vector_array(w.spec.bounds.min()),
                                                     vector_array(w.spec.bounds.max()));
                             })
      .def_property_readonly("start_position",
                             [](const PyWorld& w) { return vector_array(w.spec.start.position); })
      .def_property_readonly("start_yaw_deg", [](const PyWorld& w) { return w.spec.start.yaw_deg; })
      .def_property_readonly("start_pitch_deg",
                             [](const PyWorld& w) { return w.spec.start.pitch_deg; })
      .def_property_readonly("mode", [](const PyWorld& w) { return w.spec.mode_2d ? "2d" : "3d"; })
      .def_property_readonly("scan_spacing_m",
                             [](const PyWorld& w) { return w.spec.scan_spacing_m; })
      .def_property_readonly(
          "intrinsics", [](const PyWorld& w) { return w.spec.camera.intrinsics(); },
          "The depth camera's intrinsics (the world's camera: section).")
      .def_property_readonly("max_range_m",
                             [](const PyWorld& w) { return w.spec.camera.max_range_m; })
      .def(
          "render_depth",
          [](const PyWorld& w, const py::object& position, double yaw_deg, double pitch_deg,
             const py::object& pose, std::uint64_t seed) {
            Eigen::Isometry3d T;
            if (!pose.is_none()) {
              if (!position.is_none()) {
                throw InvalidArgument("render_depth: give a position and angles, or a pose");
              }
              T = to_pose(pose, "pose");
            } else {
              if (position.is_none()) {
                throw InvalidArgument("render_depth: expected a position (or a pose)");
              }
              if (!std::isfinite(yaw_deg) || !(pitch_deg >= -90.0 && pitch_deg <= 90.0)) {
                throw InvalidArgument(
                    "render_depth: expected a finite yaw and a pitch in [-90, 90] degrees");
              }
              T = camera_pose(to_vector3(position, "position"), yaw_deg, pitch_deg);
            }
            DepthImage d;
            {
              py::gil_scoped_release release;
              sim::DepthCamera camera(*w.world, w.spec.camera, seed);
              d = camera.render(T);
            }
            py::array_t<float> a(
                {static_cast<py::ssize_t>(d.height), static_cast<py::ssize_t>(d.width)});
            std::copy(d.depth_m.begin(), d.depth_m.end(), a.mutable_data());
            return a;
          },
          "position"_a = py::none(), "yaw_deg"_a = 0.0, "pitch_deg"_a = 0.0, py::kw_only(),
          "pose"_a = py::none(), "seed"_a = 0,
          "The depth camera's image from a pose (position, yaw and pitch in degrees, or "
          "pose= a 4 x 4 T_world_camera): (height, width) float32 z-depths in metres, NaN where "
          "a ray hits nothing; beyond max_range_m as they are. The world's camera noise, if "
          "any, is drawn from seed (as `harmex world render --seed`).")
      .def(
          "is_inside_solid",
          [](const PyWorld& w, const py::handle& p) {
            return w.world->is_inside_solid(to_vector3(p, "point"));
          },
          "point"_a)
      .def(
          "coverage",
          [](const PyWorld& w, const map::OccupancyMap& map) {
            const sim::Coverage c = w.truth().coverage(map);
            return py::dict("surface_fraction"_a = c.surface_fraction,
                            "volume_fraction"_a = c.volume_fraction,
                            "surface_cells"_a = c.surface_cells, "surface_seen"_a = c.surface_seen,
                            "free_cells"_a = c.free_cells, "free_seen"_a = c.free_seen);
          },
          "map"_a,
          "How much of the world's observable surface a map holds occupied and of its reachable "
          "free space free (the ground truth on the world's lattice).")
      .def("__repr__", [](const PyWorld& w) { return "World('" + w.file + "')"; });

  m.def(
      "load_world",
      [](const py::handle& name_or_path) {
        const std::string name = path_text(name_or_path, "world");
        py::gil_scoped_release release;
        return std::make_shared<PyWorld>(name);
      },
      "name_or_path"_a, "World(name_or_path).");
  m.def("worlds_dir", &io::worlds_dir, "The folder of shipped worlds.");
  m.def("planner_names", &plan_names, "The C++ planners harmex.explore takes by name.");
}

}  // namespace harmex::python
