// Cave: smooth irregular free space. Two octaves of value noise (random values on a coarse
// lattice, trilinearly interpolated) give a field on blocks of 2 x 2 x 2 cells (0.4 m); its
// highest share is free, the rest solid; a few passes of a majority cellular automaton
// round off single-block spikes and slots, and an opening widens every passage to two
// blocks. Blocks rather than cells: a surface stepping every cell needs a box per step and
// layer (some 1,500 boxes for 10 x 10 x 3.6 m, against 100-300 on blocks), and a one-cell
// nook is a face a camera barely sees. All integer arithmetic: the same on every machine.
#include <algorithm>
#include <cstdint>

#include "sim/world_gen_layouts.hpp"

namespace harmex::sim::detail {

namespace {

constexpr double kHeightMin_m = 3.2, kHeightMax_m = 4.0;
constexpr double kCoarseXY_m = 1.6, kCoarseZ_m = 1.0;            // the lattice spacings of octave 1
constexpr double kFineXY_m = 0.8, kFineZ_m = 0.6;                // octave 2, at half the weight
constexpr int kFreeMin_permille = 450, kFreeMax_permille = 600;  // free before smoothing
constexpr int kSmoothingPasses = 3;
constexpr double kBlock_m = 0.4;  // the field's voxel, a whole number of cells

/// Value noise on the grid's cells: lattice values in [0, 255] every `spacing` cells,
/// interpolated. Returns each cell's value times spacing.x * spacing.y * spacing.z.
std::vector<std::int64_t> value_noise(const Eigen::Vector3i& dims, const Eigen::Vector3i& spacing,
                                      Rng& rng) {
  const Eigen::Vector3i n = dims.cwiseQuotient(spacing) + Eigen::Vector3i::Constant(2);
  std::vector<int> lattice(static_cast<std::size_t>(n.x()) * n.y() * n.z());
  for (int& v : lattice) v = uniform_int(rng, 0, 255);
  auto at = [&](int x, int y, int z) {
    return static_cast<std::int64_t>(
        lattice[(static_cast<std::size_t>(z) * n.y() + y) * n.x() + x]);
  };
  std::vector<std::int64_t> out(static_cast<std::size_t>(dims.x()) * dims.y() * dims.z());
  std::size_t i = 0;
  for (int z = 0; z < dims.z(); ++z) {
    for (int y = 0; y < dims.y(); ++y) {
      for (int x = 0; x < dims.x(); ++x, ++i) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3i k = c.cwiseQuotient(spacing);
        const Eigen::Vector3i f = c - k.cwiseProduct(spacing);  // weight of the upper corner
        std::int64_t sum = 0;
        for (int corner = 0; corner < 8; ++corner) {
          std::int64_t w = 1;
          Eigen::Vector3i q = k;
          for (int a = 0; a < 3; ++a) {
            const bool upper = (corner >> a) & 1;
            q[a] += upper ? 1 : 0;
            w *= upper ? f[a] : spacing[a] - f[a];
          }
          sum += w * at(q.x(), q.y(), q.z());
        }
        out[i] = sum;
      }
    }
  }
  return out;
}

/// One majority pass: a block becomes solid if most of its 27-block neighbourhood (itself
/// included) is. Beyond the grid's faces the blocks repeat the face's (clamped), so the
/// envelope neither grows into the cave nor opens.
void smooth(CellGrid& grid) {
  const Eigen::Vector3i& d = grid.dims();
  CellGrid next = grid;
  for (int z = 0; z < d.z(); ++z) {
    for (int y = 0; y < d.y(); ++y) {
      for (int x = 0; x < d.x(); ++x) {
        int solid = 0;
        for (int dz = -1; dz <= 1; ++dz) {
          for (int dy = -1; dy <= 1; ++dy) {
            for (int dx = -1; dx <= 1; ++dx) {
              const Eigen::Vector3i n(x + dx, y + dy, z + dz);
              solid += grid.solid(n.cwiseMax(0).cwiseMin(d - Eigen::Vector3i::Ones()));
            }
          }
        }
        next.set({x, y, z}, solid >= 14);
      }
    }
  }
  grid = std::move(next);
}

/// Morphological opening of the free blocks by a cube of 2 x 2 x 2: a free block stays free
/// only inside some wholly free cube, so no passage is narrower than two blocks (0.8 m), of
/// the order of the other kinds' doors. A one-block (0.4 m) hole closes for a robot radius
/// of 0.2 m (explore --robot-radius inflates obstacles by it) and splits the cave.
void open_free(CellGrid& blocks) {
  const Eigen::Vector3i& d = blocks.dims();
  CellGrid opened(d);
  opened.fill({Eigen::Vector3i::Zero(), d}, true);
  for (int z = 0; z + 1 < d.z(); ++z) {
    for (int y = 0; y + 1 < d.y(); ++y) {
      for (int x = 0; x + 1 < d.x(); ++x) {
        const CellBox cube{{x, y, z}, {x + 2, y + 2, z + 2}};
        bool free = true;
        for (int c = 0; c < 8 && free; ++c) {
          free = !blocks.solid(cube.lo + Eigen::Vector3i(c & 1, (c >> 1) & 1, c >> 2));
        }
        if (free) opened.fill(cube, false);
      }
    }
  }
  blocks = std::move(opened);
}

}  // namespace

