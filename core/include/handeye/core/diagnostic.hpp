#pragma once
// Findings of validation and solving, with stable codes a script can match on and plain
// messages a person can act on. `field` is a JSON-pointer-like path into the problem document
// ("captures[2].points[0].camera[1]") or empty when no single field is to blame.
#include <string>
#include <string_view>
#include <vector>

namespace handeye {

enum class Severity { info, warning, error };

std::string_view to_string(Severity severity);  // "info" | "warning" | "error"

struct Diagnostic {
  Severity severity = Severity::error;
  std::string code;     // e.g. "non_finite", "collinear_points", "rotation_convention_mismatch"
  std::string message;  // plain language, says what to do
  std::string field;    // path of the offending field, or ""
};

bool has_error(const std::vector<Diagnostic>& diagnostics);

}  // namespace handeye
