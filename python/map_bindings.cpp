// harmex Python module, map part: the camera model, the occupancy map (load, integrate a
// depth image or a cloud, query, save) and the dense grid with its frontier cells.
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <sstream>

#include "bindings.hpp"
#include "harmex/core/error.hpp"
#include "harmex/map/dense_grid.hpp"
#include "harmex/map/frontier.hpp"
#include "harmex/map/occupancy_map.hpp"

namespace harmex::python {

namespace {

using map::CellState;
using map::DenseGrid;
using map::OccupancyMap;
using namespace pybind11::literals;

/// A depth image from a 2-D float array of metres, its size checked against the camera's.
DepthImage to_depth(const py::handle& obj, const PinholeIntrinsics& K) {
  const py::array raw = py::array::ensure(obj);
  if (!raw || raw.dtype().kind() != 'f' || raw.ndim() != 2) {
    throw InvalidArgument("depth: expected a 2-D float array (height, width) of metres");
  }
  if (raw.shape(0) != K.height || raw.shape(1) != K.width) {
    throw InvalidArgument("depth: the image is " + shape_text(raw) + " but the camera's is (" +
                          std::to_string(K.height) + ", " + std::to_string(K.width) + ")");
  }
  const auto a = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(raw);
  DepthImage d(K.width, K.height);
  std::copy(a.data(), a.data() + a.size(), d.depth_m.begin());
  return d;
}

py::dict stats_dict(const map::IntegrationStats& s) {
  return py::dict("rays"_a = s.rays, "skipped"_a = s.skipped, "rays_cast"_a = s.rays_cast(),
                  "traced_rays"_a = s.traced_rays, "ray_steps"_a = s.ray_steps,
                  "free_updates"_a = s.free_updates, "occupied_updates"_a = s.occupied_updates);
}

std::optional<Eigen::AlignedBox3d> to_box(const py::object& bounds) {
  if (bounds.is_none()) return std::nullopt;
  const py::sequence pair = bounds.cast<py::sequence>();
  if (pair.size() != 2) throw InvalidArgument("bounds: expected (min, max), two points");
  return Eigen::AlignedBox3d(to_vector3(pair[0], "bounds min"), to_vector3(pair[1], "bounds max"));
}

py::tuple box_tuple(const Eigen::AlignedBox3d& b) {
  return py::make_tuple(vector_array(b.min()), vector_array(b.max()));
}

map::GridParams grid_params(const py::object& bounds, int coarsen_levels, bool clamp_to_known) {
  map::GridParams p;
  p.bounds = to_box(bounds);
  p.coarsen_levels = coarsen_levels;
  p.clamp_to_known = clamp_to_known;
  return p;
}

/// A grid from an integer array of cell states (nx, ny, nz), values 0, 1, 2.
DenseGrid grid_from_states(const py::handle& states, const py::handle& origin, double cell_m) {
  const py::array raw = py::array::ensure(states);
  if (!raw ||
      (raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u' && raw.dtype().kind() != 'b') ||
      raw.ndim() != 3) {
    throw InvalidArgument(
        "states: expected a 3-D integer array (nx, ny, nz) of cell states (0 unknown, 1 free, "
        "2 occupied)");
  }
  const auto a = py::array_t<std::int64_t, py::array::f_style | py::array::forcecast>::ensure(raw);
  const Eigen::Vector3i dims(static_cast<int>(a.shape(0)), static_cast<int>(a.shape(1)),
                             static_cast<int>(a.shape(2)));
  DenseGrid grid(dims, to_vector3(origin, "origin_m"), cell_m);
  const std::int64_t* v = a.data();
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (v[i] < 0 || v[i] > 2) {
      throw InvalidArgument("states: cell " + std::to_string(i) + " holds " + std::to_string(v[i]) +
                            ", expected 0 (unknown), 1 (free) or 2 " + "(occupied)");
    }
    grid.set(i, static_cast<CellState>(v[i]));
  }
  return grid;
}

py::object cell_or_none(const std::optional<map::CellIndex>& c) {
  if (!c) return py::none();
  return py::make_tuple(c->x(), c->y(), c->z());
}

}  // namespace

void init_map(py::module_& m) {
  m.attr("UNKNOWN") = static_cast<int>(CellState::kUnknown);
  m.attr("FREE") = static_cast<int>(CellState::kFree);
  m.attr("OCCUPIED") = static_cast<int>(CellState::kOccupied);

  py::class_<PinholeIntrinsics>(
      m, "Intrinsics", "An undistorted pinhole camera, in pixels (harmex::PinholeIntrinsics).")
      .def(py::init([](int width, int height, double fx, double fy, double cx, double cy) {
             PinholeIntrinsics k{width, height, fx, fy, cx, cy};
             k.validate();
             return k;
           }),
           "width"_a, "height"_a, "fx"_a, "fy"_a, "cx"_a, "cy"_a)
      .def_static(
          "from_hfov",
          [](int width, int height, double hfov_deg) {
            PinholeIntrinsics k = PinholeIntrinsics::from_hfov(width, height, hfov_deg);
            k.validate();
            return k;
          },
          "width"_a, "height"_a, "hfov_deg"_a,
          "Square pixels, the principal point at the centre, a horizontal field of view.")
      .def_readonly("width", &PinholeIntrinsics::width)
      .def_readonly("height", &PinholeIntrinsics::height)
      .def_readonly("fx", &PinholeIntrinsics::fx)
      .def_readonly("fy", &PinholeIntrinsics::fy)
      .def_readonly("cx", &PinholeIntrinsics::cx)
      .def_readonly("cy", &PinholeIntrinsics::cy)
      .def("__repr__", [](const PinholeIntrinsics& k) {
        std::ostringstream s;
        s << "Intrinsics(width=" << k.width << ", height=" << k.height << ", fx=" << k.fx
          << ", fy=" << k.fy << ", cx=" << k.cx << ", cy=" << k.cy << ")";
        return s.str();
      });

  m.def(
      "camera_pose",
      [](const py::handle& position, double yaw_deg, double pitch_deg) {
        if (!std::isfinite(yaw_deg) || !std::isfinite(pitch_deg)) {
          throw InvalidArgument("camera_pose: expected finite angles");
        }
        return pose_array(camera_pose(to_vector3(position, "position"), yaw_deg, pitch_deg));
      },
      "position"_a, "yaw_deg"_a = 0.0, "pitch_deg"_a = 0.0,
      "T_world_camera (4 x 4) of a camera at position looking yaw_deg about +z from +x and "
      "pitch_deg up (optical frame: x right, y down, z forward).");

  py::class_<OccupancyMap>(m, "OccupancyMap",
                           "The OctoMap occupancy map with the paper's sensor model (section VI).")
      .def(py::init([](double resolution_m, double prob_hit, double prob_miss, double clamp_min,
                       double clamp_max, double occupancy_threshold, bool discretize) {
             map::MapParams p;
             p.resolution_m = resolution_m;
             p.prob_hit = prob_hit;
             p.prob_miss = prob_miss;
             p.clamp_min = clamp_min;
             p.clamp_max = clamp_max;
             p.occupancy_threshold = occupancy_threshold;
             p.discretize = discretize;
             p.validate();
             return OccupancyMap(p);
           }),
           "resolution_m"_a = map::MapParams{}.resolution_m,
           "prob_hit"_a = map::MapParams{}.prob_hit, "prob_miss"_a = map::MapParams{}.prob_miss,
           "clamp_min"_a = map::MapParams{}.clamp_min, "clamp_max"_a = map::MapParams{}.clamp_max,
           "occupancy_threshold"_a = map::MapParams{}.occupancy_threshold, "discretize"_a = false)
      .def_static(
          "load",
          [](const py::handle& path) {
            const std::string file = path_text(path, "path");
            py::gil_scoped_release release;
            return OccupancyMap::load(file);
          },
          "path"_a, "Loads a .bt or .ot OctoMap file.")
      .def(
          "save",
          [](const OccupancyMap& self, const py::handle& path) {
            self.save(path_text(path, "path"));
          },
          "path"_a, "Writes .bt or .ot by the extension.")
      .def_property_readonly("resolution_m", &OccupancyMap::resolution_m)
      .def_property_readonly("num_leaves", &OccupancyMap::num_leaves)
      .def_property_readonly("integration_ops", &OccupancyMap::integration_ops,
                             "Table I's integration ops: rays cast over every integration.")
      .def(
          "integrate_depth",
          [](OccupancyMap& self, const py::handle& depth, const PinholeIntrinsics& intrinsics,
             const py::handle& pose, double max_range_m) {
            intrinsics.validate();
            const DepthImage d = to_depth(depth, intrinsics);
            const Eigen::Isometry3d T = to_pose(pose, "pose");
            map::IntegrationStats s;
            {
              py::gil_scoped_release release;
              s = self.integrate_depth(d, intrinsics, T, max_range_m);
            }
            return stats_dict(s);
          },
          "depth"_a, "intrinsics"_a, "pose"_a, "max_range_m"_a = 5.0,
          "Integrates a depth image (height x width float array of z-depths in metres; NaN, 0 "
          "and inf are no measurement) taken at pose (T_world_camera, 4 x 4). Beams beyond "
          "max_range_m (<= 0: none) clear free space up to it and mark nothing occupied. "
          "Returns the integration's counts.")
      .def(
          "integrate_cloud",
          [](OccupancyMap& self, const py::handle& points, const py::handle& origin,
             double max_range_m) {
            const auto p = to_points(points, "points");
            const Eigen::Vector3d o = to_vector3(origin, "origin");
            map::IntegrationStats s;
            {
              py::gil_scoped_release release;
              s = self.integrate_cloud(p, o, max_range_m);
            }
            return stats_dict(s);
          },
          "points"_a, "origin"_a, "max_range_m"_a = 0.0,
          "Integrates world-frame points (N x 3) seen from origin.")
      .def(
          "state_at",
          [](const OccupancyMap& self, const py::handle& point) {
            return static_cast<int>(self.state_at(to_vector3(point, "point")));
          },
          "point"_a, "The state of the voxel holding a point: UNKNOWN, FREE or OCCUPIED.")
      .def(
          "states_at",
          [](const OccupancyMap& self, const py::handle& points) {
            const auto p = to_points(points, "points");
            py::array_t<std::uint8_t> out(static_cast<py::ssize_t>(p.size()));
            for (std::size_t i = 0; i < p.size(); ++i) {
              out.mutable_at(static_cast<py::ssize_t>(i)) =
                  static_cast<std::uint8_t>(self.state_at(p[i]));
            }
            return out;
          },
          "points"_a, "state_at for each row of an (N, 3) array: an (N,) uint8 array.")
      .def(
          "known_bounds",
          [](const OccupancyMap& self) -> py::object {
            Eigen::Vector3d lo, hi;
            if (!self.known_bounds(lo, hi)) return py::none();
            return box_tuple({lo, hi});
          },
          "(min, max) of the known leaves, or None for an empty map.")
      .def(
          "occupied_centers",
          [](const OccupancyMap& self) { return points_array(self.occupied_centers()); },
          "Centres of the occupied leaves, (N, 3).")
      .def(
          "grid",
          [](const OccupancyMap& self, const py::object& bounds, int coarsen_levels,
             bool clamp_to_known) {
            return map::extract_grid(self, grid_params(bounds, coarsen_levels, clamp_to_known));
          },
          "bounds"_a = py::none(), "coarsen_levels"_a = 0, "clamp_to_known"_a = false,
          "The map resampled as a DenseGrid over bounds ((min, max); None: the known box), "
          "cells of resolution * 2^coarsen_levels.")
      .def(
          "slice",
          [](const OccupancyMap& self, double z_m, const py::object& bounds, int coarsen_levels) {
            return map::extract_slice(self, z_m, grid_params(bounds, coarsen_levels, false));
          },
          "z_m"_a, "bounds"_a = py::none(), "coarsen_levels"_a = 0,
          "A DenseGrid one cell thick through the plane z = z_m (the 2D mode).");

  py::class_<DenseGrid>(m, "DenseGrid",
                        "Cell states on a regular grid; outside it is occupied. Per-cell arrays "
                        "are (nx, ny, nz), indexed [x, y, z].")
      .def(py::init(&grid_from_states), "states"_a, "origin_m"_a = py::make_tuple(0.0, 0.0, 0.0),
           "cell_m"_a = 0.2,
           "A grid from an integer array (nx, ny, nz) of UNKNOWN, FREE and OCCUPIED, whose "
           "first cell's min corner is origin_m.")
      .def_property_readonly("states", &states_array,
                             "The cell states, (nx, ny, nz) uint8 (a copy).")
      .def_property_readonly(
          "shape", [](const DenseGrid& g) { return py::make_tuple(g.nx(), g.ny(), g.nz()); })
      .def_property_readonly("origin_m",
                             [](const DenseGrid& g) { return vector_array(g.origin_m()); })
      .def_property_readonly("cell_m", &DenseGrid::cell_m)
      .def_property_readonly("is_2d", &DenseGrid::is_2d)
      .def_property_readonly("bounds", [](const DenseGrid& g) { return box_tuple(g.box()); })
      .def(
          "state",
          [](const DenseGrid& g, const py::handle& cell) {
            return static_cast<int>(g.state(to_cell(cell, "cell")));
          },
          "cell"_a, "The state of a cell (OCCUPIED outside the grid).")
      .def(
          "count",
          [](const DenseGrid& g, int state) {
            if (state < 0 || state > 2) throw InvalidArgument("count: state must be 0, 1 or 2");
            return g.count(static_cast<CellState>(state));
          },
          "state"_a)
      .def(
          "center",
          [](const DenseGrid& g, const py::handle& cell) {
            return vector_array(g.center(to_cell(cell, "cell")));
          },
          "cell"_a, "The centre of a cell, metres.")
      .def(
          "cell_of",
          [](const DenseGrid& g, const py::handle& point) {
            return cell_or_none(g.cell_of(to_vector3(point, "point")));
          },
          "point"_a, "The (x, y, z) index of the cell holding a point, or None outside.")
      .def(
          "frontier_cells", [](const DenseGrid& g) { return cells_array(map::frontier_cells(g)); },
          "Every frontier cell (free, with an unknown face neighbour), (N, 3) int32, in linear "
          "order.")
      .def(
          "frontier_centers",
          [](const DenseGrid& g) {
            std::vector<Eigen::Vector3d> c;
            for (const map::CellIndex& f : map::frontier_cells(g)) c.push_back(g.center(f));
            return points_array(c);
          },
          "The frontier cells' centres, (N, 3) metres.")
      .def("__repr__", [](const DenseGrid& g) {
        std::ostringstream s;
        s << "DenseGrid(shape=(" << g.nx() << ", " << g.ny() << ", " << g.nz()
          << "), cell_m=" << g.cell_m() << ", origin_m=(" << g.origin_m().x() << ", "
          << g.origin_m().y() << ", " << g.origin_m().z() << "))";
        return s.str();
      });
}

}  // namespace harmex::python
