#include "harmex/io/bench_tables.hpp"

#include <algorithm>
#include <array>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string_view>
#include <utility>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/io/atomic_file.hpp"
#include "harmex/io/bench_ratios.hpp"
#include "harmex/io/metrics_keys.hpp"

namespace harmex::io {

namespace fs = std::filesystem;
using Json = nlohmann::ordered_json;
namespace keys = metrics_keys;

namespace {

// A row of Table I: how to get one number out of a run's metrics, and the paper's figures
// (Shade & Newman 2011, Table I; empty where the paper has no such row).
struct TableOneRow {
  std::string_view key;              // table.csv's name
  std::string_view label;            // table.md's row
  std::optional<MetricsKey> metric;  // unset: the share of runs that ended complete
  double scale;                      // shown value = metric * scale
  int precision;
  std::string_view paper_frontier, paper_harmonic;
};

constexpr std::array<TableOneRow, 7> kTableOne = {{
    {"path_length_m", "Path length (m)", keys::kPathLengthM, 1.0, 1, "62.1", "40.4"},
    {"scans", "Scans taken", keys::kScans, 1.0, 1, "130", "90"},
    {"integration_ops_1e6", "Integration ops (10^6)", keys::kIntegrationOps, 1e-6, 1, "25", "18"},
    {"planning_ops_1e6", "Planning ops (10^6)", keys::kPlanningOps, 1e-6, 1, "51", "99"},
    {"explored_percent", "Explored (% of runs `complete`)", std::nullopt, 100.0, 0, "100", "100"},
    {"surface_coverage_percent", "Surface coverage (%)", keys::kExploredSurfaceFraction, 100.0, 1,
     "", ""},
    {"wall_time_s", "Wall time (s)", keys::kTimeTotal, 1.0, 2, "", ""},
}};

// The paper's numbers are for its 3D simulated room: shown beside that world only.
constexpr std::string_view kPaperWorld = "paper_room";

constexpr char kMarkdownPreamble[] =
    "# harmex bench\n\n"
    "Each cell: mean ± sample std dev [min, max] over the seeds that ran. Explored: 100 x "
    "the fraction of runs that ended `complete` (no reachable frontier left). Ops as in "
    "the paper's Table I: integration ops are the cells the beams step through; planning "
    "ops are solver voxel updates (harmonic) or ray-cell visits plus A* expansions "
    "(frontier, nearest-frontier).\n";

std::string termination_of(const Json& metrics) {
  const std::string key(keys::kTermination.name);
  return metrics.is_object() ? metrics.value(key, std::string()) : std::string();
}

// The row's values over the runs; Explored counts every run launched, a crashed one as not
// complete.
std::vector<double> values(const TableOneRow& row, const std::vector<const BenchRun*>& runs) {
  std::vector<double> out;
  for (const BenchRun* r : runs) {
    if (!row.metric) {
      if (r->status != RunStatus::kMissing) out.push_back(ended_complete(*r) ? 1.0 : 0.0);
    } else if (r->status != RunStatus::kOk) {
      continue;
    } else if (const auto v = metric_number(r->metrics, *row.metric)) {
      out.push_back(*v);
    }
  }
  for (double& v : out) v *= row.scale;
  return out;
}

std::string fixed(double v, int precision) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

std::string cell_text(const TableOneRow& row, const Stats& s, std::size_t ok_runs) {
  if (s.n == 0) return "-";
  if (!row.metric) {
    // Explored: the share of runs that ended complete, and how many.
    const auto complete = static_cast<long>(std::lround(s.mean * static_cast<double>(s.n) / 100.0));
    return fixed(s.mean, 0) + " (" + std::to_string(complete) + "/" + std::to_string(s.n) + ")";
  }
  // Small values (ops of a small world in 10^6) keep about three significant digits.
  int precision = row.precision;
  const double mag = std::max(std::abs(s.mean), std::abs(s.max));
  if (mag > 0.0 && mag < 1.0) {
    precision = std::clamp(static_cast<int>(std::ceil(-std::log10(mag))) + 2, precision, 6);
  }
  std::string t = fixed(s.mean, precision);
  if (s.n > 1) {
    t += " ± " + fixed(s.std, precision) + " [" + fixed(s.min, precision) + ", " +
         fixed(s.max, precision) + "]";
  }
  if (s.n < ok_runs) t += " (n=" + std::to_string(s.n) + ")";
  return t;
}

// One world x planner: its runs and how many ended each way.
struct Cell {
  std::vector<const BenchRun*> runs;
  std::size_t ok = 0, crashed = 0, missing = 0;
};

std::vector<Cell> cells_of(const BenchTableSpec& spec, const std::string& world,
                           const std::vector<BenchRun>& runs) {
  std::vector<Cell> cells(spec.planners.size());
  for (const BenchRun& r : runs) {
    const auto p = std::find(spec.planners.begin(), spec.planners.end(), r.planner);
    if (r.world != world || p == spec.planners.end()) continue;
    Cell& c = cells[static_cast<std::size_t>(p - spec.planners.begin())];
    c.runs.push_back(&r);
    c.ok += r.status == RunStatus::kOk;
    c.crashed += r.status == RunStatus::kCrashed;
    c.missing += r.status == RunStatus::kMissing;
  }
  return cells;
}

bool shows_paper(const BenchWorld& w) { return w.name == kPaperWorld && !w.mode_2d; }

void markdown_world(std::ostream& md, const BenchTableSpec& spec, const BenchWorld& world,
                    const std::vector<BenchRun>& runs) {
  const bool paper = shows_paper(world);
  md << "\n## " << world.name << " (" << (world.mode_2d ? "2d" : "3d") << ", ";
  if (spec.starts > 0) md << spec.starts << (spec.starts == 1 ? " start x " : " starts x ");
  md << spec.seeds << (spec.seeds == 1 ? " seed" : " seeds") << ")\n\n|  |";
  for (const auto& p : spec.planners) md << " " << p << " |";
  if (paper) md << " paper: frontier | paper: harmonic |";
  md << "\n|---|";
  for (std::size_t p = 0; p < spec.planners.size() + (paper ? 2 : 0); ++p) md << "---|";
  md << "\n";
  const std::vector<Cell> cells = cells_of(spec, world.name, runs);
  for (const TableOneRow& row : kTableOne) {
    md << "| " << row.label << " |";
    for (const Cell& c : cells)
      md << " " << cell_text(row, stats_of(values(row, c.runs)), c.ok) << " |";
    if (paper) {
      md << " " << (row.paper_frontier.empty() ? "-" : row.paper_frontier) << " | "
         << (row.paper_harmonic.empty() ? "-" : row.paper_harmonic) << " |";
    }
    md << "\n";
  }
  md << "| Runs (ok / crashed" << (spec.count_missing ? " / missing" : "") << ") |";
  for (const Cell& c : cells) {
    md << " " << c.ok << " / " << c.crashed;
    if (spec.count_missing) md << " / " << c.missing;
    md << " |";
  }
  // The paper ran each planner once.
  if (paper) md << " 1 | 1 |";
  md << "\n";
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

// A metric's text in runs.csv: strings bare, floats with ten significant digits.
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

// runs.csv's columns: the run's identity and exit, the leading metrics, then any other key
// the runs have, in the order first met. metrics.json's own world, planner and seed say what
// the bench's do (the bench names the folders) and are not repeated.
std::vector<std::string> runs_csv_columns(
    const std::vector<std::vector<std::pair<std::string, Json>>>& flat) {
  std::vector<std::string> columns = {keys::kWorld.column(), keys::kPlanner.column(),
                                      keys::kSeed.column(),  "status",
                                      "exit_code",           "bench_wall_s"};
  std::set<std::string> seen(columns.begin(), columns.begin() + 3);
  for (const MetricsKey& k : keys::kRunsCsvLeading) {
    if (seen.insert(k.column()).second) columns.push_back(k.column());
  }
  for (const auto& row : flat) {
    for (const auto& [k, v] : row) {
      if (seen.insert(k).second) columns.push_back(k);
    }
  }
  return columns;
}

std::map<std::string, std::string> runs_csv_row(
    const BenchRun& r, const std::vector<std::pair<std::string, Json>>& flat) {
  std::map<std::string, std::string> row;
  for (const auto& [k, v] : flat) row[k] = json_text(v);
  row[keys::kWorld.column()] = r.world;
  row[keys::kPlanner.column()] = r.planner;
  row[keys::kSeed.column()] = std::to_string(r.seed);
  row["status"] = to_string(r.status);
  row["exit_code"] = r.exit ? std::to_string(r.exit->exit_code) : "";
  std::ostringstream wall;
  if (r.exit && r.exit->started) wall << std::fixed << std::setprecision(3) << r.exit->wall_s;
  row["bench_wall_s"] = wall.str();
  return row;
}

}  // namespace

const char* to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kOk:
      return "ok";
    case RunStatus::kCrashed:
      return "crashed";
    case RunStatus::kMissing:
      return "missing";
  }
  return "?";
}

