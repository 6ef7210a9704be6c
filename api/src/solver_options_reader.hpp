#pragma once
// The "solver" object of a problem document read from either kind of value (private to api):
// one definition for the tree (parse_solver_options) and the tape (the daemon's fast path).
#include <string>

#include "handeye/api/document_error.hpp"
#include "handeye/core/solver_options.hpp"
#include "json_tape.hpp"

namespace handeye::api::detail {

// Instantiated for Json and TapeValue (solver_options_document.cpp).
template <class V>
Parsed<SolverOptions> read_solver_options(const V& value, const std::string& path);

}  // namespace handeye::api::detail
