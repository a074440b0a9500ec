// `harmex bench`: the paper's comparison (section VII-A, Table I) with one command. Runs
// every world x planner x start x seed as its own `harmex explore` process (this binary,
// found via /proc/self/exe), --jobs at a time, each with --preset, --config and the --set
// values given here, then tabulates the run folders' metrics.json
// (harmex/io/bench_tables.hpp, bench_ratios.hpp):
//
//   DIR/runs/<world>-<planner>[-start<k>]-<seed>/   each run's folder (and <name>.log)
//   DIR/runs.csv, DIR/table.md, DIR/table.csv, DIR/ratios.csv
//
// --starts K draws K start poses per world over its reachable free space (the same for
// every planner, so the runs pair); without it every run starts at the world's own start.
// --emit-jobs FILE writes the run lines instead of running them (for GNU parallel or a
// Slurm array); --collect DIR tabulates the run folders under DIR/runs, whoever wrote them.
//
// Exit status: 0 if every run ran (a run that stopped short of `complete` is a result too),
// 2 for bad flags or worlds (checked before anything runs), 1 if a run crashed.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bench_collect.hpp"
#include "bench_command_line.hpp"
#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/core/seeded_random.hpp"
#include "harmex/io/bench_tables.hpp"
#include "harmex/io/metrics_keys.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/start_poses.hpp"
#include "harmex/sim/world.hpp"
#include "process_pool.hpp"
#include "progress_line.hpp"

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;

struct BenchOptions {
  std::vector<std::string> worlds;
  std::vector<std::string> planners = plan::planner_names();
  int seeds = 5;
  int starts = 0;          // 0: the world's own start
  std::uint64_t seed = 0;  // the start draws and the bootstrap
  double start_clearance_m = 0.4;
  int jobs = 0;  // 0: std::thread::hardware_concurrency()
  std::string out = "runs/bench";
  ExploreSettings explore;
  bool report = false;
  bool no_run = false;
  bool resume = false;    // run only what OUT/runs lacks
  std::string emit_jobs;  // write the run lines here instead of running them
  std::string collect;    // tabulate the run folders of this bench folder
};

struct WorldEntry {
  std::string name;  // the world's name (its file's stem unless it names itself)
  std::string file;  // absolute path
  bool mode_2d = false;
  std::vector<sim::StartPose> starts;  // empty: the world's own start
};

// K start poses over the world's reachable free space, clear of solids; drawn from a
// stream named for the world, so adding a world to the bench leaves the others' starts.
std::vector<sim::StartPose> draw_starts(sim::WorldSpec spec, bool mode_2d, const BenchOptions& o) {
  spec.mode_2d = mode_2d;
  const sim::World world(spec);
  const sim::GroundTruth truth(world);
  sim::StartDrawParams params;
  params.count = o.starts;
  params.seed = stream_seed(o.seed, spec.name);
  params.clearance_m = o.start_clearance_m;
  try {
    return sim::draw_start_poses(truth, params);
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("bench: --starts: world '" + spec.name + "': " + e.what());
  }
}

// One world x planner x seed: how to run it and, once it has, what the tables get.
struct BenchJob {
  std::string name;  // <world>-<planner>-<seed>
  ExploreRun explore;
  std::string log;
  io::BenchRun run;
};

std::vector<WorldEntry> resolve_worlds(const BenchOptions& o) {
  std::vector<WorldEntry> out;
  std::set<std::string> names;
  const std::vector<std::string> given =
      o.worlds.empty() ? std::vector<std::string>{"paper_room"} : o.worlds;
  for (const std::string& arg : given) {
    WorldEntry e;
    e.file = fs::absolute(resolve_world(arg)).lexically_normal().string();
    // Reading it now reports a malformed world (exit 2) before any run starts.
    const sim::WorldSpec spec = io::load_world(e.file);
    e.name = spec.name.empty() ? fs::path(e.file).stem().string() : spec.name;
    e.mode_2d = spec.mode_2d;
    if (!names.insert(e.name).second) {
      throw InvalidArgument("bench: two worlds are named '" + e.name + "' (" + arg +
                            "); their run folders would collide");
    }
    if (o.starts > 0) e.starts = draw_starts(spec, o.explore.mode_2d || spec.mode_2d, o);
    out.push_back(e);
  }
  return out;
}

