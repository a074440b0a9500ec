// The mesh reader (sim::load_mesh, what a world's mesh: solid names) on one input: accepted
// as a triangle mesh or rejected with a harmex::Error. Inputs that start with "ply" are read
// from a .ply path, all others from a .obj path. A mesh that reads holds triangles whose
// vertex indices are in range.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/sim/mesh.hpp"

namespace harmex::fuzz {

inline Outcome mesh(const std::uint8_t* data, std::size_t size) {
  const bool ply = size >= 3 && std::memcmp(data, "ply", 3) == 0;
  const std::string path = scratch().write(ply ? "mesh.ply" : "mesh.obj", data, size);
  return run_reader([&] {
    sim::TriangleMesh mesh = sim::load_mesh(path);
    require(!mesh.triangles.empty(), "a mesh that reads holds a triangle");
    const int n = static_cast<int>(mesh.vertices.size());
    for (const auto& t : mesh.triangles) {
      for (int i : t) require(i >= 0 && i < n, "triangle vertex indices are in range");
    }
    mesh.transform(2.0, Eigen::Vector3d(1.0, -1.0, 0.5));
    require(mesh.bounds().min().allFinite(), "a mesh that reads has finite vertices");
  });
}

}  // namespace harmex::fuzz
