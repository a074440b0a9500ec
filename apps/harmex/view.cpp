// `harmex view`: a run folder (or two or more, overlaid) in 3D in the browser: one
// self-contained HTML page (io/view_page.hpp) that opens from the file system. Also the
// bench report's pages: per world, the first run of each planner overlaid.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "harmex/core/error.hpp"
#include "harmex/io/view_page.hpp"
#include "harmex/plan/make_planner.hpp"

namespace harmex::cli {

namespace {

namespace fs = std::filesystem;

struct ViewOptions {
  std::vector<std::string> runs;
  std::string out;  // default: the first run folder's view.html
};

std::string megabytes(std::uintmax_t bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f MB", static_cast<double>(bytes) / 1e6);
  return text;
}

std::string page_size(const std::string& file) {
  std::error_code ec;
  const std::uintmax_t n = fs::file_size(file, ec);
  return ec ? std::string("?") : megabytes(n);
}

int run_view(const ViewOptions& o) {
  const std::string out =
      !o.out.empty() ? o.out : (fs::path(o.runs.front()) / "view.html").string();
  io::write_view_page(out, o.runs);
  std::cout << "harmex view: wrote " << out << " (" << page_size(out) << ")\n";
  return 0;
}

// A run folder's world and planner, from its metrics.json; empty if it has none readable.
std::pair<std::string, std::string> world_and_planner(const fs::path& dir) {
  std::ifstream in(dir / "metrics.json");
  if (!in) return {};
  const nlohmann::json m = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!m.is_object() || !m.contains("world") || !m["world"].is_string() || !m.contains("planner") ||
      !m["planner"].is_string()) {
    return {};
  }
  return {m["world"].get<std::string>(), m["planner"].get<std::string>()};
}

}  // namespace

void write_bench_views(const std::string& bench_dir) {
  std::vector<fs::path> folders;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(fs::path(bench_dir) / "runs", ec)) {
    if (e.is_directory()) folders.push_back(e.path());
  }
  std::sort(folders.begin(), folders.end());
  // Per world, the first folder (in name order: the first start and seed) of each planner.
  std::map<std::string, std::map<std::string, fs::path>> first;
  for (const fs::path& f : folders) {
    const auto [world, planner] = world_and_planner(f);
    if (world.empty() || !fs::exists(f / "scans.bin", ec)) continue;
    first[world].emplace(planner, f);
  }
  for (const auto& [world, by_planner] : first) {
    std::vector<std::string> runs;
    for (const std::string& p : plan::planner_names()) {
      if (const auto it = by_planner.find(p); it != by_planner.end()) {
        runs.push_back(it->second.string());
      }
    }
    const std::string out = (fs::path(bench_dir) / ("view_" + world + ".html")).string();
    try {
      io::write_view_page(out, runs);
      std::cout << "harmex bench: wrote " << out << " (" << page_size(out) << ")\n";
    } catch (const Error& e) {
      std::cerr << "harmex bench: " << out << " not written: " << e.what() << "\n";
    }
  }
}

void add_view_command(CLI::App& app, int& exit_code) {
  auto opts = std::make_shared<ViewOptions>();
  CLI::App* sub = app.add_subcommand(
      "view",
      "Write a run folder's 3D view: one HTML page (map, path, cameras, frontier, a slider over "
      "the scans) that opens in a browser from the file system; more folders are overlaid");
  sub->add_option("runs", opts->runs,
                  "Run folders of harmex explore (up to 4; the second on: overlaid on the first)")
      ->required()
      ->expected(1, 4);
  sub->add_option("--out", opts->out, "The page (default RUN_DIR/view.html, of the first folder)");
  sub->callback([opts, &exit_code] { exit_code = run_view(*opts); });
}

}  // namespace harmex::cli
