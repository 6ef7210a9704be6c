#pragma once
// Diagnostics as documents carry them: [{severity, code, message, field}, ...].
#include <string>
#include <vector>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/diagnostic.hpp"

namespace handeye::api {

Json diagnostics_to_json(const std::vector<Diagnostic>& diagnostics);

// `path` names the array in error messages. severity and code are required, message and field
// default to "".
Parsed<std::vector<Diagnostic>> parse_diagnostics(const Json& value, const std::string& path);

}  // namespace handeye::api
