#include "harmex/sim/mesh.hpp"

#include <algorithm>
#include <bit>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::sim {

void TriangleMesh::transform(double scale, const Eigen::Vector3d& translation) {
  for (auto& v : vertices) v = scale * v + translation;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d b;
  for (const auto& v : vertices) b.extend(v);
  return b;
}

namespace {

std::string lower_extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  if (dot == std::string::npos) return {};
  std::string ext = path.substr(dot + 1);
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool parse_double(const std::string& token, double& out) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(token.c_str(), &end);
  return errno == 0 && end == token.c_str() + token.size() && std::isfinite(out);
}

bool parse_int(const std::string& token, long& out) {
  if (token.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtol(token.c_str(), &end, 10);
  return errno == 0 && end == token.c_str() + token.size();
}

std::ifstream open(const std::string& path, std::ios::openmode mode) {
  std::ifstream in(path, mode);
  if (!in) throw IoError(path + ": cannot open mesh file");
  return in;
}

void check_not_empty(const TriangleMesh& mesh, const std::string& path) {
  if (mesh.triangles.empty()) throw ParseError(path + ": the mesh holds no triangle (no faces)");
}

// ---- PLY ---------------------------------------------------------------------------------

enum class PlyFormat { kAscii, kBinaryLittle, kBinaryBig };

struct PlyProperty {
  std::string name;
  std::string type;        ///< value type, or the item type of a list
  std::string count_type;  ///< empty unless a list
  bool is_list() const { return !count_type.empty(); }
};

struct PlyElement {
  std::string name;
  std::size_t count = 0;
  std::vector<PlyProperty> properties;
};

int ply_type_size(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "int32" || t == "uint32" || t == "float" ||
      t == "float32") {
    return 4;
  }
  if (t == "double" || t == "float64") return 8;
  return 0;
}

/// Reads PLY values one at a time from the ASCII token stream or the binary bytes.
class PlyReader {
 public:
  PlyReader(std::istream& in, PlyFormat format, const std::string& path)
      : in_(in), format_(format), path_(path) {}

  /// One value of the given type; `what` names it for the error message.
  double read(const std::string& type, const std::string& what) {
    if (format_ == PlyFormat::kAscii) {
      std::string token;
      double v = 0.0;
      if (!(in_ >> token)) throw ParseError(path_ + ": " + what + ": unexpected end of data");
      if (!parse_double(token, v)) {
        throw ParseError(path_ + ": " + what + ": expected a number, got '" + token + "'");
      }
      return v;
    }
    unsigned char bytes[8];
    const int n = ply_type_size(type);
    if (!in_.read(reinterpret_cast<char*>(bytes), n)) {
      throw ParseError(path_ + ": " + what + ": unexpected end of data");
    }
    const bool swap =
        (format_ == PlyFormat::kBinaryBig) == (std::endian::native == std::endian::little);
    if (swap) std::reverse(bytes, bytes + n);
    return decode(bytes, type);
  }

 private:
  template <typename T>
  static double as(const unsigned char* b) {
    T v;
    std::memcpy(&v, b, sizeof(T));
    return static_cast<double>(v);
  }
  static double decode(const unsigned char* b, const std::string& t) {
    if (t == "char" || t == "int8") return as<std::int8_t>(b);
    if (t == "uchar" || t == "uint8") return as<std::uint8_t>(b);
    if (t == "short" || t == "int16") return as<std::int16_t>(b);
    if (t == "ushort" || t == "uint16") return as<std::uint16_t>(b);
    if (t == "int" || t == "int32") return as<std::int32_t>(b);
    if (t == "uint" || t == "uint32") return as<std::uint32_t>(b);
    if (t == "float" || t == "float32") return as<float>(b);
    return as<double>(b);
  }

  std::istream& in_;
  PlyFormat format_;
  const std::string& path_;
};

}  // namespace

