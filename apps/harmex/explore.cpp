// `harmex explore`: the paper's loop on a simulated world, with a run folder and report.
#include <signal.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/config.hpp"
#include "harmex/io/run_folder.hpp"
#include "harmex/io/simulated_run.hpp"
#include "harmex/io/view_page.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sources/vo_stereo_source.hpp"

namespace harmex::cli {

namespace {

// Set by the SIGINT handler, read once per scan by the explorer: a signal handler can only
// store to a volatile sig_atomic_t, so this one flag lives at file scope.
volatile std::sig_atomic_t interrupt_requested = 0;

extern "C" void on_sigint(int) { interrupt_requested = 1; }

/// While alive, SIGINT asks the run to stop (it then writes what it has, termination
/// `interrupted`) instead of killing the process; the previous handler comes back after.
class SigintScope {
 public:
  SigintScope() {
    interrupt_requested = 0;
    struct sigaction sa {};
    sa.sa_handler = on_sigint;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &previous_);
  }
  ~SigintScope() { sigaction(SIGINT, &previous_, nullptr); }
  SigintScope(const SigintScope&) = delete;
  SigintScope& operator=(const SigintScope&) = delete;

 private:
  struct sigaction previous_ {};
};

struct ExploreOptions {
  std::string world = "paper_room";
  std::string planner = "frontier-tour";
  std::uint64_t seed = 0;
  SettingsOptions settings;   ///< --config, --set
  std::vector<double> start;  ///< --start X Y Z: overrides the world's start position
  std::optional<double> yaw_deg, pitch_deg;  ///< --yaw, --pitch: override the world's
  // The dedicated flags: shorthands for explorer and stereo keys (run_config).
  int max_scans = explore::ExplorerParams{}.max_scans;
  double time_limit_s = 0.0;
  double robot_radius_m = 0.0;
  double depth_dropout = 0.0;
  double depth_noise_m = 0.0;
  double spurious = 0.0;
  std::vector<double> pose_noise;  ///< --pose-noise M D
  double view_standoff_m = explore::ExplorerParams{}.view_standoff_m;
  bool look_along_path = false;
  bool mode_2d = false;
  bool mode_3d = false;
  std::string out;
  bool quiet = false;
  bool report = false;
  int snapshot_every = io::run_explorer_defaults().snapshot_every;
  std::string sensor = "depth";  ///< depth (the simulator's depth camera) or stereo
  std::string matcher = "sad5";  ///< the stereo matcher (--sensor stereo)
  std::string pose = "true";     ///< true (the simulator's) or vo (visual odometry)
};

/// Checks the sensor flags; a bad combination is an InvalidArgument (exit 2).
void check_sensor_options(const ExploreOptions& o) {
  if (o.sensor != "depth" && o.sensor != "stereo") {
    throw InvalidArgument("--sensor: expected depth or stereo, got '" + o.sensor + "'");
  }
  if (o.pose != "true" && o.pose != "vo") {
    throw InvalidArgument("--pose: expected true or vo, got '" + o.pose + "'");
  }
  try {
    (void)sense::parse_matcher_kind(o.matcher);
  } catch (const InvalidArgument&) {
    throw InvalidArgument("--matcher: expected sad5, sad1, bm or sgbm, got '" + o.matcher + "'");
  }
  if (o.pose == "vo" && o.sensor != "stereo") {
    throw InvalidArgument("--pose vo: needs --sensor stereo (visual odometry runs on the stereo " +
                          std::string("images)"));
  }
}

std::string progress_line(const explore::ExplorationResult& r, double elapsed_s) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << "scans " << std::setw(4) << r.scans << "  frontier "
    << std::setw(6) << r.frontier_cells_left << "  surface " << std::setw(5)
    << 100.0 * r.explored_surface_fraction << "%  volume " << std::setw(5)
    << 100.0 * r.explored_volume_fraction << "%  path " << std::setw(6) << r.path_length_m << " m  "
    << std::setw(6) << elapsed_s << " s";
  return s.str();
}

