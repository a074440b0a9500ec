#include "bench_collect.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <set>
#include <tuple>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/bench_tables.hpp"
#include "harmex/io/metrics_keys.hpp"
#include "harmex/plan/make_planner.hpp"

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;
namespace keys = io::metrics_keys;

std::string text_at(const nlohmann::ordered_json& m, const io::MetricsKey& key) {
  const std::string name(key.name);
  return m.is_object() && m.contains(name) && m[name].is_string() ? m[name].get<std::string>() : "";
}

// Every folder under runs/, in name order (the order `harmex bench` names them in).
std::vector<fs::path> run_folders(const fs::path& runs) {
  std::vector<fs::path> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(runs, ec)) {
    if (e.is_directory()) out.push_back(e.path());
  }
  if (ec) throw IoError(runs.string() + ": cannot list the run folders: " + ec.message());
  if (out.empty()) throw IoError(runs.string() + ": no run folder to collect");
  std::sort(out.begin(), out.end());
  return out;
}

// The tables' worlds (in the order met), planners (in the CLI's order) and counts of
// seeds and starts, from the runs themselves.
io::BenchTableSpec spec_of(const std::vector<io::BenchRun>& runs, std::uint64_t seed) {
  io::BenchTableSpec spec;
  spec.bootstrap_seed = seed;
  std::set<std::string> planners, worlds;
  std::set<int> seeds;
  std::set<std::tuple<std::string, double, double, double, double>> starts;
  for (const io::BenchRun& r : runs) {
    if (r.status != io::RunStatus::kOk) continue;
    if (worlds.insert(r.world).second) {
      spec.worlds.push_back({r.world, text_at(r.metrics, keys::kMode) == "2d"});
    }
    planners.insert(r.planner);
    seeds.insert(r.seed);
    auto n = [&](const io::MetricsKey& k) { return io::metric_number(r.metrics, k).value_or(0); };
    starts.emplace(r.world, n(keys::kStartX), n(keys::kStartY), n(keys::kStartZ),
                   n(keys::kStartYawDeg));
  }
  for (const std::string& p : plan::planner_names()) {
    if (planners.count(p) != 0) spec.planners.push_back(p);
  }
  spec.seeds = static_cast<int>(seeds.size());
  // Distinct starts per world; one start is the world's own (or one drawn: either way one).
  const std::size_t per_world = spec.worlds.empty() ? 0 : starts.size() / spec.worlds.size();
  spec.starts = per_world > 1 ? static_cast<int>(per_world) : 0;
  return spec;
}

}  // namespace

int collect_bench(const std::string& dir, std::uint64_t bootstrap_seed, bool report) {
  std::vector<io::BenchRun> runs;
  std::size_t unreadable = 0;
  for (const fs::path& folder : run_folders(fs::path(dir) / "runs")) {
    io::BenchRun run;
    io::read_run_metrics(folder, folder.string() + ".log", run);
    if (run.status != io::RunStatus::kOk) {
      ++unreadable;
      std::cerr << "harmex bench: " << folder.string() << ": " << run.why << "\n";
      continue;
    }
    run.world = text_at(run.metrics, keys::kWorld);
    run.planner = text_at(run.metrics, keys::kPlanner);
    run.seed = static_cast<int>(io::metric_number(run.metrics, keys::kSeed).value_or(0));
    runs.push_back(std::move(run));
  }
  const io::BenchTableSpec spec = spec_of(runs, bootstrap_seed);
  std::cout << io::write_bench_tables(dir, spec, runs) << "\nharmex bench: collected "
            << runs.size() << " runs from " << (fs::path(dir) / "runs").string() << "\n";
  if (report) draw_bench_report(dir);
  if (unreadable > 0) {
    std::cerr << "harmex bench: " << unreadable << " run folders held no readable metrics.json\n";
    return 1;
  }
  return 0;
}

}  // namespace harmex::cli
