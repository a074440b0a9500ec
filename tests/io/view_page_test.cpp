// The run folder's scans.bin (written with the recording on, and nothing else changed) and
// the 3D view page built from run folders: its data, its determinism, its errors.
#include "harmex/io/view_page.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/explore/explorer.hpp"
#include "harmex/io/run_folder.hpp"
#include "harmex/io/scans_file.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/plan/make_planner.hpp"
#include "harmex/sim/depth_camera.hpp"
#include "harmex/sim/ground_truth.hpp"
#include "harmex/sim/world.hpp"
#include "harmex/sources/sim_depth_source.hpp"
#include "test_files.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;
using testing::read_text;
using testing::temp_dir;

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

struct ExploredRun {
  RunInfo info;
  explore::ExplorationResult result;
};

// tiny_room explored as `harmex explore` does it, with or without the recording.
ExploredRun explore_tiny(const std::string& planner_name, bool record, int max_scans) {
  const sim::WorldSpec spec = load_world(kTinyWorld);
  const sim::World world = sim::World::build(spec);
  const sim::GroundTruth truth(world);
  sim::DepthCamera camera(world, spec.camera, 0);
  sources::SimDepthSource source(camera);
  plan::PlannerConfig pc;
  pc.intrinsics = spec.camera.intrinsics();
  pc.max_range_m = spec.camera.max_range_m;
  const auto planner = plan::make_planner(planner_name, pc);
  explore::ExplorerParams params;
  params.map.resolution_m = spec.resolution_m;
  params.bounds = spec.bounds;
  params.scan_spacing_m = spec.scan_spacing_m;
  params.max_scans = max_scans;
  params.record_scans = record;
  explore::Explorer explorer(params, source, *planner, [&truth](const map::OccupancyMap& m) {
    const sim::Coverage c = truth.coverage(m);
    return explore::CoverageSample{c.surface_fraction, c.volume_fraction};
  });
  ExploredRun run;
  run.info.world = spec.name;
  run.info.world_file = kTinyWorld;
  run.info.planner = planner_name;
  run.info.resolution_m = spec.resolution_m;
  run.info.bounds = spec.bounds;
  run.result = explorer.run(spec.start.position, spec.start.yaw_deg, spec.start.pitch_deg);
  return run;
}

TEST(RunFolder, MetricsAreTheSameWithTheRecordingOnOrOffAndOnlyOnWritesScansBin) {
  const fs::path dir = temp_dir("run_folder_recording");
  const ExploredRun on = explore_tiny("harmonic", true, 200);
  const ExploredRun off = explore_tiny("harmonic", false, 200);
  EXPECT_EQ(on.result.termination, explore::Termination::kComplete) << on.result.message;
  nlohmann::json a = metrics_json(on.info, on.result), b = metrics_json(off.info, off.result);
  a.erase("time_s");
  b.erase("time_s");
  EXPECT_EQ(a, b);

  write_run_folder((dir / "on").string(), on.info, on.result);
  write_run_folder((dir / "off").string(), off.info, off.result);
  for (const char* f : {"path.csv", "cloud.ply", "map.bt"}) {  // trace.csv has timings
    EXPECT_EQ(read_text(dir / "on" / f), read_text(dir / "off" / f)) << f;
  }
  ASSERT_TRUE(fs::exists(dir / "on" / "scans.bin"));
  EXPECT_FALSE(fs::exists(dir / "off" / "scans.bin"));
  const ScansFile f = read_scans_file((dir / "on" / "scans.bin").string());
  ASSERT_EQ(f.recording.scans.size(), static_cast<std::size_t>(on.result.scans));
  EXPECT_EQ(f.recording.scans.back().frontier_removed,
            on.result.recording.scans.back().frontier_removed);

  // A folder reused by a run without the recording keeps no scans.bin nor view of the last.
  std::ofstream(dir / "on" / "view.html") << "an earlier run's page";
  write_run_folder((dir / "on").string(), off.info, off.result);
  EXPECT_FALSE(fs::exists(dir / "on" / "scans.bin"));
  EXPECT_FALSE(fs::exists(dir / "on" / "view.html"));
}

