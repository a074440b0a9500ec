#include "harmex/io/view_page.hpp"
#include "harmex/io/atomic_file.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "harmex/core/error.hpp"
#include "harmex/io/metrics_keys.hpp"
#include "harmex/io/scans_file.hpp"
#include "io/view_assets.hpp"

namespace harmex::io {

namespace {

namespace fs = std::filesystem;
using Json = nlohmann::json;

std::string read_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) {
    throw IoError(path.string() + ": no such file (" + what + ")");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(path.string() + ": cannot open for reading");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw IoError(path.string() + ": read failed");
  return bytes;
}

// What the page shows of metrics.json (those present).
Json page_metrics(const fs::path& file) {
  Json m;
  try {
    m = Json::parse(read_file(file, "not a run folder of harmex explore?"));
  } catch (const Json::exception& e) {
    throw ParseError(file.string() + ": not valid JSON (" + e.what() + ")");
  }
  if (!m.is_object()) throw ParseError(file.string() + ": expected a JSON object");
  namespace k = metrics_keys;
  Json out = Json::object();
  for (const MetricsKey& key :
       {k::kWorld, k::kPlanner, k::kSeed, k::kMode, k::kSensor, k::kPose, k::kResolutionM,
        k::kTermination, k::kTerminationMessage, k::kPathLengthM, k::kScans,
        k::kExploredSurfaceFraction, k::kExploredVolumeFraction}) {
    const std::string name(key.name);
    if (m.contains(name)) out[name] = m[name];
  }
  for (const char* needed : {"world", "planner"}) {
    if (!out.contains(needed) || !out[needed].is_string()) {
      throw ParseError(file.string() + ": '" + needed + "': expected a string");
    }
  }
  return out;
}

struct PathColumns {
  std::vector<long long> xyz_mm;
  std::vector<long long> length_mm;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream s(line);
  std::string field;
  while (std::getline(s, field, ',')) out.push_back(field);
  return out;
}

// path.csv's x, y, z and length_m columns, in millimetres.
PathColumns read_path(const fs::path& file) {
  std::istringstream in(read_file(file, "the run folder's path"));
  std::string line;
  if (!std::getline(in, line)) throw ParseError(file.string() + ": empty (expected a header)");
  const std::vector<std::string> header = split(line);
  const std::vector<std::string> wanted = {"x", "y", "z", "length_m"};
  std::vector<std::size_t> at;
  for (const std::string& w : wanted) {
    std::size_t i = 0;
    while (i < header.size() && header[i] != w) ++i;
    if (i == header.size()) throw ParseError(file.string() + ":1: no column '" + w + "'");
    at.push_back(i);
  }
  PathColumns p;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    const std::vector<std::string> f = split(line);
    for (std::size_t c = 0; c < wanted.size(); ++c) {
      const std::string& text = at[c] < f.size() ? f[at[c]] : std::string();
      char* end = nullptr;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || *end != '\0' || !std::isfinite(v)) {
        throw ParseError(file.string() + ":" + std::to_string(line_no) + ": '" + wanted[c] +
                         "': expected a number, got '" + text + "'");
      }
      const long long mm = std::llround(v * 1000.0);
      (c < 3 ? p.xyz_mm : p.length_mm).push_back(mm);
    }
  }
  if (p.length_mm.empty()) throw ParseError(file.string() + ": no pose (expected one a line)");
  return p;
}

std::string base64(const std::string& bytes) {
  static constexpr char kDigits[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += kDigits[v >> 6 & 63];
    out += kDigits[v & 63];
  }
  if (i < bytes.size()) {
    const bool two = i + 1 < bytes.size();
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 |
                       (two ? static_cast<unsigned char>(bytes[i + 1]) << 8 : 0U);
    out += kDigits[v >> 18 & 63];
    out += kDigits[v >> 12 & 63];
    out += two ? kDigits[v >> 6 & 63] : '=';
    out += '=';
  }
  return out;
}

std::string folder_name(const std::string& dir) {
  fs::path p = fs::path(dir).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  if (p.filename().empty() || p.filename() == ".") p = fs::absolute(p).lexically_normal();
  if (p.filename().empty()) p = p.parent_path();
  return p.filename().string();
}

Json run_data(const std::string& dir) {
  const fs::path d(dir);
  Json run = Json::object();
  run["name"] = folder_name(dir);
  run["metrics"] = page_metrics(d / "metrics.json");
  const PathColumns path = read_path(d / "path.csv");
  run["path_mm"] = path.xyz_mm;
  run["length_mm"] = path.length_mm;
  const fs::path scans_file = d / "scans.bin";
  const std::string bytes =
      read_file(scans_file,
                "written by harmex explore with explorer.record_scans on, the default: "
                "explore the run again");
  const ScansFile scans = decode_scans(bytes, scans_file.string());
  if (scans.recording.scans.empty()) throw ParseError(scans_file.string() + ": holds no scan");
  for (const explore::ScanRecord& s : scans.recording.scans) {
    if (s.path_index >= path.length_mm.size()) {
      throw ParseError(scans_file.string() + ": scan " + std::to_string(s.scan) +
                       " is at path pose " + std::to_string(s.path_index) + ", but " +
                       (d / "path.csv").string() + " has " + std::to_string(path.length_mm.size()) +
                       " poses");
    }
  }
  run["scans_b64"] = base64(bytes);
  return run;
}

std::string html_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// JSON inside <script>: "</" would end the element early.
std::string script_safe(const std::string& json) {
  std::string out;
  out.reserve(json.size());
  for (std::size_t i = 0; i < json.size(); ++i) {
    out += json[i];
    if (json[i] == '<' && i + 1 < json.size() && json[i + 1] == '/') out += '\\';
  }
  return out;
}

// The template with each @MARKER@ replaced once, in the template's order.
std::string fill(std::string_view page,
                 const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  std::size_t from = 0;
  for (const auto& [marker, value] : values) {
    const std::size_t at = page.find(marker, from);
    if (at == std::string_view::npos) {
      throw Error("view page: the built-in template lacks " + marker);
    }
    out.append(page.substr(from, at - from));
    out += value;
    from = at + marker.size();
  }
  out.append(page.substr(from));
  return out;
}

}  // namespace

std::string view_page(const std::vector<std::string>& run_dirs) {
  if (run_dirs.empty()) throw InvalidArgument("view: no run folder given");
  Json data = Json::object();
  data["runs"] = Json::array();
  std::string title = "harmex view:";
  for (const std::string& dir : run_dirs) {
    Json run = run_data(dir);
    // Appended piece by piece: GCC 12 warns falsely (-Wrestrict) on " " + std::string.
    title.append(1, ' ').append(run["metrics"]["world"].get<std::string>());
    title.append(1, ' ').append(run["metrics"]["planner"].get<std::string>());
    data["runs"].push_back(std::move(run));
  }
  return fill(detail::view_page_html(),
              {{"@TITLE@", html_escape(title)},
               {"@THREE_JS@", std::string(detail::three_js())},
               {"@ORBIT_CONTROLS_JS@", std::string(detail::orbit_controls_js())},
               {"@DATA_JSON@", script_safe(data.dump())},
               {"@VIEWER_JS@", std::string(detail::viewer_js())}});
}

void write_view_page(const std::string& file, const std::vector<std::string>& run_dirs) {
  write_file_atomically(file, view_page(run_dirs));
}

}  // namespace harmex::io