void check_planners(const std::vector<std::string>& planners) {
  if (planners.empty()) throw InvalidArgument("bench: --planners: no planner given");
  const std::vector<std::string> known = plan::planner_names();
  std::set<std::string> seen;
  for (const std::string& p : planners) {
    if (std::find(known.begin(), known.end(), p) == known.end()) {
      std::string list;
      for (const auto& k : known) list += (list.empty() ? "" : ", ") + k;
      throw InvalidArgument("bench: --planners: unknown planner '" + p +
                            "', expected some of: " + list);
    }
    if (!seen.insert(p).second) {
      throw InvalidArgument("bench: --planners: '" + p + "' is given twice");
    }
  }
}

std::vector<BenchJob> plan_jobs(const std::vector<WorldEntry>& worlds, const BenchOptions& o) {
  // Absolute, so that the emitted lines run from any folder.
  const fs::path runs = fs::absolute(fs::path(o.out) / "runs");
  std::vector<BenchJob> jobs;
  for (const WorldEntry& w : worlds) {
    const std::size_t starts = std::max<std::size_t>(1, w.starts.size());
    for (const std::string& p : o.planners) {
      for (std::size_t k = 0; k < starts; ++k) {
        for (int s = 0; s < o.seeds; ++s) {
          BenchJob j;
          j.name = w.name + "-" + p + (w.starts.empty() ? "" : "-start" + std::to_string(k)) + "-" +
                   std::to_string(s);
          j.explore = {w.file, p, s, (runs / j.name).string(), std::nullopt};
          if (!w.starts.empty()) j.explore.start = w.starts[k];
          j.log = (runs / (j.name + ".log")).string();
          j.run.world = w.name;
          j.run.planner = p;
          j.run.seed = s;
          jobs.push_back(std::move(j));
        }
      }
    }
  }
  return jobs;
}

std::string progress_text(const BenchJob& j) {
  const io::BenchRun& r = j.run;
  if (r.status == io::RunStatus::kOk) {
    return j.name + ": " +
           r.metrics.value(std::string(io::metrics_keys::kTermination.name), std::string("?"));
  }
  return j.name + ": " + io::to_string(r.status) + " (" + (r.exit ? io::describe(*r.exit) : "") +
         ")";
}

// What the tables make of a finished process: its run folder read back.
void collect(BenchJob& j, const ProcessEnd& end) {
  j.run.exit = io::RunExit{end.started, end.started ? end.exit_code : 127, end.signal, end.wall_s};
  if (end.started) {
    io::read_run_metrics(j.explore.out_dir, j.log, j.run);
  } else {
    j.run.status = io::RunStatus::kCrashed;
    j.run.why = end.error;
  }
}

// The jobs to run: all of them, or with --resume those whose folder holds no finished run
// (no readable metrics.json, or one of a run that SIGINT stopped); the others keep theirs.
std::vector<std::size_t> jobs_to_run(std::vector<BenchJob>& jobs, bool resume) {
  std::vector<std::size_t> todo;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    BenchJob& j = jobs[i];
    if (resume) {
      io::read_run_metrics(j.explore.out_dir, j.log, j.run);
      const std::string term =
          j.run.metrics.is_object()
              ? j.run.metrics.value(std::string(io::metrics_keys::kTermination.name), "")
              : "";
      if (j.run.status == io::RunStatus::kOk && term != "interrupted") continue;
      j.run.metrics = nullptr;
      j.run.status = io::RunStatus::kMissing;
    }
    todo.push_back(i);
  }
  return todo;
}

void run_jobs(std::vector<BenchJob>& jobs, const std::vector<std::size_t>& todo,
              const BenchOptions& o, int parallel) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  std::vector<ProcessCommand> commands;
  for (std::size_t i : todo) {
    const BenchJob& j = jobs[i];
    std::error_code ec;
    fs::remove_all(j.explore.out_dir, ec);  // a stale metrics.json must never pass for this run's
    commands.push_back({explore_command_line(exe, j.explore, o.explore), j.log});
  }
  ProgressLine progress(todo.size());
  ProcessPool::Observer observer;
  observer.finished = [&](std::size_t i, const ProcessEnd& end, std::size_t done,
                          std::size_t running) {
    collect(jobs[todo[i]], end);
    progress.finished(done, running, progress_text(jobs[todo[i]]));
  };
  observer.tick = [&](std::size_t done, std::size_t running) { progress.tick(done, running); };
  ProcessPool::Params params;
  params.max_running = parallel;
  ProcessPool(params).run(commands, observer);
  progress.end();
}

