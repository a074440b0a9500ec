// `harmex bench`: the paper's comparison (section VII-A, Table I) with one command. Runs
// every world x planner x seed as its own `harmex explore` process (this binary, found via
// /proc/self/exe), --jobs at a time, then tabulates the run folders' metrics.json:
//
//   DIR/runs/<world>-<planner>-<seed>/   each run's folder (and <name>.log, its output)
//   DIR/runs.csv   one row per run: world, planner, seed, status, exit code, then every
//                  metric of metrics.json flattened (time_s.sense -> time_s_sense)
//   DIR/table.md   Table I's rows per world, one column per planner, mean +- std dev
//                  [min, max] over seeds; beside paper_room the paper's own Table I
//   DIR/table.csv  the same numbers, one row per world x planner x metric
//
// Exit status: 0 if every run ran (a run that stopped short of `complete` is a result too),
// 2 for bad flags or worlds (checked before anything runs), 1 if a run crashed.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/make_planner.hpp"

extern char** environ;

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;

struct BenchOptions {
  std::vector<std::string> worlds;
  std::vector<std::string> planners = {"harmonic", "frontier", "nearest-frontier"};
  int seeds = 5;
  int jobs = 0;  // 0: std::thread::hardware_concurrency()
  std::string out = "runs/bench";
  int max_scans = 0;  // 0: the explore command's default
  bool mode_2d = false;
  bool report = false;
  bool no_run = false;
};

struct WorldEntry {
  std::string name;  // the world's name (its file's stem unless it names itself)
  std::string file;  // absolute path
  bool mode_2d = false;
};

enum class RunStatus { kOk, kCrashed, kMissing };

const char* to_string(RunStatus s) {
  switch (s) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kCrashed:
      return "crashed";
    case RunStatus::kMissing:
      return "missing";
  }
  return "?";
}

struct Job {
  std::size_t world = 0;  // index into the world list
  std::string planner;
  int seed = 0;
  std::string name;  // <world>-<planner>-<seed>
  fs::path dir;
  fs::path log;
  // Filled in as it runs.
  pid_t pid = -1;
  std::chrono::steady_clock::time_point started;
  double wall_s = 0.0;
  int exit_code = -1;  // -1: did not exit normally
  int signal = 0;
  RunStatus status = RunStatus::kMissing;
  std::string why;  // for a crashed or missing run
  Json metrics;
};

// ------------------------------------------------------------------------- running

std::string describe_exit(const Job& j) {
  if (j.signal != 0) return std::string("killed by signal ") + std::to_string(j.signal);
  return "exit " + std::to_string(j.exit_code);
}

// Reads the finished run's metrics.json; a run that exited 0 without one crashed.
void collect(Job& j) {
  const fs::path m = j.dir / "metrics.json";
  std::error_code ec;
  const bool exited_ok = j.signal == 0 && j.exit_code == 0;
  if (fs::is_regular_file(m, ec)) {
    try {
      std::ifstream in(m);
      j.metrics = Json::parse(in);
      if (!j.metrics.is_object()) throw std::runtime_error("not a JSON object");
    } catch (const std::exception& e) {
      j.metrics = Json();
      j.status = RunStatus::kCrashed;
      j.why = m.string() + ": unreadable (" + e.what() + ")";
      return;
    }
    j.status = exited_ok || j.pid < 0 ? RunStatus::kOk : RunStatus::kCrashed;
    if (j.status == RunStatus::kCrashed) j.why = describe_exit(j) + ", see " + j.log.string();
    return;
  }
  if (j.pid < 0 && j.exit_code < 0) {
    j.status = RunStatus::kMissing;
    j.why = m.string() + ": no such file";
  } else {
    j.status = RunStatus::kCrashed;
    j.why = (exited_ok ? std::string("exit 0 but no metrics.json") : describe_exit(j)) + ", see " +
            j.log.string();
  }
}