std::string base64_decode(const std::string& s) {
  const std::string digits = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  unsigned bits = 0;
  int n = 0;
  for (const char c : s) {
    if (c == '=') break;
    bits = bits << 6 | static_cast<unsigned>(digits.find(c));
    n += 6;
    if (n >= 8) {
      n -= 8;
      out += static_cast<char>(bits >> n & 0xFF);
    }
  }
  return out;
}

// The page's data: the JSON of its #harmex-data element.
nlohmann::json page_data(const std::string& page) {
  const std::string open = "<script id=\"harmex-data\" type=\"application/json\">\n";
  const std::size_t from = page.find(open);
  const std::size_t to = page.find("\n</script>", from);
  if (from == std::string::npos || to == std::string::npos) return {};
  return nlohmann::json::parse(page.substr(from + open.size(), to - from - open.size()));
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

class ViewPage : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = temp_dir("view_page");
    const ExploredRun h = explore_tiny("harmonic", true, 12);
    write_run_folder((dir_ / "harmonic").string(), h.info, h.result);
    const ExploredRun n = explore_tiny("nearest-frontier", true, 12);
    write_run_folder((dir_ / "nearest").string(), n.info, n.result);
    const ExploredRun off = explore_tiny("harmonic", false, 3);
    write_run_folder((dir_ / "unrecorded").string(), off.info, off.result);
  }
  static std::string run(const char* name) { return (dir_ / name).string(); }
  static fs::path dir_;
};
fs::path ViewPage::dir_;

TEST_F(ViewPage, InlinesEverythingAndCarriesEachRunsDataExactly) {
  const std::string page = view_page({run("harmonic"), run("nearest")});
  EXPECT_EQ(page, view_page({run("harmonic"), run("nearest")}));  // deterministic
  for (const char* marker :
       {"@TITLE@", "@THREE_JS@", "@ORBIT_CONTROLS_JS@", "@DATA_JSON@", "@VIEWER_JS@"}) {
    EXPECT_EQ(page.find(marker), std::string::npos) << marker;
  }
  EXPECT_NE(page.find("REVISION=\"111\""), std::string::npos);  // three.js, inline
  EXPECT_NE(page.find("THREE.OrbitControls"), std::string::npos);
  EXPECT_NE(page.find("window.harmexView"), std::string::npos);  // the page's script
  EXPECT_EQ(page.find("src=\"http"), std::string::npos);         // nothing from the network
  EXPECT_EQ(count(page, "</script>"), 4u);
  EXPECT_NE(page.find("<title>harmex view: tiny_room harmonic tiny_room nearest-frontier</title>"),
            std::string::npos);

  const nlohmann::json data = page_data(page);
  ASSERT_EQ(data["runs"].size(), 2u);
  const nlohmann::json& h = data["runs"][0];
  EXPECT_EQ(h["name"], "harmonic");
  EXPECT_EQ(h["metrics"]["planner"], "harmonic");
  EXPECT_EQ(data["runs"][1]["metrics"]["planner"], "nearest-frontier");
  EXPECT_EQ(h["metrics"]["world"], "tiny_room");
  EXPECT_EQ(h["metrics"]["scans"], 12);
  EXPECT_EQ(base64_decode(h["scans_b64"].get<std::string>()),
            read_text(dir_ / "harmonic" / "scans.bin"));
  // path.csv in millimetres: x, y, z a pose, and the length.
  std::ifstream csv(dir_ / "harmonic" / "path.csv");
  std::string line;
  std::getline(csv, line);
  std::vector<long long> xyz, length;
  while (std::getline(csv, line)) {
    std::stringstream s(line);
    std::vector<double> v;
    for (std::string f; std::getline(s, f, ',');) v.push_back(std::stod(f));
    for (int i = 0; i < 3; ++i) xyz.push_back(std::llround(v[i] * 1000));
    length.push_back(std::llround(v[6] * 1000));
  }
  EXPECT_EQ(h["path_mm"].get<std::vector<long long>>(), xyz);
  EXPECT_EQ(h["length_mm"].get<std::vector<long long>>(), length);
}

