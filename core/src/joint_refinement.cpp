#include "handeye/core/joint_refinement.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "handeye/core/hand_eye_ml.hpp"

namespace handeye {
namespace {

// A weight never reaches 0: a touch point that no camera point sees would leave its centre
// undetermined, and the normal equations singular.
constexpr double kMinWeight = 1e-8;
// The median of the χ² distribution with 3 degrees of freedom.
constexpr double kChi2Median3 = 2.365974;

}  // namespace

JointRefinement refine_jointly(const JointRefinementInput& input,
                               const JointRefinementOptions& options) {
  JointRefinement out;
  if (input.correspondences == nullptr) {
    out.error = "correspondences: missing";
    return out;
  }
  const Correspondences& c = *input.correspondences;
  if (input.camera_covariance.size() != c.size() ||
      input.touch_sigma_mm.size() != c.touch_base.size()) {
    out.error = "covariances: one per correspondence and one σ per touch point are needed";
    return out;
  }

  HandEyeMlInput ml;
  ml.end_to_base = c.end_to_base;
  ml.touch_measured = c.touch_base;
  ml.touch_sigmas_mm = input.touch_sigma_mm;
  ml.observations.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    ml.observations.push_back({c.capture[i], c.touch[i], c.camera[i], input.camera_covariance[i]});
  ml.observation_weights.assign(c.size(), 1.0);
  ml.touch_weights.assign(c.touch_base.size(), 1.0);
  for (int k : input.flagged_touches)
    if (k >= 0 && static_cast<std::size_t>(k) < ml.touch_weights.size())
      ml.touch_weights[static_cast<std::size_t>(k)] = kMinWeight;
  ml.initial = input.initial;
  // One Gauss-Newton step per re-weighting (iteratively re-weighted Gauss-Newton): the weights and
  // the estimate settle together, instead of a full solve for weights about to change.
  ml.max_iterations = 1;
  ml.want_covariance = false;  // only at the end

  // Σ⁻¹ once: the Mahalanobis norms below are needed every re-weighting.
  std::vector<Eigen::Matrix3d> information(c.size());
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Eigen::LLT<Eigen::Matrix3d> llt(input.camera_covariance[i]);
    if (llt.info() != Eigen::Success) {
      out.error = "camera_covariance[" + std::to_string(i) + "]: not positive definite";
      return out;
    }
    information[i] = llt.solve(Eigen::Matrix3d::Identity());
  }

  HandEyeMlEstimate estimate;
  std::vector<double> d2(c.size()), sorted, robust_weights(c.size(), 1.0);
  for (out.iterations = 1; out.iterations <= options.max_iterations; ++out.iterations) {
    estimate = hand_eye_ml_estimate(ml);
    if (!estimate.ok) {
      out.error = estimate.error;
      return out;
    }
    ml.initial = estimate.camera_to_end;  // the next solve starts where this one ended
    ml.initial_touch = estimate.touch_base;
    const Eigen::Matrix3d r_t = estimate.camera_to_end.linear().transpose();
    const Eigen::Vector3d t = estimate.camera_to_end.translation();
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Eigen::Vector3d p_end =
          c.end_to_base[static_cast<std::size_t>(c.capture[i])].inverse() *
          estimate.touch_base[static_cast<std::size_t>(c.touch[i])];
      const Eigen::Vector3d e = c.camera[i] - r_t * (p_end - t);
      d2[i] = e.dot(information[i] * e);
    }
    // The stated Σ holds the lookup's noise, not what it cannot see (an uncorrected range bias):
    // when the residuals say the camera points are worse, all of them are, by the variance
    // factor f = median(d²) / median(χ²₃), never below 1 (a pessimistic Σ stands).
    sorted = d2;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double f = std::max(1.0, sorted[sorted.size() / 2] / kChi2Median3);
    double change = std::abs(f - out.variance_factor);
    out.variance_factor = f;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const double w = std::max(kMinWeight, options.weight(std::sqrt(d2[i] / f)));
      change = std::max(change, std::abs(w - robust_weights[i]));
      robust_weights[i] = w;
      ml.observation_weights[i] = w / f;  // Σ·f
    }
    for (std::size_t k = 0; k < c.touch_base.size(); ++k) {
      const double d = (c.touch_base[k] - estimate.touch_base[k]).norm() / input.touch_sigma_mm[k];
      const double w = std::max(kMinWeight, options.weight(d));
      change = std::max(change, std::abs(w - ml.touch_weights[k]));
      ml.touch_weights[k] = w;
    }
    if (change <= options.tolerance && estimate.converged) {
      out.converged = true;
      break;
    }
  }
  // A last step under the final weights, with the covariance: the estimate and the reported
  // weights then agree even when the loop ran out (otherwise the step is ~0).
  out.iterations = std::min(out.iterations, options.max_iterations);
  ml.want_covariance = true;
  estimate = hand_eye_ml_estimate(ml);
  if (!estimate.ok) {
    out.error = estimate.error;
    return out;
  }
  out.ok = true;
  out.camera_to_end = estimate.camera_to_end;
  out.touch_base = estimate.touch_base;
  out.observation_weights = std::move(robust_weights);
  out.touch_weights = std::move(ml.touch_weights);
  out.covariance = estimate.covariance;  // Σ already scaled by the variance factor
  return out;
}

}  // namespace handeye