void launch(Job& j, const std::string& exe, const WorldEntry& w, const BenchOptions& o) {
  std::error_code ec;
  fs::remove_all(j.dir, ec);  // a stale metrics.json must never pass for this run's
  std::vector<std::string> args = {exe,         "explore",      "--world", w.file,
                                   "--planner", j.planner,      "--seed",  std::to_string(j.seed),
                                   "--out",     j.dir.string(), "--quiet"};
  if (o.max_scans > 0) {
    args.push_back("--max-scans");
    args.push_back(std::to_string(o.max_scans));
  }
  if (o.mode_2d) args.push_back("--2d");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, j.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC,
                                   0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  j.started = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&j.pid, exe.c_str(), &fa, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) {
    j.pid = -1;
    j.exit_code = 127;
    j.status = RunStatus::kCrashed;
    j.why = "could not start " + exe + ": " + std::strerror(rc);
  }
}

class Progress {
 public:
  explicit Progress(std::size_t total)
      : total_(total), tty_(isatty(STDOUT_FILENO) != 0), t0_(std::chrono::steady_clock::now()) {}
  double elapsed_s() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
  }
  // A finished run: in a terminal the one line is redrawn, else a plain line is printed.
  void finished(std::size_t done, std::size_t running, const Job& j) {
    std::ostringstream s;
    s << j.name << ": ";
    if (j.status == RunStatus::kOk) {
      s << j.metrics.value("termination", std::string("?"));
    } else {
      s << to_string(j.status) << " (" << describe_exit(j) << ")";
    }
    last_ = s.str();
    if (tty_) {
      redraw(done, running);
    } else {
      std::cout << head(done) << "  " << last_ << "\n" << std::flush;
    }
  }
  void tick(std::size_t done, std::size_t running) {
    if (tty_) redraw(done, running);
  }
  void end() {
    if (tty_ && drawn_) std::cout << "\n" << std::flush;
  }

 private:
  std::string head(std::size_t done) const {
    std::ostringstream s;
    s << "[" << done << "/" << total_ << "] " << std::fixed << std::setprecision(1) << elapsed_s()
      << " s";
    return s.str();
  }
  void redraw(std::size_t done, std::size_t running) {
    std::string line = head(done) + "  running " + std::to_string(running);
    if (!last_.empty()) line += "  last " + last_;
    const std::size_t width = std::max(line.size(), last_width_);
    last_width_ = line.size();
    std::cout << "\r" << std::left << std::setw(static_cast<int>(width)) << line << std::flush;
    drawn_ = true;
  }
  std::size_t total_;
  bool tty_;
  std::chrono::steady_clock::time_point t0_;
  std::string last_;
  std::size_t last_width_ = 0;
  bool drawn_ = false;
};

void run_all(std::vector<Job>& jobs, const std::vector<WorldEntry>& worlds, const BenchOptions& o,
             int parallel) {
  const std::string exe = fs::read_symlink("/proc/self/exe").string();
  Progress progress(jobs.size());
  std::size_t next = 0, done = 0;
  std::vector<std::size_t> running;
  auto last_tick = std::chrono::steady_clock::now();
  while (done < jobs.size()) {
    while (running.size() < static_cast<std::size_t>(parallel) && next < jobs.size()) {
      Job& j = jobs[next];
      launch(j, exe, worlds[j.world], o);
      if (j.pid < 0) {
        ++done;
        progress.finished(done, running.size(), j);
      } else {
        running.push_back(next);
      }
      ++next;
    }
    bool reaped = false;
    for (std::size_t k = 0; k < running.size();) {
      Job& j = jobs[running[k]];
      int status = 0;
      const pid_t r = waitpid(j.pid, &status, WNOHANG);
      if (r == 0 || (r < 0 && errno == EINTR)) {
        ++k;
        continue;
      }
      j.wall_s =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - j.started).count();
      if (r > 0 && WIFEXITED(status)) j.exit_code = WEXITSTATUS(status);
      if (r > 0 && WIFSIGNALED(status)) j.signal = WTERMSIG(status);
      collect(j);
      running.erase(running.begin() + static_cast<std::ptrdiff_t>(k));
      ++done;
      reaped = true;
      progress.finished(done, running.size(), j);
    }
    if (!reaped) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      const auto now = std::chrono::steady_clock::now();
      if (now - last_tick > std::chrono::milliseconds(500)) {
        progress.tick(done, running.size());
        last_tick = now;
      }
    }
  }
  progress.end();
}

