#include "handeye/api/document_error.hpp"

namespace handeye::api {

std::string format_errors(const std::vector<DocumentError>& errors) {
  std::string text;
  for (const DocumentError& e : errors) {
    // append, not operator+: GCC 12 warns falsely (-Wrestrict) on string + literal here.
    if (!e.field.empty()) text.append(e.field).append(": ");
    text.append(e.message).append("\n");
  }
  return text;
}

}  // namespace handeye::api
