#include "handeye/core/solver_uncertainty.hpp"
#include "handeye/core/skew.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <cmath>
#include <numbers>

namespace handeye {
namespace {

// A' with its smallest eigenvalue below this fraction of the largest is singular.
constexpr double kSingular = 1e-12;

}  // namespace

bool PoseCovarianceSums::covariance(Eigen::Matrix<double, 6, 6>& covariance) const {
  // Σ w JᵀJ in closed form: with p = R·c and S = [Σ w p]×, the normal matrix is
  // [[A, S], [Sᵀ, W·I]], A = Σ w (|p|²I − ppᵀ). Its inverse by the Schur complement of the
  // translation block, A' = A − S Sᵀ / W = Σ w (|q|²I − qqᵀ) with q = p − p̄ (the centred
  // scatter): C_θθ = A'⁻¹, C_θt = −A'⁻¹ S / W, C_tt = I / W + Sᵀ A'⁻¹ S / W². A 3x3 inverse
  // instead of a 6x6 factorization; p is taken relative to the first point so the centring
  // does not cancel the digits of large coordinates.
  const double dof = 3.0 * sum_w_ - 6.0;
  if (!(dof > 0.0)) return false;
  const Eigen::Vector3d sum_q(sum_qx_, sum_qy_, sum_qz_);
  Eigen::Matrix3d sum_qqt;
  sum_qqt << sxx_, sxy_, sxz_, sxy_, syy_, syz_, sxz_, syz_, szz_;
  const double sum_sq = sxx_ + syy_ + szz_;  // Σ w |q|²
  const Eigen::Vector3d mean_q = sum_q / sum_w_;
  const Eigen::Matrix3d a_schur =
      (sum_sq - sum_w_ * mean_q.squaredNorm()) * Eigen::Matrix3d::Identity() -
      (sum_qqt - sum_w_ * mean_q * mean_q.transpose());
  // Collinear (or coincident) points leave a rotation free: A' singular (λ₀ <= 1e-12 λ₂). With
  // λ₀ <= λ₁ <= λ₂ of the positive semi-definite A': λ₁λ₂ <= (tr/2)² and λ₂ <= tr, so
  // 4 det / tr³ <= λ₀ / λ₂; clearly above the threshold (factor 2 for rounding) no eigen solve
  // is needed.
  const double trace = a_schur.trace();
  if (!(trace > 0.0 && 4.0 * a_schur.determinant() > 2.0 * kSingular * trace * trace * trace)) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen;
    eigen.computeDirect(a_schur, Eigen::EigenvaluesOnly);
    const Eigen::Vector3d l = eigen.eigenvalues();  // ascending
    if (!(l(2) > 0.0) || l(0) <= kSingular * l(2)) return false;
  }
  const Eigen::Matrix3d a_inv = a_schur.inverse();
  const Eigen::Matrix3d s = skew(sum_q + sum_w_ * origin_);
  const Eigen::Matrix3d a_inv_s = a_inv * s / sum_w_;
  const double s2 = rss_ / dof;
  covariance.topLeftCorner<3, 3>() = s2 * a_inv;
  covariance.topRightCorner<3, 3>() = -s2 * a_inv_s;
  covariance.bottomLeftCorner<3, 3>() = -s2 * a_inv_s.transpose();
  covariance.bottomRightCorner<3, 3>() =
      s2 * (Eigen::Matrix3d::Identity() / sum_w_ + s.transpose() * a_inv_s / sum_w_);
  return covariance.allFinite();
}

Uncertainty PoseCovarianceSums::uncertainty() const {
  Eigen::Matrix<double, 6, 6> c;
  if (!covariance(c)) return {};
  return uncertainty_of(c);
}

Uncertainty uncertainty_of(const Eigen::Matrix<double, 6, 6>& c) {
  Uncertainty u;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  u.available = true;
  u.rotation_deg = kDeg * c.diagonal().head<3>().cwiseMax(0.0).cwiseSqrt();
  u.translation = c.diagonal().tail<3>().cwiseMax(0.0).cwiseSqrt();
  u.rotation_norm_deg = kDeg * std::sqrt(std::max(0.0, c.topLeftCorner<3, 3>().trace()));
  u.translation_norm = std::sqrt(std::max(0.0, c.bottomRightCorner<3, 3>().trace()));
  return u;
}

namespace {

PoseCovarianceSums sums_of(std::span<const Eigen::Vector3d> camera,
                           std::span<const Eigen::Vector3d> end, std::span<const double> weights,
                           const Eigen::Isometry3d& x) {
  const Eigen::Matrix3d r = x.linear();
  const Eigen::Vector3d t = x.translation();
  PoseCovarianceSums sums(camera.empty() ? Eigen::Vector3d::Zero()
                                         : Eigen::Vector3d(r * camera[0]));
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const Eigen::Vector3d p = r * camera[i];
    sums.add(weights.empty() ? 1.0 : weights[i], p, end[i] - p - t);
  }
  return sums;
}

}  // namespace

bool pose_covariance(std::span<const Eigen::Vector3d> camera, std::span<const Eigen::Vector3d> end,
                     std::span<const double> weights, const Eigen::Isometry3d& x,
                     Eigen::Matrix<double, 6, 6>& covariance) {
  return sums_of(camera, end, weights, x).covariance(covariance);
}

Uncertainty estimate_uncertainty(std::span<const Eigen::Vector3d> camera,
                                 std::span<const Eigen::Vector3d> end,
                                 std::span<const double> weights,
                                 const Eigen::Isometry3d& camera_to_end) {
  return sums_of(camera, end, weights, camera_to_end).uncertainty();
}

}  // namespace handeye