// ------------------------------------------------------------------------- tables

// Flattens a JSON object: {"time_s": {"sense": 1}} -> time_s_sense; arrays by index.
void flatten(const Json& v, const std::string& key,
             std::vector<std::pair<std::string, Json>>& out) {
  if (v.is_object()) {
    for (auto it = v.begin(); it != v.end(); ++it) {
      flatten(it.value(), key.empty() ? it.key() : key + "_" + it.key(), out);
    }
  } else if (v.is_array()) {
    for (std::size_t i = 0; i < v.size(); ++i) flatten(v[i], key + "_" + std::to_string(i), out);
  } else {
    out.emplace_back(key, v);
  }
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

std::string json_text(const Json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "";
  if (v.is_number_float()) {
    std::ostringstream s;
    s << std::setprecision(10) << v.get<double>();
    return s.str();
  }
  return v.dump();
}

// The columns metrics.json is known to have, in the order a reader wants them; any other
// key follows in the file's order.
const std::vector<std::string> kPreferredColumns = {
    "mode",
    "termination",
    "termination_message",
    "path_length_m",
    "scans",
    "integration_ops",
    "planning_ops",
    "explored_surface_fraction",
    "explored_volume_fraction",
    "frontier_cells_left",
    "unreachable_frontier_cells",
    "fallbacks",
    "replans",
    "resolution_m",
    "time_s_sense",
    "time_s_integrate",
    "time_s_grid",
    "time_s_solve",
    "time_s_plan",
    "time_s_total",
};

void write_runs_csv(const fs::path& path, const std::vector<Job>& jobs,
                    const std::vector<WorldEntry>& worlds) {
  // The run's identity comes from the bench (it names the folders); metrics.json's own
  // world, planner and seed say the same and are not repeated.
  const std::set<std::string> identity = {"world", "planner", "seed"};
  std::vector<std::vector<std::pair<std::string, Json>>> flat(jobs.size());
  std::vector<std::string> extra;
  std::set<std::string> seen(kPreferredColumns.begin(), kPreferredColumns.end());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].metrics.is_object()) flatten(jobs[i].metrics, "", flat[i]);
    for (const auto& [k, v] : flat[i]) {
      if (identity.count(k) == 0 && seen.insert(k).second) extra.push_back(k);
    }
  }
  std::vector<std::string> columns = {"world",  "planner",   "seed",
                                      "status", "exit_code", "bench_wall_s"};
  columns.insert(columns.end(), kPreferredColumns.begin(), kPreferredColumns.end());
  columns.insert(columns.end(), extra.begin(), extra.end());

  std::ofstream out(path);
  if (!out) throw IoError(path.string() + ": cannot write");
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    const Job& j = jobs[i];
    std::map<std::string, std::string> row;
    for (const auto& [k, v] : flat[i]) row[k] = json_text(v);
    row["world"] = worlds[j.world].name;
    row["planner"] = j.planner;
    row["seed"] = std::to_string(j.seed);
    row["status"] = to_string(j.status);
    row["exit_code"] = j.pid < 0 && j.exit_code < 0 ? "" : std::to_string(j.exit_code);
    std::ostringstream wall;
    wall << std::fixed << std::setprecision(3) << j.wall_s;
    row["bench_wall_s"] = j.pid < 0 ? "" : wall.str();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      out << (c ? "," : "") << csv_field(row[columns[c]]);
    }
    out << "\n";
  }
  if (!out) throw IoError(path.string() + ": write failed");
}

