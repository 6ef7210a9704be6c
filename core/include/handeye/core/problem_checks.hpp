#pragma once
// The checks solve() runs before and after fitting (the diagnostics table of docs/solver.md).
// Every finding has a stable code and, where one field is to blame, its path.
#include <vector>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/diagnostic.hpp"
#include "handeye/core/hand_eye_problem.hpp"
#include "handeye/core/solver_options.hpp"

namespace handeye {

// Option ranges, fields "solver.max_iterations", "solver.weight.k0", ...: code invalid_option.
std::vector<Diagnostic> check_options(const SolverOptions& options);

// The document's own consistency: non_finite, wrong_pose_length, non_unit_quaternion,
// duplicate_touch_point, duplicate_capture_point, duplicate_capture_id (errors) and
// missing_touch_point (warning: the point is left out).
std::vector<Diagnostic> check_problem(const HandEyeProblem& problem);
// The same with the problem's touch-point lookup, which solve() builds once for the checks and
// the correspondences.
std::vector<Diagnostic> check_problem(const HandEyeProblem& problem,
                                      const TouchPointLookup& touched);

// What the correspondences allow: too_few_points, collinear_points (errors), single_pose
// (warning), few_captures (info).
std::vector<Diagnostic> check_geometry(const Correspondences& correspondences);

// The declared convention against the alternatives. `declared_rms_mm` is the RMS of the plain
// SVD fit under the declared format. Re-solves with every other rotation convention of the same
// pose length, the other angle unit, and camera or robot lengths scaled by 1000 or 0.001; warns
// rotation_convention_mismatch / length_unit_mismatch when one fits at least
// kMismatchRatio times better while the declared fit is worse than kMismatchFloorMm.
inline constexpr double kMismatchRatio = 3.0;
inline constexpr double kMismatchFloorMm = 0.5;
std::vector<Diagnostic> check_conventions(const HandEyeProblem& problem, double declared_rms_mm);

// RMS (mm) of the plain SVD fit of `correspondences`; infinity when it cannot be fitted.
double plain_fit_rms(const Correspondences& correspondences);

}  // namespace handeye