void print_summary(std::ostream& os, const io::RunInfo& info, const explore::ExplorationResult& r,
                   const std::string& out) {
  auto row = [&](const std::string& k, const std::string& v) {
    os << "  " << std::left << std::setw(28) << k << " " << v << "\n";
  };
  std::ostringstream f;
  auto num = [&](double v, int p) {
    f.str("");
    f << std::fixed << std::setprecision(p) << v;
    return f.str();
  };
  os << "harmex explore: " << info.world << ", planner " << info.planner << ", seed " << info.seed
     << " (" << info.mode << ", sensor " << info.sensor << ", pose " << info.pose << ")\n";
  row("termination", std::string(explore::to_string(r.termination)) + " (" + r.message + ")");
  row("path length", num(r.path_length_m, 2) + " m");
  row("scans", std::to_string(r.scans));
  const auto millions = [&](std::uint64_t v) { return num(static_cast<double>(v) / 1e6, 2); };
  row("integration ops", millions(r.integration_ops) + " x 10^6 rays cast (" +
                             millions(r.integration_traced_rays) + " traced, " +
                             millions(r.integration_cell_steps) + " cell steps)");
  row("planning ops", millions(r.planning_ops) + " x 10^6");
  row("explored surface", num(100.0 * r.explored_surface_fraction, 2) + " %");
  row("explored volume", num(100.0 * r.explored_volume_fraction, 2) + " %");
  row("frontier cells left", std::to_string(r.frontier_cells_left));
  row("streamline fallbacks", std::to_string(r.fallbacks));
  if (info.pose == "vo") {
    row("trajectory error (ATE)", num(r.ate_m, 3) + " m");
    row("drift", num(r.drift_percent, 2) + " % of the path");
    row("scans without a pose", std::to_string(r.pose_failures));
    row("plans from a relocated start", std::to_string(r.relocations));
  }
  row("time (sense/integrate/grid/solve/plan)",
      num(r.time_s.sense, 2) + " / " + num(r.time_s.integrate, 2) + " / " + num(r.time_s.grid, 2) +
          " / " + num(r.time_s.solve, 2) + " / " + num(r.time_s.plan, 2) + " s");
  row("time total", num(r.time_s.total, 2) + " s");
  row("run folder", out);
}

/// The run's settings, in order: the defaults, the world file's camera, scan spacing and
/// mode, --config, --set, then the dedicated flags, which are shorthands for keys and apply
/// only when given (so that they override a file, and an absent flag's default does not).
io::RunConfig run_config(const ExploreOptions& o, const CLI::App& cmd, const sim::WorldSpec& spec) {
  io::RunConfig c;
  io::apply_world(c, spec);
  apply_settings_options(o.settings, c);
  explore::ExplorerParams& e = c.explorer;
  const auto given = [&cmd](const char* flag) { return cmd.count(flag) > 0; };
  if (given("--max-scans")) e.max_scans = o.max_scans;
  if (given("--time-limit")) e.time_limit_s = o.time_limit_s;
  if (given("--robot-radius")) e.robot_radius_m = o.robot_radius_m;
  if (given("--view-standoff")) e.view_standoff_m = o.view_standoff_m;
  if (given("--snapshot-every")) e.snapshot_every = o.snapshot_every;
  if (o.look_along_path) e.look_at_target = false;
  if (o.mode_2d) e.mode_2d = true;
  if (o.mode_3d) e.mode_2d = false;
  if (given("--matcher")) c.stereo.matcher.kind = sense::parse_matcher_kind(o.matcher);
  if (given("--depth-dropout")) c.faults.depth_dropout = o.depth_dropout;
  if (given("--depth-noise")) c.faults.depth_noise_m = o.depth_noise_m;
  if (given("--spurious")) c.faults.spurious = o.spurious;
  if (given("--pose-noise")) {
    c.faults.pose_drift_m_per_m = o.pose_noise[0];
    c.faults.pose_drift_deg_per_m = o.pose_noise[1];
  }
  c.validate();
  return c;
}

void print_vo_stats(std::ostream& os, const sources::VoSourceStats& v) {
  os << "  " << std::left << std::setw(28) << "vo frames (failed)"
     << " " << std::to_string(v.frames) + " (" + std::to_string(v.failed_frames) + ")"
     << "\n";
  // Why frames failed, and how often tracking was restarted after a loss (the pose
  // across such a gap is the odometry's, see vo_stereo_source.hpp).
  std::string why;
  for (std::size_t k = 0; k < v.failed_by_status.size(); ++k) {
    if (v.failed_by_status[k] == 0) continue;
    if (!why.empty()) why += ", ";
    why += std::to_string(v.failed_by_status[k]) + " " +
           sense::to_string(static_cast<sense::VoStatus>(k));
  }
  os << "  " << std::left << std::setw(28) << "vo failures"
     << " " << (why.empty() ? "none" : why) << "\n";
}