struct Stats {
  std::size_t n = 0;
  double mean = NAN, std = NAN, min = NAN, max = NAN;
};

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  // The sample standard deviation (n - 1); one run has no spread.
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

// A row of Table I: how to get one number out of a run's metrics.
struct Metric {
  std::string key;    // table.csv's name
  std::string label;  // table.md's row
  double scale;       // shown value = metric * scale
  int precision;
  std::string json_path;  // dotted path in metrics.json; empty: explored %
  std::string paper_frontier, paper_harmonic;
};

const std::vector<Metric> kMetrics = {
    {"path_length_m", "Path length (m)", 1.0, 1, "path_length_m", "62.1", "40.4"},
    {"scans", "Scans taken", 1.0, 1, "scans", "130", "90"},
    {"integration_ops_1e6", "Integration ops (10^6)", 1e-6, 1, "integration_ops", "25", "18"},
    {"planning_ops_1e6", "Planning ops (10^6)", 1e-6, 1, "planning_ops", "51", "99"},
    {"explored_percent", "Explored (% of runs `complete`)", 100.0, 0, "", "100", "100"},
    {"surface_coverage_percent", "Surface coverage (%)", 100.0, 1, "explored_surface_fraction", "",
     ""},
    {"wall_time_s", "Wall time (s)", 1.0, 2, "time_s.total", "", ""},
};

std::optional<double> number_at(const Json& m, const std::string& dotted) {
  const Json* v = &m;
  std::size_t start = 0;
  while (start <= dotted.size()) {
    const std::size_t dot = dotted.find('.', start);
    const std::string part = dotted.substr(start, dot == std::string::npos ? dot : dot - start);
    if (!v->is_object() || !v->contains(part)) return std::nullopt;
    v = &(*v)[part];
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!v->is_number()) return std::nullopt;
  return v->get<double>();
}

// The metric's values over the runs; Explored counts every run launched, a crashed one as
// not complete.
std::vector<double> values(const Metric& m, const std::vector<const Job*>& runs) {
  std::vector<double> out;
  for (const Job* j : runs) {
    if (m.json_path.empty()) {
      const bool complete = j->status == RunStatus::kOk &&
                            j->metrics.value("termination", std::string()) == "complete";
      if (j->status != RunStatus::kMissing) out.push_back(complete ? 1.0 : 0.0);
    } else if (j->status != RunStatus::kOk) {
      continue;
    } else if (const auto v = number_at(j->metrics, m.json_path)) {
      out.push_back(*v);
    }
  }
  for (double& v : out) v *= m.scale;
  return out;
}

