#include "harmex/field/neumann_form.hpp"

#include <string>

#include "harmex/core/error.hpp"

namespace harmex::field {

const char* to_string(NeumannForm form) {
  switch (form) {
    case NeumannForm::kMirror:
      return "mirror";
    case NeumannForm::kFace:
      return "face";
  }
  return "unknown";
}

NeumannForm parse_neumann_form(const std::string& name) {
  for (const NeumannForm f : {NeumannForm::kMirror, NeumannForm::kFace}) {
    if (name == to_string(f)) return f;
  }
  throw InvalidArgument("solver: unknown Neumann form '" + name + "' (expected mirror or face)");
}

}  // namespace harmex::field
