// World files: the stereo keys of the camera block (baseline_m, stereo_width,
// stereo_height, image_noise_grey) and a solid's texture (noise or none), with the
// Bumblebee2 defaults and one-line errors naming the file and the key.
#include <gtest/gtest.h>

#include <string>
#include <variant>

#include "harmex/core/error.hpp"
#include "harmex/io/world_file.hpp"

namespace harmex::io {
namespace {

std::string world(const std::string& solid_extra, const std::string& camera) {
  return "resolution_m: 0.2\n"
         "bounds: {min: [0, 0, 0], max: [4, 4, 4]}\n"
         "solids:\n"
         "  - box: {min: [0, 0, 0], max: [4, 4, 0.2]" +
         solid_extra +
         "}\n"
         "  - box: {min: [3, 0, 0], max: [3.2, 4, 4]}\n"
         "start: {position: [1.1, 1.1, 1.1]}\n" +
         camera;
}

std::string error(const std::string& text) {
  try {
    parse_world(text, "w.yaml", ".");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(WorldFileStereo, DefaultsAreTheBumblebee2AndTexturedSolids) {
  const sim::WorldSpec spec = parse_world(world("", ""), "w.yaml", ".");
  EXPECT_DOUBLE_EQ(spec.camera.baseline_m, 0.12);
  EXPECT_EQ(spec.camera.stereo_width, 512);
  EXPECT_EQ(spec.camera.stereo_height, 384);
  EXPECT_DOUBLE_EQ(spec.camera.hfov_deg, 65.0);
  EXPECT_DOUBLE_EQ(spec.camera.image_noise_grey, 0.0);
  for (const sim::Solid& s : spec.solids) EXPECT_EQ(sim::solid_texture(s), sim::Texture::kNoise);
}

TEST(WorldFileStereo, ReadsTheStereoKeysAndTextures) {
  const sim::WorldSpec spec =
      parse_world(world(", texture: none",
                        "camera: {baseline_m: 0.2, stereo_width: 640, stereo_height: 480, "
                        "image_noise_grey: 1.5}\n"),
                  "w.yaml", ".");
  EXPECT_DOUBLE_EQ(spec.camera.baseline_m, 0.2);
  EXPECT_EQ(spec.camera.stereo_width, 640);
  EXPECT_EQ(spec.camera.stereo_height, 480);
  EXPECT_DOUBLE_EQ(spec.camera.image_noise_grey, 1.5);
  EXPECT_EQ(std::get<sim::BoxSolid>(spec.solids[0]).texture, sim::Texture::kNone);
  EXPECT_EQ(std::get<sim::BoxSolid>(spec.solids[1]).texture, sim::Texture::kNoise);
  EXPECT_TRUE(
      std::get<sim::BoxSolid>(spec.solids[0])
          .box.isApprox(Eigen::AlignedBox3d(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(4, 4, 0.2))));
  const sim::WorldSpec noise = parse_world(world(", texture: noise", ""), "w.yaml", ".");
  EXPECT_EQ(sim::solid_texture(noise.solids[0]), sim::Texture::kNoise);
}

TEST(WorldFileStereo, BadValuesNameTheKey) {
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {world(", texture: plaid", ""),
       "w.yaml: solids[0].box.texture: expected noise or none, got 'plaid'"},
      {world(", texture: [1]", ""),
       "w.yaml: solids[0].box.texture: expected noise or none, got a list"},
      {world(", colour: red", ""), "w.yaml: solids[0].box.colour: unknown key"},
      {world("", "camera: {baseline_m: 0}\n"),
       "w.yaml: camera.baseline_m: expected a number in (0, 10], got 0"},
      {world("", "camera: {baseline_m: wide}\n"),
       "w.yaml: camera.baseline_m: expected a number, got 'wide'"},
      {world("", "camera: {stereo_width: 8}\n"),
       "w.yaml: camera.stereo_width: expected an integer in [16, 8192], got 8"},
      {world("", "camera: {stereo_height: 38.4}\n"),
       "w.yaml: camera.stereo_height: expected an integer, got '38.4'"},
      {world("", "camera: {image_noise_grey: -1}\n"),
       "w.yaml: camera.image_noise_grey: expected a number in [0, 100], got -1"},
      {world("", "camera: {stereo_baseline: 0.1}\n"),
       "w.yaml: camera.stereo_baseline: unknown key"},
  };
  for (const Case& c : cases) {
    const std::string m = error(c.text);
    EXPECT_EQ(m.rfind(c.expected, 0), 0u) << "got: " << m << "\nexpected: " << c.expected;
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace harmex::io
