#include "handeye/core/irls.hpp"

#include <algorithm>
#include <cmath>

#include "handeye/core/dual_quaternion_fit.hpp"
#include "handeye/core/pose.hpp"

namespace handeye {
namespace {

// sqrt(χ²₃ median / 3): the median of |e|/σ_rms for isotropic Gaussian residuals.
constexpr double kMedianToRms = 0.88808;  // sqrt(2.365974 / 3)

void compute_errors(const Eigen::Isometry3d& x, std::span<const Eigen::Vector3d> camera,
                    std::span<const Eigen::Vector3d> end, std::vector<double>& errors) {
  const Eigen::Matrix3d r = x.linear();
  const Eigen::Vector3d t = x.translation();
  const std::size_t n = camera.size();
  double* out = errors.data();
  for (std::size_t i = 0; i < n; ++i) out[i] = (end[i] - (r * camera[i] + t)).norm();
}

}  // namespace

RigidFit fit_rigid(RigidFitKind kind, std::span<const Eigen::Vector3d> camera,
                   std::span<const Eigen::Vector3d> end, std::span<const double> weights) {
  return kind == RigidFitKind::svd ? fit_rigid_svd(camera, end, weights)
                                   : fit_rigid_dual_quaternion(camera, end, weights);
}

double transform_change(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm() +
         rotation_angle_between(a.linear(), b.linear());
}

double residual_scale(ResidualScale scale, std::span<const double> errors,
                      std::span<const double> prior, std::vector<double>& scratch) {
  const bool unit = prior.empty();
  if (scale == ResidualScale::rms) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < errors.size(); ++i) {
      if (!unit && prior[i] == 0.0) continue;
      sum += errors[i] * errors[i];
      ++n;
    }
    return n == 0 ? 0.0 : std::sqrt(sum / static_cast<double>(n));
  }
  scratch.clear();
  for (std::size_t i = 0; i < errors.size(); ++i)
    if (unit || prior[i] != 0.0) scratch.push_back(errors[i]);
  if (scratch.empty()) return 0.0;
  const auto middle = scratch.begin() + static_cast<std::ptrdiff_t>(scratch.size() / 2);
  std::nth_element(scratch.begin(), middle, scratch.end());
  double median = *middle;
  if (scratch.size() % 2 == 0) median = 0.5 * (median + *std::max_element(scratch.begin(), middle));
  return median / kMedianToRms;
}

IrlsResult iterate_reweighted(std::span<const Eigen::Vector3d> camera,
                              std::span<const Eigen::Vector3d> end, std::span<const double> prior,
                              const IrlsOptions& options) {
  const std::size_t n = camera.size();
  IrlsResult result;
  std::vector<double> weights(n, 1.0), errors(n, 0.0), scratch;
  scratch.reserve(n);
  if (!prior.empty()) std::copy(prior.begin(), prior.end(), weights.begin());

  auto reweight = [&](const Eigen::Isometry3d& x) {
    compute_errors(x, camera, end, errors);
    const double sigma = residual_scale(options.scale, errors, prior, scratch);
    // σ = 0 only for exact data: nothing to down-weight.
    if (prior.empty()) {
      for (std::size_t i = 0; i < n; ++i)
        weights[i] = sigma > 0.0 ? options.weight(errors[i] / sigma) : 1.0;
    } else {
      for (std::size_t i = 0; i < n; ++i)
        weights[i] = sigma > 0.0 && prior[i] != 0.0 ? prior[i] * options.weight(errors[i] / sigma)
                                                    : prior[i];
    }
    return sigma;
  };

  Eigen::Isometry3d previous = Eigen::Isometry3d::Identity();
  for (int it = 1; it <= options.max_iterations; ++it) {
    const RigidFit fit = fit_rigid(options.fit, camera, end, weights);
    if (!fit.ok) return result;
    result.camera_to_end = fit.camera_to_end;
    result.iterations = it;
    // The translation change alone is a lower bound of transform_change: while it is above the
    // tolerance the rotation angle (two 3x3 products and an atan2) need not be computed.
    if (it > 1 &&
        (fit.camera_to_end.translation() - previous.translation()).norm() < options.tolerance &&
        transform_change(fit.camera_to_end, previous) < options.tolerance) {
      result.converged = true;
      break;
    }
    previous = fit.camera_to_end;
    if (it < options.max_iterations) reweight(fit.camera_to_end);
  }
  result.scale = reweight(result.camera_to_end);
  result.weights = std::move(weights);
  result.ok = true;
  return result;
}

}  // namespace handeye