TriangleMesh load_obj(const std::string& path) {
  std::ifstream in = open(path, std::ios::in);
  TriangleMesh mesh;
  std::string line;
  std::size_t line_no = 0;
  std::vector<int> polygon;
  while (std::getline(in, line)) {
    ++line_no;
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream tokens(line);
    std::string tag;
    if (!(tokens >> tag)) continue;
    const std::string where = path + ":" + std::to_string(line_no) + ": ";
    if (tag == "v") {
      Eigen::Vector3d v;
      std::string t;
      for (int a = 0; a < 3; ++a) {
        if (!(tokens >> t) || !parse_double(t, v[a])) {
          throw ParseError(where + "v: expected three finite numbers x y z");
        }
      }
      mesh.vertices.push_back(v);
    } else if (tag == "f") {
      polygon.clear();
      std::string t;
      while (tokens >> t) {
        // v, v/vt, v/vt/vn or v//vn: the vertex index is the first field.
        long index = 0;
        if (!parse_int(t.substr(0, t.find('/')), index) || index == 0) {
          throw ParseError(where + "f: expected vertex indices (1-based, or negative), got '" + t +
                           "'");
        }
        const long n = static_cast<long>(mesh.vertices.size());
        const long resolved = index > 0 ? index - 1 : n + index;
        if (resolved < 0 || resolved >= n) {
          throw ParseError(where + "f: vertex index " + std::to_string(index) + " out of range (" +
                           std::to_string(n) + " vertices so far)");
        }
        polygon.push_back(static_cast<int>(resolved));
      }
      if (polygon.size() < 3) throw ParseError(where + "f: expected at least three vertices");
      for (std::size_t i = 1; i + 1 < polygon.size(); ++i) {  // fan triangulation
        mesh.triangles.push_back({polygon[0], polygon[i], polygon[i + 1]});
      }
    }
    // vt, vn, g, o, s, usemtl, mtllib, l, ...: not geometry we need.
  }
  check_not_empty(mesh, path);
  return mesh;
}

