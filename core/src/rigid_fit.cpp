#include "handeye/core/rigid_fit.hpp"

#include <Eigen/SVD>

namespace handeye {

RigidFit fit_rigid_svd(std::span<const Eigen::Vector3d> camera,
                       std::span<const Eigen::Vector3d> end, std::span<const double> weights) {
  const std::size_t n = camera.size();
  RigidFit fit;
  if (n == 0) return fit;
  const bool unit = weights.empty();
  // One pass: H = Σ w c eᵀ − W c̄ ēᵀ, with the points taken relative to the first pair so the
  // subtraction does not cancel the digits of large absolute coordinates.
  const Eigen::Vector3d c0 = camera[0], e0 = end[0];
  double sum_w = 0.0;
  Eigen::Vector3d sum_cam = Eigen::Vector3d::Zero(), sum_end = Eigen::Vector3d::Zero();
  Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double w = unit ? 1.0 : weights[i];
    if (w == 0.0) continue;
    const Eigen::Vector3d c = camera[i] - c0, e = end[i] - e0;
    sum_w += w;
    sum_cam += w * c;
    sum_end += w * e;
    h.noalias() += (w * c) * e.transpose();
  }
  if (!(sum_w > 0.0)) return fit;
  const Eigen::Vector3d mean_cam = sum_cam / sum_w;  // (8), relative to c0
  const Eigen::Vector3d mean_end = sum_end / sum_w;  // (9), relative to e0
  h.noalias() -= sum_w * mean_cam * mean_end.transpose();
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  Eigen::Vector3d guard(1.0, 1.0, (v * u.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  const Eigen::Matrix3d r = v * guard.asDiagonal() * u.transpose();
  fit.camera_to_end.linear() = r;
  fit.camera_to_end.translation() = (mean_end + e0) - r * (mean_cam + c0);  // (16)
  fit.ok = true;
  return fit;
}

}  // namespace handeye
