#include "harmex/sim/world_generator.hpp"

#include <cmath>
#include <string>

#include "harmex/core/error.hpp"
#include "sim/format.hpp"
#include "sim/world_gen_finish.hpp"
#include "sim/world_gen_layouts.hpp"

namespace harmex::sim {

using detail::fmt;

namespace {

constexpr double kMinSide_m = 4.0;    // x and y: a few rooms or maze cells
constexpr double kMinHeight_m = 2.0;  // z: 1.6 m free between floor and ceiling
constexpr double kMinOutdoorHeight_m = 3.0;
constexpr double kMaxSize_m = 100.0;
constexpr double kMinResolution_m = 0.05, kMaxResolution_m = 0.5;
constexpr std::size_t kMaxCells = std::size_t{1} << 24;
/// The largest size a default can draw, per axis (for the cell count check).
constexpr double kMaxDefault_m[3] = {13.0, 12.0, 6.2};

const char* const kKindNames[] = {"rooms", "maze", "cave", "hall", "corridors", "outdoor"};

detail::Layout paint(WorldKind kind, const WorldGenParams& p, const detail::Cells& cells,
                     detail::Rng& rng) {
  switch (kind) {
    case WorldKind::kRooms:
      return detail::paint_rooms(p, cells, rng);
    case WorldKind::kMaze:
      return detail::paint_maze(p, cells, rng);
    case WorldKind::kCave:
      return detail::paint_cave(p, cells, rng);
    case WorldKind::kHall:
      return detail::paint_hall(p, cells, rng);
    case WorldKind::kCorridors:
      return detail::paint_corridors(p, cells, rng);
    case WorldKind::kOutdoor:
      return detail::paint_outdoor(p, cells, rng);
  }
  throw InvalidArgument("kind: unknown world kind " + std::to_string(static_cast<int>(kind)));
}

bool known(WorldKind kind) {
  const int k = static_cast<int>(kind);
  return k >= 0 && k < static_cast<int>(std::size(kKindNames));
}

}  // namespace

const char* to_string(WorldKind kind) {
  return known(kind) ? kKindNames[static_cast<int>(kind)] : "unknown";
}

WorldKind parse_world_kind(const std::string& name) {
  std::string list;
  for (WorldKind k : world_kinds()) {
    if (name == to_string(k)) return k;
    list += (list.empty() ? "" : ", ") + std::string(to_string(k));
  }
  throw InvalidArgument("kind: expected one of " + list + ", got '" + name + "'");
}

const std::vector<WorldKind>& world_kinds() {
  static const std::vector<WorldKind> kinds = {WorldKind::kRooms,     WorldKind::kMaze,
                                               WorldKind::kCave,      WorldKind::kHall,
                                               WorldKind::kCorridors, WorldKind::kOutdoor};
  return kinds;
}

const std::vector<std::string>& world_set_names() {
  static const std::vector<std::string> names = {"tuning", "test"};
  return names;
}

std::vector<std::uint64_t> world_set_seeds(const std::string& set_name) {
  std::uint64_t first = 0;
  if (set_name == "tuning") {
    first = 0;
  } else if (set_name == "test") {
    first = 1000;
  } else {
    throw InvalidArgument("set: expected tuning or test, got '" + set_name + "'");
  }
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = first; s < first + 20; ++s) seeds.push_back(s);
  return seeds;
}

void WorldGenParams::validate() const {
  if (!known(kind)) {
    throw InvalidArgument("kind: expected one of the world kinds, got " +
                          std::to_string(static_cast<int>(kind)));
  }
  if (!(std::isfinite(resolution_m) && resolution_m >= kMinResolution_m &&
        resolution_m <= kMaxResolution_m)) {
    throw InvalidArgument("resolution_m: expected a number in [" + fmt(kMinResolution_m) + ", " +
                          fmt(kMaxResolution_m) + "] m, got " + fmt(resolution_m));
  }
  // Whole micrometres keep every coordinate a short decimal (world_gen_finish.cpp).
  if (std::abs(resolution_m * 1e6 - std::round(resolution_m * 1e6)) > 1e-3) {
    throw InvalidArgument("resolution_m: expected a whole number of micrometres, got " +
                          fmt(resolution_m));
  }
  const char* const axes[] = {"size_m.x", "size_m.y", "size_m.z"};
  double cells = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double v = size_m[a];
    const double lo =
        a < 2 ? kMinSide_m : (kind == WorldKind::kOutdoor ? kMinOutdoorHeight_m : kMinHeight_m);
    if (!(std::isfinite(v) && (v == 0.0 || (v >= lo && v <= kMaxSize_m)))) {
      throw InvalidArgument(std::string(axes[a]) + ": expected 0 (the kind's default) or a size " +
                            "in [" + fmt(lo) + ", " + fmt(kMaxSize_m) + "] m for " +
                            to_string(kind) + ", got " + fmt(v));
    }
    cells *= std::round((v > 0.0 ? v : kMaxDefault_m[a]) / resolution_m);
  }
  if (cells > static_cast<double>(kMaxCells)) {
    throw InvalidArgument("size_m: " + fmt(cells) + " cells at resolution_m " + fmt(resolution_m) +
                          " is more than the " + std::to_string(kMaxCells) +
                          " the generator builds; use a smaller size or a coarser resolution");
  }
}

WorldSpec generate_world(const WorldGenParams& params) {
  params.validate();
  const detail::Cells cells{params.resolution_m};
  const std::string name = std::string(to_string(params.kind)) + "-" + std::to_string(params.seed);
  std::string why;
  for (int draw = 0; draw < kMaxDraws; ++draw) {
    // One stream per kind and draw, so rooms-7 and maze-7 share no draws (the same first
    // draws would give them the same footprint).
    const auto stream =
        static_cast<std::uint64_t>(static_cast<int>(params.kind) * kMaxDraws + draw);
    detail::Rng rng(detail::derived_seed(params.seed, stream));
    detail::Layout layout = paint(params.kind, params, cells, rng);
    if (auto spec = detail::finish_world(layout, name, params.resolution_m, rng, why)) {
      return *spec;
    }
  }
  throw InvalidArgument("kind " + std::string(to_string(params.kind)) + ", seed " +
                        std::to_string(params.seed) + ": no draw passed the checks in " +
                        std::to_string(kMaxDraws) + " tries (the last: " + why +
                        "); try a larger size_m");
}

}  // namespace harmex::sim
