// Procedural worlds nobody tuned on (issue #17): rooms, mazes, caves, halls, building wings
// and outdoor scenes, drawn from a seed on the map's voxel lattice. Every world is made of
// box solids whose faces lie on the lattice, so the ground truth (sim/ground_truth.hpp) is
// exact and `harmex world check` has nothing to note. The same parameters give the same
// world on any machine: the draws use only std::mt19937_64's raw output, which the C++
// standard fixes (the std::uniform_*_distribution algorithms are left to the library), and
// the geometry is integer arithmetic on cells.
//
// What generate_world guarantees, and checks on the world it returns (sim::World and
// sim::GroundTruth built from the spec):
// - the spec validates and its boxes rasterise to exactly the cells the layout painted;
// - every free cell in the bounds is reachable from the start (free pockets the layout left
//   apart are filled solid), that reachable part was at least kMinKeptFreeFraction of the
//   free cells before the filling, and it is at least kMinReachableShare of the bounds;
// - the start is a free cell with every cell within kStartClearanceCells (a cube) free,
//   kStartMaxHeight_m or less above the floor under it (the lowest floor where it can);
//   yaw drawn in whole degrees, pitch 0;
// - enclosed kinds (all but outdoor) have a whole envelope: the outermost cell layer of the
//   bounds is solid. Outdoor has a solid ground layer under every column, and free cells
//   in the top and side layers (an open sky and open sides).
// Each kind draws from its own stream of the seed; a draw that fails a check is drawn again
// from the next stream (the same way every time); after kMaxDraws failures generate_world
// throws InvalidArgument.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "harmex/sim/world_spec.hpp"

namespace harmex::sim {

enum class WorldKind {
  kRooms,      ///< rooms and doors on 1-2 floors (the seed picks), a shaft between floors
  kMaze,       ///< a grid maze on one floor: 1-cell walls, corridors 1.0-1.2 m wide
  kCave,       ///< smooth irregular free space: a thresholded value-noise field
  kHall,       ///< one big hall with pillars and furniture-sized boxes
  kCorridors,  ///< a building wing: a corridor with side rooms through doors
  /// Buildings and objects on solid ground; the sky and the sides open inside the bounds.
  /// Beyond them the ground goes on and a shell closes the scene, past the camera's range:
  /// the simulated camera clears no free space along a ray that hits nothing.
  kOutdoor,
};

/// "rooms", "maze", "cave", "hall", "corridors", "outdoor" (the CLI's --kind spelling).
const char* to_string(WorldKind kind);
/// The kind named so; throws InvalidArgument ("kind: expected one of ..., got 'x'").
WorldKind parse_world_kind(const std::string& name);
/// Every kind, in the order above.
const std::vector<WorldKind>& world_kinds();

/// The fixed world sets: every kind with each of the set's seeds. Constants are chosen on
/// "tuning" (seeds 0-19) only; results are reported on "test" (seeds 1000-1019).
const std::vector<std::string>& world_set_names();
/// The seeds of a set; throws InvalidArgument ("set: expected tuning or test, got 'x'").
std::vector<std::uint64_t> world_set_seeds(const std::string& set_name);

struct WorldGenParams {
  WorldKind kind = WorldKind::kRooms;
  std::uint64_t seed = 0;
  /// The bounds' size (x, y, z), rounded to whole cells; a component 0 takes the kind's
  /// default, drawn from the seed: footprint 8-12 m (corridors: 11-13 x 8-10 m), one floor
  /// 2.4-3.0 m high (rooms: 1-2 floors; outdoor: 5 m of ground and sky). For rooms, a
  /// given height holds as many storeys of at least 2.4 m as fit.
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  /// Voxel edge; walls are one cell thick, every other length is in metres and rounded to
  /// cells. A whole number of micrometres, in [0.05, 0.5].
  double resolution_m = 0.2;

  /// Throws InvalidArgument naming the field ("size_m: ...", "resolution_m: ...").
  void validate() const;
};

/// Draws the world: name "<kind>-<seed>", bounds [0, size], box solids, the camera's
/// defaults (CameraParams), scan_spacing_m 0.5, mode 3d. Validates the params first.
WorldSpec generate_world(const WorldGenParams& params);

/// Every cell within this many cells of the start (a cube) is free: 0.4 m at 0.2 m.
inline constexpr int kStartClearanceCells = 2;
/// The start's cell centre is at most this high above the floor under it (a camera height).
inline constexpr double kStartMaxHeight_m = 1.4;
/// The kept free component holds at least this share of the free cells the layout left.
inline constexpr double kMinKeptFreeFraction = 0.3;
/// The reachable cells are at least this share of the bounds' cells: no world of rock.
inline constexpr double kMinReachableShare = 0.2;
/// Draws before generate_world gives up on a seed.
inline constexpr int kMaxDraws = 16;

}  // namespace harmex::sim
