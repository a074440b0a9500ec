#include "harmex/io/bench_ratios.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <random>
#include <sstream>
#include <tuple>

#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"

namespace harmex::io {

namespace keys = metrics_keys;

void BootstrapParams::validate() const {
  if (resamples < 1) throw InvalidArgument("bootstrap: resamples must be >= 1");
  if (!(level > 0.0 && level < 1.0)) throw InvalidArgument("bootstrap: level must be in (0, 1)");
}

namespace {

double mean_of(const std::vector<double>& v) {
  double sum = 0.0;
  for (double x : v) sum += x;
  return sum / static_cast<double>(v.size());
}

// The q-quantile of sorted values, interpolated between order statistics.
double quantile(const std::vector<double>& sorted, double q) {
  const double at = q * static_cast<double>(sorted.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(at));
  if (i + 1 >= sorted.size()) return sorted.back();
  return sorted[i] + (at - static_cast<double>(i)) * (sorted[i + 1] - sorted[i]);
}

}  // namespace

BootstrapInterval bootstrap_mean(const std::vector<double>& values, const BootstrapParams& params) {
  params.validate();
  BootstrapInterval out;
  if (values.empty()) return out;
  out.mean = mean_of(values);
  std::mt19937_64 rng(params.seed);
  std::vector<double> means(static_cast<std::size_t>(params.resamples));
  std::vector<double> sample(values.size());
  for (double& m : means) {
    for (double& s : sample) s = values[uniform_below(rng, values.size())];
    m = mean_of(sample);
  }
  std::sort(means.begin(), means.end());
  const double tail = 0.5 * (1.0 - params.level);
  out.low = quantile(means, tail);
  out.high = quantile(means, 1.0 - tail);
  return out;
}

namespace {

struct RatioMetric {
  const char* name;
  MetricsKey key;
};
constexpr RatioMetric kRatioMetrics[] = {{"path_length_m", keys::kPathLengthM},
                                         {"scans", keys::kScans}};

// What pairs two runs: the same start pose and seed (the world is matched by the caller).
using PairKey = std::tuple<double, double, double, double, int>;

std::optional<PairKey> pair_key(const BenchRun& r) {
  const auto x = metric_number(r.metrics, keys::kStartX);
  const auto y = metric_number(r.metrics, keys::kStartY);
  const auto z = metric_number(r.metrics, keys::kStartZ);
  const auto yaw = metric_number(r.metrics, keys::kStartYawDeg);
  if (!x || !y || !z || !yaw) return std::nullopt;
  return PairKey{*x, *y, *z, *yaw, r.seed};
}

// A planner's complete runs on a world (or on every world: world empty), by pair key.
std::map<std::pair<std::string, PairKey>, const BenchRun*> complete_runs(
    const std::vector<BenchRun>& runs, const std::string& world, const std::string& planner,
    std::size_t& other) {
  std::map<std::pair<std::string, PairKey>, const BenchRun*> out;
  for (const BenchRun& r : runs) {
    if (r.planner != planner || (!world.empty() && r.world != world)) continue;
    const auto key = ended_complete(r) ? pair_key(r) : std::nullopt;
    if (!key || !out.emplace(std::make_pair(r.world, *key), &r).second) ++other;
  }
  return out;
}

PairedRatio ratio_of(const std::vector<BenchRun>& runs, const std::string& world,
                     const std::string& a, const std::string& b, const RatioMetric& metric,
                     std::uint64_t seed) {
  PairedRatio out;
  out.world = world.empty() ? "all" : world;
  out.planner_a = a;
  out.planner_b = b;
  out.metric = metric.name;
  std::size_t unpaired = 0;
  const auto runs_a = complete_runs(runs, world, a, unpaired);
  const auto runs_b = complete_runs(runs, world, b, unpaired);
  std::vector<double> ratios;
  for (const auto& [key, ra] : runs_a) {
    const auto it = runs_b.find(key);
    const auto va = metric_number(ra->metrics, metric.key);
    const auto vb =
        it == runs_b.end() ? std::nullopt : metric_number(it->second->metrics, metric.key);
    if (!va || !vb || !(*vb > 0.0)) continue;
    ratios.push_back(*va / *vb);
    out.a_smaller += *va < *vb;
  }
  out.pairs = ratios.size();
  out.unpaired = unpaired + (runs_a.size() - out.pairs) + (runs_b.size() - out.pairs);
  BootstrapParams bp;
  bp.seed = stream_seed(seed, out.world + "/" + a + "/" + b + "/" + metric.name);
  out.ratio = bootstrap_mean(ratios, bp);
  return out;
}

}  // namespace

std::vector<PairedRatio> paired_ratios(const BenchTableSpec& spec,
                                       const std::vector<BenchRun>& runs, std::uint64_t seed) {
  std::vector<std::string> worlds;
  for (const BenchWorld& w : spec.worlds) worlds.push_back(w.name);
  if (worlds.size() > 1) worlds.push_back("");  // every world pooled
  std::vector<PairedRatio> out;
  for (const std::string& w : worlds) {
    for (std::size_t i = 0; i < spec.planners.size(); ++i) {
      for (std::size_t j = i + 1; j < spec.planners.size(); ++j) {
        for (const RatioMetric& m : kRatioMetrics) {
          out.push_back(ratio_of(runs, w, spec.planners[i], spec.planners[j], m, seed));
        }
      }
    }
  }
  return out;
}

namespace {

std::string fixed3(double v) {
  if (std::isnan(v)) return "-";
  std::ostringstream s;
  s << std::fixed << std::setprecision(3) << v;
  return s.str();
}

}  // namespace

std::string ratios_markdown(const std::vector<PairedRatio>& ratios) {
  if (ratios.empty()) return "";
  std::ostringstream md;
  md << "\n## Paired ratios\n\n"
        "a / b: the mean over pairs of a's value over b's from the same start and seed, both "
        "runs `complete`, with a 95 % bootstrap interval; below 1, a needs less. \"a less\": "
        "the pairs where a's value is lower. Unpaired: runs left out (not complete, or no "
        "partner).\n\n"
        "| world | a / b | metric | pairs | mean ratio | 95 % interval | a less | unpaired |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const PairedRatio& r : ratios) {
    md << "| " << r.world << " | " << r.planner_a << " / " << r.planner_b << " | " << r.metric
       << " | " << r.pairs << " | " << fixed3(r.ratio.mean) << " | [" << fixed3(r.ratio.low) << ", "
       << fixed3(r.ratio.high) << "] | " << r.a_smaller << "/" << r.pairs << " | " << r.unpaired
       << " |\n";
  }
  return md.str();
}

std::string ratios_csv(const std::vector<PairedRatio>& ratios) {
  std::ostringstream csv;
  csv << "world,planner_a,planner_b,metric,pairs,mean,ci_low,ci_high,a_smaller,unpaired\n"
      << std::setprecision(10);
  for (const PairedRatio& r : ratios) {
    csv << r.world << "," << r.planner_a << "," << r.planner_b << "," << r.metric << "," << r.pairs;
    for (double v : {r.ratio.mean, r.ratio.low, r.ratio.high}) {
      csv << ",";
      if (!std::isnan(v)) csv << v;
    }
    csv << "," << r.a_smaller << "," << r.unpaired << "\n";
  }
  return csv.str();
}

}  // namespace harmex::io
