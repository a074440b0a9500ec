// Number formatting for error messages (shortest form: -3, 0.2, nan).
#pragma once

#include <Eigen/Core>
#include <sstream>
#include <string>

namespace harmex::sim::detail {

inline std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// Streams rather than "[" + std::string: GCC 12 warns falsely (-Wrestrict) on the latter.
inline std::string fmt(const Eigen::Vector3d& v) {
  std::ostringstream s;
  s.precision(10);
  s << '[' << v.x() << ", " << v.y() << ", " << v.z() << ']';
  return s.str();
}

inline std::string fmt(const Eigen::Vector3i& v) {
  std::ostringstream s;
  s << '(' << v.x() << ", " << v.y() << ", " << v.z() << ')';
  return s.str();
}

/// "<source>: " or "" for a spec built in code.
inline std::string prefix(const std::string& source_path) {
  return source_path.empty() ? std::string() : source_path + ": ";
}

}  // namespace harmex::sim::detail
