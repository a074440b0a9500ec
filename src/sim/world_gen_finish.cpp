#include "sim/world_gen_finish.hpp"

#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"

namespace harmex::sim::detail {

namespace {

/// Lattice coordinates as the decimals they are: n * resolution in micrometres over 1e6 is
/// one correctly rounded division of exact integers, so three cells of 0.2 m are the double
/// nearest 0.6 (the file says 0.6, not 0.6000000000000001 as 3 * 0.2 would).
struct Coordinates {
  std::int64_t res_um;
  double corner(int i) const { return static_cast<double>(i * res_um) / 1e6; }
  double centre(int i) const { return static_cast<double>((2 * i + 1) * res_um) / 2e6; }
  Eigen::Vector3d corner(const Eigen::Vector3i& c) const {
    return {corner(c.x()), corner(c.y()), corner(c.z())};
  }
};

/// Free cells directly below each cell down to the first solid one (0 for solid cells).
std::vector<int> free_below(const CellGrid& grid) {
  std::vector<int> out(grid.size(), 0);
  const Eigen::Vector3i& d = grid.dims();
  for (int z = 1; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        const std::size_t i = grid.linear({x, y, z}), below = grid.linear({x, y, z - 1});
        if (!grid.solid(i)) out[i] = grid.solid(below) ? 0 : out[below] + 1;
      }
    }
  }
  return out;
}

/// Cells of the component that may hold the start: clear by kStartClearanceCells and a
/// camera height above a floor; those over the lowest floor (layer 0) if there are any,
/// so the camera starts on the ground, not on a roof or an upper storey.
std::vector<std::size_t> start_cells(const CellGrid& grid, const FreeComponents& components,
                                     int keep, double resolution_m) {
  const std::vector<std::uint8_t> clear = clear_cells(grid, kStartClearanceCells);
  const std::vector<int> below = free_below(grid);
  // The centre of a cell with k free cells under it is (k + 0.5) cells above the floor.
  const int max_below = static_cast<int>(std::floor(kStartMaxHeight_m / resolution_m - 0.5 + 1e-9));
  std::vector<std::size_t> ground, higher;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const int z = grid.cell(i).z();
    if (components.label[i] != keep || !clear[i] || below[i] > max_below || z <= below[i]) {
      continue;  // (z <= below: no floor under it, only the grid's bottom)
    }
    (z - below[i] == 1 ? ground : higher).push_back(i);
  }
  return ground.empty() ? higher : ground;
}

/// The finished grid as a spec: its boxes, then the layout's beyond the bounds.
WorldSpec to_spec(const Layout& layout, const std::string& name, double resolution_m,
                  const Eigen::Vector3i& start, int yaw_deg) {
  const Coordinates at{static_cast<std::int64_t>(std::llround(resolution_m * 1e6))};
  WorldSpec spec;
  spec.name = name;
  spec.resolution_m = static_cast<double>(at.res_um) / 1e6;
  spec.bounds =
      Eigen::AlignedBox3d(at.corner(Eigen::Vector3i::Zero()), at.corner(layout.grid.dims()));
  std::vector<CellBox> boxes = merge_solid_boxes(layout.grid);
  boxes.insert(boxes.end(), layout.outside.begin(), layout.outside.end());
  for (const CellBox& b : boxes) {
    spec.solids.push_back(BoxSolid{Eigen::AlignedBox3d(at.corner(b.lo), at.corner(b.hi))});
  }
  spec.start.position = {at.centre(start.x()), at.centre(start.y()), at.centre(start.z())};
  spec.start.yaw_deg = yaw_deg;
  spec.start.pitch_deg = 0.0;
  spec.camera = CameraParams{};
  spec.scan_spacing_m = 0.5;
  spec.mode_2d = false;
  return spec;
}

