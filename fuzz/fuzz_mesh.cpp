// libFuzzer target: harmex::fuzz::mesh (fuzz/mesh.hpp) on each input. Anything but a harmex::Error
// escaping, a crash, a sanitizer report, a hang or an allocation past -rss_limit_mb is a bug.
#include <cstddef>
#include <cstdint>

#include "mesh.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)harmex::fuzz::mesh(data, size);
  return 0;
}
