#pragma once
// Solve(options, problem) -> result, the shape of ceres::Solve. Never throws on bad input: an
// invalid problem gives success = false and error diagnostics naming the field.
#include <string>

#include "handeye/core/hand_eye_problem.hpp"
#include "handeye/core/hand_eye_result.hpp"
#include "handeye/core/solver_options.hpp"

namespace handeye {

HandEyeResult solve(const SolverOptions& options, const HandEyeProblem& problem);

// A readable multi-line report of a result: method, transform, errors, suspects, diagnostics.
std::string report(const HandEyeResult& result);

}  // namespace handeye
