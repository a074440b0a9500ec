// The world generator's last steps, the same for every layout: keep the largest free
// component (filling the rest solid), draw the start, merge the solid cells into boxes,
// and check the spec that comes out against the cells it came from.
#pragma once

#include <optional>
#include <string>

#include "harmex/sim/world_spec.hpp"
#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

/// The spec of a painted layout named `name`, or nullopt with `why` set if the layout
/// fails a guarantee (world_generator.hpp). The layout's grid ends as the world's cells.
std::optional<WorldSpec> finish_world(Layout& layout, const std::string& name, double resolution_m,
                                      Rng& rng, std::string& why);

/// True if the spec validates, sim::World and sim::GroundTruth build from it, its cells
/// are exactly the grid's, every free cell is reachable, the start is clear and the
/// envelope (enclosed) or the ground (outdoor) is whole; else false with `why` set.
bool check_world(const WorldSpec& spec, const CellGrid& grid, bool enclosed, std::string& why);

}  // namespace harmex::sim::detail