std::string fixed(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string cell_text(const Metric& m, const Stats& s, std::size_t runs) {
  if (s.n == 0) return "-";
  if (m.json_path.empty()) {
    // Explored: the share of runs that ended complete, and how many.
    const auto complete = static_cast<long>(std::lround(s.mean * static_cast<double>(s.n) / 100.0));
    return fixed(s.mean, 0) + " (" + std::to_string(complete) + "/" + std::to_string(s.n) + ")";
  }
  // Small values (ops of a small world in 10^6) keep about three significant digits.
  int precision = m.precision;
  const double mag = std::max(std::abs(s.mean), std::abs(s.max));
  if (mag > 0.0 && mag < 1.0) {
    precision = std::clamp(static_cast<int>(std::ceil(-std::log10(mag))) + 2, precision, 6);
  }
  std::string t = fixed(s.mean, precision);
  if (s.n > 1) {
    t += " ± " + fixed(s.std, precision) + " [" + fixed(s.min, precision) + ", " +
         fixed(s.max, precision) + "]";
  }
  if (s.n < runs) t += " (n=" + std::to_string(s.n) + ")";
  return t;
}

void write_tables(const fs::path& dir, const std::vector<Job>& jobs,
                  const std::vector<WorldEntry>& worlds, const BenchOptions& o,
                  std::string& markdown) {
  std::ostringstream md;
  md << "# harmex bench\n\n"
     << "Each cell: mean ± sample std dev [min, max] over the seeds that ran. Explored: 100 x "
        "the fraction of runs that ended `complete` (no reachable frontier left). Ops as in "
        "the paper's Table I: integration ops are the cells the beams step through; planning "
        "ops are solver voxel updates (harmonic) or ray-cell visits plus A* expansions "
        "(frontier, nearest-frontier).\n";
  std::ofstream csv(dir / "table.csv");
  if (!csv) throw IoError((dir / "table.csv").string() + ": cannot write");
  csv << "world,planner,metric,n,mean,std,min,max\n";
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    const bool two_d = o.mode_2d || worlds[w].mode_2d;
    // The paper's numbers are for its 3D simulated room: shown beside paper_room only.
    const bool paper = worlds[w].name == "paper_room" && !two_d;
    md << "\n## " << worlds[w].name << " (" << (two_d ? "2d" : "3d") << ", " << o.seeds
       << (o.seeds == 1 ? " seed" : " seeds") << ")\n\n|  |";
    for (const auto& p : o.planners) md << " " << p << " |";
    if (paper) md << " paper: frontier | paper: harmonic |";
    md << "\n|---|";
    for (std::size_t p = 0; p < o.planners.size() + (paper ? 2 : 0); ++p) md << "---|";
    md << "\n";
    std::vector<std::vector<const Job*>> all(o.planners.size());
    std::vector<std::size_t> ok(o.planners.size(), 0), crashed(o.planners.size(), 0),
        missing(o.planners.size(), 0);
    for (const Job& j : jobs) {
      if (j.world != w) continue;
      const auto p = static_cast<std::size_t>(
          std::find(o.planners.begin(), o.planners.end(), j.planner) - o.planners.begin());
      all[p].push_back(&j);
      if (j.status == RunStatus::kOk) ++ok[p];
      if (j.status == RunStatus::kCrashed) ++crashed[p];
      if (j.status == RunStatus::kMissing) ++missing[p];
    }
    for (const Metric& m : kMetrics) {
      md << "| " << m.label << " |";
      for (std::size_t p = 0; p < o.planners.size(); ++p) {
        const Stats s = stats_of(values(m, all[p]));
        md << " " << cell_text(m, s, ok[p]) << " |";
        csv << csv_field(worlds[w].name) << "," << o.planners[p] << "," << m.key << "," << s.n;
        for (double v : {s.mean, s.std, s.min, s.max}) {
          csv << ",";
          if (s.n > 0) csv << std::setprecision(10) << v;
        }
        csv << "\n";
      }
      if (paper) {
        md << " " << (m.paper_frontier.empty() ? "-" : m.paper_frontier) << " | "
           << (m.paper_harmonic.empty() ? "-" : m.paper_harmonic) << " |";
      }
      md << "\n";
    }
    md << "| Runs (ok / crashed" << (o.no_run ? " / missing" : "") << ") |";
    for (std::size_t p = 0; p < o.planners.size(); ++p) {
      md << " " << ok[p] << " / " << crashed[p];
      if (o.no_run) md << " / " << missing[p];
      md << " |";
    }
    if (paper) md << " 1 | 1 |";
    md << "\n";
  }
  if (std::find_if(worlds.begin(), worlds.end(),
                   [](const WorldEntry& e) { return e.name == "paper_room"; }) != worlds.end()) {
    md << "\nThe paper's columns are its Table I (Shade & Newman 2011, one run each): "
          "\"paper: harmonic\" is \"This Method\".\n";
  }
  markdown = md.str();
  std::ofstream out(dir / "table.md");
  if (!out) throw IoError((dir / "table.md").string() + ": cannot write");
  out << markdown;
  if (!out || !csv) throw IoError(dir.string() + ": writing the tables failed");
}

