#include "harmex/io/run_folder.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <string>
#include <utility>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/atomic_file.hpp"
#include "harmex/io/metrics_keys.hpp"
#include "harmex/io/scans_file.hpp"

namespace harmex::io {

namespace fs = std::filesystem;

namespace {

// Numbers with nine significant digits, as every run-folder file has them.
std::ofstream& precise(std::ofstream& out) {
  out << std::setprecision(9);
  return out;
}

nlohmann::json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

void write_snapshot(const fs::path& dir, const explore::Snapshot& s, const std::string& mode) {
  char stem[32];
  std::snprintf(stem, sizeof stem, "snapshot_%03d", s.scan);
  {
    nlohmann::json meta = {
        {"scan", s.scan},           {"z_m", s.z_m}, {"origin_m", {s.origin_m.x(), s.origin_m.y()}},
        {"cell_m", s.cell_m},       {"nx", s.nx},   {"ny", s.ny},
        {"sensor", vec3(s.sensor)}, {"mode", mode}};
    const fs::path p = dir / (std::string(stem) + ".json");
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << meta.dump(2) << "\n";
    file.commit();
  }
  {
    const fs::path p = dir / (std::string(stem) + "_phi.csv");
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << std::setprecision(17);
    for (int y = 0; y < s.ny; ++y) {
      for (int x = 0; x < s.nx; ++x) {
        const double v = s.phi[static_cast<std::size_t>(y) * s.nx + x];
        if (x) out << ',';
        if (std::isnan(v)) {
          out << "nan";
        } else {
          out << v;
        }
      }
      out << '\n';
    }
    file.commit();
  }
  {
    const fs::path p = dir / (std::string(stem) + "_state.csv");
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    for (int y = 0; y < s.ny; ++y) {
      for (int x = 0; x < s.nx; ++x) {
        if (x) out << ',';
        out << static_cast<int>(s.state[static_cast<std::size_t>(y) * s.nx + x]);
      }
      out << '\n';
    }
    file.commit();
  }
  {
    const fs::path p = dir / (std::string(stem) + "_streamline.csv");
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << "x,y,z\n";
    for (const auto& q : s.streamline) out << q.x() << ',' << q.y() << ',' << q.z() << '\n';
    file.commit();
  }
}

}  // namespace

nlohmann::json metrics_json(const RunInfo& info, const explore::ExplorationResult& r) {
  namespace k = metrics_keys;
  nlohmann::json m = nlohmann::json::object();
  auto put = [&m](const MetricsKey& key, nlohmann::json value) {
    nlohmann::json& at = key.parent.empty() ? m : m[std::string(key.parent)];
    at[std::string(key.name)] = std::move(value);
  };
  put(k::kWorld, info.world);
  put(k::kWorldFile, info.world_file);
  put(k::kPlanner, info.planner);
  put(k::kSeed, info.seed);
  put(k::kMode, info.mode);
  put(k::kSensor, info.sensor);
  put(k::kPose, info.pose);
  put(k::kResolutionM, info.resolution_m);
  put(k::kBoundsMin, vec3(info.bounds.min()));
  put(k::kBoundsMax, vec3(info.bounds.max()));
  put(k::kStartX, info.start_position.x());
  put(k::kStartY, info.start_position.y());
  put(k::kStartZ, info.start_position.z());
  put(k::kStartYawDeg, info.start_yaw_deg);
  put(k::kStartPitchDeg, info.start_pitch_deg);
  put(k::kTermination, explore::to_string(r.termination));
  put(k::kTerminationMessage, r.message);
  put(k::kPathLengthM, r.path_length_m);
  put(k::kScans, r.scans);
  put(k::kReplans, r.replans);
  put(k::kPlansSkipped, r.plans_skipped);
  put(k::kSolves, r.solves);
  put(k::kIntegrationOps, r.integration_ops);
  put(k::kIntegrationTracedRays, r.integration_traced_rays);
  put(k::kIntegrationCellSteps, r.integration_cell_steps);
  put(k::kPlanningOps, r.planning_ops);
  put(k::kPlanningCellSteps, r.planning_cell_steps);
  put(k::kPlanningSearchExpansions, r.planning_search_expansions);
  put(k::kExploredSurfaceFraction, r.explored_surface_fraction);
  put(k::kExploredVolumeFraction, r.explored_volume_fraction);
  put(k::kFrontierCellsLeft, r.frontier_cells_left);
  put(k::kUnreachableFrontierCells, r.unreachable_frontier_cells);
  put(k::kFallbacks, r.fallbacks);
  put(k::kAteM, r.ate_m);
  put(k::kDriftPercent, r.drift_percent);
  put(k::kPoseFailures, r.pose_failures);
  put(k::kRelocations, r.relocations);
  put(k::kTimeSense, r.time_s.sense);
  put(k::kTimeIntegrate, r.time_s.integrate);
  put(k::kTimeGrid, r.time_s.grid);
  put(k::kTimeSolve, r.time_s.solve);
  put(k::kTimePlan, r.time_s.plan);
  put(k::kTimeTotal, r.time_s.total);
  return m;
}

void write_run_folder(const std::string& dir_name, const RunInfo& info,
                      const explore::ExplorationResult& r) {
  const fs::path dir(dir_name);
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(dir_name + ": cannot create the run folder: " + ec.message());
  // A writer killed earlier leaves its temporary files (".<stem>.tmp-<pid><ext>").
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 1 && n[0] == '.' && n.find(".tmp-") != std::string::npos)
      fs::remove(e.path(), ec);
  }
  // metrics.json goes last: a folder that has it has every other file of the same run (a
  // bench takes its presence for a finished run), so the old one goes first.
  const fs::path metrics = dir / "metrics.json";
  fs::remove(metrics, ec);
  if (ec) throw IoError(metrics.string() + ": cannot remove the old one: " + ec.message());
  {
    const fs::path p = dir / "path.csv";
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << "x,y,z,yaw_deg,pitch_deg,scan,length_m,est_x,est_y,est_z\n";
    for (const auto& q : r.path) {
      out << q.position.x() << ',' << q.position.y() << ',' << q.position.z() << ',' << q.yaw_deg
          << ',' << q.pitch_deg << ',' << (q.scan ? 1 : 0) << ',' << q.length_m << ','
          << q.estimated_position.x() << ',' << q.estimated_position.y() << ','
          << q.estimated_position.z() << '\n';
    }
    file.commit();
  }
  {
    const fs::path p = dir / "trace.csv";
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << "scan,length_m,frontier_cells,surface_fraction,volume_fraction,solve_iterations,"
           "solve_time_s,planning_ops,integration_ops,fallbacks,planned,solves,grid_time_s,"
           "plan_time_s\n";
    for (const auto& t : r.trace) {
      out << t.scan << ',' << t.length_m << ',' << t.frontier_cells << ',' << t.surface_fraction
          << ',' << t.volume_fraction << ',' << t.solve_iterations << ',' << t.solve_time_s << ','
          << t.planning_ops << ',' << t.integration_ops << ',' << t.fallbacks << ','
          << (t.planned ? 1 : 0) << ',' << t.solves << ',' << t.grid_time_s << ',' << t.plan_time_s
          << '\n';
    }
    file.commit();
  }
  {
    // The unknown cells the loop gave up (walled off behind frontier cells it could not
    // clear): the soak checks each against the true world.
    const fs::path p = dir / "given_up_cells.csv";
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << "x,y,z\n";
    for (const auto& c : r.given_up_cells) out << c.x() << ',' << c.y() << ',' << c.z() << '\n';
    file.commit();
  }
  {
    AtomicFile file(dir / "map.bt");
    file.stream().close();  // OctoMap writes the file by its name
    r.map.save(file.temp_path().string());
    file.commit();
  }
  {
    const fs::path p = dir / "cloud.ply";
    const auto centers = r.map.occupied_centers();
    AtomicFile file(p);
    std::ofstream& out = precise(file.stream());
    out << "ply\nformat ascii 1.0\ncomment harmex occupied cell centres\nelement vertex "
        << centers.size() << "\nproperty float x\nproperty float y\nproperty float z\nend_header\n";
    out << std::setprecision(7);
    for (const auto& c : centers) out << c.x() << ' ' << c.y() << ' ' << c.z() << '\n';
    file.commit();
  }
  // A reused run folder must not keep an earlier run's scans.bin (a run that recorded none)
  // nor the view page drawn from it.
  if (!r.recording.scans.empty()) {
    write_scans_file((dir / "scans.bin").string(), r);
  } else {
    fs::remove(dir / "scans.bin", ec);
  }
  fs::remove(dir / "view.html", ec);
  // Nor an earlier run's field snapshots, nor the field_KKK.png drawn from them: the report
  // would plot them as this run's.
  const fs::path snaps = dir / "snapshots";
  fs::remove_all(snaps, ec);
  if (ec) throw IoError(snaps.string() + ": cannot remove the old snapshots: " + ec.message());
  std::vector<fs::path> old_figures;  // field_<digits>.png, collected before removing
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() > 10 && n.rfind("field_", 0) == 0 && e.path().extension() == ".png" &&
        n.find_first_not_of("0123456789", 6) == n.size() - 4) {
      old_figures.push_back(e.path());
    }
  }
  for (const auto& f : old_figures) fs::remove(f, ec);
  if (!r.snapshots.empty()) {
    fs::create_directories(snaps, ec);
    if (ec) throw IoError(snaps.string() + ": cannot create: " + ec.message());
    for (const auto& s : r.snapshots) write_snapshot(snaps, s, info.mode);
  }
  AtomicFile file(metrics);
  precise(file.stream()) << metrics_json(info, r).dump(2) << "\n";
  file.commit();
}

}  // namespace harmex::io
