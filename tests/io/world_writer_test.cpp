// io::world_yaml and io::save_world: what they write reads back with io::parse_world as
// the same spec, field by field, for hand-made specs with awkward numbers and names, for
// every shipped world and for generated ones; the same spec gives the same bytes; errors
// name the file.
#include "harmex/io/world_writer.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <variant>

#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"
#include "harmex/sim/world_generator.hpp"
#include "test_files.hpp"

namespace harmex::io {
namespace {

namespace fs = std::filesystem;
using V = Eigen::Vector3d;

/// Every field of two specs but source_path, with exact doubles: the writer promises a
/// round trip, not a close one.
void expect_same(const sim::WorldSpec& a, const sim::WorldSpec& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.resolution_m, b.resolution_m);
  EXPECT_EQ(a.bounds.min(), b.bounds.min());
  EXPECT_EQ(a.bounds.max(), b.bounds.max());
  ASSERT_EQ(a.solids.size(), b.solids.size());
  for (std::size_t i = 0; i < a.solids.size(); ++i) {
    SCOPED_TRACE("solids[" + std::to_string(i) + "]");
    ASSERT_EQ(a.solids[i].index(), b.solids[i].index());
    EXPECT_EQ(sim::solid_texture(a.solids[i]), sim::solid_texture(b.solids[i]));
    if (const auto* box = std::get_if<sim::BoxSolid>(&a.solids[i])) {
      const auto& other = std::get<sim::BoxSolid>(b.solids[i]);
      EXPECT_EQ(box->box.min(), other.box.min());
      EXPECT_EQ(box->box.max(), other.box.max());
    } else if (const auto* oct = std::get_if<sim::OctomapSolid>(&a.solids[i])) {
      EXPECT_EQ(oct->file, std::get<sim::OctomapSolid>(b.solids[i]).file);
    } else {
      const auto& m = std::get<sim::MeshSolid>(a.solids[i]);
      const auto& n = std::get<sim::MeshSolid>(b.solids[i]);
      EXPECT_EQ(m.file, n.file);
      EXPECT_EQ(m.scale, n.scale);
      EXPECT_EQ(m.translation, n.translation);
    }
  }
  EXPECT_EQ(a.start.position, b.start.position);
  EXPECT_EQ(a.start.yaw_deg, b.start.yaw_deg);
  EXPECT_EQ(a.start.pitch_deg, b.start.pitch_deg);
  const sim::CameraParams &c = a.camera, &d = b.camera;
  EXPECT_EQ(c.width, d.width);
  EXPECT_EQ(c.height, d.height);
  EXPECT_EQ(c.hfov_deg, d.hfov_deg);
  EXPECT_EQ(c.max_range_m, d.max_range_m);
  EXPECT_EQ(c.depth_noise, d.depth_noise);
  EXPECT_EQ(c.baseline_m, d.baseline_m);
  EXPECT_EQ(c.stereo_width, d.stereo_width);
  EXPECT_EQ(c.stereo_height, d.stereo_height);
  EXPECT_EQ(c.image_noise_grey, d.image_noise_grey);
  EXPECT_EQ(a.scan_spacing_m, b.scan_spacing_m);
  EXPECT_EQ(a.mode_2d, b.mode_2d);
}

sim::WorldSpec reparse(const std::string& yaml) { return parse_world(yaml, "<written>", "/"); }

/// Numbers with no short decimal form, a name YAML would misread unquoted, every camera
/// field off its default, a blank texture, 2D mode.
sim::WorldSpec awkward_spec() {
  sim::WorldSpec s;
  s.name = "a: \"quoted\" # not a comment\\ \t\xc3\xa9";
  s.resolution_m = 0.1 + 0.2;  // 0.30000000000000004
  s.bounds = Eigen::AlignedBox3d(V(-1.0 / 3.0, 0, 1e-7), V(12.345678901234567, 1e5, 7.5));
  s.solids.push_back(sim::BoxSolid{Eigen::AlignedBox3d(V(-0.3, 0, 1e-7), V(0, 1e5, 7.5))});
  s.solids.push_back(
      sim::BoxSolid{Eigen::AlignedBox3d(V(4, 5, 6), V(4.2, 5.2, 6.2)), sim::Texture::kNone});
  s.start.position = V(1.1, 2.0 / 3.0, 3.3);
  s.start.yaw_deg = -123.456;
  s.start.pitch_deg = 89.99999999999999;
  s.camera.width = 64;
  s.camera.height = 48;
  s.camera.hfov_deg = 90.5;
  s.camera.max_range_m = 7.25;
  s.camera.depth_noise = 0.001;
  s.camera.baseline_m = 0.3;
  s.camera.stereo_width = 320;
  s.camera.stereo_height = 240;
  s.camera.image_noise_grey = 2.5;
  s.scan_spacing_m = 0.1 + 0.7;
  s.mode_2d = true;
  return s;
}

TEST(WorldWriter, AwkwardSpecReadsBackTheSame) {
  const sim::WorldSpec spec = awkward_spec();
  const std::string yaml = world_yaml(spec);
  expect_same(spec, reparse(yaml));
  // A fixed point: written again, the same bytes.
  EXPECT_EQ(world_yaml(reparse(yaml)), yaml);
  EXPECT_NE(yaml.find("resolution_m: 0.30000000000000004\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("texture: none"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("mode: 2d\n"), std::string::npos) << yaml;
}

TEST(WorldWriter, NoSolidsIsAnEmptyList) {
  sim::WorldSpec spec = awkward_spec();
  spec.solids.clear();
  const std::string yaml = world_yaml(spec);
  EXPECT_NE(yaml.find("solids: []\n"), std::string::npos) << yaml;
  expect_same(spec, reparse(yaml));
}

TEST(WorldWriter, OctomapAndMeshSolidsReadBackTheSame) {
  const fs::path dir = harmex::testing::temp_dir("world_writer_files");
  // parse_world only checks that the files exist (World reads them).
  const fs::path obj = dir / "tri.obj", bt = dir / "a map, with \"quotes\".bt";
  std::ofstream(obj) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
  std::ofstream(bt) << "not read here";
  sim::WorldSpec spec = awkward_spec();
  spec.solids.push_back(sim::OctomapSolid{bt.string(), sim::Texture::kNone});
  sim::MeshSolid mesh;
  mesh.file = obj.string();
  mesh.scale = 0.1;
  mesh.translation = V(1.0 / 7.0, -2, 3);
  spec.solids.push_back(mesh);
  expect_same(spec, reparse(world_yaml(spec)));
  fs::remove_all(dir);
}

// Every world the project ships (boxes, an octomap) survives load, write, parse.
TEST(WorldWriter, EveryShippedWorldReadsBackTheSame) {
  int worlds = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(HARMEX_SOURCE_DIR) / "worlds")) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const sim::WorldSpec spec = load_world(entry.path().string());
    expect_same(spec, reparse(world_yaml(spec)));
    ++worlds;
  }
  EXPECT_GE(worlds, 6);
}

