#include "handeye/core/dual_quaternion_fit.hpp"
#include "handeye/core/skew.hpp"

#include <Eigen/Eigenvalues>

namespace handeye {
namespace {

// With quaternions written vector part first, q = [v; w], and x̂ = [x; 0]:
// y ⊗ r − r ⊗ x = (Q(ŷ) − W(x̂))·r, where Q(ŷ) multiplies from the left and W(x̂) from the right.
// Both are skew-symmetric for pure quaternions.
Eigen::Matrix4d difference_matrix(const Eigen::Vector3d& x, const Eigen::Vector3d& y) {
  Eigen::Matrix4d m;
  m.topLeftCorner<3, 3>() = skew(y) + skew(x);
  m.topRightCorner<3, 1>() = y - x;
  m.bottomLeftCorner<1, 3>() = -(y - x).transpose();
  m(3, 3) = 0.0;
  return m;
}

}  // namespace

RigidFit fit_rigid_dual_quaternion(std::span<const Eigen::Vector3d> camera,
                                   std::span<const Eigen::Vector3d> end,
                                   std::span<const double> weights) {
  // Residual y − R x − T, multiplied on the right by r (norm-preserving), is M·r − 2s with the
  // dual part s = ½ T̂ ⊗ r. The minimum over s (it stays ⊥ r because M is skew) is s = S·r / 2W,
  // leaving E(r) = rᵀ (Σ w MᵀM − SᵀS / W) r to minimize over unit r.
  const bool unit = weights.empty();
  double sum_w = 0.0;
  Eigen::Matrix4d mtm = Eigen::Matrix4d::Zero(), s = Eigen::Matrix4d::Zero();
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const double w = unit ? 1.0 : weights[i];
    if (w == 0.0) continue;
    const Eigen::Matrix4d m = difference_matrix(camera[i], end[i]);
    sum_w += w;
    mtm.noalias() += w * m.transpose() * m;
    s += w * m;
  }
  RigidFit fit;
  if (!(sum_w > 0.0)) return fit;
  const Eigen::Matrix4d a = mtm - s.transpose() * s / sum_w;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> eigen(a);
  const Eigen::Vector4d r = eigen.eigenvectors().col(0);  // smallest eigenvalue
  const Eigen::Quaterniond rotation(r(3), r(0), r(1), r(2));
  const Eigen::Vector4d dual = s * r / sum_w;  // 2s
  const Eigen::Quaterniond translation =
      Eigen::Quaterniond(dual(3), dual(0), dual(1), dual(2)) * rotation.conjugate();
  fit.camera_to_end.linear() = rotation.normalized().toRotationMatrix();
  fit.camera_to_end.translation() = translation.vec();
  fit.ok = true;
  return fit;
}

}  // namespace handeye
