// libFuzzer target: harmex::fuzz::scan_graph (fuzz/scan_graph.hpp) on each input. Anything but a
// harmex::Error escaping, a crash, a sanitizer report, a hang or an allocation past -rss_limit_mb
// is a bug.
#include <cstddef>
#include <cstdint>

#include "scan_graph.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)harmex::fuzz::scan_graph(data, size);
  return 0;
}
