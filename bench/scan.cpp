// The cost of one scan at the paper's 512 x 384 (section VII-B, the Bumblebee2) against the
// default 128 x 96, in one run: sense (sim::DepthCamera::render: Embree packets of 8 along
// each image row, rows over the 2 threads the loop's camera uses) and integrate
// (map::OccupancyMap::integrate_depth into an empty map, Eq. (13), exact and with OctoMap's
// discretised insertion, MapParams::discretize), on paper_room from its start pose: a run's
// first scan. Prints the time ratios 512 x 384 / 128 x 96 (the baseline) for sense and for
// each insertion, and how far the discretised map of that scan is from the exact one, cell
// by cell. The exact insertion is timed also with OctoMap's own update
// (min_clear_chord_fraction 0), so the chord rule's cost is a ratio in the same run.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdio>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "harmex/io/world_file.hpp"
#include "harmex/map/occupancy_map.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/world.hpp"

namespace {

using namespace harmex;

constexpr int kSmall = 128;  // the default camera, 128 x 96
constexpr int kLarge = 512;  // the paper's, 512 x 384

struct Fixture {
  sim::WorldSpec spec = io::load_world(std::string(HARMEX_SOURCE_DIR) + "/worlds/paper_room.yaml");
  sim::World world{spec};
  Eigen::Isometry3d pose =
      camera_pose(spec.start.position, spec.start.yaw_deg, spec.start.pitch_deg);

