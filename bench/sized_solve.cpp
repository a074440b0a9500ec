// Does the solve sized to the flux streamline's need (the explorer's default: a loose
// residual target, re-solved tighter only where the path crosses a cell whose flux does not
// balance, StreamlineParams::path_balance_ratio) lead where a tightly converged field leads?
// Explores each world with the default harmonic planner and, at every plan, solves the same
// request again cold to a relative residual of 1e-12 and traces it: counts the plans whose
// target frontier cell is the same, and the solve time of the two. The loop follows the sized
// planner, so the exploration is the default's.
//
//   build/bench/harmex_bench_sized_solve [--max-scans N] [world ...]   (default: paper_room,
//   paper_room_51 and maze, 300 scans each, as the README quotes)
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "harmex/explore/explorer.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/harmonic_planner.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"

namespace {

using namespace harmex;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// Plans with the sized planner and, beside it, a cold tight solve of the same request.
class ComparingPlanner : public plan::Planner {
 public:
  explicit ComparingPlanner(const plan::HarmonicPlannerParams& sized) : sized_(sized) {
    plan::HarmonicPlannerParams tight = sized;
    tight.solver.tolerance = 1e-12;
    tight.streamline.path_balance_ratio = 0.0;
    tight.warm_start = false;
    tight_params_ = tight;
  }
  std::string name() const override { return "harmonic"; }
  plan::PlanResult plan(const plan::PlanRequest& request) override {
    auto t0 = std::chrono::steady_clock::now();
    plan::PlanResult r = sized_.plan(request);
    sized_s += seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    plan::HarmonicPlanner tight(tight_params_);
    const plan::PlanResult t = tight.plan(request);
    tight_s += seconds_since(t0);
    if (r.target && t.target) {
      ++compared;
      if (*r.target == *t.target) ++same_target;
    }
    solves += r.solves;
    ++plans;
    return r;
  }
  int plans = 0, compared = 0, same_target = 0, solves = 0;
  double sized_s = 0.0, tight_s = 0.0;

 private:
  plan::HarmonicPlanner sized_;
  plan::HarmonicPlannerParams tight_params_;
};

void run_world(const std::string& name, int max_scans) {
  const std::string file = std::string(HARMEX_SOURCE_DIR) + "/worlds/" + name + ".yaml";
  sim::WorldSpec spec = io::load_world(file);
  io::RunConfig config;
  io::apply_world(config, spec);
  const sim::World world = sim::World::build(spec);
  sim::DepthCamera camera(world, spec.camera, 0);
  sources::SimDepthSource source(camera);
  ComparingPlanner planner(config.planners.harmonic);
  explore::ExplorerParams params = config.explorer;
  params.map.resolution_m = spec.resolution_m;
  params.bounds = spec.bounds;
  params.max_scans = max_scans;
  const explore::ExplorationResult r =
      explore::Explorer(params, source, planner)
          .run(spec.start.position, spec.start.yaw_deg, spec.start.pitch_deg);
  std::printf("| %s | %d | %s | %d | %d | %d of %d (%.1f %%) | %.3f | %.3f | %.2f |\n",
              name.c_str(), r.scans, explore::to_string(r.termination), planner.plans,
              planner.solves, planner.same_target, planner.compared,
              planner.compared ? 100.0 * planner.same_target / planner.compared : 0.0,
              planner.sized_s / std::max(planner.plans, 1),
              planner.tight_s / std::max(planner.plans, 1),
              planner.tight_s / std::max(planner.sized_s, 1e-12));
}

}  // namespace

int main(int argc, char** argv) {
  int max_scans = 300;
  std::vector<std::string> worlds;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--max-scans") == 0 && i + 1 < argc) {
      max_scans = std::atoi(argv[++i]);
    } else {
      worlds.emplace_back(argv[i]);
    }
  }
  if (worlds.empty()) worlds = {"paper_room", "paper_room_51", "maze"};
  std::printf("Sized solve against a cold 1e-12 solve of every plan (up to %d scans a world)\n\n",
              max_scans);
  std::printf(
      "| world | scans | termination | plans | solves (sized) | same target | sized s/plan | "
      "1e-12 s/plan | time ratio |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& w : worlds) run_world(w, max_scans);
  return 0;
}
