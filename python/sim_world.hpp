// The world object of the harmex Python module: a world file's spec and its built scene,
// shared by the sim part (rendering, coverage) and the explore part (runs on it).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sim/world_spec.hpp"

namespace harmex::python {

struct PyWorld {
  /// Loads name_or_path (io::resolve_world) and builds the scene. Throws harmex::Error.
  explicit PyWorld(const std::string& name_or_path);

  std::string file;  ///< the world file
  sim::WorldSpec spec;
  std::unique_ptr<sim::World> world;
  /// The ground truth, rasterised on first use.
  const sim::GroundTruth& truth() const;

 private:
  mutable std::unique_ptr<sim::GroundTruth> truth_;
};

/// plan::planner_names().
std::vector<std::string> plan_names();

}  // namespace harmex::python
