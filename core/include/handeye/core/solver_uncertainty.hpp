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
  // `origin`: the points are taken relative to it so that the centring does not cancel the digits
  // of large coordinates; R·P_cam of the first correspondence.
  explicit PoseCovarianceSums(const Eigen::Vector3d& origin) : origin_(origin) {}

  // Inline, in scalars (the upper triangle of Σ w q qᵀ): it runs once per correspondence inside
  // the caller's loop, where a 3x3 accumulator stayed in memory.
  void add(double w, const Eigen::Vector3d& p, const Eigen::Vector3d& e) {
    if (w == 0.0) return;
    const double qx = p.x() - origin_.x(), qy = p.y() - origin_.y(), qz = p.z() - origin_.z();
    const double wx = w * qx, wy = w * qy, wz = w * qz;
    sum_w_ += w;
    sum_qx_ += wx;
    sum_qy_ += wy;
    sum_qz_ += wz;
    sxx_ += wx * qx;
    sxy_ += wx * qy;
    sxz_ += wx * qz;
    syy_ += wy * qy;
    syz_ += wy * qz;
    szz_ += wz * qz;
    rss_ += w * e.squaredNorm();
  }
  // Covariance of (δθ [rad], δt [mm]); false when degenerate or without redundancy.
  bool covariance(Eigen::Matrix<double, 6, 6>& covariance) const;
  // The same as an Uncertainty, translation in millimetres, rotation in degrees.
  Uncertainty uncertainty() const;

 private:
  Eigen::Vector3d origin_;
  double sum_w_ = 0.0, rss_ = 0.0;
  double sum_qx_ = 0.0, sum_qy_ = 0.0, sum_qz_ = 0.0;
  double sxx_ = 0.0, sxy_ = 0.0, sxz_ = 0.0, syy_ = 0.0, syz_ = 0.0, szz_ = 0.0;
};

// 1σ per axis and the norms of a covariance of (δθ [rad], δt [mm]): rotation in degrees,
// translation in millimetres.
Uncertainty uncertainty_of(const Eigen::Matrix<double, 6, 6>& covariance);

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
