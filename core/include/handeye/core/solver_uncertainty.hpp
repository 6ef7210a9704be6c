#pragma once
// 1σ of camera_to_end from the residuals and the Jacobian at the solution: the weighted
// Gauss-Newton covariance C = s²·(Σ w_i J_iᵀJ_i)⁻¹ with s² = Σ w_i|e_i|² / (3·Σw_i − 6), for the
// perturbation R → exp([δθ]×)·R (δθ about the end frame's axes), T → T + δt, where
// J_i = ∂e_i/∂(δθ, δt) = [ [R·P_cam,i]×, −I ].
#include <Eigen/Geometry>
#include <span>

#include "handeye/core/hand_eye_result.hpp"

namespace handeye {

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
