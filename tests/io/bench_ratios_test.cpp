// io::bench_ratios: the bootstrap interval on known data, and the pairing of runs by world,
// start and seed on hand-made runs (only complete runs pair; the rest are counted).
#include "harmex/io/bench_ratios.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"

namespace harmex::io {
namespace {

using Json = nlohmann::ordered_json;

TEST(Bootstrap, OneValueOrEqualValuesHaveNoSpread) {
  BootstrapParams p;
  const BootstrapInterval one = bootstrap_mean({2.5}, p);
  EXPECT_EQ(one.mean, 2.5);
  EXPECT_EQ(one.low, 2.5);
  EXPECT_EQ(one.high, 2.5);
  const BootstrapInterval same = bootstrap_mean({1.0, 1.0, 1.0}, p);
  EXPECT_EQ(same.low, 1.0);
  EXPECT_EQ(same.high, 1.0);
  EXPECT_TRUE(std::isnan(bootstrap_mean({}, p).mean));
}

TEST(Bootstrap, IntervalMatchesTheNormalTheoryOneForManyValues) {
  // 400 draws of N(1, 0.2^2): the mean's 95 % interval is about +-1.96 * 0.2 / 20 wide.
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(1.0, 0.2);
  std::vector<double> v(400);
  for (double& x : v) x = normal(rng);
  BootstrapParams p;
  p.seed = 11;
  const BootstrapInterval b = bootstrap_mean(v, p);
  double sd = 0.0;
  for (double x : v) sd += (x - b.mean) * (x - b.mean);
  sd = std::sqrt(sd / (v.size() - 1));
  const double half = 1.96 * sd / std::sqrt(static_cast<double>(v.size()));
  EXPECT_LT(b.low, b.mean);
  EXPECT_GT(b.high, b.mean);
  EXPECT_NEAR(b.mean - b.low, half, 0.15 * half);
  EXPECT_NEAR(b.high - b.mean, half, 0.15 * half);
  // The same seed, the same interval; another seed, nearly the same.
  const BootstrapInterval again = bootstrap_mean(v, p);
  EXPECT_EQ(again.low, b.low);
  EXPECT_EQ(again.high, b.high);
  p.seed = 12;
  EXPECT_NEAR(bootstrap_mean(v, p).low, b.low, 0.1 * half);
}

TEST(Bootstrap, BadParamsAreErrors) {
  BootstrapParams p;
  p.level = 1.0;
  EXPECT_THROW(bootstrap_mean({1.0}, p), InvalidArgument);
  p.level = 0.9;
  p.resamples = 0;
  EXPECT_THROW(bootstrap_mean({1.0}, p), InvalidArgument);
}

BenchRun run(const std::string& world, const std::string& planner, double start_x, int seed,
             double path_m, int scans, const std::string& termination = "complete") {
  BenchRun r;
  r.world = world;
  r.planner = planner;
  r.seed = seed;
  r.status = RunStatus::kOk;
  r.metrics = {{"termination", termination},
               {"path_length_m", path_m},
               {"scans", scans},
               {"start", {{"x", start_x}, {"y", 1.0}, {"z", 1.0}, {"yaw_deg", 0.0}}}};
  return r;
}

BenchTableSpec spec_of(std::vector<std::string> worlds) {
  BenchTableSpec spec;
  for (const auto& w : worlds) spec.worlds.push_back({w, false});
  spec.planners = {"harmonic", "frontier"};
  return spec;
}

TEST(PairedRatios, RunsPairByStartAndSeedAndOnlyWhenBothAreComplete) {
  const std::vector<BenchRun> runs = {
      run("w", "harmonic", 1.0, 0, 10.0, 5),
      run("w", "frontier", 1.0, 0, 20.0, 10),
      run("w", "harmonic", 2.0, 0, 30.0, 6),
      run("w", "frontier", 2.0, 0, 20.0, 12),
      // Same start, another seed: its own pair.
      run("w", "harmonic", 2.0, 1, 15.0, 6),
      run("w", "frontier", 2.0, 1, 30.0, 12),
      // A start only harmonic ran, and a pair whose frontier run did not complete.
      run("w", "harmonic", 3.0, 0, 99.0, 9),
      run("w", "harmonic", 4.0, 0, 10.0, 9),
      run("w", "frontier", 4.0, 0, 5.0, 3, "max_scans"),
  };
  const std::vector<PairedRatio> r = paired_ratios(spec_of({"w"}), runs, 0);
  ASSERT_EQ(r.size(), 2u);  // path length and scans, one world, one pair of planners
  const PairedRatio& path = r[0];
  EXPECT_EQ(path.world, "w");
  EXPECT_EQ(path.planner_a, "harmonic");
  EXPECT_EQ(path.planner_b, "frontier");
  EXPECT_EQ(path.metric, "path_length_m");
  EXPECT_EQ(path.pairs, 3u);
  EXPECT_DOUBLE_EQ(path.ratio.mean, (0.5 + 1.5 + 0.5) / 3.0);
  EXPECT_EQ(path.a_smaller, 2u);
  // Harmonic's runs from x = 3 and x = 4 and frontier's cut-short run.
  EXPECT_EQ(path.unpaired, 3u);
  EXPECT_GE(path.ratio.low, 0.5);
  EXPECT_LE(path.ratio.high, 1.5);
  EXPECT_EQ(r[1].metric, "scans");
  EXPECT_DOUBLE_EQ(r[1].ratio.mean, 0.5);
  EXPECT_EQ(r[1].ratio.low, 0.5);
}

TEST(PairedRatios, WorldsArePooledButNeverPairedAcrossWorlds) {
  const std::vector<BenchRun> runs = {
      run("a", "harmonic", 1.0, 0, 10.0, 5),
      run("a", "frontier", 1.0, 0, 20.0, 10),
      run("b", "harmonic", 1.0, 0, 40.0, 5),  // the same start as a's, in another world
      run("b", "frontier", 2.0, 0, 10.0, 5),
  };
  const std::vector<PairedRatio> r = paired_ratios(spec_of({"a", "b"}), runs, 0);
  ASSERT_EQ(r.size(), 6u);  // a, b and "all", two metrics each
  EXPECT_EQ(r[2].world, "b");
  EXPECT_EQ(r[2].pairs, 0u);
  EXPECT_TRUE(std::isnan(r[2].ratio.mean));
  EXPECT_EQ(r[4].world, "all");
  EXPECT_EQ(r[4].pairs, 1u);
  EXPECT_DOUBLE_EQ(r[4].ratio.mean, 0.5);
  const std::string md = ratios_markdown(r);
  EXPECT_NE(md.find("| all | harmonic / frontier | path_length_m | 1 | 0.500 | [0.500, 0.500] | "
                    "1/1 | 2 |"),
            std::string::npos)
      << md;
  const std::string csv = ratios_csv(r);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "world,planner_a,planner_b,metric,pairs,mean,ci_low,ci_high,a_smaller,unpaired");
  EXPECT_NE(csv.find("\nb,harmonic,frontier,path_length_m,0,,,,0,2\n"), std::string::npos) << csv;
}

TEST(PairedRatios, OnePlannerHasNoPairs) {
  BenchTableSpec spec = spec_of({"w"});
  spec.planners = {"harmonic"};
  EXPECT_TRUE(paired_ratios(spec, {run("w", "harmonic", 1.0, 0, 1.0, 1)}, 0).empty());
  EXPECT_EQ(ratios_markdown({}), "");
}

}  // namespace
}  // namespace harmex::io
