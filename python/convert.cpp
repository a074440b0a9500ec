// numpy <-> library conversions of the harmex Python module (bindings.hpp).
#include <cmath>
#include <cstring>

#include "bindings.hpp"
#include "harmex/core/error.hpp"

namespace harmex::python {

namespace {

/// obj as a float64 array, refusing what is not numbers (strings, objects) rather than
/// letting numpy turn them into NaN or fail with its own message.
py::array_t<double> float_array(const py::handle& obj, const std::string& what,
                                const std::string& expected) {
  const py::array raw = py::array::ensure(obj);
  if (!raw || raw.dtype().kind() == 'O' || raw.dtype().kind() == 'U' || raw.dtype().kind() == 'S' ||
      raw.dtype().kind() == 'c') {
    throw InvalidArgument(what + ": expected " + expected);
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(raw);
}

}  // namespace

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    if (i > 0) s += ", ";
    s += std::to_string(a.shape(i));
  }
  if (a.ndim() == 1) s += ",";
  s += ")";
  return s;
}

Eigen::Vector3d to_vector3(const py::handle& obj, const std::string& what) {
  const py::array_t<double> a = float_array(obj, what, "3 numbers");
  if (a.ndim() != 1 || a.shape(0) != 3) {
    throw InvalidArgument(what + ": expected 3 numbers, got an array of shape " + shape_text(a));
  }
  const Eigen::Vector3d v(a.at(0), a.at(1), a.at(2));
  if (!v.allFinite()) throw InvalidArgument(what + ": expected finite numbers");
  return v;
}

map::CellIndex to_cell(const py::handle& obj, const std::string& what) {
  py::array raw = py::array::ensure(obj);
  if (!raw || (raw.dtype().kind() != 'i' && raw.dtype().kind() != 'u') || raw.ndim() != 1 ||
      raw.shape(0) != 3) {
    throw InvalidArgument(what + ": expected a cell index, 3 integers");
  }
  const auto a = py::array_t<std::int64_t, py::array::forcecast>::ensure(raw);
  return {static_cast<int>(a.at(0)), static_cast<int>(a.at(1)), static_cast<int>(a.at(2))};
}

Eigen::Isometry3d to_pose(const py::handle& obj, const std::string& what) {
  const py::array_t<double> a = float_array(obj, what, "a 4 x 4 pose");
  if (a.ndim() != 2 || a.shape(0) != 4 || a.shape(1) != 4) {
    throw InvalidArgument(what + ": expected a 4 x 4 pose (T_world_camera)");
  }
  Eigen::Matrix4d m;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = a.at(r, c);
  }
  if (!m.allFinite()) throw InvalidArgument(what + ": expected finite numbers");
  if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
    throw InvalidArgument(what + ": the last row of a 4 x 4 pose must be 0 0 0 1");
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.matrix() = m;
  validate_pose(T, what.c_str());
  return T;
}

std::vector<Eigen::Vector3d> to_points(const py::handle& obj, const std::string& what) {
  const py::array_t<double> a = float_array(obj, what, "an (N, 3) array of points");
  if (a.ndim() != 2 || a.shape(1) != 3) {
    throw InvalidArgument(what + ": expected an (N, 3) array of points, got shape " +
                          shape_text(a));
  }
  std::vector<Eigen::Vector3d> points(static_cast<std::size_t>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    points[static_cast<std::size_t>(i)] = {a.at(i, 0), a.at(i, 1), a.at(i, 2)};
    if (!points[static_cast<std::size_t>(i)].allFinite()) {
      throw InvalidArgument(what + ": expected finite numbers (row " + std::to_string(i) + ")");
    }
  }
  return points;
}

py::array_t<double> vector_array(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int i = 0; i < 3; ++i) a.mutable_at(i) = v[i];
  return a;
}

py::array_t<double> pose_array(const Eigen::Isometry3d& T) {
  py::array_t<double> a({4, 4});
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) a.mutable_at(r, c) = T.matrix()(r, c);
  }
  return a;
}

py::array_t<double> points_array(const std::vector<Eigen::Vector3d>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (int k = 0; k < 3; ++k) a.mutable_at(static_cast<py::ssize_t>(i), k) = points[i][k];
  }
  return a;
}

py::array_t<std::int32_t> cells_array(const std::vector<map::CellIndex>& cells) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(cells.size()), py::ssize_t{3}});
  for (std::size_t i = 0; i < cells.size(); ++i) {
    for (int k = 0; k < 3; ++k) a.mutable_at(static_cast<py::ssize_t>(i), k) = cells[i][k];
  }
  return a;
}

namespace {
template <typename T>
py::array_t<T, py::array::f_style> grid_shaped(const map::GridGeometry& g) {
  return py::array_t<T, py::array::f_style>({static_cast<py::ssize_t>(g.nx()),
                                             static_cast<py::ssize_t>(g.ny()),
                                             static_cast<py::ssize_t>(g.nz())});
}
}  // namespace

py::array_t<std::uint8_t> states_array(const map::DenseGrid& grid) {
  auto a = grid_shaped<std::uint8_t>(grid);
  static_assert(sizeof(map::CellState) == 1);
  if (grid.size() > 0) std::memcpy(a.mutable_data(), grid.cells().data(), grid.size());
  return a;
}

py::array_t<bool> mask_array(const map::GridGeometry& geometry,
                             const std::vector<std::uint8_t>& mask) {
  auto a = grid_shaped<bool>(geometry);
  bool* out = a.mutable_data();
  for (std::size_t i = 0; i < mask.size(); ++i) out[i] = mask[i] != 0;
  return a;
}

std::string path_text(const py::handle& obj, const std::string& what) {
  if (py::isinstance<py::str>(obj)) return obj.cast<std::string>();
  if (py::hasattr(obj, "__fspath__")) {
    const py::object text = obj.attr("__fspath__")();
    if (py::isinstance<py::str>(text)) return text.cast<std::string>();
  }
  throw InvalidArgument(what + ": expected a file name (str or os.PathLike)");
}

std::string setting_text(const py::handle& value) {
  if (py::isinstance<py::bool_>(value)) return value.cast<bool>() ? "true" : "false";
  if (py::isinstance<py::float_>(value)) return py::repr(value).cast<std::string>();
  return py::str(value).cast<std::string>();
}

}  // namespace harmex::python
