// Simulator speed on the paper's world: camera rays per second (packets of 8 vs one
// rtcIntersect1 per ray, the baseline) and GroundTruth::coverage() per call (one walk over
// the map's leaves vs a tree search per ground-truth cell, the baseline).
#include <benchmark/benchmark.h>
#include <octomap/OcTree.h>

#include <random>

#include "harmex/io/world_file.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"

namespace {

using namespace harmex;

struct Fixture {
  sim::WorldSpec spec = io::load_world(std::string(HARMEX_SOURCE_DIR) + "/worlds/paper_room.yaml");
  sim::World world{spec};
  sim::GroundTruth truth{world};
  std::vector<Eigen::Isometry3d> poses;
  map::OccupancyMap map;
  Fixture() {
    std::mt19937_64 rng(1);
    std::uniform_int_distribution<int> c(0, 50);
    std::uniform_real_distribution<double> yaw(-180, 180), pitch(-60, 60);
    while (poses.size() < 90) {
      const Eigen::Vector3i k = truth.min_index() + Eigen::Vector3i(c(rng), c(rng), c(rng));
      if (truth.flags(k) & sim::GroundTruth::kReachable) {
        poses.push_back(camera_pose(truth.center(k), yaw(rng), pitch(rng)));
      }
    }
    sim::DepthCamera camera(world, spec.camera, 1);
    for (const auto& p : poses) {
      map.integrate_depth(camera.render(p), camera.intrinsics(), p, spec.camera.max_range_m);
    }
  }
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_RaysSingle(benchmark::State& state) {  // baseline
  Fixture& f = fixture();
  const PinholeIntrinsics k = f.spec.camera.intrinsics();
  std::size_t i = 0, rays = 0;
  for (auto _ : state) {
    const Eigen::Isometry3d& p = f.poses[i++ % f.poses.size()];
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        benchmark::DoNotOptimize(
            f.world.raycast(p.translation(), p.linear() * k.ray(u, v).normalized(), 1e30));
      }
    }
    rays += static_cast<std::size_t>(k.width) * k.height;
  }
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(rays), benchmark::Counter::kIsRate);
}

void BM_RenderPackets(benchmark::State& state) {
  Fixture& f = fixture();
  sim::DepthCamera camera(f.world, f.spec.camera, 1, static_cast<int>(state.range(0)));
  std::size_t i = 0;
  for (auto _ : state) benchmark::DoNotOptimize(camera.render(f.poses[i++ % f.poses.size()]));
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(camera.rays_cast()), benchmark::Counter::kIsRate);
}

void BM_CoveragePerCellSearch(benchmark::State& state) {  // baseline
  Fixture& f = fixture();
  for (auto _ : state) {
    std::size_t seen = 0;
    const Eigen::Vector3i& d = f.truth.dims();
    for (int z = 0; z < d.z(); ++z) {
      for (int y = 0; y < d.y(); ++y) {
        for (int x = 0; x < d.x(); ++x) {
          const Eigen::Vector3i k = f.truth.min_index() + Eigen::Vector3i(x, y, z);
          const std::uint8_t fl = f.truth.flags(k);
          if (!(fl & (sim::GroundTruth::kSurface | sim::GroundTruth::kReachable))) continue;
          const map::CellState s = f.map.state_at(f.truth.center(k));
          seen += ((fl & sim::GroundTruth::kSurface) && s == map::CellState::kOccupied) ||
                  ((fl & sim::GroundTruth::kReachable) && s == map::CellState::kFree);
        }
      }
    }
    benchmark::DoNotOptimize(seen);
  }
}

void BM_Coverage(benchmark::State& state) {
  Fixture& f = fixture();
  for (auto _ : state) benchmark::DoNotOptimize(f.truth.coverage(f.map));
}

BENCHMARK(BM_RaysSingle)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_RenderPackets)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_CoveragePerCellSearch)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Coverage)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
