#pragma once
// The maximum-likelihood camera_to_end of the CRLB's measurement model (hand_eye_crlb.hpp):
// X and the true touch centres b_k jointly, minimizing
//   Σ_jk |c_jk − X⁻¹T_j⁻¹b_k|²_{Σ_jk⁻¹} + Σ_k |b̃_k − b_k|² / σ_touch²
// by Gauss-Newton. It knows the noise model, so it is the efficient reference the bound is
// checked against and the bench's "what the bound is worth" row, not a production solver (no
// gross-error handling).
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
  // Start; empty = the unweighted SVD rigid fit of the camera points to T_j⁻¹·b̃_k.
  std::optional<Eigen::Isometry3d> initial;
  int max_iterations = 50;
};

struct HandEyeMlEstimate {
  bool ok = false;
  std::string error;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::vector<Eigen::Vector3d> touch_base;  // estimated true centres
  int iterations = 0;
  bool converged = false;
  double cost = 0.0;  // the weighted sum of squares above, at the solution
};

HandEyeMlEstimate hand_eye_ml_estimate(const HandEyeMlInput& input);

}  // namespace handeye
