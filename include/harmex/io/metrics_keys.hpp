// The keys of a run folder's metrics.json, named once: the run folder writer
// (run_folder.cpp) writes them and the bench tables (bench_tables.cpp) read them, so a key
// renamed here is renamed for both.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace harmex::io {

/// A key of metrics.json; a nested one (time_s.total) names the object it sits in.
struct MetricsKey {
  std::string_view name;
  std::string_view parent = {};

  /// The key as runs.csv flattens it: time_s.total -> time_s_total.
  std::string column() const {
    return parent.empty() ? std::string(name) : std::string(parent) + "_" + std::string(name);
  }
};

namespace metrics_keys {

// What the run was (RunInfo).
inline constexpr MetricsKey kWorld{"world"};
inline constexpr MetricsKey kWorldFile{"world_file"};
inline constexpr MetricsKey kPlanner{"planner"};
inline constexpr MetricsKey kSeed{"seed"};
inline constexpr MetricsKey kMode{"mode"};
inline constexpr MetricsKey kSensor{"sensor"};
inline constexpr MetricsKey kPose{"pose"};
inline constexpr MetricsKey kResolutionM{"resolution_m"};
inline constexpr MetricsKey kBoundsMin{"min", "bounds"};
inline constexpr MetricsKey kBoundsMax{"max", "bounds"};
inline constexpr MetricsKey kStartX{"x", "start"};
inline constexpr MetricsKey kStartY{"y", "start"};
inline constexpr MetricsKey kStartZ{"z", "start"};
inline constexpr MetricsKey kStartYawDeg{"yaw_deg", "start"};
inline constexpr MetricsKey kStartPitchDeg{"pitch_deg", "start"};

// What the explorer measured (ExplorationResult).
inline constexpr MetricsKey kTermination{"termination"};
inline constexpr MetricsKey kTerminationMessage{"termination_message"};
inline constexpr MetricsKey kPathLengthM{"path_length_m"};
inline constexpr MetricsKey kScans{"scans"};
inline constexpr MetricsKey kReplans{"replans"};
inline constexpr MetricsKey kPlansSkipped{"plans_skipped"};
inline constexpr MetricsKey kSolves{"solves"};
// Table I's ops in the paper's units (rays cast per pixel; solver cell updates or the
// frontier's rays cast), and beside them the work they stand for (ExplorationResult).
inline constexpr MetricsKey kIntegrationOps{"integration_ops"};
inline constexpr MetricsKey kIntegrationTracedRays{"integration_traced_rays"};
inline constexpr MetricsKey kIntegrationCellSteps{"integration_cell_steps"};
inline constexpr MetricsKey kPlanningOps{"planning_ops"};
inline constexpr MetricsKey kPlanningCellSteps{"planning_cell_steps"};
inline constexpr MetricsKey kPlanningSearchExpansions{"planning_search_expansions"};
inline constexpr MetricsKey kExploredSurfaceFraction{"explored_surface_fraction"};
inline constexpr MetricsKey kExploredVolumeFraction{"explored_volume_fraction"};
inline constexpr MetricsKey kFrontierCellsLeft{"frontier_cells_left"};
inline constexpr MetricsKey kUnreachableFrontierCells{"unreachable_frontier_cells"};
inline constexpr MetricsKey kFallbacks{"fallbacks"};
inline constexpr MetricsKey kAteM{"ate_m"};
inline constexpr MetricsKey kDriftPercent{"drift_percent"};
inline constexpr MetricsKey kPoseFailures{"pose_failures"};
inline constexpr MetricsKey kRelocations{"relocations"};
inline constexpr MetricsKey kTimeSense{"sense", "time_s"};
inline constexpr MetricsKey kTimeIntegrate{"integrate", "time_s"};
inline constexpr MetricsKey kTimeGrid{"grid", "time_s"};
inline constexpr MetricsKey kTimeSolve{"solve", "time_s"};
inline constexpr MetricsKey kTimePlan{"plan", "time_s"};
inline constexpr MetricsKey kTimeTotal{"total", "time_s"};

/// Every key metrics_json() writes (tests/io checks the writer against this list).
inline constexpr std::array kAll = {
    // What the run was.
    kWorld, kWorldFile, kPlanner, kSeed, kMode, kSensor, kPose, kResolutionM, kBoundsMin,
    kBoundsMax, kStartX, kStartY, kStartZ, kStartYawDeg, kStartPitchDeg,
    // What the explorer measured.
    kTermination, kTerminationMessage, kPathLengthM, kScans, kReplans, kPlansSkipped, kSolves,
    kIntegrationOps, kIntegrationTracedRays, kIntegrationCellSteps, kPlanningOps,
    kPlanningCellSteps, kPlanningSearchExpansions, kExploredSurfaceFraction,
    kExploredVolumeFraction, kFrontierCellsLeft, kUnreachableFrontierCells, kFallbacks, kAteM,
    kDriftPercent, kPoseFailures, kRelocations, kTimeSense, kTimeIntegrate, kTimeGrid, kTimeSolve,
    kTimePlan, kTimeTotal};

/// The columns runs.csv leads with, in the order a reader wants them; the run's other keys
/// follow in the file's order.
inline constexpr std::array kRunsCsvLeading = {
    // Where it started, what ended the run and what it cost.
    kStartX, kStartY, kStartZ, kStartYawDeg, kStartPitchDeg, kMode, kTermination,
    kTerminationMessage, kPathLengthM, kScans, kIntegrationOps, kPlanningOps,
    kExploredSurfaceFraction, kExploredVolumeFraction, kFrontierCellsLeft,
    kUnreachableFrontierCells, kFallbacks, kReplans, kResolutionM,
    // Where the time went.
    kTimeSense, kTimeIntegrate, kTimeGrid, kTimeSolve, kTimePlan, kTimeTotal};

}  // namespace metrics_keys

}  // namespace harmex::io