// ------------------------------------------------------------------------- the command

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
    out.push_back(e);
  }
  return out;
}

void check_planners(const std::vector<std::string>& planners) {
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

int run_bench(BenchOptions o) {
  if (o.planners.empty()) throw InvalidArgument("bench: --planners: no planner given");
  check_planners(o.planners);
  const std::vector<WorldEntry> worlds = resolve_worlds(o);
  const int parallel =
      o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

  const fs::path dir(o.out);
  std::error_code ec;
  fs::create_directories(dir / "runs", ec);
  if (ec) throw IoError(o.out + ": cannot create the bench folder: " + ec.message());

  std::vector<Job> jobs;
  for (std::size_t w = 0; w < worlds.size(); ++w) {
    for (const std::string& p : o.planners) {
      for (int s = 0; s < o.seeds; ++s) {
        Job j;
        j.world = w;
        j.planner = p;
        j.seed = s;
        j.name = worlds[w].name + "-" + p + "-" + std::to_string(s);
        j.dir = dir / "runs" / j.name;
        j.log = dir / "runs" / (j.name + ".log");
        jobs.push_back(std::move(j));
      }
    }
  }
  if (o.no_run) {
    for (Job& j : jobs) collect(j);
  } else {
    std::cout << "harmex bench: " << jobs.size() << " runs (" << worlds.size() << " world"
              << (worlds.size() == 1 ? "" : "s") << " x " << o.planners.size() << " planner"
              << (o.planners.size() == 1 ? "" : "s") << " x " << o.seeds << " seed"
              << (o.seeds == 1 ? "" : "s") << "), " << parallel << " at a time, into " << o.out
              << "\n"
              << std::flush;
    run_all(jobs, worlds, o, parallel);
  }

  write_runs_csv(dir / "runs.csv", jobs, worlds);
  std::string markdown;
  write_tables(dir, jobs, worlds, o, markdown);
  std::cout << markdown << "\nwrote " << (dir / "runs.csv").string() << ", "
            << (dir / "table.md").string() << ", " << (dir / "table.csv").string() << "\n";

  int failed = 0;
  for (const Job& j : jobs) {
    if (j.status == RunStatus::kOk) continue;
    ++failed;
    std::cerr << "harmex bench: " << j.name << " " << to_string(j.status) << ": " << j.why << "\n";
  }

  if (o.report) {
    const fs::path script = fs::path(scripts_dir()) / "plot_bench.py";
    if (!fs::exists(script, ec)) {
      std::cerr << "harmex bench: " << script.string() << " not found, no figures drawn\n";
    } else {
      const std::string cmd = "/usr/bin/python3 '" + script.string() + "' '" + o.out + "'";
      if (std::system(cmd.c_str()) != 0) {
        std::cerr << "harmex bench: the report failed: " << cmd << "\n";
      }
    }
  }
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
  sub->add_option("--seeds", opts->seeds, "Seeds 0..N-1 per world and planner")
      ->check(CLI::Range(1, 1000000))
      ->capture_default_str();
  sub->add_option("--jobs", opts->jobs, "Runs at a time (default: the number of hardware threads)")
      ->check(CLI::Range(1, 1000000));
  sub->add_option("--out", opts->out, "Bench folder")->capture_default_str();
  sub->add_option("--max-scans", opts->max_scans, "Passed to each explore run")
      ->check(CLI::Range(1, 1000000));
  sub->add_flag("--2d", opts->mode_2d, "Explore each world's start plane (passed to explore)");
  sub->add_flag("--report", opts->report, "Draw the comparison figures (scripts/plot_bench.py)");
  sub->add_flag("--no-run", opts->no_run,
                "Run nothing: tabulate the run folders already under OUT/runs");
  sub->callback([opts, &exit_code] { exit_code = run_bench(*opts); });
}

}  // namespace harmex::cli
