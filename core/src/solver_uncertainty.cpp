#include "handeye/core/solver_uncertainty.hpp"

#include <Eigen/Cholesky>
#include <cmath>
#include <numbers>

namespace handeye {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

}  // namespace

bool pose_covariance(std::span<const Eigen::Vector3d> camera, std::span<const Eigen::Vector3d> end,
                     std::span<const double> weights, const Eigen::Isometry3d& x,
                     Eigen::Matrix<double, 6, 6>& covariance) {
  Eigen::Matrix<double, 6, 6> normal = Eigen::Matrix<double, 6, 6>::Zero();
  double sum_w = 0.0, rss = 0.0;
  const Eigen::Matrix3d r = x.linear();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const double w = weights.empty() ? 1.0 : weights[i];
    if (w == 0.0) continue;
    Eigen::Matrix<double, 3, 6> j;
    j.leftCols<3>() = skew(r * camera[i]);
    j.rightCols<3>() = -Eigen::Matrix3d::Identity();
    normal.noalias() += w * j.transpose() * j;
    rss += w * (end[i] - x * camera[i]).squaredNorm();
    sum_w += w;
  }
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