  sim::CameraParams camera(int width) const {
    sim::CameraParams c = spec.camera;
    c.width = width;
    c.height = width * 3 / 4;
    return c;
  }
  map::MapParams map_params(bool discretize, bool chord_rule = true) const {
    map::MapParams p;
    p.resolution_m = spec.resolution_m;
    p.discretize = discretize;
    if (!chord_rule) p.min_clear_chord_fraction = 0.0;
    return p;
  }
  /// The start pose's depth image at `width` (rendered once).
  const DepthImage& image(int width) {
    auto it = images.find(width);
    if (it == images.end()) {
      sim::DepthCamera cam(world, camera(width), 0);
      it = images.emplace(width, cam.render(pose)).first;
    }
    return it->second;
  }
  std::map<int, DepthImage> images;
};

Fixture& fixture() {
  static Fixture f;
  return f;
}

void BM_Sense(benchmark::State& state) {
  Fixture& f = fixture();
  sim::DepthCamera cam(f.world, f.camera(static_cast<int>(state.range(0))), 0);
  for (auto _ : state) benchmark::DoNotOptimize(cam.render(f.pose));
  state.counters["rays/s"] =
      benchmark::Counter(static_cast<double>(cam.rays_cast()), benchmark::Counter::kIsRate);
}

void BM_Integrate(benchmark::State& state) {
  Fixture& f = fixture();
  const int width = static_cast<int>(state.range(0));
  const sim::CameraParams c = f.camera(width);
  const DepthImage& depth = f.image(width);
  const PinholeIntrinsics k = c.intrinsics();
  const map::MapParams params = f.map_params(state.range(1) != 0, state.range(2) != 0);
  map::OccupancyMap map(params);
  map::IntegrationStats s;
  for (auto _ : state) {
    state.PauseTiming();
    map = map::OccupancyMap(params);  // each scan into an empty map: the run's first scan
    state.ResumeTiming();
    s = map.integrate_depth(depth, k, f.pose, c.max_range_m);
  }
  state.counters["rays_cast"] = static_cast<double>(s.rays_cast());
  state.counters["traced"] = static_cast<double>(s.traced_rays);
  state.counters["cell_steps"] = static_cast<double>(s.ray_steps);
}

BENCHMARK(BM_Sense)
    ->ArgName("width")
    ->Arg(kSmall)
    ->Arg(kLarge)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Integrate)
    ->ArgNames({"width", "discretize", "chord_rule"})
    ->ArgsProduct({{kSmall, kLarge}, {0, 1}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Each benchmark's best real time per iteration (ms) over repetitions: other work on a
// shared machine only ever adds time (--benchmark_repetitions=N).
class Recorder : public benchmark::ConsoleReporter {
 public:
  std::map<std::string, double> ms;
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const Run& r : runs) {
      if (r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
      const double t = 1e3 * r.real_accumulated_time / static_cast<double>(r.iterations);
      auto [it, fresh] = ms.emplace(r.benchmark_name(), t);
      if (!fresh) it->second = std::min(it->second, t);
    }
    ConsoleReporter::ReportRuns(runs);
  }
  /// The time of `name`, or a negative number if it did not run (a --benchmark_filter).
  double at(const std::string& name) const {
    const auto it = ms.find(name);
    return it == ms.end() ? -1.0 : it->second;
  }
};

std::string sense_name(int width) {
  return "BM_Sense/width:" + std::to_string(width) + "/real_time";
}
std::string integrate_name(int width, bool discretize, bool chord_rule = true) {
  return "BM_Integrate/width:" + std::to_string(width) + "/discretize:" + (discretize ? "1" : "0") +
         "/chord_rule:" + (chord_rule ? "1" : "0") + "/real_time";
}

void print_ratio(const char* what, double small_ms, double large_ms) {
  if (small_ms <= 0.0 || large_ms <= 0.0) return;
  std::printf("  %-24s %8.3f ms  %8.3f ms  %6.1fx\n", what, small_ms, large_ms,
              large_ms / small_ms);
}

/// One scan's map, discretised against exact, over the cells of the box both maps know.
void print_map_difference(int width) {
  Fixture& f = fixture();
  const sim::CameraParams c = f.camera(width);
  map::OccupancyMap exact(f.map_params(false)), merged(f.map_params(true));
  const map::IntegrationStats se =
      exact.integrate_depth(f.image(width), c.intrinsics(), f.pose, c.max_range_m);
  const map::IntegrationStats sd =
      merged.integrate_depth(f.image(width), c.intrinsics(), f.pose, c.max_range_m);
  Eigen::Vector3d lo, hi, lo2, hi2;
  if (!exact.known_bounds(lo, hi) || !merged.known_bounds(lo2, hi2)) return;
  lo = lo.cwiseMin(lo2);
  hi = hi.cwiseMax(hi2);
  const double h = exact.resolution_m();
  std::size_t known = 0, free_lost = 0, free_gained = 0, gained_in_solid = 0, other = 0;
  for (double z = lo.z() + h / 2; z < hi.z(); z += h) {
    for (double y = lo.y() + h / 2; y < hi.y(); y += h) {
      for (double x = lo.x() + h / 2; x < hi.x(); x += h) {
        const map::CellState a = exact.state_at({x, y, z});
        const map::CellState b = merged.state_at({x, y, z});
        known += a != map::CellState::kUnknown;
        if (a == b) continue;
        if (a == map::CellState::kFree && b == map::CellState::kUnknown) {
          ++free_lost;
        } else if (b == map::CellState::kFree && a == map::CellState::kUnknown) {
          ++free_gained;
          gained_in_solid += f.world.is_inside_solid({x, y, z});
        } else {
          ++other;
        }
      }
    }
  }
  const double percent = 100.0 / static_cast<double>(std::max<std::size_t>(known, 1));
  std::printf(
      "  %dx%d: %llu rays cast, %llu traced discretised; of the exact map's %zu known cells, "
      "%zu free are unknown discretised (%.1f %%); %zu unknown are free discretised (%.1f %%), "
      "%zu of them inside a solid; %zu other differences\n",
      width, c.height, static_cast<unsigned long long>(se.rays_cast()),
      static_cast<unsigned long long>(sd.traced_rays), known, free_lost,
      percent * static_cast<double>(free_lost), free_gained,
      percent * static_cast<double>(free_gained), gained_in_solid, other);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  Recorder rec;
  benchmark::RunSpecifiedBenchmarks(&rec);
  benchmark::Shutdown();
  std::printf(
      "one scan on paper_room from its start pose, best repetition (real time):\n"
      "  %-24s %11s  %11s  %7s\n",
      "", "128x96", "512x384", "ratio");
  print_ratio("sense (render)", rec.at(sense_name(kSmall)), rec.at(sense_name(kLarge)));
  print_ratio("integrate, exact", rec.at(integrate_name(kSmall, false)),
              rec.at(integrate_name(kLarge, false)));
  print_ratio("integrate, discretised", rec.at(integrate_name(kSmall, true)),
              rec.at(integrate_name(kLarge, true)));
  const double exact = rec.at(integrate_name(kLarge, false));
  const double merged = rec.at(integrate_name(kLarge, true));
  if (exact > 0.0 && merged > 0.0) {
    std::printf("  discretised / exact at 512x384: %.3f\n", merged / exact);
  }
  for (int width : {kSmall, kLarge}) {
    const double with_rule = rec.at(integrate_name(width, false, true));
    const double octomaps = rec.at(integrate_name(width, false, false));
    if (with_rule > 0.0 && octomaps > 0.0) {
      std::printf("  exact, the chord rule / OctoMap's own update at %dx%d: %.3f\n", width,
                  width * 3 / 4, with_rule / octomaps);
    }
  }
  std::printf("that scan's map, discretised against exact:\n");
  print_map_difference(kSmall);
  print_map_difference(kLarge);
  return 0;
}
