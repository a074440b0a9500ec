// Where the tests find the real data: data/ in the repository (HARMEX_SHARED_DATA_DIR). It
// ships with the code, so a missing file fails the test: a checkout without it is broken.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace harmex::testing {

inline std::string shared_data(const std::string& relative) {
  return std::string(HARMEX_SHARED_DATA_DIR) + "/" + relative;
}

/// True under the sanitizer build, where tests may shrink their problem sizes.
inline bool sanitized() { return std::getenv("HARMEX_SANITIZED") != nullptr; }

}  // namespace harmex::testing

#define HARMEX_REQUIRE_FILE(path)                                                               \
  do {                                                                                          \
    if (!std::filesystem::exists(path)) FAIL() << "missing data (it ships in data/): " << path; \
  } while (0)
