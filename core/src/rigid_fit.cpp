#include "handeye/core/rigid_fit.hpp"

#include <Eigen/SVD>
#include <cmath>

namespace handeye {
namespace {

// Below this det(H) / |H|_F³ (roughly σ_min / σ_max), or for det(H) <= 0, the SVD decides.
constexpr double kPolarMinConditioning = 1e-6;
constexpr int kPolarMaxSteps = 30;

// R = V·diag(1, 1, det(V Uᵀ))·Uᵀ for H = U A Vᵀ (13-15). For det(H) > 0 that is the orthogonal
// polar factor of Hᵀ, which the scaled Newton iteration X ← (γX + X⁻ᵀ/γ)/2 reaches in a handful
// of 3x3 cofactor steps, several times cheaper than the Jacobi SVD. A reflection (det(H) <= 0),
// a near-singular H (coplanar or collinear points) or a stalled iteration go to the SVD with the
// reflection guard.
Eigen::Matrix3d rotation_from_covariance(const Eigen::Matrix3d& h) {
  const double scale = h.norm();
  if (scale > 0.0 && h.determinant() > kPolarMinConditioning * scale * scale * scale) {
    Eigen::Matrix3d x = h.transpose() / scale;
    for (int step = 0; step < kPolarMaxSteps; ++step) {
      Eigen::Matrix3d cofactor;  // X⁻ᵀ · det(X)
      cofactor.col(0) = x.col(1).cross(x.col(2));
      cofactor.col(1) = x.col(2).cross(x.col(0));
      cofactor.col(2) = x.col(0).cross(x.col(1));
      const double det = x.col(0).dot(cofactor.col(0));
      if (!(det > 0.0)) break;
      const Eigen::Matrix3d inverse_transpose = cofactor * (1.0 / det);
      // Frobenius scaling until close, then plain Newton steps for the last digits. Squared
      // norms and reciprocals: the step is latency-bound on sqrt and division.
      const double change_sq = (x - inverse_transpose).squaredNorm();
      const double gamma =
          change_sq > 1e-4 ? std::sqrt(std::sqrt(inverse_transpose.squaredNorm() / x.squaredNorm()))
                           : 1.0;
      const Eigen::Matrix3d next = 0.5 * (gamma * x + (1.0 / gamma) * inverse_transpose);
      const double moved_sq = (next - x).squaredNorm();
      x = next;
      if (moved_sq < 1e-30) return x;
      if (moved_sq < 1e-16 && step > 0) {
        // Quadratic convergence: one more step brings the error to rounding level.
        cofactor.col(0) = x.col(1).cross(x.col(2));
        cofactor.col(1) = x.col(2).cross(x.col(0));
        cofactor.col(2) = x.col(0).cross(x.col(1));
        return 0.5 * (x + (1.0 / x.col(0).dot(cofactor.col(0))) * cofactor);
      }
    }
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Eigen::Matrix3d& u = svd.matrixU();
  const Eigen::Matrix3d& v = svd.matrixV();
  const Eigen::Vector3d guard(1.0, 1.0, (v * u.transpose()).determinant() < 0.0 ? -1.0 : 1.0);
  return v * guard.asDiagonal() * u.transpose();
}

}  // namespace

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
  const Eigen::Matrix3d r = rotation_from_covariance(h);
  fit.camera_to_end.linear() = r;
  fit.camera_to_end.translation() = (mean_end + e0) - r * (mean_cam + c0);  // (16)
  fit.ok = true;
  return fit;
}

}  // namespace handeye
