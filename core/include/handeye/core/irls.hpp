#pragma once
// Iteratively re-weighted least squares of section 3.4: fit, residuals (17)
// e_i = P_end − (R·P_cam + T), scale σ, u_i = |e_i| / σ, w_i = w(u_i), re-fit; stop after
// `max_iterations` fits or when the transform moves by less than `tolerance` (mm + rad).
#include <span>
#include <vector>

#include "handeye/core/rigid_fit.hpp"
#include "handeye/core/weight_function.hpp"

namespace handeye {

enum class RigidFitKind { svd, dual_quaternion };

enum class ResidualScale {
  rms,     // σ = sqrt(Σ|e_i|² / n), the paper's point error
  median,  // σ = median|e_i| / sqrt(χ²₃(0.5) / 3): equals the RMS for isotropic Gaussian
           // residuals, yet ignores up to half of the points being gross errors
};

struct IrlsOptions {
  WeightFunction weight = WeightFunction::standard(WeightKind::danish);
  ResidualScale scale = ResidualScale::rms;
  RigidFitKind fit = RigidFitKind::svd;
  int max_iterations = 50;  // number of fits, the first one with the prior weights
  double tolerance = 1e-9;
};

struct IrlsResult {
  bool ok = false;  // false when a fit had nothing to fit (every weight zero)
  Eigen::Isometry3d camera_to_end = Eigen::Isometry3d::Identity();
  std::vector<double> weights;  // prior · w(u) at the final transform
  int iterations = 0;           // fits done
  bool converged = false;
  double scale = 0.0;  // σ at the final transform, mm
};

// `prior` (empty = all 1) multiplies every weight; a zero prior excludes the point for good,
// also from the scale.
IrlsResult iterate_reweighted(std::span<const Eigen::Vector3d> camera,
                              std::span<const Eigen::Vector3d> end, std::span<const double> prior,
                              const IrlsOptions& options);

// One fit of the chosen kind.
RigidFit fit_rigid(RigidFitKind kind, std::span<const Eigen::Vector3d> camera,
                   std::span<const Eigen::Vector3d> end, std::span<const double> weights);

// Translation change (mm) plus rotation change (rad) between two transforms.
double transform_change(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// σ of the residual norms `errors` over the points with a non-zero prior; `scratch` avoids a
// heap allocation per call.
double residual_scale(ResidualScale scale, std::span<const double> errors,
                      std::span<const double> prior, std::vector<double>& scratch);

}  // namespace handeye
