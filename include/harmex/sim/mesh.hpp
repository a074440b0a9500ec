// Triangle meshes for world solids: a small reader for Wavefront OBJ (v and f records,
// polygons fan-triangulated) and PLY (ASCII or binary little-endian, vertex and face
// elements). No installed Debian library reads these for us (OpenCV is not linked to
// sim), so the readers live here, self-contained and tested.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

namespace harmex::sim {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;  ///< vertex indices, counter-clockwise = outward

  /// Applies world = scale * v + translation to every vertex.
  void transform(double scale, const Eigen::Vector3d& translation);
  /// Axis-aligned box of the vertices (empty box for no vertices).
  Eigen::AlignedBox3d bounds() const;
};

/// Reads `.obj` or `.ply` by extension (case-insensitive). Throws IoError if the file
/// cannot be opened and ParseError ("<file>:<line>: <what was expected>") if it is
/// malformed, has an index out of range, or holds no triangle.
TriangleMesh load_mesh(const std::string& path);

TriangleMesh load_obj(const std::string& path);
TriangleMesh load_ply(const std::string& path);

}  // namespace harmex::sim