/// The ground truth's cells are the grid's, all free ones reachable; the envelope whole
/// (enclosed) or the ground whole and the sky open (outdoor).
bool check_cells(const GroundTruth& truth, const CellGrid& grid, bool enclosed, std::string& why) {
  const Eigen::Vector3i& d = grid.dims();
  std::size_t free_cells = 0, sky = 0;
  for (std::size_t i = 0; i < grid.size(); ++i) {
    const Eigen::Vector3i c = grid.cell(i);
    const bool solid = (truth.flags(c) & GroundTruth::kSolid) != 0;
    if (solid != grid.solid(i)) {
      why = "the boxes do not cover exactly the solid cells";
      return false;
    }
    if (solid) continue;
    ++free_cells;
    sky += c.z() == d.z() - 1;
    const bool outer = c.x() == 0 || c.y() == 0 || c.z() == 0 || c.x() == d.x() - 1 ||
                       c.y() == d.y() - 1 || c.z() == d.z() - 1;
    if (enclosed ? outer : c.z() == 0) {
      why = enclosed ? "a free cell lies in the envelope" : "a free cell lies in the ground";
      return false;
    }
  }
  if (!enclosed && sky == 0) {
    why = "the sky is closed";
    return false;
  }
  if (truth.reachable_cells() != free_cells) {
    why = "not every free cell is reachable from the start";
    return false;
  }
  return true;
}

/// Every cell within kStartClearanceCells of the start is reachable.
bool check_start(const GroundTruth& truth, std::string& why) {
  const Eigen::Vector3i s = truth.start_index();
  const int r = kStartClearanceCells;
  for (int z = -r; z <= r; ++z) {
    for (int y = -r; y <= r; ++y) {
      for (int x = -r; x <= r; ++x) {
        if ((truth.flags(s + Eigen::Vector3i(x, y, z)) & GroundTruth::kReachable) == 0) {
          why = "the start is not clear";
          return false;
        }
      }
    }
  }
  return true;
}

}  // namespace

std::optional<WorldSpec> finish_world(Layout& layout, const std::string& name, double resolution_m,
                                      Rng& rng, std::string& why) {
  CellGrid& grid = layout.grid;
  const FreeComponents components = free_components(grid);
  const int keep = components.largest();
  const std::size_t free_cells = grid.size() - grid.count_solid();
  if (keep < 0) {
    why = "the layout left no free cell";
    return std::nullopt;
  }
  const std::size_t kept = components.size[static_cast<std::size_t>(keep)];
  if (static_cast<double>(kept) < kMinKeptFreeFraction * static_cast<double>(free_cells)) {
    why = "the largest free component holds " + std::to_string(kept) + " of " +
          std::to_string(free_cells) + " free cells";
    return std::nullopt;
  }
  for (std::size_t i = 0; i < grid.size(); ++i) {
    if (components.label[i] != keep) grid.set(i, true);  // pockets the start cannot reach
  }
  if (static_cast<double>(kept) < kMinReachableShare * static_cast<double>(grid.size())) {
    why = "the largest free component holds " + std::to_string(kept) + " of " +
          std::to_string(grid.size()) + " cells";
    return std::nullopt;
  }
  const std::vector<std::size_t> starts = start_cells(grid, components, keep, resolution_m);
  if (starts.empty()) {
    why = "no free cell is clear by " + std::to_string(kStartClearanceCells) +
          " cells within a camera height of a floor";
    return std::nullopt;
  }
  const Eigen::Vector3i s = grid.cell(
      starts[static_cast<std::size_t>(uniform_int(rng, 0, static_cast<int>(starts.size()) - 1))]);

  const WorldSpec spec = to_spec(layout, name, resolution_m, s, uniform_int(rng, 0, 359));
  if (!check_world(spec, grid, layout.enclosed, why)) return std::nullopt;
  return spec;
}

bool check_world(const WorldSpec& spec, const CellGrid& grid, bool enclosed, std::string& why) {
  try {
    spec.validate();
    const GroundTruth truth{World(spec)};
    if (truth.dims() != grid.dims() || truth.min_index() != Eigen::Vector3i::Zero()) {
      why = "the ground truth's grid is not the layout's";
      return false;
    }
    return check_cells(truth, grid, enclosed, why) && check_start(truth, why);
  } catch (const Error& e) {
    why = e.what();
    return false;
  }
}

}  // namespace harmex::sim::detail
