// The world-file reader (io::parse_world, the text half of io::load_world) on one input:
// accepted as a WorldSpec or rejected with a harmex::Error. A world that reads must also write
// back (io::world_yaml) to text that reads as the same world, as world_writer.hpp promises.
// The solids' files resolve inside the process's scratch folder, which holds a mesh.obj and a
// map.bt for inputs to name (the reader only checks that they exist).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_input.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/io/world_writer.hpp"

namespace harmex::fuzz {

inline const std::string& world_base_dir() {
  static const std::string dir = [] {
    scratch().write("mesh.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    scratch().write("map.bt", "");
    return scratch().path().string();
  }();
  return dir;
}

inline Outcome world_yaml(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  sim::WorldSpec spec;
  const Outcome outcome =
      run_reader([&] { spec = io::parse_world(text, "fuzz.yaml", world_base_dir()); });
  if (!outcome.accepted) return outcome;
  spec.source_path.clear();
  const std::string written = io::world_yaml(spec);
  const Outcome again = run_reader([&] {
    sim::WorldSpec read_back = io::parse_world(written, "fuzz-written.yaml", world_base_dir());
    read_back.source_path.clear();
    require(io::world_yaml(read_back) == written, "world_yaml(parse_world(text)) reads back");
  });
  require(again.accepted, "a world that reads writes back to text that reads");
  return outcome;
}

}  // namespace harmex::fuzz
