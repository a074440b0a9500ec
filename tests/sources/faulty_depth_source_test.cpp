// sources::FaultyDepthSource: each fault's rate and size measured on a known image and a
// known motion, none at all when off, the same draws for the same seed; and exploration
// under every fault at once still terminates with a reason on a map that stays consistent.
#include "harmex/sources/faulty_depth_source.hpp"

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"

namespace harmex::sources {
namespace {

constexpr int kW = 200, kH = 150;

/// Every pixel at the same range (or none), at any pose.
class FlatSource : public explore::DepthSource {
 public:
  explicit FlatSource(float range) : range_(range) {}
  PinholeIntrinsics intrinsics() const override { return PinholeIntrinsics::from_hfov(kW, kH, 65); }
  double max_range_m() const override { return 5.0; }
  explore::Scan capture(const Eigen::Isometry3d& T) override {
    DepthImage d(kW, kH);
    std::fill(d.depth_m.begin(), d.depth_m.end(), range_);
    return {d, T, true};
  }

 private:
  float range_;
};

Eigen::Isometry3d at(double x) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, 0, 0);
  return T;
}

double valid_fraction(const DepthImage& d) {
  std::size_t n = 0;
  for (float z : d.depth_m) n += DepthImage::is_valid(z);
  return static_cast<double>(n) / static_cast<double>(d.depth_m.size());
}

TEST(FaultyDepthSource, OffChangesNothing) {
  FlatSource flat(2.0f);
  FaultyDepthSource faulty(flat, SensorFaultParams{});
  for (double x : {0.0, 1.0, 3.5}) {
    const explore::Scan s = faulty.capture(at(x));
    EXPECT_EQ(valid_fraction(s.depth), 1.0);
    for (float z : s.depth.depth_m) ASSERT_EQ(z, 2.0f);
    EXPECT_TRUE(s.T_world_camera.isApprox(at(x)));
  }
}

TEST(FaultyDepthSource, DropoutNoiseAndSpuriousReturnsAtTheirRates) {
  FlatSource flat(2.0f);
  SensorFaultParams p;
  p.depth_dropout = 0.3;
  FaultyDepthSource dropout(flat, p);
  EXPECT_NEAR(valid_fraction(dropout.capture(at(0)).depth), 0.7, 0.01);

  p = {};
  p.depth_noise_m = 0.05;
  FaultyDepthSource noisy(flat, p);
  double sum = 0.0, sq = 0.0;
  const DepthImage d = noisy.capture(at(0)).depth;
  for (float z : d.depth_m) {
    sum += z - 2.0;
    sq += (z - 2.0) * (z - 2.0);
  }
  const double n = static_cast<double>(d.depth_m.size());
  EXPECT_NEAR(sum / n, 0.0, 0.002);
  EXPECT_NEAR(std::sqrt(sq / n), 0.05, 0.002);

  // Spurious returns appear even where nothing was hit, anywhere in (0, max range).
  FlatSource empty(std::nanf(""));
  p = {};
  p.spurious = 0.1;
  FaultyDepthSource spurious(empty, p);
  const DepthImage s = spurious.capture(at(0)).depth;
  EXPECT_NEAR(valid_fraction(s), 0.1, 0.01);
  double lo = 1e9, hi = 0.0;
  for (float z : s.depth_m) {
    if (!DepthImage::is_valid(z)) continue;
    lo = std::min<double>(lo, z);
    hi = std::max<double>(hi, z);
  }
  EXPECT_GT(lo, 0.0);
  EXPECT_LE(hi, 5.0);
  EXPECT_GT(hi - lo, 4.5);  // spread over the range
}

TEST(FaultyDepthSource, PoseDriftIsARandomWalkInTheDistanceTravelled) {
  // Over 100 m in 1 m steps the position error's std dev per axis is M * sqrt(100).
  const double m_per_m = 0.02;
  double sq = 0.0;
  const int runs = 300;
  for (int seed = 0; seed < runs; ++seed) {
    FlatSource flat(2.0f);
    SensorFaultParams p;
    p.pose_drift_m_per_m = m_per_m;
    p.seed = static_cast<std::uint64_t>(seed);
    FaultyDepthSource faulty(flat, p);
    explore::Scan s;
    for (int k = 0; k <= 100; ++k) s = faulty.capture(at(k));
    sq += (s.T_world_camera.translation() - at(100).translation()).squaredNorm();
  }
  EXPECT_NEAR(std::sqrt(sq / (3.0 * runs)), m_per_m * 10.0, 0.15 * m_per_m * 10.0);
  // Standing still does not drift.
  FlatSource flat(2.0f);
  SensorFaultParams p;
  p.pose_drift_m_per_m = 0.5;
  p.pose_drift_deg_per_m = 5.0;
  FaultyDepthSource still(flat, p);
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(still.capture(at(1.0)).T_world_camera.isApprox(at(1.0)));
}

