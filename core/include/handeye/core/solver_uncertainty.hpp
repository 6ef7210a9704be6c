#pragma once
// 1σ of camera_to_end from the residuals and the Jacobian at the solution: the weighted
// Gauss-Newton covariance C = s²·(Σ w_i J_iᵀJ_i)⁻¹ with s² = Σ w_i|e_i|² / (3·Σw_i − 6), for the
// perturbation R → exp([δθ]×)·R (δθ about the end frame's axes), T → T + δt, where
// J_i = ∂e_i/∂(δθ, δt) = [ [R·P_cam,i]×, −I ].
#include <Eigen/Geometry>
#include <span>

#include "handeye/core/hand_eye_result.hpp"

namespace handeye {

// The sums C needs, fed one correspondence at a time with p = R·P_cam,i and its residual
// e_i = P_end,i − p − T (mm) at the solution: solve() feeds them from its metrics pass, which
// computes both anyway, instead of a pass of its own.
class PoseCovarianceSums {
 public:
  // Inline: it runs once per correspondence inside the caller's loop.
  void add(double w, const Eigen::Vector3d& p, const Eigen::Vector3d& e) {
    if (!started_) {
      p0_ = p;
      started_ = true;
    }
    if (w == 0.0) return;
    const Eigen::Vector3d q = p - p0_;
    sum_w_ += w;
    sum_q_ += w * q;
    sum_sq_ += w * q.squaredNorm();
    sum_qqt_.noalias() += (w * q) * q.transpose();
    rss_ += w * e.squaredNorm();
  }
  // Covariance of (δθ [rad], δt [mm]); false when degenerate or without redundancy.
  bool covariance(Eigen::Matrix<double, 6, 6>& covariance) const;
  // The same as an Uncertainty, translation in millimetres, rotation in degrees.
  Uncertainty uncertainty() const;

 private:
  bool started_ = false;
  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();  // the first p: q = p − p0 keeps the digits
  double sum_w_ = 0.0, rss_ = 0.0, sum_sq_ = 0.0;
  Eigen::Vector3d sum_q_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_qqt_ = Eigen::Matrix3d::Zero();
};

// Covariance of (δθ [rad], δt [mm]); false when the problem is degenerate or has no redundancy.
bool pose_covariance(std::span<const Eigen::Vector3d> camera, std::span<const Eigen::Vector3d> end,
                     std::span<const double> weights, const Eigen::Isometry3d& camera_to_end,
                     Eigen::Matrix<double, 6, 6>& covariance);

// The same as an Uncertainty, translation in millimetres, rotation in degrees.
Uncertainty estimate_uncertainty(std::span<const Eigen::Vector3d> camera,
                                 std::span<const Eigen::Vector3d> end,
                                 std::span<const double> weights,
                                 const Eigen::Isometry3d& camera_to_end);

}  // namespace handeye