Layout paint_cave(const WorldGenParams& params, const Cells& cells, Rng& rng) {
  const int nx = cells.axis(params.size_m.x(), kFootprintMin_m, kFootprintMax_m, rng);
  const int ny = cells.axis(params.size_m.y(), kFootprintMin_m, kFootprintMax_m, rng);
  const int nz = cells.axis(params.size_m.z(), kHeightMin_m, kHeightMax_m, rng);
  const Eigen::Vector3i dims(nx, ny, nz);
  // The blocks tile the interior (inside the 1-cell envelope); the last ones may stick out.
  const int block = cells.of(kBlock_m);
  const Cells blocks{cells.resolution_m * block};
  const Eigen::Vector3i inner = dims - Eigen::Vector3i::Constant(2);
  const Eigen::Vector3i bdims = (inner + Eigen::Vector3i::Constant(block - 1)) / block;
  const Eigen::Vector3i coarse(blocks.of(kCoarseXY_m), blocks.of(kCoarseXY_m),
                               blocks.of(kCoarseZ_m));
  const Eigen::Vector3i fine(blocks.of(kFineXY_m), blocks.of(kFineXY_m), blocks.of(kFineZ_m));
  const std::vector<std::int64_t> a = value_noise(bdims, coarse, rng);
  const std::vector<std::int64_t> b = value_noise(bdims, fine, rng);
  // The field a + b / 2 on one scale: 2 * a * db + b * da.
  const std::int64_t da = coarse.prod(), db = fine.prod();
  std::vector<std::int64_t> field(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) field[i] = 2 * a[i] * db + b[i] * da;

  // The threshold that frees the drawn share of the blocks (their highest field values).
  // Integers: a floating-point product could round differently where the compiler fuses
  // a multiply-add.
  const auto share =
      static_cast<std::size_t>(uniform_int(rng, kFreeMin_permille, kFreeMax_permille));
  const std::size_t k = field.size() * share / 1000;
  std::vector<std::int64_t> sorted = field;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(k), sorted.end(),
                   std::greater<>());
  const std::int64_t threshold = sorted[k];
  CellGrid solid_blocks(bdims);
  for (std::size_t i = 0; i < field.size(); ++i) solid_blocks.set(i, field[i] <= threshold);
  for (int pass = 0; pass < kSmoothingPasses; ++pass) smooth(solid_blocks);
  open_free(solid_blocks);

  Layout layout{CellGrid(dims), true, {}};
  CellGrid& grid = layout.grid;
  grid.fill_envelope(true);
  for (int z = 1; z + 1 < nz; ++z) {
    for (int y = 1; y + 1 < ny; ++y) {
      for (int x = 1; x + 1 < nx; ++x) {
        const Eigen::Vector3i c(x, y, z);
        const Eigen::Vector3i blk = (c - Eigen::Vector3i::Ones()) / block;
        grid.set(c, solid_blocks.solid(blk));
      }
    }
  }
  return layout;
}

}  // namespace harmex::sim::detail