TEST(FaultyDepthSource, TheSameSeedGivesTheSameFaultsAndBadParamsAreErrors) {
  SensorFaultParams p;
  p.depth_dropout = 0.2;
  p.spurious = 0.05;
  p.depth_noise_m = 0.01;
  p.seed = 9;
  FlatSource a_in(2.0f), b_in(2.0f);
  FaultyDepthSource a(a_in, p), b(b_in, p);
  const DepthImage da = a.capture(at(0)).depth, db = b.capture(at(0)).depth;
  for (std::size_t i = 0; i < da.depth_m.size(); ++i) {
    ASSERT_TRUE(da.depth_m[i] == db.depth_m[i] ||
                (std::isnan(da.depth_m[i]) && std::isnan(db.depth_m[i])));
  }
  FlatSource flat(2.0f);
  for (auto bad : {&SensorFaultParams::depth_dropout, &SensorFaultParams::spurious}) {
    SensorFaultParams q;
    q.*bad = 1.5;
    EXPECT_THROW(FaultyDepthSource(flat, q), InvalidArgument);
  }
  SensorFaultParams q;
  q.depth_noise_m = -1.0;
  EXPECT_THROW(FaultyDepthSource(flat, q), InvalidArgument);
}

// A closed room with a partition and a doorway (tests/data/tiny_room.yaml's layout).
sim::WorldSpec room() {
  auto box = [](double x0, double y0, double z0, double x1, double y1, double z1) {
    return sim::BoxSolid{
        Eigen::AlignedBox3d(Eigen::Vector3d(x0, y0, z0), Eigen::Vector3d(x1, y1, z1))};
  };
  sim::WorldSpec w;
  w.name = "room";
  w.resolution_m = 0.2;
  w.bounds = Eigen::AlignedBox3d(Eigen::Vector3d::Zero(), Eigen::Vector3d(4.4, 3.4, 2.4));
  w.solids = {box(0, 0, 0, 4.4, 3.4, 0.2),   box(0, 0, 2.2, 4.4, 3.4, 2.4),
              box(0, 0, 0, 0.2, 3.4, 2.4),   box(4.2, 0, 0, 4.4, 3.4, 2.4),
              box(0, 0, 0, 4.4, 0.2, 2.4),   box(0, 3.2, 0, 4.4, 3.4, 2.4),
              box(2.0, 0, 0, 2.2, 1.8, 2.4), box(2.0, 2.6, 0, 2.2, 3.4, 2.4)};
  w.start.position = {1.0, 1.0, 1.1};
  w.camera.max_range_m = 4.0;
  return w;
}

TEST(FaultyDepthSource, ExplorationUnderEveryFaultTerminatesOnAConsistentMap) {
  const sim::WorldSpec spec = room();
  const sim::World world(spec);
  sim::DepthCamera camera(world, spec.camera, 1);
  SimDepthSource clean(camera);
  SensorFaultParams p;
  p.depth_dropout = 0.3;
  p.depth_noise_m = 0.05;
  p.spurious = 0.01;
  p.pose_drift_m_per_m = 0.02;
  p.pose_drift_deg_per_m = 0.5;
  for (const std::string planner_name : {"harmonic", "nearest-frontier"}) {
    FaultyDepthSource faulty(clean, p);
    explore::ExplorerParams params;
    params.map.resolution_m = spec.resolution_m;
    params.bounds = spec.bounds;
    params.max_scans = 150;
    plan::PlannerConfig pc;
    pc.intrinsics = spec.camera.intrinsics();
    pc.max_range_m = spec.camera.max_range_m;
    auto planner = plan::make_planner(planner_name, pc);
    explore::Explorer explorer(params, faulty, *planner);
    const explore::ExplorationResult r = explorer.run(spec.start.position, 0.0, 0.0);
    EXPECT_FALSE(r.message.empty()) << planner_name;  // it says why it stopped
    EXPECT_LE(r.scans, 150);
    // Every leaf's log-odds is a number within OctoMap's clamping thresholds.
    const octomap::OcTree& tree = r.map.tree();
    const double lo = tree.getClampingThresMinLog() - 1e-6;
    const double hi = tree.getClampingThresMaxLog() + 1e-6;
    std::size_t leaves = 0;
    for (auto it = tree.begin_leafs(); it != tree.end_leafs(); ++it, ++leaves) {
      const double l = it->getLogOdds();
      ASSERT_TRUE(std::isfinite(l)) << planner_name;
      ASSERT_GE(l, lo) << planner_name;
      ASSERT_LE(l, hi) << planner_name;
    }
    EXPECT_GT(leaves, 100u) << planner_name;
  }
}

}  // namespace
}  // namespace harmex::sources
