// The 3D view of exploration runs (`harmex view`): one self-contained HTML page, three.js and
// the page's script inline, that draws each run folder's final map (occupied cells coloured
// by height), its path (coloured by length), the camera's view at each scan and, with a
// slider over the scans, the map, frontier and path as they were after any scan (replayed
// from scans.bin, io/scans_file.hpp). Several run folders are overlaid, each path in its own
// colours (two planners on one world). The page's script is src/io/view/viewer.js.
#pragma once

#include <string>
#include <vector>

namespace harmex::io {

/// The page for `run_dirs` (at least one). Reads each folder's metrics.json, path.csv and
/// scans.bin: throws IoError for a missing or unreadable file and ParseError for a
/// malformed one, each naming the file. The same folders give the same bytes.
std::string view_page(const std::vector<std::string>& run_dirs);

/// Writes view_page(run_dirs) to `file`. Throws as view_page, and IoError naming `file`.
void write_view_page(const std::string& file, const std::vector<std::string>& run_dirs);

}  // namespace harmex::io