std::string plural(std::size_t n, const std::string& word) {
  return std::to_string(n) + " " + word + (n == 1 ? "" : "s");
}

io::BenchTableSpec table_spec(const std::vector<WorldEntry>& worlds, const BenchOptions& o) {
  io::BenchTableSpec spec;
  for (const WorldEntry& w : worlds)
    spec.worlds.push_back({w.name, o.explore.mode_2d || w.mode_2d});
  spec.planners = o.planners;
  spec.seeds = o.seeds;
  spec.starts = o.starts;
  spec.count_missing = o.no_run;
  spec.bootstrap_seed = o.seed;
  return spec;
}

// One shell line per run, for GNU parallel (`parallel --jobs N < FILE`, also with
// --sshlogin on a shared file system) or a Slurm array (FILE.sbatch, written beside it).
// Each line first removes its run folder: a stale metrics.json must never pass for the run.
void emit_jobs(const std::vector<BenchJob>& jobs, const BenchOptions& o) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  std::ofstream lines(o.emit_jobs);
  for (const BenchJob& j : jobs) {
    lines << "rm -rf " << shell_quote(j.explore.out_dir) << " && "
          << shell_line(explore_command_line(exe, j.explore, o.explore), j.log) << "\n";
  }
  lines.flush();
  if (!lines) throw IoError(o.emit_jobs + ": cannot write the job list");
  const std::string sbatch_file = o.emit_jobs + ".sbatch";
  std::ofstream sbatch(sbatch_file);
  sbatch << "#!/bin/bash\n"
         << "#SBATCH --job-name=harmex-bench\n"
         << "#SBATCH --array=1-" << jobs.size() << "\n"
         << "#SBATCH --cpus-per-task=1\n"
         << "# One harmex explore run per array task: line SLURM_ARRAY_TASK_ID of the job list.\n"
         << "# When all have ended: harmex bench --collect " << shell_quote(o.out) << "\n"
         << "sed -n \"${SLURM_ARRAY_TASK_ID}p\" " << shell_quote(fs::absolute(o.emit_jobs).string())
         << " | bash\n";
  sbatch.flush();
  if (!sbatch) throw IoError(sbatch_file + ": cannot write the Slurm script");
  std::cout << "harmex bench: wrote " << jobs.size() << " run lines to " << o.emit_jobs << " and "
            << sbatch_file << "\n  run them: parallel --will-cite --jobs 2 < " << o.emit_jobs
            << "   (or: sbatch " << sbatch_file << ")\n  then:     harmex bench --collect " << o.out
            << "\n";
}

}  // namespace

void draw_bench_report(const std::string& bench_dir) {
  write_bench_views(bench_dir);
  std::error_code ec;
  const fs::path script = fs::path(scripts_dir()) / "plot_bench.py";
  if (!fs::exists(script, ec)) {
    std::cerr << "harmex bench: " << script.string() << " not found, no figures drawn\n";
    return;
  }
  const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + bench_dir + "'";
  if (std::system(cmd.c_str()) != 0)
    std::cerr << "harmex bench: the report failed: " << cmd << "\n";
}