TEST_F(ViewPage, AWorldNameCannotEndTheDataScriptEarly) {
  const fs::path copy = dir_ / "odd_name";
  fs::create_directories(copy);
  for (const char* f : {"path.csv", "scans.bin"}) {
    fs::copy_file(dir_ / "harmonic" / f, copy / f, fs::copy_options::overwrite_existing);
  }
  nlohmann::json m = nlohmann::json::parse(read_text(dir_ / "harmonic" / "metrics.json"));
  m["world"] = "a</script><script>alert(1)</script>";
  std::ofstream(copy / "metrics.json") << m.dump();
  const std::string page = view_page({copy.string()});
  EXPECT_EQ(count(page, "</script>"), 4u);
  EXPECT_EQ(page_data(page)["runs"][0]["metrics"]["world"], m["world"]);
  EXPECT_NE(page.find("<title>harmex view: a&lt;/script&gt;"), std::string::npos);
}

template <typename E>
void expect_error_naming(const std::vector<std::string>& dirs, const std::string& text) {
  try {
    (void)view_page(dirs);
    ADD_FAILURE() << "no error, expected one naming " << text;
  } catch (const E& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << e.what();
  }
}

TEST_F(ViewPage, MissingOrMalformedFilesAreErrorsNamingTheFile) {
  expect_error_naming<IoError>({(dir_ / "nope").string()},
                               (dir_ / "nope" / "metrics.json").string());
  expect_error_naming<IoError>({run("harmonic"), run("unrecorded")},
                               (dir_ / "unrecorded" / "scans.bin").string());
  expect_error_naming<IoError>({run("unrecorded")}, "record_scans");

  const fs::path bad = dir_ / "bad";
  fs::create_directories(bad);
  for (const char* f : {"metrics.json", "path.csv", "scans.bin"}) {
    fs::copy_file(dir_ / "harmonic" / f, bad / f, fs::copy_options::overwrite_existing);
  }
  std::ofstream(bad / "path.csv")
      << "x,y,z,yaw_deg,pitch_deg,scan,length_m\n1,2,3,0,0,1,0\n1,2,x,0,0,1,0\n";
  expect_error_naming<ParseError>({bad.string()}, (bad / "path.csv").string() + ":3: 'z'");
  // A path shorter than the scans' poses: the scans do not belong to it.
  std::ofstream(bad / "path.csv") << "x,y,z,yaw_deg,pitch_deg,scan,length_m\n1,2,3,0,0,1,0\n";
  expect_error_naming<ParseError>({bad.string()}, (bad / "scans.bin").string());
  fs::copy_file(dir_ / "harmonic" / "path.csv", bad / "path.csv",
                fs::copy_options::overwrite_existing);
  std::ofstream(bad / "scans.bin") << "HXSCANS1 and then not much";
  expect_error_naming<ParseError>({bad.string()}, (bad / "scans.bin").string());
  std::ofstream(bad / "metrics.json") << "{\"world\": ";
  expect_error_naming<ParseError>({bad.string()}, (bad / "metrics.json").string());
  EXPECT_THROW(view_page({}), InvalidArgument);
}

TEST_F(ViewPage, WritesThePageOrSaysWhichFileItCouldNot) {
  const fs::path out = dir_ / "page.html";
  write_view_page(out.string(), {run("harmonic")});
  EXPECT_EQ(read_text(out), view_page({run("harmonic")}));
  EXPECT_THROW(write_view_page((dir_ / "no" / "such" / "page.html").string(), {run("harmonic")}),
               IoError);
}

}  // namespace
}  // namespace harmex::io
