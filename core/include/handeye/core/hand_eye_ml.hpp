#pragma once
// The maximum-likelihood camera_to_end of the CRLB's measurement model (hand_eye_crlb.hpp):
// X and the true touch centres b_k jointly, minimizing
//   Σ_jk |c_jk − X⁻¹T_j⁻¹b_k|²_{Σ_jk⁻¹} + Σ_k |b̃_k − b_k|² / σ_touch²
// by Gauss-Newton. Given the noise model it is the efficient reference the bound is checked
// against (the bench's "what the bound is worth" row). With weights it is the weighted
// least-squares step of the robust method's joint refinement (joint_refinement.hpp), which
// handles the gross errors.
#include <Eigen/Geometry>
#include <optional>
#include <string>
#include <vector>

namespace handeye {

struct MlObservation {
  int capture = 0;                                   // index into end_to_base
  int touch = 0;                                     // index into touch_measured
  Eigen::Vector3d camera = Eigen::Vector3d::Zero();  // measured camera point, mm
  Eigen::Matrix3d camera_covariance = Eigen::Matrix3d::Identity();
};

struct HandEyeMlInput {
  std::vector<Eigen::Isometry3d> end_to_base;   // per capture, mm
  std::vector<Eigen::Vector3d> touch_measured;  // b̃_k, mm
  std::vector<MlObservation> observations;
  double touch_sigma_mm = 0.3;  // 0: touch points taken as exact
  // Per touch point, overriding touch_sigma_mm (> 0 each); empty = touch_sigma_mm for all.
  std::vector<double> touch_sigmas_mm;
  // Weights in [0, 1] multiplying each term of the cost; empty = all 1.
  std::vector<double> observation_weights;
  std::vector<double> touch_weights;
  // Start; empty = the unweighted SVD rigid fit of the camera points to T_j⁻¹·b̃_k.
  std::optional<Eigen::Isometry3d> initial;
  std::vector<Eigen::Vector3d> initial_touch;  // start of the touch centres; empty = touch_measured
  int max_iterations = 50;
  bool want_covariance = true;  // false: `covariance` stays zero (it costs a full inverse)
};

struct HandEyeMlEstimate {
  bool ok = false;
  std::string error;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> touch_base;  // estimated true centres
  int iterations = 0;
  bool converged = false;
  double cost = 0.0;  // the weighted sum of squares above, at the solution
  // Inverse of the normal equations' matrix at the solution, block of (δθ [rad], δt [mm]) (the
  // touch centres marginalized): the covariance when the weights and Σ are right.
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();
};

HandEyeMlEstimate hand_eye_ml_estimate(const HandEyeMlInput& input);

}  // namespace handeye