TEST(WorldWriter, GeneratedWorldsSaveAndLoadBackTheSame) {
  const fs::path dir = harmex::testing::temp_dir("world_writer_generated");
  for (sim::WorldKind kind : sim::world_kinds()) {
    SCOPED_TRACE(sim::to_string(kind));
    sim::WorldGenParams params;
    params.kind = kind;
    params.seed = 1000;
    const sim::WorldSpec spec = sim::generate_world(params);
    const std::string path = (dir / (spec.name + ".yaml")).string();
    save_world(spec, path);
    const sim::WorldSpec loaded = load_world(path);
    expect_same(spec, loaded);
    EXPECT_EQ(loaded.source_path, path);
    // The file is world_yaml's text, and lattice coordinates are short decimals.
    const std::string text = harmex::testing::read_text(path);
    EXPECT_EQ(text, world_yaml(spec));
    EXPECT_EQ(text.find("00000"), std::string::npos) << text.substr(0, 2000);
    EXPECT_EQ(text.find("99999"), std::string::npos) << text.substr(0, 2000);
    // The same params, the same bytes; another seed, other bytes.
    EXPECT_EQ(world_yaml(sim::generate_world(params)), text);
    params.seed = 1001;
    EXPECT_NE(world_yaml(sim::generate_world(params)), text);
  }
  fs::remove_all(dir);
}

TEST(WorldWriter, ErrorsNameTheFile) {
  const fs::path dir = harmex::testing::temp_dir("world_writer_errors");
  const std::string path = (dir / "no_such_folder" / "w.yaml").string();
  try {
    save_world(awkward_spec(), path);
    ADD_FAILURE() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": cannot write world file", 0), 0u) << e.what();
  }
  // A folder where the file should be.
  EXPECT_THROW(save_world(awkward_spec(), dir.string()), IoError);
  // A spec that does not validate is not written.
  sim::WorldSpec bad = awkward_spec();
  bad.resolution_m = -1;
  EXPECT_THROW(world_yaml(bad), InvalidArgument);
  EXPECT_THROW(save_world(bad, (dir / "bad.yaml").string()), InvalidArgument);
  EXPECT_FALSE(fs::exists(dir / "bad.yaml"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace harmex::io
