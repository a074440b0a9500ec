// For the world and settings file readers: reading the file, parsing YAML with the file and
// line in the error, and how a node reads in a message ("a list", "'abc'").
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "harmex/core/error.hpp"

namespace harmex::io::detail {

inline std::string describe(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Null:
      return "nothing";
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    case YAML::NodeType::Scalar:
      return "'" + node.Scalar() + "'";
    default:
      return "an undefined value";
  }
}

/// The whole of a text file; `what` names it in the IoError ("world file").
inline std::string read_text_file(const std::string& path, const std::string& what) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw IoError(path + ": cannot open " + what + " (no such file)");
  }
  std::ifstream in(path);
  if (!in) throw IoError(path + ": cannot open " + what);
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) throw IoError(path + ": cannot read " + what);
  return text.str();
}

/// Parses YAML text; a syntax error throws E ("<source>:<line>:<column>: invalid YAML: ...").
template <class E>
YAML::Node load_yaml(const std::string& text, const std::string& source) {
  try {
    return YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw E(source + ":" + std::to_string(e.mark.line + 1) + ":" +
            std::to_string(e.mark.column + 1) + ": invalid YAML: " + e.msg);
  }
}

}  // namespace harmex::io::detail
