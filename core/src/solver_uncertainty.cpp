#include "handeye/core/solver_uncertainty.hpp"
#include "handeye/core/skew.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

namespace handeye {

bool pose_covariance(std::span<const Eigen::Vector3d> camera, std::span<const Eigen::Vector3d> end,
                     std::span<const double> weights, const Eigen::Isometry3d& x,
                     Eigen::Matrix<double, 6, 6>& covariance) {
  // Σ w JᵀJ in closed form: with p = R·c and S = [p]×, JᵀJ = [[|p|²I − ppᵀ, S], [Sᵀ, I]].
  double sum_w = 0.0, rss = 0.0, sum_sq = 0.0;
  Eigen::Vector3d sum_p = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_ppt = Eigen::Matrix3d::Zero();
  const Eigen::Matrix3d r = x.linear();
  const Eigen::Vector3d t = x.translation();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (w == 0.0) continue;
    const Eigen::Vector3d p = r * camera[i];
    sum_w += w;
    sum_p += w * p;
    sum_sq += w * p.squaredNorm();
    sum_ppt.noalias() += (w * p) * p.transpose();
    rss += w * (end[i] - p - t).squaredNorm();
  }
  Eigen::Matrix<double, 6, 6> normal;
  normal.topLeftCorner<3, 3>() = sum_sq * Eigen::Matrix3d::Identity() - sum_ppt;
  normal.topRightCorner<3, 3>() = skew(sum_p);
  normal.bottomLeftCorner<3, 3>() = skew(sum_p).transpose();
  normal.bottomRightCorner<3, 3>() = sum_w * Eigen::Matrix3d::Identity();
  const double dof = 3.0 * sum_w - 6.0;
  if (!(dof > 0.0)) return false;
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
  const Eigen::VectorXd d = ldlt.vectorD();
  if (d.minCoeff() <= 1e-12 * d.maxCoeff()) return false;
  covariance = (rss / dof) * ldlt.solve(Eigen::Matrix<double, 6, 6>::Identity());
  return covariance.allFinite();
}

Uncertainty estimate_uncertainty(std::span<const Eigen::Vector3d> camera,
                                 std::span<const Eigen::Vector3d> end,
                                 std::span<const double> weights,
                                 const Eigen::Isometry3d& camera_to_end) {
  Uncertainty u;
  Eigen::Matrix<double, 6, 6> c;
  if (!pose_covariance(camera, end, weights, camera_to_end, c)) return u;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  u.available = true;
  u.rotation_deg = kDeg * c.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
  u.translation = c.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
  u.rotation_norm_deg = kDeg * std::sqrt(std::max(0.0, c.topLeftCorner<3, 3>().trace()));
  u.translation_norm = std::sqrt(std::max(0.0, c.bottomRightCorner<3, 3>().trace()));
  return u;
}

}  // namespace handeye
