// The files of one exploration run: metrics.json, path.csv, trace.csv, given_up_cells.csv
// (the unknown cells given up behind frontier cells not cleared), map.bt, cloud.ply,
// scans.bin (what each scan changed, for `harmex view`; io/scans_file.hpp) and, if kept,
// the field snapshots under snapshots/ that scripts/plot_run.py draws.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>

#include "harmex/explore/explorer.hpp"

namespace harmex::io {

/// What the run was, beside what the explorer measured.
struct RunInfo {
  std::string world;
  std::string world_file;
  std::string planner;
  std::string mode = "3d";
  std::string sensor = "depth";  ///< depth (the simulator's depth camera) or stereo
  std::string pose = "true";     ///< true (the simulator's pose) or vo (visual odometry)
  std::uint64_t seed = 0;
  double resolution_m = 0.0;
  Eigen::AlignedBox3d bounds;
  Eigen::Vector3d start_position = Eigen::Vector3d::Zero();  ///< where the run started (m)
  double start_yaw_deg = 0.0;
  double start_pitch_deg = 0.0;
};

/// metrics.json's content. Everything but time_s is deterministic for a given seed.
nlohmann::json metrics_json(const RunInfo& info, const explore::ExplorationResult& result);

/// Writes the run folder (created if missing). Throws IoError naming the file it failed on.
void write_run_folder(const std::string& dir, const RunInfo& info,
                      const explore::ExplorationResult& result);

}  // namespace harmex::io