int run_explore(const ExploreOptions& o, const CLI::App& cmd) {
  // From the start: a SIGINT while the world loads stops the run at its first scan.
  const SigintScope sigint;
  check_sensor_options(o);
  const std::string world_file = resolve_world(o.world);
  const sim::WorldSpec spec = io::load_world(world_file);
  const io::RunConfig config = run_config(o, cmd, spec);
  io::SimulatedRun sim_run(spec, config, {o.planner, o.seed, o.sensor, o.pose});
  std::optional<Eigen::Vector3d> start;
  if (!o.start.empty()) start = Eigen::Vector3d(o.start[0], o.start[1], o.start[2]);
  sim_run.set_start(start, o.yaw_deg, o.pitch_deg, "--start");
  const auto planner = plan::make_planner(o.planner, sim_run.planner_config(), config.planners);
  const io::RunInfo info = sim_run.info(world_file);
  const bool mode_2d = sim_run.spec().mode_2d;
  const std::string out = !o.out.empty() ? o.out
                                         : "runs/" + spec.name + "-" + o.planner + "-" +
                                               std::to_string(o.seed) + (mode_2d ? "-2d" : "") +
                                               (o.sensor == "stereo" ? "-stereo" : "") +
                                               (o.pose == "vo" ? "-vo" : "");

  const bool tty = isatty(STDOUT_FILENO) != 0;
  explore::ProgressCallback progress;
  if (!o.quiet) {
    progress = [tty](const explore::ExplorationResult& r) {
      const std::string line = progress_line(r, r.time_s.total);
      if (tty) {
        std::cout << "\r" << line << std::flush;
      } else if (r.scans % 10 == 1) {
        std::cout << line << "\n";
      }
    };
  }
  const explore::ExplorationResult result =
      sim_run.run(*planner, progress, [] { return interrupt_requested != 0; });
  if (!o.quiet && tty) std::cout << "\n";
  // The settings that reproduce this run, then the run folder (metrics.json last).
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) throw IoError(out + ": cannot create the run folder: " + ec.message());
  io::save_config(out + "/config.yaml", config);
  io::write_run_folder(out, info, result);
  if (!o.quiet) print_summary(std::cout, info, result, out);
  if (!o.quiet && sim_run.vo_source() != nullptr) {
    print_vo_stats(std::cout, sim_run.vo_source()->stats());
  }
  // 128 + SIGINT, as a shell reports a process that SIGINT ended; the folder is complete.
  if (result.termination == explore::Termination::kInterrupted) return 130;
  if (o.report) {
    const std::string script = scripts_dir() + "/plot_run.py";
    if (!std::filesystem::exists(script)) throw IoError(script + ": plot script not found");
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + out + "'";
    if (std::system(cmd.c_str()) != 0) throw Error("report: '" + cmd + "' failed");
    if (!result.recording.scans.empty()) io::write_view_page(out + "/view.html", {out});
  }
  return 0;
}

}  // namespace

void add_explore_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ExploreOptions>();
  CLI::App* sub =
      app.add_subcommand("explore", "Explore a simulated world until no frontier is left");
  sub->add_option("--world", opts->world, "World file, or the name of a shipped world")
      ->capture_default_str();
  std::string planner_help = "One of:";
  for (const std::string& name : plan::planner_names()) {
    planner_help += ' ';
    planner_help += name;
  }
  sub->add_option("--planner", opts->planner, planner_help)->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of every random choice")->capture_default_str();
  sub->add_option("--max-scans", opts->max_scans, "Stop after this many scans")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--time-limit", opts->time_limit_s, "Stop after this many seconds (0: none)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--robot-radius", opts->robot_radius_m, "Inflate obstacles by this (m)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--view-standoff", opts->view_standoff_m,
                  "Look at a frontier cell from this far short of it (m; 0: from inside it)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--start", opts->start, "Start position X Y Z (m; default: the world's)")
      ->expected(3);
  sub->add_option("--yaw", opts->yaw_deg, "Start yaw (deg; default: the world's)");
  sub->add_option("--pitch", opts->pitch_deg, "Start pitch (deg; default: the world's)");
  sub->add_option("--depth-dropout", opts->depth_dropout,
                  "Fault: probability a pixel returns nothing (faults.depth_dropout)");
  sub->add_option("--depth-noise", opts->depth_noise_m,
                  "Fault: std dev of Gaussian range noise, m (faults.depth_noise_m)");
  sub->add_option("--spurious", opts->spurious,
                  "Fault: probability a pixel returns a random range (faults.spurious)");
  sub->add_option("--pose-noise", opts->pose_noise,
                  "Fault: pose drift M D, m and deg of random walk per metre travelled")
      ->expected(2);
  sub->add_flag("--look-along-path", opts->look_along_path,
                "On the way, always look along the path (default: at the target once in sight)");
  auto* flag_2d =
      sub->add_flag("--2d", opts->mode_2d, "Explore the horizontal plane of the start (yaw only)");
  sub->add_flag("--3d", opts->mode_3d, "Explore in 3D even if the world file says mode: 2d")
      ->excludes(flag_2d);
  sub->add_option("--out", opts->out, "Run folder (default runs/<world>-<planner>-<seed>)");
  sub->add_option("--snapshot-every", opts->snapshot_every,
                  "Keep a field snapshot every K scans for the report (0: none)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  sub->add_option("--sensor", opts->sensor,
                  "depth (the simulator's depth camera) or stereo (rendered pairs, matched)")
      ->capture_default_str();
  sub->add_option("--matcher", opts->matcher, "Stereo matcher: sad5, sad1, bm or sgbm")
      ->capture_default_str();
  sub->add_option("--pose", opts->pose,
                  "true (the simulator's pose) or vo (stereo visual odometry; --sensor stereo)")
      ->capture_default_str();
  sub->add_flag("--quiet", opts->quiet, "No progress line or summary");
  sub->add_flag("--report", opts->report, "Draw the report's figures (scripts/plot_run.py)");
  add_settings_options(*sub, opts->settings);
  sub->callback([opts, sub, &exit_code] { exit_code = run_explore(*opts, *sub); });
}

}  // namespace harmex::cli
