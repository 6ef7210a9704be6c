#pragma once
// The Cramér-Rao lower bound of camera_to_end: the best covariance any unbiased estimator can
// reach from the captures, whatever the solver.
//
// Measurement model (the paper's section 2.2 with its noise made explicit, lengths in mm):
//   camera points  c_jk = X⁻¹ · T_j⁻¹ · b_k + ε_jk,   ε_jk ~ N(0, Σ_jk)  (camera frame)
//   touch points   b̃_k  = b_k + η_k,                 η_k  ~ N(0, σ_touch² I) (base frame)
// with X = camera_to_end (unknown), T_j = end_to_base of capture j (known: robot repeatability
// is far below everything else) and the true circle centres b_k unknown nuisance parameters.
//
// Parameters: X = (exp([δθ]×)·R, t + δt), δθ about the end frame's axes (rad), δt in mm (the
// solver's own perturbation, solver_uncertainty.hpp), and b_k + δb_k. Jacobians:
//   ∂c_jk/∂δθ = Rᵀ [T_j⁻¹b_k − t]×,   ∂c_jk/∂δt = −Rᵀ,   ∂c_jk/∂δb_k = Rᵀ R_jᵀ,   ∂b̃_k/∂δb_k = I.
// Fisher information of the Gaussian model, then the Schur complement that removes the b_k:
//   I_X = Σ_jk A_jkᵀ Σ_jk⁻¹ A_jk − Σ_k F_kᵀ G_k⁻¹ F_k,
//   F_k = Σ_j B_jkᵀ Σ_jk⁻¹ A_jk,  G_k = Σ_j B_jkᵀ Σ_jk⁻¹ B_jk + σ_touch⁻² I,
// and the bound Cov(δθ, δt) ⪰ I_X⁻¹. Since the rotation error angle is |δθ| and the translation
// error |δt| to first order, sqrt(trace) of the blocks bound the RMS errors.
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace handeye {

// Camera point k of capture j, with the covariance of its error in the camera frame (mm²).
struct CrlbObservation {
  int capture = 0;  // index into end_to_base
  int touch = 0;    // index into touch_base
  Eigen::Matrix3d camera_covariance = Eigen::Matrix3d::Identity();
};

struct HandEyeCrlbInput {
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();  // the truth, mm
  std::vector<Eigen::Isometry3d> end_to_base;                       // per capture, mm
  std::vector<Eigen::Vector3d> touch_base;                          // true centres, mm
  std::vector<CrlbObservation> observations;
  // σ of each touch coordinate (mm). 0: the touch points are known exactly (no nuisance).
  double touch_sigma_mm = 0.3;
};

struct HandEyeCrlb {
  bool valid = false;
  std::string error;  // why not valid: the field and the reason
  // Bound on Cov(δθ [rad], δt [mm]).
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  // I_X
  Eigen::Vector3d rotation_sigma_deg = Eigen::Vector3d::Zero();  // per end-frame axis
  Eigen::Vector3d translation_sigma_mm = Eigen::Vector3d::Zero();
  double rotation_rms_deg = 0.0;    // sqrt(trace) of the rotation block, degrees
  double translation_rms_mm = 0.0;  // sqrt(trace) of the translation block
};

// Never throws: bad input (indices out of range, non-finite values, a covariance that is not
// symmetric positive definite, σ_touch < 0) or a geometry that does not determine X (too few
// captures or points) gives valid = false and the error.
HandEyeCrlb hand_eye_crlb(const HandEyeCrlbInput& input);

// Σ = diag(σ_x², σ_y², σ_z²) in the camera frame, from per-axis sigmas (mm).
Eigen::Matrix3d diagonal_covariance(const Eigen::Vector3d& sigma_mm);

}  // namespace handeye