std::string describe(const RunExit& exit) {
  if (exit.signal != 0) return "killed by signal " + std::to_string(exit.signal);
  return "exit " + std::to_string(exit.exit_code);
}

void read_run_metrics(const fs::path& run_dir, const std::string& log, BenchRun& run) {
  const fs::path m = run_dir / "metrics.json";
  const bool exited_ok = run.exit && run.exit->signal == 0 && run.exit->exit_code == 0;
  const std::string see_log = ", see " + log;
  run.metrics = Json();
  std::error_code ec;
  if (!fs::is_regular_file(m, ec)) {
    if (!run.exit) {
      run.status = RunStatus::kMissing;
      run.why = m.string() + ": no such file";
    } else {
      run.status = RunStatus::kCrashed;
      run.why =
          (exited_ok ? std::string("exit 0 but no metrics.json") : describe(*run.exit)) + see_log;
    }
    return;
  }
  try {
    std::ifstream in(m);
    Json parsed = Json::parse(in);
    if (!parsed.is_object()) throw std::runtime_error("not a JSON object");
    run.metrics = std::move(parsed);
  } catch (const std::exception& e) {
    run.status = RunStatus::kCrashed;
    run.why = m.string() + ": unreadable (" + e.what() + ")";
    return;
  }
  // A run that wrote its metrics and then failed is not trusted.
  run.status = exited_ok || !run.exit ? RunStatus::kOk : RunStatus::kCrashed;
  run.why = run.status == RunStatus::kOk ? "" : describe(*run.exit) + see_log;
}

