#include "handeye/core/covariance.hpp"

#include <Eigen/Cholesky>

namespace handeye {

std::string_view covariance_problem(const Eigen::Matrix3d& m) {
  if (!m.allFinite()) return "is not finite";
  const double scale = m.cwiseAbs().maxCoeff();
  if (!((m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * scale)) return "is not symmetric";
  if (!(scale > 0.0) || Eigen::LLT<Eigen::Matrix3d>(m).info() != Eigen::Success)
    return "is not positive definite";
  return {};
}

}  // namespace handeye
