// io::RunConfig settings files: a dump reads back to an equal config (defaults, and every
// kind of value changed), every key is reachable from a file and from --set, layers apply
// in order, and each bad input names the source, the key and what was expected.
#include "harmex/io/config.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;

/// The config a text gives when applied onto the defaults.
RunConfig from_text(const std::string& text) {
  RunConfig c;
  apply_config_text(c, text, "test.yaml");
  return c;
}

/// The error message apply_config_text gives for `text`, or "" if it is accepted.
std::string file_error(const std::string& text) {
  try {
    (void)from_text(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string set_error(const std::vector<std::string>& settings,
                      const std::vector<std::string>& only_sections = {}) {
  RunConfig c;
  try {
    apply_settings(c, settings, "--set", only_sections);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RunConfig, DefaultsAreWhatExploreRunsWith) {
  const RunConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.planners.harmonic.solver.tolerance, plan::exploration_solver_params().tolerance);
  EXPECT_EQ(c.explorer.snapshot_every, 10);  // the CLI's --snapshot-every default
  EXPECT_EQ(c.stereo.matcher.num_disparities, 96);
}

TEST(RunConfig, KeysAreUniqueAndSectionsContiguous) {
  const std::vector<std::string> keys = config_keys();
  EXPECT_GT(keys.size(), 100u);
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  // dump_config opens each section once: a section whose keys were interrupted by another
  // section's would be written twice, and YAML keeps one of the two maps.
  std::set<std::string> closed;
  std::vector<std::string> open;
  for (const std::string& key : keys) {
    std::vector<std::string> sections;
    for (auto dot = key.find('.'); dot != std::string::npos; dot = key.find('.', dot + 1)) {
      sections.push_back(key.substr(0, dot));
    }
    for (const std::string& o : open) {
      if (std::find(sections.begin(), sections.end(), o) == sections.end()) closed.insert(o);
    }
    for (const std::string& s : sections) EXPECT_EQ(closed.count(s), 0u) << key << " reopens " << s;
    open = sections;
  }
}

TEST(RunConfig, DumpOfTheDefaultsLoadsBackToTheDefaults) {
  const std::string dump = dump_config(RunConfig{});
  EXPECT_EQ(dump_config(from_text(dump)), dump);
  const std::string commented = dump_config(RunConfig{}, WorldKeys::kDefaultsAsComments);
  EXPECT_NE(commented, dump);
  EXPECT_EQ(dump_config(from_text(commented)), dump);
  // Every key is in the dump, each as its own line.
  for (const std::string& key : config_keys()) {
    const std::string leaf = key.substr(key.rfind('.') + 1);
    EXPECT_NE(dump.find(" " + leaf + ": "), std::string::npos) << key;
  }
}

TEST(RunConfig, ChangedValuesOfEveryTypeRoundTrip) {
  RunConfig c;
  c.planners.harmonic.solver.type = field::SolverType::kSor;               // enum
  c.planners.harmonic.solver.tolerance = 0.1 + 0.2;                        // no short decimal
  c.planners.harmonic.solver.multigrid.krylov = field::Krylov::kBiCGStab;  // io's own names
  c.planners.harmonic.warm_start = false;                                  // bool
  c.planners.frontier.candidates = 7;                                      // int
  c.explorer.scan_spacing_m = 0.25;
  c.camera.max_range_m = 4.0;
  c.stereo.matcher.sgbm.mode = cv::StereoSGBM::MODE_HH4;  // an int by name
  c.vo.odometry_seed = 18446744073709551615ull;           // uint64's largest
  const RunConfig back = from_text(dump_config(c));
  EXPECT_EQ(back.planners.harmonic.solver.type, field::SolverType::kSor);
  EXPECT_EQ(back.planners.harmonic.solver.tolerance, 0.1 + 0.2);
  EXPECT_EQ(back.planners.harmonic.solver.multigrid.krylov, field::Krylov::kBiCGStab);
  EXPECT_FALSE(back.planners.harmonic.warm_start);
  EXPECT_EQ(back.planners.frontier.candidates, 7);
  EXPECT_EQ(back.explorer.scan_spacing_m, 0.25);
  EXPECT_EQ(back.camera.max_range_m, 4.0);
  EXPECT_EQ(back.stereo.matcher.sgbm.mode, cv::StereoSGBM::MODE_HH4);
  EXPECT_EQ(back.vo.odometry_seed, 18446744073709551615ull);
  EXPECT_EQ(dump_config(back), dump_config(c));
  // A changed world key stays a setting in the commented dump: only defaults are left out.
  const std::string commented = dump_config(c, WorldKeys::kDefaultsAsComments);
  EXPECT_NE(commented.find("\n  max_range_m: 4\n"), std::string::npos) << commented;
  EXPECT_NE(commented.find("\n  # hfov_deg: 65\n"), std::string::npos) << commented;
}

TEST(RunConfig, EveryKeyTakesItsDumpedValueFromSet) {
  RunConfig c;
  c.planners.harmonic.solver.type = field::SolverType::kGaussSeidel;
  const std::string before = dump_config(c);
  const std::vector<std::string> keys = config_keys();
  // Each key's value as the dump writes it, read back through --set onto the defaults.
  std::istringstream lines(before);
  std::vector<std::string> values;
  for (std::string line; std::getline(lines, line);) {
    const auto colon = line.find(": ");
    if (line.find('#') == line.find_first_not_of(' ') || colon == std::string::npos) continue;
    values.push_back(line.substr(colon + 2, line.find("  #") - colon - 2));
  }
  ASSERT_EQ(values.size(), keys.size());
  std::vector<std::string> settings;
  for (std::size_t i = 0; i < keys.size(); ++i) settings.push_back(keys[i] + "=" + values[i]);
  RunConfig d;
  apply_settings(d, settings, "--set");
  EXPECT_EQ(dump_config(d), before);
}

TEST(RunConfig, NestedMapsAndSetSpellTheSameKeys) {
  const RunConfig a = from_text(
      "planners:\n  harmonic:\n    solver: {type: sor, multigrid: {pre_smoothing: 3}}\n"
      "explorer: {scan_spacing_m: 0.25}\n");
  RunConfig b;
  apply_settings(
      b,
      {"planners.harmonic.solver.type=sor", "planners.harmonic.solver.multigrid.pre_smoothing = 3",
       "explorer.scan_spacing_m=0.25"},
      "--set");
  EXPECT_EQ(a.planners.harmonic.solver.type, field::SolverType::kSor);
  EXPECT_EQ(a.planners.harmonic.solver.multigrid.pre_smoothing, 3);
  EXPECT_EQ(dump_config(a), dump_config(b));
  EXPECT_EQ(dump_config(from_text("")), dump_config(RunConfig{}));             // empty file
  EXPECT_EQ(dump_config(from_text("explorer:\n")), dump_config(RunConfig{}));  // empty section
}

TEST(RunConfig, TheNewPlannersKeysAreSpelledAsThePlannersAre) {
  // planners.<planner name>.<member path>: `--planner gain-field` is set by
  // `planners.gain-field.kappa_per_m`, in a file as well as from --set.
  RunConfig c;
  apply_settings(
      c,
      {"planners.gain-field.kappa_per_m=2.5", "planners.gain-field.clusters.max_extent_m=3",
       "planners.frontier-tour.replan_seen_fraction=0.5",
       "planners.frontier-tour.tour.exact_max_nodes=8"},
      "--set");
  EXPECT_EQ(c.planners.gain_field.kappa_per_m, 2.5);
  EXPECT_EQ(c.planners.gain_field.clusters.max_extent_m, 3.0);
  EXPECT_EQ(c.planners.frontier_tour.replan_seen_fraction, 0.5);
  EXPECT_EQ(c.planners.frontier_tour.tour.exact_max_nodes, 8);
  const RunConfig f = from_text(
      "planners:\n  gain-field: {gain_exponent: 0.5}\n  frontier-tour: {min_cluster_cells: 3}\n");
  EXPECT_EQ(f.planners.gain_field.gain_exponent, 0.5);
  EXPECT_EQ(f.planners.frontier_tour.min_cluster_cells, 3);
  EXPECT_NE(set_error({"planners.gain-field.kappa_per_m=-1"})
                .find("--set: planners.gain-field.kappa_per_m: '-1' refused"),
            std::string::npos)
      << set_error({"planners.gain-field.kappa_per_m=-1"});
  EXPECT_NE(set_error({"planners.gain_field.kappa_per_m=1"}).find("unknown key"),
            std::string::npos);
}

TEST(RunConfig, LayersApplyInOrderAndAFileSetsOnlyWhatItNames) {
  sim::WorldSpec world;
  world.camera.max_range_m = 4.0;
  world.camera.hfov_deg = 90.0;
  world.scan_spacing_m = 0.3;
  world.mode_2d = true;
  RunConfig c;
  apply_world(c, world);
  EXPECT_EQ(c.camera.max_range_m, 4.0);
  EXPECT_EQ(c.explorer.scan_spacing_m, 0.3);
  EXPECT_TRUE(c.explorer.mode_2d);
  apply_config_text(c, "camera: {max_range_m: 6}\n", "f.yaml");
  EXPECT_EQ(c.camera.max_range_m, 6.0);
  EXPECT_EQ(c.camera.hfov_deg, 90.0);  // not named: the world's
  apply_setting(c, "camera.max_range_m=7", "--set");
  EXPECT_EQ(c.camera.max_range_m, 7.0);
  // The defaults' dump with the world keys as comments leaves the world's values alone.
  RunConfig w;
  apply_world(w, world);
  apply_config_text(w, dump_config(RunConfig{}, WorldKeys::kDefaultsAsComments), "d.yaml");
  EXPECT_EQ(w.camera.hfov_deg, 90.0);
  EXPECT_TRUE(w.explorer.mode_2d);
}

TEST(RunConfig, ApplyingReturnsTheKeysNamedAndTheDumpSetsThoseOfTheWorld) {
  RunConfig c;
  const std::vector<std::string> from_file = apply_config_text(
      c, "explorer: {scan_spacing_m: 0.5, max_scans: 9}\ncamera: {width: 64}\n", "f.yaml");
  EXPECT_EQ(from_file, (std::vector<std::string>{"explorer.scan_spacing_m", "explorer.max_scans",
                                                 "camera.width"}));
  EXPECT_EQ(apply_settings(c, {"camera.height=48", "explorer.max_scans=8"}, "--set"),
            (std::vector<std::string>{"camera.height", "explorer.max_scans"}));
  // scan_spacing_m is at its default: a comment unless named.
  ASSERT_EQ(c.explorer.scan_spacing_m, RunConfig{}.explorer.scan_spacing_m);
  EXPECT_NE(dump_config(c, WorldKeys::kDefaultsAsComments).find("# scan_spacing_m: 0.5\n"),
            std::string::npos);
  const std::string named = dump_config(c, WorldKeys::kDefaultsAsComments, from_file);
  EXPECT_EQ(named.find("# scan_spacing_m"), std::string::npos) << named;
  EXPECT_NE(named.find("  scan_spacing_m: 0.5\n"), std::string::npos) << named;
  EXPECT_NE(named.find("# hfov_deg: 65\n"), std::string::npos) << named;  // not named
}

// configs/paper.yaml, the `--preset paper` settings: it loads, and sets what the paper says.
TEST(PaperPreset, LoadsAndSetsThePapersConfiguration) {
  const std::string path = std::string(HARMEX_SOURCE_DIR) + "/configs/paper.yaml";
  const RunConfig c = load_config(path);
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.camera.width, 512);  // VII-B
  EXPECT_EQ(c.camera.height, 384);
  EXPECT_EQ(c.camera.hfov_deg, 65.0);
  EXPECT_EQ(c.explorer.scan_spacing_m, 0.5);
  EXPECT_FALSE(c.explorer.look_at_target);
  EXPECT_TRUE(c.explorer.plan_on_course);
  EXPECT_EQ(c.explorer.view_standoff_m, 0.0);
  const field::SolverParams& s = c.planners.harmonic.solver;
  EXPECT_EQ(s.type, field::SolverType::kGaussSeidel);                       // IV-C
  EXPECT_EQ(s.effective_stop_rule(), field::StopRule::kMaxRelativeChange);  // Eq. (10)
  EXPECT_EQ(s.max_relative_change, 1e-4);
  EXPECT_EQ(s.neumann, field::NeumannForm::kMirror);  // Eq. (9)
  EXPECT_EQ(c.planners.harmonic.streamline.tracer, plan::StreamlineTracer::kGradient);
  // Every setting says where it comes from: a comment on its line or just above it.
  std::ifstream in(path);
  const auto is_comment = [](const std::string& l) {
    const auto first = l.find_first_not_of(' ');
    return first != std::string::npos && l[first] == '#';
  };
  std::string line, previous;
  int settings = 0;
  while (std::getline(in, line)) {
    const auto colon = line.find(':');
    const auto value = colon == std::string::npos ? colon : line.find_first_not_of(' ', colon + 1);
    // A leaf: "key: value", not a section ("key:") nor a comment.
    if (!is_comment(line) && value != std::string::npos && line[value] != '#') {
      ++settings;
      EXPECT_TRUE(line.find('#') != std::string::npos || is_comment(previous))
          << "no comment on: " << line;
    }
    previous = line;
  }
  EXPECT_GT(settings, 10);
}

TEST(RunConfig, ValidationRunsAfterTheLastSettingOfABatch) {
  // min above the old max is valid once max moves too.
  RunConfig c;
  apply_settings(c, {"planners.frontier.min_pitch_deg=70", "planners.frontier.max_pitch_deg=80"},
                 "--set");
  EXPECT_EQ(c.planners.frontier.min_pitch_deg, 70.0);
  // ... and names the key that made it invalid, leaving the config as it was.
  const std::string e = set_error({"explorer.max_scans=50", "planners.frontier.min_pitch_deg=70"});
  EXPECT_NE(e.find("--set: planners.frontier.min_pitch_deg: '70' refused"), std::string::npos) << e;
  RunConfig d;
  EXPECT_THROW(apply_settings(d, {"explorer.max_scans=50", "explorer.max_scans=0"}, "--set"),
               ConfigError);
  EXPECT_EQ(d.explorer.max_scans, RunConfig{}.explorer.max_scans);
}

TEST(RunConfigErrors, EachNamesTheSourceTheKeyAndWhatWasExpected) {
  struct Case {
    std::string text;
    std::string expected;
  };
  const std::vector<Case> cases = {
      {"explorer: {scan_spacin_m: 1}\n", "test.yaml: explorer.scan_spacin_m: unknown key"},
      {"no_such: {key: 1}\n", "test.yaml: no_such: unknown key (expected one of: planners,"},
      {"explorer: {max_scans: abc}\n", "test.yaml: explorer.max_scans: expected an integer"},
      {"explorer: {max_scans: 2.5}\n", "explorer.max_scans: expected an integer, got '2.5'"},
      {"explorer: {scan_spacing_m: nan}\n", "explorer.scan_spacing_m: expected a finite number"},
      {"explorer: {look_at_target: maybe}\n", "explorer.look_at_target: expected true or false"},
      {"explorer: {max_scans: [1, 2]}\n", "explorer.max_scans: expected an integer, got a list"},
      {"explorer: {max_scans: }\n", "explorer.max_scans: expected an integer, got nothing"},
      {"explorer: 3\n", "test.yaml: explorer: expected a map of scan_spacing_m, max_scans,"},
      {"planners: {harmonic: {solver: {type: fast}}}\n",
       "planners.harmonic.solver.type: expected one of: gauss-seidel, sor, multigrid, got 'fast'"},
      {"explorer: {max_scans: 0}\n", "test.yaml: explorer.max_scans: '0' refused: explorer:"},
      {"camera: {hfov_deg: 200}\n", "test.yaml: camera.hfov_deg: '200' refused"},
      {"vo: {odometry_seed: -1}\n", "vo.odometry_seed: expected a non-negative integer"},
      {"[1, 2]\n", "test.yaml: top level: expected a map of planners, explorer,"},
      {"explorer: {max_scans: 3\n", "test.yaml:"},  // broken YAML: the file and line
  };
  for (const Case& c : cases) {
    const std::string e = file_error(c.text);
    EXPECT_NE(e.find(c.expected), std::string::npos) << c.text << " gave: " << e;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;  // one line
  }
}

TEST(RunConfigErrors, SetNamesTheKey) {
  EXPECT_NE(set_error({"no.such.key=1"})
                .find("--set: no.such.key: unknown key (expected one of: planners, explorer,"),
            std::string::npos);
  EXPECT_NE(set_error({"explorer.max_scans=abc"})
                .find("--set: explorer.max_scans: expected an integer, got 'abc'"),
            std::string::npos);
  EXPECT_NE(set_error({"planners.harmonic.solver.tol=1"})
                .find("planners.harmonic.solver.tol: unknown key (expected one of: type,"),
            std::string::npos);
  EXPECT_NE(set_error({"explorer.map=1"}).find("explorer.map: is a section"), std::string::npos);
  EXPECT_NE(set_error({"explorer.max_scans"}).find("--set: expected KEY=VALUE"), std::string::npos);
  EXPECT_NE(set_error({"explorer.max_scans=3"}, {"planners.harmonic.solver"})
                .find("--set: explorer.max_scans: not used by this command"),
            std::string::npos);
  EXPECT_EQ(set_error({"planners.harmonic.solver.threads=2"}, {"planners.harmonic.solver"}), "");
}

TEST(RunConfigErrors, FilesThatCannotBeReadAreIoErrors) {
  EXPECT_THROW((void)load_config("/nonexistent/settings.yaml"), IoError);
  const fs::path path = fs::temp_directory_path() / "harmex_config_test.yaml";
  std::ofstream(path) << "explorer:\n  scan_spacing_m: 0.25\n";
  EXPECT_EQ(load_config(path.string()).explorer.scan_spacing_m, 0.25);
  std::ofstream(path) << "explorer:\n  scan_spacing: 0.25\n";
  try {
    (void)load_config(path.string());
    FAIL() << "a typo was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string() + ": explorer.scan_spacing: unknown key"),
              std::string::npos)
        << e.what();
  }
  fs::remove(path);
}

}  // namespace
}  // namespace harmex::io
