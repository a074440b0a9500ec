// Where the tests find the real data in ../shared/data. A missing folder skips the test,
// unless HARMEX_REQUIRE_DATA=1 (CI), where it fails.
#pragma once

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace harmex::testing {

inline std::string shared_data(const std::string& relative) {
  return std::string(HARMEX_SHARED_DATA_DIR) + "/" + relative;
}

inline bool require_data() {
  const char* v = std::getenv("HARMEX_REQUIRE_DATA");
  return v != nullptr && std::string(v) == "1";
}

/// True under the sanitizer build, where tests may shrink their problem sizes.
inline bool sanitized() { return std::getenv("HARMEX_SANITIZED") != nullptr; }

}  // namespace harmex::testing

#define HARMEX_REQUIRE_FILE(path)                                                \
  do {                                                                           \
    if (!std::filesystem::exists(path)) {                                        \
      if (::harmex::testing::require_data()) FAIL() << "missing data: " << path; \
      GTEST_SKIP() << "missing data: " << path;                                  \
    }                                                                            \
  } while (0)
