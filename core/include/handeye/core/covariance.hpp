#pragma once
// Whether a 3x3 matrix is a usable covariance (of a camera point's error): one test for the
// problem documents, the solver's checks and the bound.
#include <Eigen/Core>
#include <string_view>

namespace handeye {

// Empty when `m` is finite, symmetric (to 1e-9 of its largest element) and positive definite;
// otherwise why not: "is not finite", "is not symmetric" or "is not positive definite".
std::string_view covariance_problem(const Eigen::Matrix3d& m);

}  // namespace handeye
