#include "handeye/core/rigid_fit.hpp"

#include <Eigen/SVD>

namespace handeye {

RigidFit fit_rigid_svd(std::span<const Eigen::Vector3d> camera,
                       std::span<const Eigen::Vector3d> end, std::span<const double> weights) {
  const std::size_t n = camera.size();
  const bool unit = weights.empty();
  double sum_w = 0.0;
  Eigen::Vector3d mean_cam = Eigen::Vector3d::Zero(), mean_end = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = unit ? 1.0 : weights[i];
    sum_w += w;
    mean_cam += w * camera[i];
    mean_end += w * end[i];
  }
  RigidFit fit;
  if (!(sum_w > 0.0)) return fit;
  mean_cam /= sum_w;  // (8)
  mean_end /= sum_w;  // (9)
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = unit ? 1.0 : weights[i];
    if (w == 0.0) continue;
    h.noalias() += (w * (camera[i] - mean_cam)) * (end[i] - mean_end).transpose();
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  Eigen::Vector3d guard(1.0, 1.0, (v * u.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  const Eigen::Matrix3d r = v * guard.asDiagonal() * u.transpose();
  fit.camera_to_end.linear() = r;
  fit.camera_to_end.translation() = mean_end - r * mean_cam;  // (16)
  fit.ok = true;
  return fit;
}

}  // namespace handeye
