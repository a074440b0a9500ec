// The fuzz targets' inputs replayed in the normal suite (GCC, and ASan + UBSan under make
// test-asan): every seed of fuzz/corpus/<target>/ and every input a fuzz run found breaking a
// reader, kept in tests/data/fuzz_regressions/<target>/ once the reader was fixed, go through
// the same code the libFuzzer targets run (fuzz/<target>.hpp). Each is read, or rejected with
// a one-line harmex::Error; the regressions also say which, and what the message names.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "euroc_calib.hpp"
#include "fuzz_input.hpp"
#include "mesh.hpp"
#include "octomap.hpp"
#include "scan_graph.hpp"
#include "stereo.hpp"
#include "tum.hpp"
#include "world_yaml.hpp"

namespace harmex {
namespace {

namespace fs = std::filesystem;

struct Target {
  const char* name;
  fuzz::Outcome (*run)(const std::uint8_t*, std::size_t);
};

const Target kTargets[] = {
    {"fuzz_world_yaml", &fuzz::world_yaml},   {"fuzz_octomap", &fuzz::octomap},
    {"fuzz_scan_graph", &fuzz::scan_graph},   {"fuzz_mesh", &fuzz::mesh},
    {"fuzz_euroc_calib", &fuzz::euroc_calib}, {"fuzz_tum", &fuzz::tum},
    {"fuzz_stereo", &fuzz::stereo},
};

const fs::path kCorpora = fs::path(HARMEX_SOURCE_DIR) / "fuzz" / "corpus";
const fs::path kRegressionDir = fs::path(HARMEX_SOURCE_DIR) / "tests" / "data" / "fuzz_regressions";

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

fuzz::Outcome replay(const Target& target, const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return target.run(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

const Target& target_named(const std::string& name) {
  for (const Target& t : kTargets) {
    if (name == t.name) return t;
  }
  ADD_FAILURE() << "no fuzz target " << name;
  return kTargets[0];
}

TEST(FuzzCorpora, EverySeedIsReadOrRejectedInOneLine) {
  for (const Target& target : kTargets) {
    const std::vector<fs::path> seeds = files_in(kCorpora / target.name);
    ASSERT_FALSE(seeds.empty()) << "no seeds in " << (kCorpora / target.name);
    int accepted = 0;
    for (const fs::path& seed : seeds) {
      const fuzz::Outcome outcome = replay(target, seed);
      if (outcome.accepted) {
        ++accepted;
        continue;
      }
      EXPECT_FALSE(outcome.error.empty()) << seed;
      EXPECT_EQ(outcome.error.find('\n'), std::string::npos) << seed << ": " << outcome.error;
    }
    // The seeds are real files (shipped worlds, OctoMap's own output, EuRoC's calibration):
    // a target that rejects them all fuzzes nothing but its error paths.
    EXPECT_GT(accepted, 0) << target.name << " rejects every seed";
  }
}

/// One input that broke a reader, and what the fixed reader makes of it.
struct Regression {
  const char* target;
  const char* file;
  bool accepted;
  const char* message;  ///< in the error when rejected
  const char* bug;      ///< what it did before the fix
};

const Regression kFoundBugs[] = {
    {"fuzz_world_yaml", "box_far_out.yaml", false,
     "fuzz.yaml: solids[2].box: expected coordinates within 2^30 cells of 0 (",
     "a box corner at 2e88 m reached the lattice's double-to-int cast in WorldSpec::validate "
     "(undefined behaviour)"},
    {"fuzz_euroc_calib", "opencv_length_error.yaml", false, "sensor.yaml: ",
     "a broken key line (':owrs 4') made OpenCV's YAML parser throw std::length_error, which "
     "escaped load_euroc_camera (only cv::Exception was caught)"},
    {"fuzz_euroc_calib", "opencv_hang.yaml", false, "sensor.yaml: ",
     "an 851-byte calibration (a T_BS list broken across lines, a truncated key) kept OpenCV's "
     "FileStorage parser looping for minutes (a libFuzzer timeout): the reader is yaml-cpp's "
     "now"},
    {"fuzz_mesh", "ply_count_past_the_data.ply", false,
     "mesh.ply: header: element vertex 2000000000: more items than the 6 bytes of data",
     "'element vertex 2000000000' in a short file: the reader reserved 48 GB for the vertices "
     "(out of memory; seen in review, then confirmed with fuzz_mesh)"},
    {"fuzz_mesh", "ply_element_without_properties.ply", true, "",
     "an element of 2000000000 items without properties: two billion empty reads (a timeout; "
     "seen in review, then confirmed with fuzz_mesh)"},
    {"fuzz_octomap", "children_past_the_end.ot", false, "map.ot: not a valid OctoMap (.ot) file: ",
     "OctoMap's .ot reader recursed into children the bytes announced, with no bound on the "
     "depth and past the end of the data (uninitialised child masks): a timeout"},
    {"fuzz_scan_graph", "subnormal_beam.graph", true, "",
     "a beam of about 1e-20 m across a cell face gave OctoMap's ray traversal an infinite "
     "direction: it stepped on until its 100000-key buffer ran out (an assert; a write past "
     "the end without one)"},
    {"fuzz_scan_graph", "pose_far_outside_the_map.graph", false,
     "scans.graph: scan 1: integrate: sensor origin (5.76461e+17 0 0.5) lies outside the map's "
     "extent",
     "a scan's pose at about 1e17 m reached OctoMap's coordinate-to-key int cast, which "
     "overflowed (undefined behaviour)"},
    {"fuzz_stereo", "sgbm_3way_narrow.bin", true, "",
     "an 11-pixel-wide pair at 16 disparities in StereoSGBM's 3-way mode reached OpenCV's "
     "allocator with a negative size (now all NaN, as MODE_SGBM answers)"},
};

TEST(FuzzRegressions, EachInputThatBrokeAReaderIsNowReadOrRejectedInOneLine) {
  for (const Regression& r : kFoundBugs) {
    const fs::path file = kRegressionDir / r.target / r.file;
    ASSERT_TRUE(fs::is_regular_file(file)) << file;
    const fuzz::Outcome outcome = replay(target_named(r.target), file);
    EXPECT_EQ(outcome.accepted, r.accepted)
        << file << ": " << outcome.error << " (was: " << r.bug << ")";
    if (!r.accepted) {
      EXPECT_NE(outcome.error.find(r.message), std::string::npos)
          << file << ": " << outcome.error << "\n expected it to contain: " << r.message;
      EXPECT_EQ(outcome.error.find('\n'), std::string::npos) << file << ": " << outcome.error;
    }
  }
}

TEST(FuzzRegressions, EveryKeptInputIsListedWithItsBug) {
  std::set<std::string> listed;
  for (const Regression& r : kFoundBugs) listed.insert(std::string(r.target) + "/" + r.file);
  std::size_t kept = 0;
  for (const Target& target : kTargets) {
    for (const fs::path& file : files_in(kRegressionDir / target.name)) {
      ++kept;
      EXPECT_TRUE(listed.count(std::string(target.name) + "/" + file.filename().string()))
          << file << " is not in kFoundBugs (say what it broke and what the reader does now)";
    }
  }
  EXPECT_EQ(kept, listed.size()) << "a kFoundBugs entry names a target with no such folder";
}

}  // namespace
}  // namespace harmex
