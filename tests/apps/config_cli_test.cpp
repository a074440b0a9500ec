// `harmex config dump`, --config FILE and --set KEY=VALUE as a user meets them: a dumped
// file changes nothing, a setting changes the run, the dedicated flags still win, and a bad
// key or value exits 2 with one line naming it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "cli_run.hpp"
#include "test_files.hpp"

namespace {

namespace fs = std::filesystem;
using harmex::testing::CliRun;
using harmex::testing::count_lines;
using harmex::testing::harmex;

const std::string kTinyWorld = std::string(HARMEX_SOURCE_DIR) + "/tests/data/tiny_room.yaml";

class ConfigCli : public ::testing::Test {
 protected:
  void SetUp() override {
    // One folder per test process: ctest runs the tests of this program side by side.
    dir_ =
        harmex::testing::temp_dir(std::string("config_cli_") +
                                  ::testing::UnitTest::GetInstance()->current_test_info()->name());
  }
  void TearDown() override { fs::remove_all(dir_); }

  /// A short run of the tiny room (15 scans: past the first in-place look round, so the
  /// path and the scan positions depend on the settings); its metrics without time_s.
  nlohmann::json explore(const std::string& name, const std::string& args) {
    const fs::path out = dir_ / name;
    const CliRun r = harmex("explore --world " + kTinyWorld + " --max-scans 15 --quiet " + args +
                            " --out " + out.string());
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.output;
    std::ifstream in(out / "metrics.json");
    if (!in) return {};
    nlohmann::json m = nlohmann::json::parse(in);
    m.erase("time_s");
    return m;
  }

  std::string write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << text;
    return p.string();
  }

  fs::path dir_;
};

TEST_F(ConfigCli, DumpedDefaultsGiveTheSameRun) {
  const CliRun dump = harmex("config dump");
  ASSERT_EQ(dump.exit_code, 0) << dump.output;
  const std::string file = write("defaults.yaml", dump.output);
  const nlohmann::json plain = explore("plain", "");
  ASSERT_FALSE(plain.empty());
  EXPECT_EQ(explore("config", "--config " + file), plain);
  // Not vacuous: the dump leaves the camera to the world (the tiny room's 4 m range); a
  // setting of it changes the run.
  EXPECT_NE(explore("range", "--set camera.max_range_m=2"), plain);
}

TEST_F(ConfigCli, ASettingChangesTheRunAndTheRunFolderKeepsIt) {
  const nlohmann::json plain = explore("plain", "");
  const nlohmann::json closer = explore("closer", "--set explorer.scan_spacing_m=0.25");
  EXPECT_NE(closer["path_length_m"], plain["path_length_m"]);
  // config.yaml in the run folder holds the settings the run used, and reproduces it.
  const fs::path kept = dir_ / "closer" / "config.yaml";
  std::ifstream in(kept);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("scan_spacing_m: 0.25\n"), std::string::npos) << text.str();
  EXPECT_EQ(explore("again", "--config " + kept.string()), closer);
}

