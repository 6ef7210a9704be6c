#pragma once
// The robust method's last stage when the problem states its noise: every capture point's
// covariance Σ_jk (camera frame) and every touch point's σ_k. It estimates camera_to_end X and
// the true touch centres b_k together, minimizing
//   Σ_jk w_jk·|c_jk − X⁻¹T_j⁻¹b_k|²_{Σ_jk⁻¹} + Σ_k v_k·|b̃_k − b_k|²/σ_k²
// (the measurement model of hand_eye_crlb.hpp, solved by hand_eye_ml.hpp), re-weighting both
// kinds of term with the Danish function of their Mahalanobis norms:
//   d_jk = |c_jk − X⁻¹T_j⁻¹b_k|_{Σ⁻¹},  d_k = |b̃_k − b_k| / σ_k,
//   w = 1 for d <= k0, exp(1 − (d/k0)²) beyond, k0 = sqrt(χ²₃(0.99)) = 3.368,
// where the camera points' d is first divided by sqrt(f), f the variance factor (>= 1) of their
// residuals, and their weights by f: Σ states the lookup's noise, not an uncorrected bias.
// Why: the camera's error is mostly along its ray (z, about 10x the lateral), and a touch error
// is shared by every capture of that circle. The point-pair fit weighs x, y, z alike and puts a
// touch error into every pair; here a bad touch costs only its own prior (its circle's centre then
// comes from the camera points), and a bad camera point only itself.
#include <Eigen/Geometry>
#include <string>
#include <vector>

#include "handeye/core/correspondences.hpp"
#include "handeye/core/weight_function.hpp"

namespace handeye {

struct JointRefinementOptions {
  WeightFunction weight{WeightKind::danish, 3.368, 0.0};
  int max_iterations = 50;  // re-weightings, one Gauss-Newton step each
  double tolerance = 1e-6;  // stop when no weight changes by more than this and the step is tiny
};

struct JointRefinementInput {
  const Correspondences* correspondences = nullptr;  // mm
  std::vector<Eigen::Matrix3d> camera_covariance;    // per correspondence, mm²
  std::vector<double> touch_sigma_mm;                // per touch point of the correspondences
  Eigen::Isometry3d initial = Eigen::Isometry3d::Identity();
  std::vector<int> flagged_touches;  // touch positions screened out: their priors start at 0
};

struct JointRefinement {
  bool ok = false;
  std::string error;
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();  // mm
  std::vector<Eigen::Vector3d> touch_base;                          // estimated b_k, mm
  std::vector<double> observation_weights;  // w_jk (the robust weight; the fit used w_jk / f)
  std::vector<double> touch_weights;        // v_k
  // The camera covariances were scaled by this (>= 1) when the residuals showed them optimistic.
  double variance_factor = 1.0;
  int iterations = 0;  // re-weightings
  bool converged = false;
  Eigen::Matrix<double, 6, 6> covariance = Eigen::Matrix<double, 6, 6>::Zero();  // (δθ, δt)
};

JointRefinement refine_jointly(const JointRefinementInput& input,
                               const JointRefinementOptions& options = {});

}  // namespace handeye
