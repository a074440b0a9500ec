// The one table of run-setting keys: each key with how to read and write its RunConfig
// member as text. The loader, --set and dump_config all go through it, so a key is
// written once.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "harmex/io/config.hpp"

namespace harmex::io::detail {

struct Setting {
  std::string key;       ///< the member path in RunConfig, e.g. "explorer.max_scans"
  std::string expected;  ///< for messages: "an integer", "one of: sor, multigrid"
  std::string choices;   ///< for the dump's comment: "sor | multigrid" (empty: not an enum)
  std::function<std::string(const RunConfig&)> get;
  /// Parses `text` into the member; false (the member unchanged) if it is not a value of
  /// the member's type.
  std::function<bool(RunConfig&, const std::string& text)> set;
};

/// Every setting, sections contiguous, in the order the structs declare their members.
const std::vector<Setting>& settings();

}  // namespace harmex::io::detail