namespace {

int run_bench(const BenchOptions& o) {
  check_planners(o.planners);
  o.explore.validate();
  if (!o.explore.preset.empty()) (void)resolve_preset(o.explore.preset);  // exit 2 before runs
  const std::vector<WorldEntry> worlds = resolve_worlds(o);
  const int parallel =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  if (ec) throw IoError(o.out + ": cannot create the bench folder: " + ec.message());

  std::vector<BenchJob> jobs = plan_jobs(worlds, o);
  if (!o.emit_jobs.empty()) {
    emit_jobs(jobs, o);
    return 0;
  }
  if (o.no_run) {
    for (BenchJob& j : jobs) io::read_run_metrics(j.explore.out_dir, j.log, j.run);
  } else {
    const std::vector<std::size_t> todo = jobs_to_run(jobs, o.resume);
    std::cout << "harmex bench: " << jobs.size() << " runs (" << plural(worlds.size(), "world")
              << " x " << plural(o.planners.size(), "planner") << " x "
              << (o.starts > 0 ? plural(static_cast<std::size_t>(o.starts), "start") + " x " : "")
              << plural(static_cast<std::size_t>(o.seeds), "seed") << "), " << parallel
              << " at a time, into " << o.out;
    if (o.resume) std::cout << "; resuming: " << todo.size() << " to run";
    std::cout << "\n" << std::flush;
    run_jobs(jobs, todo, o, parallel);
  }

  std::vector<io::BenchRun> runs;
  for (const BenchJob& j : jobs) runs.push_back(j.run);
  const std::string markdown = io::write_bench_tables(dir, table_spec(worlds, o), runs);
  std::cout << markdown << "\nwrote " << (dir / "runs.csv").string() << ", "
            << (dir / "table.md").string() << ", " << (dir / "table.csv").string() << ", "
            << (dir / "ratios.csv").string() << "\n";

  std::size_t failed = 0;
  for (const BenchJob& j : jobs) {
    if (j.run.status == io::RunStatus::kOk) continue;
    ++failed;
    std::cerr << "harmex bench: " << j.name << " " << io::to_string(j.run.status) << ": "
              << j.run.why << "\n";
  }
  if (o.report) draw_bench_report(o.out);
  if (failed > 0) {
    std::cerr << "harmex bench: " << failed << " of " << jobs.size() << " runs "
              << (o.no_run ? "missing or crashed" : "crashed") << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_bench_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<BenchOptions>();
  CLI::App* sub = app.add_subcommand(
      "bench", "Compare the planners over worlds and seeds (the paper's Table I)");
  sub->add_option("--worlds", opts->worlds,
                  "World files or shipped world names (default: paper_room)");
  sub->add_option("--planners", opts->planners, "Comma-separated planners")
      ->delimiter(',')
      ->capture_default_str();
  sub->add_option("--seeds", opts->seeds, "Seeds 0..N-1 per world, planner and start")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub->add_option("--starts", opts->starts,
                  "Draw K start poses per world over its reachable free space, the same for "
                  "every planner (0: the world's own start)")
      ->check(CLI::Range(0, 100000))
      ->capture_default_str();
  sub->add_option("--seed", opts->seed, "Seed of the start draws and the bootstrap intervals")
      ->capture_default_str();
  sub->add_option("--start-clearance", opts->start_clearance_m,
                  "A drawn start is at least this far from every solid (m)")
      ->check(CLI::Range(0.0, 100.0))
      ->capture_default_str();
  sub->add_option("--emit-jobs", opts->emit_jobs,
                  "Write one explore command line per run to FILE (and FILE.sbatch, a Slurm "
                  "array) instead of running them; then --collect OUT");
  sub->add_option("--jobs", opts->jobs, "Runs at a time (default: the number of hardware threads)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--out", opts->out, "Bench folder")->capture_default_str();
  sub->add_option("--max-scans", opts->explore.max_scans, "Passed to each explore run")
      ->check(CLI::Range(1, 1000000));
  sub->add_flag("--2d", opts->explore.mode_2d,
                "Explore each world's start plane (passed to explore)");
  sub->add_option("--preset", opts->explore.preset,
                  "Named settings or a settings file, passed to each explore run as --preset "
                  "(a name is checked before anything runs)");
  sub->add_option("--config", opts->explore.config,
                  "Explore settings file, passed to each explore run as --config FILE")
      ->check(CLI::ExistingFile);
  sub->add_option("--set", opts->explore.sets,
                  "KEY=VALUE passed to each explore run as --set KEY=VALUE (repeatable)")
      ->expected(1)
      ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll);
  sub->add_flag("--report", opts->report, "Draw the comparison figures (scripts/plot_bench.py)");
  sub->add_flag("--resume", opts->resume,
                "Run only the runs whose folder under OUT/runs holds no finished run (an "
                "interrupted bench goes on where it stopped)");
  sub->add_flag("--no-run", opts->no_run,
                "Run nothing: tabulate the run folders already under OUT/runs");
  sub->add_option("--collect", opts->collect,
                  "Run nothing: tabulate every run folder under DIR/runs, whoever wrote them "
                  "(the worlds, planners, starts and seeds are read from the folders)");
  sub->callback([sub, opts, &exit_code] {
    // Starts pair the runs; one seed per start is the useful default then.
    if (opts->starts > 0 && sub->count("--seeds") == 0) opts->seeds = 1;
    exit_code = opts->collect.empty() ? run_bench(*opts)
                                      : collect_bench(opts->collect, opts->seed, opts->report);
  });
}

}  // namespace harmex::cli
