// The files the run view's page inlines (io/view_page.hpp), built into the library from
// cmake/embed_assets.cmake: three.js and its OrbitControls from Debian's libjs-three, and the
// page's own template and script (src/io/view/).
#pragma once

#include <string_view>

namespace harmex::io::detail {

std::string_view three_js();           ///< three.min.js (r111)
std::string_view orbit_controls_js();  ///< examples/js/controls/OrbitControls.js
std::string_view view_page_html();     ///< src/io/view/view_page.html, with @MARKERS@
std::string_view viewer_js();          ///< src/io/view/viewer.js

}  // namespace harmex::io::detail
