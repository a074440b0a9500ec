// scans.bin: the bytes the format's header comment describes, read back exactly, and every
// malformed file refused with its name.
#include "harmex/io/scans_file.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "harmex/core/error.hpp"
#include "test_files.hpp"

namespace harmex::io {
namespace {

using explore::LatticeKey;

// Two scans over a 4 x 3 x 2 box whose first cell is (-1, 0, 2).
explore::ExplorationResult small_result() {
  explore::ExplorationResult r;
  explore::ScanRecording& rec = r.recording;
  rec.resolution_m = 0.5;
  rec.hfov_deg = 60.0;
  rec.vfov_deg = 45.0;
  rec.max_range_m = 3.0;
  rec.lattice_min = LatticeKey(-1, 0, 2);
  rec.lattice_dims = Eigen::Vector3i(4, 3, 2);
  const auto pose = [](double x, double y, double z, double yaw, double pitch, bool scan,
                       double length) {
    explore::PathPose p;
    p.position = Eigen::Vector3d(x, y, z);
    p.estimated_position = p.position;
    p.yaw_deg = yaw;
    p.pitch_deg = pitch;
    p.scan = scan;
    p.length_m = length;
    return p;
  };
  r.path = {pose(0.25, 0.5, 1.25, 30.0, -10.0, true, 0.0),
            pose(0.5, 0.5, 1.25, 45.0, 0.0, false, 0.25),
            pose(0.75, 1.0, 1.25, 90.0, 5.0, true, 0.8)};
  explore::ScanRecord a;
  a.scan = 1;
  a.path_index = 0;
  a.occupied_added = {LatticeKey(-1, 0, 2), LatticeKey(2, 2, 3)};  // indices 0 and 23
  a.frontier_added = {LatticeKey(0, 1, 2)};                        // index 5
  explore::ScanRecord b;
  b.scan = 2;
  b.path_index = 2;
  b.occupied_removed = {LatticeKey(2, 2, 3)};
  b.frontier_added = {LatticeKey(1, 1, 2)};  // index 6
  b.frontier_removed = {LatticeKey(0, 1, 2)};
  rec.scans = {a, b};
  return r;
}

template <typename T>
T at(const std::string& bytes, std::size_t offset) {
  T v;
  std::memcpy(&v, bytes.data() + offset, sizeof(T));
  return v;
}

TEST(ScansFile, EncodesTheDocumentedBytes) {
  const std::string b = encode_scans(small_result());
  ASSERT_GE(b.size(), 68u);
  EXPECT_EQ(b.substr(0, 8), "HXSCANS1");
  EXPECT_EQ(at<double>(b, 8), 0.5);
  EXPECT_EQ(at<double>(b, 16), 60.0);
  EXPECT_EQ(at<double>(b, 24), 45.0);
  EXPECT_EQ(at<double>(b, 32), 3.0);
  EXPECT_EQ(at<std::int32_t>(b, 40), -1);
  EXPECT_EQ(at<std::int32_t>(b, 48), 2);
  EXPECT_EQ(at<std::int32_t>(b, 52), 4);
  EXPECT_EQ(at<std::int32_t>(b, 60), 2);
  EXPECT_EQ(at<std::uint32_t>(b, 64), 2u);
  // Scan 1: number, path index, pose, then the lists: 2 cells (0, gap 23), none, 1 (5), none.
  EXPECT_EQ(b[68], 1);
  EXPECT_EQ(b[69], 0);
  EXPECT_EQ(at<float>(b, 70), 0.25F);
  EXPECT_EQ(at<float>(b, 82), 30.0F);
  EXPECT_EQ(at<float>(b, 86), -10.0F);
  EXPECT_EQ(b.substr(90, 7), std::string("\x02\x00\x17\x00\x01\x05\x00", 7));
  // Scan 2 at path pose 2: none added, 1 removed (23), 1 added (6), 1 removed (5).
  EXPECT_EQ(b[97], 2);
  EXPECT_EQ(b[98], 2);
  EXPECT_EQ(at<float>(b, 111), 90.0F);
  EXPECT_EQ(b.substr(119), std::string("\x00\x01\x17\x01\x06\x01\x05", 7));
}

TEST(ScansFile, AnIndexPast127TakesTwoBytesAndEverythingReadsBack) {
  explore::ExplorationResult r = small_result();
  r.recording.lattice_dims = Eigen::Vector3i(300, 2, 1);
  r.recording.scans[0].occupied_added = {LatticeKey(-1, 0, 2), LatticeKey(199, 0, 2),
                                         LatticeKey(10, 1, 2)};  // 0, 200, 311
  r.recording.scans[0].frontier_added = {};
  r.recording.scans[1].occupied_removed = {};
  r.recording.scans[1].frontier_removed = {};
  const std::string b = encode_scans(r);
  EXPECT_EQ(b.substr(90, 6), std::string("\x03\x00\xC8\x01\x6F\x00", 6));  // 200, then 111
  const ScansFile f = decode_scans(b, "x");
  ASSERT_EQ(f.recording.scans.size(), 2u);
  EXPECT_EQ(f.recording.scans[0].occupied_added, r.recording.scans[0].occupied_added);
  EXPECT_EQ(f.recording.scans[1].frontier_added, r.recording.scans[1].frontier_added);
}

TEST(ScansFile, WrittenAndReadBackExactly) {
  const auto dir = testing::temp_dir("scans_file");
  const explore::ExplorationResult r = small_result();
  const std::string file = (dir / "scans.bin").string();
  write_scans_file(file, r);
  const ScansFile f = read_scans_file(file);
  const explore::ScanRecording& a = r.recording;
  const explore::ScanRecording& b = f.recording;
  EXPECT_EQ(b.resolution_m, a.resolution_m);
  EXPECT_EQ(b.hfov_deg, a.hfov_deg);
  EXPECT_EQ(b.vfov_deg, a.vfov_deg);
  EXPECT_EQ(b.max_range_m, a.max_range_m);
  EXPECT_EQ(b.lattice_min, a.lattice_min);
  EXPECT_EQ(b.lattice_dims, a.lattice_dims);
  ASSERT_EQ(b.scans.size(), a.scans.size());
  for (std::size_t i = 0; i < a.scans.size(); ++i) {
    EXPECT_EQ(b.scans[i].scan, a.scans[i].scan);
    EXPECT_EQ(b.scans[i].path_index, a.scans[i].path_index);
    EXPECT_EQ(b.scans[i].occupied_added, a.scans[i].occupied_added);
    EXPECT_EQ(b.scans[i].occupied_removed, a.scans[i].occupied_removed);
    EXPECT_EQ(b.scans[i].frontier_added, a.scans[i].frontier_added);
    EXPECT_EQ(b.scans[i].frontier_removed, a.scans[i].frontier_removed);
    const explore::PathPose& p = r.path[a.scans[i].path_index];
    EXPECT_EQ(f.poses[i].position, p.position.cast<float>());
    EXPECT_EQ(f.poses[i].yaw_deg, static_cast<float>(p.yaw_deg));
    EXPECT_EQ(f.poses[i].pitch_deg, static_cast<float>(p.pitch_deg));
  }
}

void expect_parse_error(const std::string& bytes, const std::string& why) {
  try {
    (void)decode_scans(bytes, "run/scans.bin");
    ADD_FAILURE() << "no error: " << why;
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("run/scans.bin: ", 0), 0u) << e.what();
  }
}

TEST(ScansFile, EveryTruncationAndEveryCorruptionIsAParseErrorNamingTheFile) {
  const std::string b = encode_scans(small_result());
  for (std::size_t n = 0; n < b.size(); ++n)
    expect_parse_error(b.substr(0, n), "cut at " + std::to_string(n));
  expect_parse_error(b + '\0', "a byte after the last scan");
  std::string magic = b;
  magic[7] = '2';
  expect_parse_error(magic, "another version");
  std::string twice = b;
  twice[92] = 0;  // scan 1's second occupied cell: a gap of 0, the same cell again
  expect_parse_error(twice, "a cell listed twice");
  std::string outside = b;
  outside[92] = 24;  // index 24 of a 24-cell box
  expect_parse_error(outside, "a cell outside the box");
  std::string many = b;
  many[64] = 100;  // 100 scans
  expect_parse_error(many, "more scans than bytes");
}

TEST(ScansFile, EncodingRefusesCellsOutsideTheBoxOrOutOfOrderAndAPoseOffThePath) {
  explore::ExplorationResult r = small_result();
  r.recording.scans[0].frontier_added = {LatticeKey(3, 0, 2)};  // x = -1 + 4
  EXPECT_THROW(encode_scans(r), InvalidArgument);
  r = small_result();
  std::swap(r.recording.scans[0].occupied_added[0], r.recording.scans[0].occupied_added[1]);
  EXPECT_THROW(encode_scans(r), InvalidArgument);
  r = small_result();
  r.recording.scans[1].path_index = 3;
  EXPECT_THROW(encode_scans(r), InvalidArgument);
}

TEST(ScansFile, AMissingFileIsAnIoErrorNamingIt) {
  try {
    (void)read_scans_file("/nonexistent/scans.bin");
    ADD_FAILURE() << "no error";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scans.bin"), std::string::npos);
  }
}

}  // namespace
}  // namespace harmex::io
