// Shared pieces of the harmex Python module (python/*.cpp): the module's parts, each
// registered by one init_* function, and the conversions between numpy arrays and the
// library's types. Conventions, the same in every part: a point or vector is 3 numbers, a
// pose (T_world_camera) a 4 x 4 array; a grid's per-cell arrays have the grid's shape
// (nx, ny, nz) and are indexed [x, y, z] like map::CellIndex (Fortran order, so their
// memory is the library's x-fastest order); lists of points or cells are (N, 3) arrays.
// Bad shapes and dtypes raise harmex.InvalidArgument (a harmex.Error and a ValueError).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "harmex/core/camera.hpp"
#include "harmex/map/dense_grid.hpp"

namespace harmex::python {

namespace py = pybind11;

void init_map(py::module_& m);
void init_field(py::module_& m);
void init_sim(py::module_& m);
void init_explore(py::module_& m);

/// 3 finite numbers (a tuple, list or array) as a vector; InvalidArgument naming `what`.
Eigen::Vector3d to_vector3(const py::handle& obj, const std::string& what);
/// A cell index: 3 integers.
map::CellIndex to_cell(const py::handle& obj, const std::string& what);
/// A 4 x 4 rigid transform (T_world_camera), checked by validate_pose.
Eigen::Isometry3d to_pose(const py::handle& obj, const std::string& what);
/// An (N, 3) array of finite numbers as points (N may be 0).
std::vector<Eigen::Vector3d> to_points(const py::handle& obj, const std::string& what);

py::array_t<double> vector_array(const Eigen::Vector3d& v);
py::array_t<double> pose_array(const Eigen::Isometry3d& T);
/// (N, 3) float64.
py::array_t<double> points_array(const std::vector<Eigen::Vector3d>& points);
/// (N, 3) int32.
py::array_t<std::int32_t> cells_array(const std::vector<map::CellIndex>& cells);
/// The grid's cell states, (nx, ny, nz) uint8 (0 unknown, 1 free, 2 occupied), a copy.
py::array_t<std::uint8_t> states_array(const map::DenseGrid& grid);
/// One byte per cell in the grid's linear order as an (nx, ny, nz) bool array, a copy.
py::array_t<bool> mask_array(const map::GridGeometry& geometry,
                             const std::vector<std::uint8_t>& mask);

/// An array's shape as Python writes it: "(96, 128)".
std::string shape_text(const py::array& a);

/// A file name given as a str or an os.PathLike (pathlib.Path); InvalidArgument naming
/// `what` for anything else.
std::string path_text(const py::handle& obj, const std::string& what);

/// A RunConfig setting's value as the text apply_settings reads (a bool as true/false).
std::string setting_text(const py::handle& value);

}  // namespace harmex::python
