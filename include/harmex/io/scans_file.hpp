// scans.bin, the run folder's record of what each scan changed (explore/scan_record.hpp),
// which `harmex view` replays. Compact: a cell is its index in the recorded lattice box, a
// list of cells the gaps between its ascending indices, as variable-length integers. All
// numbers little-endian:
//
//   "HXSCANS1"                                   8 bytes: the format, version 1
//   f64 resolution_m, hfov_deg, vfov_deg, max_range_m
//   i32 lattice_min x, y, z; i32 lattice_dims x, y, z
//   u32 scans, then per scan:
//     varint scan, varint path_index
//     f32 x, y, z, yaw_deg, pitch_deg            the scan's true pose (path.csv's row)
//     4 lists: occupied added, occupied removed, frontier added, frontier removed; each
//       varint count, then count varints: the first index, then each index minus the one
//       before. A cell's index is (z * ny + y) * nx + x, relative to lattice_min.
//
// varint: unsigned LEB128, 7 bits a byte, the low ones first, the high bit set on every
// byte but the last.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "harmex/explore/explorer.hpp"

namespace harmex::io {

/// A scan's pose as scans.bin holds it (single precision).
struct ScanPose {
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  float yaw_deg = 0.0F;
  float pitch_deg = 0.0F;
};

/// What scans.bin holds: the recording and each scan's pose.
struct ScansFile {
  explore::ScanRecording recording;
  std::vector<ScanPose> poses;  ///< one per record
};

/// The bytes of scans.bin for a run. Throws InvalidArgument if a record's path_index is
/// outside the path or a cell outside the recorded lattice box.
std::string encode_scans(const explore::ExplorationResult& result);

/// Parses scans.bin's bytes; `name` (the file) heads the message of the ParseError thrown
/// for bytes that are not a whole, valid file.
ScansFile decode_scans(const std::string& bytes, const std::string& name);

/// Writes encode_scans(result) to `path`. Throws IoError naming the file.
void write_scans_file(const std::string& path, const explore::ExplorationResult& result);

/// Reads a scans.bin. Throws IoError for a missing or unreadable file, ParseError for a
/// malformed one, each naming the file.
ScansFile read_scans_file(const std::string& path);

}  // namespace harmex::io
