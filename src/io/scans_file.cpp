#include "harmex/io/scans_file.hpp"
#include "harmex/io/atomic_file.hpp"

#include <bit>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>

#include "harmex/core/error.hpp"

namespace harmex::io {

namespace {

static_assert(std::endian::native == std::endian::little, "scans.bin is written little-endian");

constexpr char kMagic[8] = {'H', 'X', 'S', 'C', 'A', 'N', 'S', '1'};

class Writer {
 public:
  template <typename T>
  void raw(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out_.append(b, sizeof(T));
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>((v & 0x7F) | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  void bytes(const char* p, std::size_t n) { out_.append(p, n); }
  std::string take() { return std::move(out_); }

 private:
  std::string out_;
};

class Reader {
 public:
  Reader(const std::string& bytes, const std::string& name) : b_(bytes), name_(name) {}
  template <typename T>
  T raw(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, b_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::uint64_t varint(const char* what) {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      need(1, what);
      const auto byte = static_cast<unsigned char>(b_[at_++]);
      v |= static_cast<std::uint64_t>(byte & 0x7F) << shift;
      if ((byte & 0x80) == 0) return v;
    }
    fail(std::string(what) + ": a variable-length integer longer than 64 bits");
  }
  bool at_end() const { return at_ == b_.size(); }
  std::size_t offset() const { return at_; }
  [[noreturn]] void fail(const std::string& why) const {
    throw ParseError(name_ + ": byte " + std::to_string(at_) + ": " + why);
  }

 private:
  void need(std::size_t n, const char* what) const {
    if (b_.size() - at_ < n) fail(std::string("truncated in ") + what);
  }
  const std::string& b_;
  const std::string& name_;
  std::size_t at_ = 0;
};

std::uint64_t cell_count(const Eigen::Vector3i& dims) {
  return static_cast<std::uint64_t>(dims.x()) * static_cast<std::uint64_t>(dims.y()) *
         static_cast<std::uint64_t>(dims.z());
}

void write_cells(Writer& w, const explore::ScanRecording& rec,
                 const std::vector<explore::LatticeKey>& cells) {
  w.varint(cells.size());
  std::uint64_t last = 0;
  bool first = true;
  for (const explore::LatticeKey& k : cells) {
    const explore::LatticeKey c = k - rec.lattice_min;
    if ((c.array() < 0).any() || (c.array() >= rec.lattice_dims.array()).any()) {
      throw InvalidArgument("scans.bin: a recorded cell lies outside the recorded lattice box");
    }
    const std::uint64_t i =
        (static_cast<std::uint64_t>(c.z()) * rec.lattice_dims.y() + c.y()) * rec.lattice_dims.x() +
        c.x();
    if (!first && i <= last) {
      throw InvalidArgument("scans.bin: a record's cells are not in ascending (z, y, x) order");
    }
    w.varint(first ? i : i - last);
    last = i;
    first = false;
  }
}

std::vector<explore::LatticeKey> read_cells(Reader& r, const explore::ScanRecording& rec,
                                            const char* what) {
  const std::uint64_t n = r.varint(what);
  const std::uint64_t cells = cell_count(rec.lattice_dims);
  if (n > cells) r.fail(std::string(what) + ": more cells than the lattice box holds");
  std::vector<explore::LatticeKey> out;
  out.reserve(static_cast<std::size_t>(n));
  std::uint64_t i = 0;
  for (std::uint64_t j = 0; j < n; ++j) {
    const std::uint64_t gap = r.varint(what);
    if (j > 0 && gap == 0) r.fail(std::string(what) + ": a cell listed twice");
    if (gap >= cells - i) {
      r.fail(std::string(what) + ": a cell outside the lattice box");
    }
    i += gap;
    const std::uint64_t nx = static_cast<std::uint64_t>(rec.lattice_dims.x());
    const std::uint64_t ny = static_cast<std::uint64_t>(rec.lattice_dims.y());
    out.push_back(rec.lattice_min + explore::LatticeKey(static_cast<int>(i % nx),
                                                        static_cast<int>((i / nx) % ny),
                                                        static_cast<int>(i / (nx * ny))));
  }
  return out;
}

}  // namespace

std::string encode_scans(const explore::ExplorationResult& result) {
  const explore::ScanRecording& rec = result.recording;
  Writer w;
  w.bytes(kMagic, sizeof kMagic);
  w.raw<double>(rec.resolution_m);
  w.raw<double>(rec.hfov_deg);
  w.raw<double>(rec.vfov_deg);
  w.raw<double>(rec.max_range_m);
  for (int a = 0; a < 3; ++a) w.raw<std::int32_t>(rec.lattice_min[a]);
  for (int a = 0; a < 3; ++a) w.raw<std::int32_t>(rec.lattice_dims[a]);
  if (rec.scans.size() > std::numeric_limits<std::uint32_t>::max()) {
    throw InvalidArgument("scans.bin: too many scans");
  }
  w.raw<std::uint32_t>(static_cast<std::uint32_t>(rec.scans.size()));
  for (const explore::ScanRecord& s : rec.scans) {
    if (s.path_index >= result.path.size()) {
      throw InvalidArgument("scans.bin: scan " + std::to_string(s.scan) +
                            ": its path index lies outside the path");
    }
    const explore::PathPose& p = result.path[s.path_index];
    w.varint(static_cast<std::uint64_t>(s.scan));
    w.varint(s.path_index);
    for (int a = 0; a < 3; ++a) w.raw<float>(static_cast<float>(p.position[a]));
    w.raw<float>(static_cast<float>(p.yaw_deg));
    w.raw<float>(static_cast<float>(p.pitch_deg));
    write_cells(w, rec, s.occupied_added);
    write_cells(w, rec, s.occupied_removed);
    write_cells(w, rec, s.frontier_added);
    write_cells(w, rec, s.frontier_removed);
  }
  return w.take();
}

ScansFile decode_scans(const std::string& bytes, const std::string& name) {
  Reader r(bytes, name);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0) {
    throw ParseError(name + ": not a harmex scans file (expected it to begin with HXSCANS1)");
  }
  for (std::size_t i = 0; i < sizeof kMagic; ++i) (void)r.raw<char>("the header");
  ScansFile f;
  explore::ScanRecording& rec = f.recording;
  rec.resolution_m = r.raw<double>("the header");
  rec.hfov_deg = r.raw<double>("the header");
  rec.vfov_deg = r.raw<double>("the header");
  rec.max_range_m = r.raw<double>("the header");
  for (int a = 0; a < 3; ++a) rec.lattice_min[a] = r.raw<std::int32_t>("the header");
  for (int a = 0; a < 3; ++a) rec.lattice_dims[a] = r.raw<std::int32_t>("the header");
  if (!(rec.resolution_m > 0.0) || (rec.lattice_dims.array() < 0).any()) {
    r.fail("the header: a resolution <= 0 or a negative lattice size");
  }
  const std::uint32_t n = r.raw<std::uint32_t>("the header");
  // Each scan takes at least 26 bytes: no count can exceed what the bytes hold.
  if (n > bytes.size() / 26) r.fail("the header: more scans than the file can hold");
  rec.scans.reserve(n);
  f.poses.reserve(n);
  for (std::uint32_t k = 0; k < n; ++k) {
    explore::ScanRecord s;
    const std::uint64_t scan = r.varint("a scan's number");
    if (scan > static_cast<std::uint64_t>(std::numeric_limits<int>::max())) {
      r.fail("a scan's number is out of range");
    }
    s.scan = static_cast<int>(scan);
    s.path_index = static_cast<std::size_t>(r.varint("a scan's path index"));
    ScanPose pose;
    for (int a = 0; a < 3; ++a) pose.position[a] = r.raw<float>("a scan's pose");
    pose.yaw_deg = r.raw<float>("a scan's pose");
    pose.pitch_deg = r.raw<float>("a scan's pose");
    s.occupied_added = read_cells(r, rec, "a scan's occupied cells");
    s.occupied_removed = read_cells(r, rec, "a scan's cleared cells");
    s.frontier_added = read_cells(r, rec, "a scan's new frontier cells");
    s.frontier_removed = read_cells(r, rec, "a scan's removed frontier cells");
    rec.scans.push_back(std::move(s));
    f.poses.push_back(pose);
  }
  if (!r.at_end()) r.fail("bytes after the last scan");
  return f;
}

void write_scans_file(const std::string& path, const explore::ExplorationResult& result) {
  write_file_atomically(path, encode_scans(result));
}

ScansFile read_scans_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path + ": cannot open (no such file, or not readable)");
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path + ": read failed");
  return decode_scans(bytes, path);
}

}  // namespace harmex::io