TriangleMesh load_ply(const std::string& path) {
  std::ifstream in = open(path, std::ios::in | std::ios::binary);
  std::string line;
  auto next_line = [&](const char* expected) {
    if (!std::getline(in, line)) {
      throw ParseError(path + ": header: unexpected end of file, expected " + expected);
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
  };
  next_line("'ply'");
  if (line != "ply") throw ParseError(path + ": header: expected 'ply' on the first line");
  PlyFormat format = PlyFormat::kAscii;
  bool have_format = false;
  std::vector<PlyElement> elements;
  for (;;) {
    next_line("'end_header'");
    std::istringstream tokens(line);
    std::string tag;
    tokens >> tag;
    if (tag == "end_header") break;
    if (tag.empty() || tag == "comment" || tag == "obj_info") continue;
    if (tag == "format") {
      std::string f;
      tokens >> f;
      if (f == "ascii") {
        format = PlyFormat::kAscii;
      } else if (f == "binary_little_endian") {
        format = PlyFormat::kBinaryLittle;
      } else if (f == "binary_big_endian") {
        format = PlyFormat::kBinaryBig;
      } else {
        throw ParseError(path + ": header: format: expected ascii, binary_little_endian or " +
                         "binary_big_endian, got '" + f + "'");
      }
      have_format = true;
    } else if (tag == "element") {
      PlyElement e;
      long count = -1;
      std::string count_token;
      tokens >> e.name >> count_token;
      if (e.name.empty() || !parse_int(count_token, count) || count < 0 || count > (1L << 31)) {
        throw ParseError(path + ": header: expected 'element <name> <count>', got '" + line + "'");
      }
      e.count = static_cast<std::size_t>(count);
      elements.push_back(e);
    } else if (tag == "property") {
      if (elements.empty()) {
        throw ParseError(path + ": header: 'property' before any 'element'");
      }
      PlyProperty p;
      std::string type;
      tokens >> type;
      if (type == "list") {
        tokens >> p.count_type >> p.type >> p.name;
        if (ply_type_size(p.count_type) == 0 || ply_type_size(p.type) == 0 || p.name.empty()) {
          throw ParseError(path + ": header: expected 'property list <count type> <type> " +
                           "<name>', got '" + line + "'");
        }
      } else {
        p.type = type;
        tokens >> p.name;
        if (ply_type_size(p.type) == 0 || p.name.empty()) {
          throw ParseError(path + ": header: expected 'property <type> <name>' with a PLY " +
                           "type (char uchar short ushort int uint float double), got '" + line +
                           "'");
        }
      }
      elements.back().properties.push_back(p);
    } else {
      throw ParseError(path + ": header: unexpected line '" + line + "'");
    }
  }
  if (!have_format) throw ParseError(path + ": header: missing 'format' line");
  // Every item of an element with properties takes at least one byte of the data (a binary
  // value, or an ASCII token), so a count the rest of the file cannot hold is an error before
  // anything is reserved for it (found by fuzz/fuzz_mesh: 'element vertex 2000000000' in a
  // short file reserved 48 GB); an element without properties takes no bytes and is skipped.
  const std::streamoff data_start = in.tellg();
  in.seekg(0, std::ios::end);
  const std::streamoff file_end = in.tellg();
  in.seekg(data_start);
  if (data_start < 0 || file_end < data_start || !in) {
    throw ParseError(path + ": cannot find the data after the header");
  }
  const auto data_bytes = static_cast<std::uint64_t>(file_end - data_start);
  for (const PlyElement& e : elements) {
    if (!e.properties.empty() && e.count > data_bytes) {
      throw ParseError(path + ": header: element " + e.name + " " + std::to_string(e.count) +
                       ": more items than the " + std::to_string(data_bytes) +
                       " bytes of data after the header can hold");
    }
  }

  TriangleMesh mesh;
  PlyReader reader(in, format, path);
  bool have_vertices = false;
  for (const PlyElement& e : elements) {
    const bool is_vertex = e.name == "vertex";
    const bool is_face = e.name == "face";
    int axis_of[3] = {-1, -1, -1};  // property index of x, y, z
    if (is_vertex) {
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const std::string& n = e.properties[p].name;
        if (n == "x" || n == "y" || n == "z") axis_of[n[0] - 'x'] = static_cast<int>(p);
      }
      if (axis_of[0] < 0 || axis_of[1] < 0 || axis_of[2] < 0) {
        throw ParseError(path + ": header: element vertex: expected properties x, y and z");
      }
      mesh.vertices.reserve(e.count);
      have_vertices = true;
    }
    if (is_face && !have_vertices) {
      throw ParseError(path + ": header: element face before element vertex");
    }
    if (e.properties.empty()) continue;
    std::vector<int> polygon;
    for (std::size_t i = 0; i < e.count; ++i) {
      const std::string what = e.name + " " + std::to_string(i);
      Eigen::Vector3d v = Eigen::Vector3d::Zero();
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const PlyProperty& prop = e.properties[p];
        if (!prop.is_list()) {
          const double value = reader.read(prop.type, what);
          for (int a = 0; a < 3; ++a) {
            if (axis_of[a] == static_cast<int>(p)) v[a] = value;
          }
          continue;
        }
        const double count = reader.read(prop.count_type, what);
        if (!(count >= 0.0 && count <= 1e6)) {
          throw ParseError(path + ": " + what + ": list length " + std::to_string(count) +
                           " out of range");
        }
        const bool indices =
            is_face && (prop.name == "vertex_indices" || prop.name == "vertex_index");
        polygon.clear();
        for (int k = 0; k < static_cast<int>(count); ++k) {
          const double idx = reader.read(prop.type, what);
          if (!indices) continue;
          if (!(idx >= 0.0 && idx < static_cast<double>(mesh.vertices.size()))) {
            throw ParseError(path + ": " + what + ": vertex index " + std::to_string(idx) +
                             " out of range (" + std::to_string(mesh.vertices.size()) +
                             " vertices)");
          }
          polygon.push_back(static_cast<int>(idx));
        }
        if (indices) {
          if (polygon.size() < 3) {
            throw ParseError(path + ": " + what + ": expected at least three vertex indices");
          }
          for (std::size_t j = 1; j + 1 < polygon.size(); ++j) {
            mesh.triangles.push_back({polygon[0], polygon[j], polygon[j + 1]});
          }
        }
      }
      if (is_vertex) {
        if (!v.allFinite()) throw ParseError(path + ": " + what + ": non-finite coordinate");
        mesh.vertices.push_back(v);
      }
    }
  }
  check_not_empty(mesh, path);
  return mesh;
}

TriangleMesh load_mesh(const std::string& path) {
  const std::string ext = lower_extension(path);
  if (ext == "obj") return load_obj(path);
  if (ext == "ply") return load_ply(path);
  throw ParseError(path + ": unknown mesh format '." + ext + "' (expected .obj or .ply)");
}

}  // namespace harmex::sim
