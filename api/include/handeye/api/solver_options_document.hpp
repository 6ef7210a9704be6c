#pragma once
// The "solver" object of a problem document <-> SolverOptions. Every field is optional; an absent
// one keeps the documented default of SolverOptions (docs/documents.md lists them).
#include <nlohmann/json.hpp>
#include <string>

#include "handeye/api/document_error.hpp"
#include "handeye/api/json_text.hpp"
#include "handeye/core/solver_options.hpp"

namespace handeye::api {

// Every field written out, defaults included, so a stored document says exactly what ran.
Json solver_options_to_json(const SolverOptions& options);

// `path` names the object in error messages ("solver" inside a problem document).
Parsed<SolverOptions> parse_solver_options(const Json& value, const std::string& path = "solver");

// "svd", "danish-svd", ...: every method name, for messages and --help.
std::string solver_method_names();

}  // namespace handeye::api
