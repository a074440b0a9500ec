#include "harmex/plan/planner.hpp"

namespace harmex::plan {

const char* to_string(PlanStatus s) {
  switch (s) {
    case PlanStatus::kPath:
      return "path";
    case PlanStatus::kNoFrontier:
      return "no_frontier";
    case PlanStatus::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

}  // namespace harmex::plan