TEST_F(ConfigCli, LayersApplyInOrderAndTheDedicatedFlagsWin) {
  const std::string file = write("scans.yaml", "explorer:\n  max_scans: 2\n");
  // --max-scans 15 comes with every explore() run: it wins over the file and --set.
  EXPECT_EQ(explore("flag", "--config " + file + " --set explorer.max_scans=3")["scans"], 15);
  const fs::path out = dir_ / "set";
  const CliRun r = harmex("explore --world " + kTinyWorld + " --quiet --config " + file +
                          " --set explorer.max_scans=3 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "metrics.json");
  EXPECT_EQ(nlohmann::json::parse(in)["scans"], 3);  // --set after --config
  const CliRun dump = harmex("config dump --config " + file + " --set explorer.time_limit_s=9");
  EXPECT_NE(dump.output.find("max_scans: 2\n"), std::string::npos) << dump.output;
  EXPECT_NE(dump.output.find("time_limit_s: 9\n"), std::string::npos) << dump.output;
}

TEST_F(ConfigCli, DumpWithAWorldSetsTheWorldsKeys) {
  const CliRun plain = harmex("config dump");
  EXPECT_NE(plain.output.find("  # max_range_m: 5\n"), std::string::npos) << plain.output;
  const CliRun tiny = harmex("config dump --world " + kTinyWorld);
  ASSERT_EQ(tiny.exit_code, 0) << tiny.output;
  EXPECT_NE(tiny.output.find("\n  max_range_m: 4\n"), std::string::npos) << tiny.output;
  const CliRun office = harmex("config dump --world office");
  EXPECT_NE(office.output.find("\n  mode_2d: true\n"), std::string::npos) << office.output;
}

TEST_F(ConfigCli, BadKeysAndValuesExitTwoWithOneLineNamingTheKey) {
  const std::string typo = write("typo.yaml", "explorer:\n  scan_spacin_m: 0.25\n");
  const std::string out = " --quiet --out " + (dir_ / "bad").string();
  const struct {
    std::string args;
    std::string named;
  } cases[] = {
      {"explore --set no.such.key=1" + out, "no.such.key"},
      {"explore --set explorer.max_scans=abc" + out, "explorer.max_scans"},
      {"explore --set explorer.max_scans=0" + out, "explorer.max_scans"},
      {"explore --config " + typo + out, typo + ": explorer.scan_spacin_m"},
      {"explore --config /nonexistent/settings.yaml" + out, "/nonexistent/settings.yaml"},
      {"field --map x.bt --sensor 1 1 1 --set explorer.max_scans=3", "explorer.max_scans"},
      {"field --map x.bt --sensor 1 1 1 --set planners.harmonic.solver.tol=3",
       "planners.harmonic.solver.tol"},
      {"config dump --set camera.hfov_deg=200", "camera.hfov_deg"},
  };
  for (const auto& c : cases) {
    const CliRun r = harmex(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << c.args << ": " << r.output;
    EXPECT_NE(r.output.find(c.named), std::string::npos) << c.args << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));  // refused before the run started
}

// --preset NAME is configs/NAME.yaml; it applies before --config and --set.
TEST_F(ConfigCli, PresetIsTheShippedFileAndLayersUnderConfigAndSet) {
  const CliRun named = harmex("config dump --preset paper");
  ASSERT_EQ(named.exit_code, 0) << named.output;
  for (const char* line : {"\n  width: 512\n", "\n  height: 384\n", "\n      type: gauss-seidel",
                           "\n  look_at_target: false\n", "\n  plan_on_course: true\n"}) {
    EXPECT_NE(named.output.find(line), std::string::npos) << line << " in\n" << named.output;
  }
  // A world key the preset names is set for every world even at its default (0.5 m is
  // ExplorerParams' default spacing): not left as a comment to each world's own.
  EXPECT_NE(named.output.find("\n  scan_spacing_m: 0.5\n"), std::string::npos) << named.output;
  EXPECT_NE(named.output.find("\n  hfov_deg: 65\n"), std::string::npos) << named.output;
  // The same as the file's path.
  const std::string path = std::string(HARMEX_SOURCE_DIR) + "/configs/paper.yaml";
  EXPECT_EQ(harmex("config dump --preset " + path).output, named.output);
  // --config over the preset, --set over both.
  const std::string file = write("wide.yaml", "camera:\n  width: 300\n");
  const CliRun over = harmex("config dump --preset paper --config " + file);
  EXPECT_NE(over.output.find("\n  width: 300\n"), std::string::npos) << over.output;
  EXPECT_NE(over.output.find("\n  height: 384\n"), std::string::npos) << over.output;
  const CliRun set =
      harmex("config dump --preset paper --config " + file + " --set camera.width=256");
  EXPECT_NE(set.output.find("\n  width: 256\n"), std::string::npos) << set.output;
}

// A preset run integrates one ray per pixel of the preset's 512 x 384 camera (the tiny room
// is closed: every pixel hits), and its run folder keeps the preset's settings.
TEST_F(ConfigCli, APresetRunCountsOneIntegrationOpPerPixel) {
  const nlohmann::json m = explore("paper", "--preset paper");
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m["scans"], 15);
  EXPECT_EQ(m["integration_ops"], 15 * 512 * 384);
  EXPECT_GT(m["integration_cell_steps"].get<double>(), m["integration_traced_rays"].get<double>());
  std::ifstream in(dir_ / "paper" / "config.yaml");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_NE(text.str().find("tracer: gradient"), std::string::npos) << text.str();
}

TEST_F(ConfigCli, AnUnknownPresetOrAPresetWithAnUnknownKeyExitsTwoNamingIt) {
  const std::string out = " --quiet --out " + (dir_ / "bad").string();
  const CliRun unknown = harmex("explore --preset no_such_preset" + out);
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_EQ(count_lines(unknown.output), 1) << unknown.output;
  // Names the flag, the name, and the presets there are.
  for (const char* s : {"--preset", "no_such_preset", "paper"}) {
    EXPECT_NE(unknown.output.find(s), std::string::npos) << s << " in " << unknown.output;
  }
  // A preset file is checked as --config files (and worlds) are: an unknown key is refused,
  // naming the file and the key.
  const std::string typo = write("typo_preset.yaml", "explorer:\n  scan_spacin_m: 0.5\n");
  for (const std::string& cmd : {"explore --preset " + typo + out, "config dump --preset " + typo,
                                 "field --map x.bt --sensor 1 1 1 --preset " + typo}) {
    const CliRun r = harmex(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.output;
    EXPECT_EQ(count_lines(r.output), 1) << cmd << ": " << r.output;
    EXPECT_NE(r.output.find(typo + ": explorer.scan_spacin_m: unknown key"), std::string::npos)
        << cmd << ": " << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));  // refused before the run started
}

}  // namespace