bool ended_complete(const BenchRun& run) {
  return run.status == RunStatus::kOk &&
         termination_of(run.metrics) == explore::to_string(explore::Termination::kComplete);
}

std::optional<double> metric_number(const Json& m, const MetricsKey& key) {
  const Json* v = &m;
  for (std::string_view part : {key.parent, key.name}) {
    if (part.empty()) continue;
    const std::string name(part);
    if (!v->is_object() || !v->contains(name)) return std::nullopt;
    v = &(*v)[name];
  }
  if (!v->is_number()) return std::nullopt;
  return v->get<double>();
}

Stats stats_of(const std::vector<double>& v) {
  Stats s;
  s.n = v.size();
  if (v.empty()) return s;
  double sum = 0.0;
  for (double x : v) sum += x;
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  // One run has no spread.
  s.std = v.size() > 1 ? std::sqrt(ss / static_cast<double>(v.size() - 1)) : 0.0;
  s.min = *std::min_element(v.begin(), v.end());
  s.max = *std::max_element(v.begin(), v.end());
  return s;
}

std::string runs_csv(const std::vector<BenchRun>& runs) {
  std::vector<std::vector<std::pair<std::string, Json>>> flat(runs.size());
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].metrics.is_object()) flatten(runs[i].metrics, "", flat[i]);
  }
  const std::vector<std::string> columns = runs_csv_columns(flat);
  std::ostringstream out;
  for (std::size_t c = 0; c < columns.size(); ++c) out << (c ? "," : "") << columns[c];
  out << "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::map<std::string, std::string> row = runs_csv_row(runs[i], flat[i]);
    for (std::size_t c = 0; c < columns.size(); ++c) {
      out << (c ? "," : "") << csv_field(row[columns[c]]);
    }
    out << "\n";
  }
  return out.str();
}

std::string table_markdown(const BenchTableSpec& spec, const std::vector<BenchRun>& runs) {
  std::ostringstream md;
  md << kMarkdownPreamble;
  for (const BenchWorld& w : spec.worlds) markdown_world(md, spec, w, runs);
  // Named for any world called paper_room, also one explored in 2D (whose table omits them).
  if (std::any_of(spec.worlds.begin(), spec.worlds.end(),
                  [](const BenchWorld& w) { return w.name == kPaperWorld; })) {
    md << "\nThe paper's columns are its Table I (Shade & Newman 2011, one run each): "
          "\"paper: harmonic\" is \"This Method\".\n";
  }
  return md.str();
}

std::string table_csv(const BenchTableSpec& spec, const std::vector<BenchRun>& runs) {
  std::ostringstream csv;
  csv << "world,planner,metric,n,mean,std,min,max\n" << std::setprecision(10);
  for (const BenchWorld& w : spec.worlds) {
    const std::vector<Cell> cells = cells_of(spec, w.name, runs);
    for (const TableOneRow& row : kTableOne) {
      for (std::size_t p = 0; p < cells.size(); ++p) {
        const Stats s = stats_of(values(row, cells[p].runs));
        csv << csv_field(w.name) << "," << spec.planners[p] << "," << row.key << "," << s.n;
        for (double v : {s.mean, s.std, s.min, s.max}) {
          csv << ",";
          if (s.n > 0) csv << v;
        }
        csv << "\n";
      }
    }
  }
  return csv.str();
}

std::string write_bench_tables(const fs::path& dir, const BenchTableSpec& spec,
                               const std::vector<BenchRun>& runs) {
  write_file_atomically(dir / "runs.csv", runs_csv(runs));
  const std::vector<PairedRatio> ratios = paired_ratios(spec, runs, spec.bootstrap_seed);
  std::string markdown = table_markdown(spec, runs) + ratios_markdown(ratios);
  write_file_atomically(dir / "table.md", markdown);
  write_file_atomically(dir / "table.csv", table_csv(spec, runs));
  write_file_atomically(dir / "ratios.csv", ratios_csv(ratios));
  return markdown;
}

}  // namespace harmex::io
